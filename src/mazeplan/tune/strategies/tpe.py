"""Optuna's samplers through its ask-and-tell interface: TPE and quasi-Monte Carlo (Sobol)."""

from __future__ import annotations

from typing import Any

from mazeplan.tune.outcome import Outcome
from mazeplan.tune.scenario import Scenario
from mazeplan.tune.space import DesignSpace, Point
from mazeplan.tune.strategies.base import Strategy


class OptunaSearch(Strategy):
    """An Optuna sampler minimising :meth:`Outcome.loss`. A discrete knob is offered to the
    sampler as the integer index of its level (its levels are ordered), a continuous one as a
    float range (log where the knob says so). Optuna's log messages are turned down to warnings."""

    name = "optuna"

    def sampler(self, seed: int) -> Any:
        """The Optuna sampler (subclasses)."""
        raise NotImplementedError

    def start(self, space: DesignSpace, scenario: Scenario, seed: int) -> None:
        import optuna

        super().start(space, scenario, seed)
        optuna.logging.set_verbosity(optuna.logging.WARNING)
        self._study = optuna.create_study(direction="minimize", sampler=self.sampler(seed))
        self._pending: dict[str, list[Any]] = {}

    def ask(self) -> Point | None:
        trial = self._study.ask()
        point: Point = {}
        for k in self.space.knobs:
            if k.discrete:
                point[k.name] = k.levels[trial.suggest_int(k.name, 0, len(k.levels) - 1)]
            else:
                lo, hi = sorted((float(k.low or 0.0), float(k.high or 0.0)))
                if k.log and lo < 0:
                    point[k.name] = -trial.suggest_float(k.name, -hi, -lo, log=True)
                else:
                    point[k.name] = trial.suggest_float(k.name, lo, hi, log=k.log)
        self._pending.setdefault(self.space.key(point), []).append(trial)
        return point

    def tell(self, point: Point, outcome: Outcome) -> None:
        waiting = self._pending.get(self.space.key(point))
        if waiting:
            self._study.tell(waiting.pop(0), outcome.loss())


class TPESearch(OptunaSearch):
    """Tree-structured Parzen estimator (``optuna.samplers.TPESampler(seed=seed, constant_liar=True)``: the
    points of a batch asked before any is told are kept apart); ``multivariate`` and ``group`` are
    the sampler's options of those names (a joint density over the knobs)."""

    name = "tpe"

    def __init__(self, n_startup_trials: int = 10, multivariate: bool = False, group: bool = False):
        self.n_startup_trials = n_startup_trials
        self.multivariate, self.group = multivariate, group

    def sampler(self, seed: int) -> Any:
        import warnings

        import optuna

        with warnings.catch_warnings():  # constant_liar is marked experimental
            warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
            return optuna.samplers.TPESampler(seed=seed, n_startup_trials=self.n_startup_trials, constant_liar=True,
                                              multivariate=self.multivariate, group=self.group)


class QMCSearch(OptunaSearch):
    """Scrambled Sobol points (``optuna.samplers.QMCSampler(qmc_type="sobol", scramble=True, seed=seed)``):
    a space-filling sequence over the knobs' level indices, for discrete spaces a stratified random search."""

    name = "qmc"

    def sampler(self, seed: int) -> Any:
        import warnings

        import optuna

        with warnings.catch_warnings():  # "QMCSampler is experimental": stable since Optuna 3.0 in what is used here
            warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
            return optuna.samplers.QMCSampler(qmc_type="sobol", scramble=True, seed=seed,
                                              warn_independent_sampling=False)
