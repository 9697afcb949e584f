"""SMAC3 (random-forest Bayesian optimisation) as a bench-only peer of another family.

``SMACSearch`` drives ``smac.HyperparameterOptimizationFacade`` (random forest, log expected
improvement, local and random search over the configuration space) through its ask-and-tell
interface. Each discrete knob is an ordinal hyperparameter over its level indices (the levels
are ordered); the cost is :meth:`~mazeplan.tune.outcome.Outcome.loss`. SMAC is an optional
install (``pip install smac``); nothing outside the benchmark imports this module.
"""

from __future__ import annotations

import shutil
import tempfile
import weakref
from pathlib import Path
from typing import Any

from mazeplan.errors import MazeplanError
from mazeplan.tune.outcome import Outcome
from mazeplan.tune.scenario import Scenario
from mazeplan.tune.space import DesignSpace, Point
from mazeplan.tune.strategies.base import Strategy


class SMACSearch(Strategy):
    """SMAC3's hyperparameter-optimisation facade, ``n_initial`` Sobol points first (the same
    start as the project's TPE), the surrogate retrained after every 8 results (SMAC's default)."""

    name = "smac"

    def __init__(self, n_initial: int = 10, n_trials: int = 10_000):
        self.n_initial, self.n_trials = n_initial, n_trials

    def start(self, space: DesignSpace, scenario: Scenario, seed: int) -> None:
        try:
            from ConfigSpace import ConfigurationSpace, OrdinalHyperparameter
            from smac import HyperparameterOptimizationFacade as Facade
            from smac import Scenario as SMACScenario
        except ImportError:
            raise MazeplanError("the smac peer needs SMAC3: pip install smac") from None
        super().start(space, scenario, seed)
        if not all(k.discrete for k in space.knobs):
            raise MazeplanError("the smac peer searches discrete knobs only")
        cs = ConfigurationSpace(seed=seed)
        cs.add([OrdinalHyperparameter(k.name, list(range(len(k.levels)))) for k in space.knobs])
        folder = tempfile.mkdtemp(prefix="mazeplan-smac-")  # SMAC's own files, removed with the strategy
        weakref.finalize(self, shutil.rmtree, folder, True)
        sc = SMACScenario(cs, deterministic=True, n_trials=self.n_trials, seed=seed, output_directory=Path(folder))
        self._smac = Facade(sc, lambda config, seed=0: 0.0, overwrite=True, logging_level=40,
                         initial_design=Facade.get_initial_design(sc, n_configs=self.n_initial))
        self._pending: dict[str, list[Any]] = {}

    def ask(self) -> Point | None:
        from smac.main.exceptions import ConfigurationSpaceExhaustedException

        try:
            info = self._smac.ask()
        except (ConfigurationSpaceExhaustedException, StopIteration):  # every point proposed
            return None
        point = {k.name: k.levels[int(info.config[k.name])] for k in self.space.knobs}
        self._pending.setdefault(self.space.key(point), []).append(info)
        return point

    def tell(self, point: Point, outcome: Outcome) -> None:
        from smac.runhistory.dataclasses import TrialValue

        waiting = self._pending.get(self.space.key(point))
        if waiting:
            self._smac.tell(waiting.pop(0), TrialValue(cost=outcome.loss()), save=False)
