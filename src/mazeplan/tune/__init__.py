"""The auto-tuner: a study searches a design space of the planner's knobs on one scenario.

The public face is this package's modules: ``scenario`` (the true world a design point is judged in),
``space`` (the knobs), ``outcome`` (what a point achieved, and the order on outcomes), ``evaluators`` (what
plans with points and judges them, and how a list of points is split over an engine) and ``study`` (ask/tell,
the run loop, resuming). Below them, one wing per job, each a package with its own curated ``__init__``:
``strategies/`` (the registry of search strategies: a new strategy goes there), ``ordinal/`` (the ranking
model, the strategy and the Optuna sampler built on it: a new tuner feature goes there), ``engines/`` (where
work runs: a new engine) and ``store/`` (where studies are kept: a new storage backend). The wings read the
tuner's terms (scenario, space, outcome), never the study or the evaluators; ``tests/test_layers.py`` checks it.
"""

from typing import Any

from mazeplan.tune.evaluators import Evaluator, PointEvaluator
from mazeplan.tune.scenario import Scenario
from mazeplan.tune.space import DesignSpace, Knob, default_space
from mazeplan.tune.strategies import make_strategy
from mazeplan.tune.study import FrozenTrial, Study, StudyResult, Trial, create_study

__all__ = ["DesignSpace", "Evaluator", "FrozenTrial", "Knob", "OrdinalSampler", "PointEvaluator", "Scenario", "Study",
           "StudyResult", "Trial", "create_study", "default_space", "design_objective", "make_strategy"]


def __getattr__(name: str) -> Any:
    """``OrdinalSampler`` and ``design_objective`` load Optuna only when asked for."""
    if name in ("OrdinalSampler", "design_objective"):
        from mazeplan.tune import ordinal

        return getattr(ordinal, name)
    raise AttributeError(f"module 'mazeplan.tune' has no attribute {name!r}")
