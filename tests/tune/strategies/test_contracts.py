"""Every registered strategy passes the shipped checker (as scikit-learn runs ``check_estimator`` on its own
estimators), and the checker catches what breaks the contract."""

from __future__ import annotations

import pytest
from tests.tune.conftest import SMALL_KNOBS

from mazeplan.testing import check_strategy
from mazeplan.tune.space import DesignSpace
from mazeplan.tune.strategies import STRATEGY_NAMES, make_strategy
from mazeplan.tune.strategies.simple import RandomSearch


@pytest.mark.parametrize("name", STRATEGY_NAMES)
def test_every_registered_strategy_keeps_the_contract(name, relative_model):
    if name == "ordinal":  # the shipped model knows the default space: check on the small space's model
        check_strategy(make_strategy(name, model=relative_model), DesignSpace(list(SMALL_KNOBS)))
    else:
        check_strategy(make_strategy(name))


class Forgetful(RandomSearch):
    """Keeps its random stream across starts: a restart does not begin the same search again."""

    name = "forgetful"

    def start(self, space, scenario, seed):
        rng = getattr(self, "_rng", None)
        super().start(space, scenario, seed)
        if rng is not None:
            self._rng = rng
            self._order = rng.permutation(space.size)


class Greedy(RandomSearch):
    """Proposes one point too many."""

    name = "greedy"

    def ask_batch(self, n):
        return super().ask_batch(n + 1)


@pytest.mark.parametrize(("strategy", "message"), [(Forgetful(), "forget"), (Greedy(), "gave 5 points")])
def test_check_strategy_catches_a_broken_strategy(strategy, message):
    with pytest.raises(AssertionError, match=message):
        check_strategy(strategy)
