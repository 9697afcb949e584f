"""Every registered strategy and every engine passes the shipped checkers (as scikit-learn runs
``check_estimator`` on its own estimators), and the checkers catch what breaks the contracts."""

from __future__ import annotations

import os

import pytest
from tests.tune.conftest import SMALL_KNOBS

from mazeplan.testing import check_engine, check_strategy
from mazeplan.tune.engines import InlineEngine, LocalEngine, RayEngine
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


@pytest.mark.parametrize("make", [InlineEngine, lambda: LocalEngine(workers=1), lambda: LocalEngine(workers=2)],
                         ids=["inline", "local-1", "local-2"])
def test_every_engine_keeps_the_contract(make):
    engine = make()
    try:
        check_engine(engine)
    finally:
        engine.close()


def test_the_automatic_engine_runs_inline_until_a_call_is_slow(monkeypatch):
    """``LocalEngine()`` evaluates in this process (no pool) while calls are quick, starts the pool of all cores
    after one (not the first) that took longer than ``POOL_AFTER_S``, and keeps the contract across the switch."""
    from mazeplan.tune import engines

    engine = LocalEngine()
    try:
        monkeypatch.setattr(engines, "POOL_AFTER_S", -1.0)
        assert engine.map(abs, [-1, 2]) == [1, 2] and engine.workers == 1  # the first call does not count
        engine.map(abs, [-3])
        assert engine.workers == engine.cores == (os.cpu_count() or 1)
        check_engine(engine)
    finally:
        engine.close()


def test_the_ray_engine_keeps_the_contract(ray_local):
    engine = RayEngine()
    try:
        check_engine(engine)
    finally:
        engine.close()


class Reversed(InlineEngine):
    name = "reversed"

    def map(self, fn, items):
        return [fn(x) for x in items][::-1]


def test_check_engine_catches_an_engine_that_loses_the_order():
    with pytest.raises(AssertionError, match="order"):
        check_engine(Reversed())
