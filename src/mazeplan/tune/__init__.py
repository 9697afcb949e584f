"""The auto-tuner: design spaces, studies, strategies, the ranking model and engines."""

from typing import Any

from mazeplan.tune.scenario import Scenario
from mazeplan.tune.space import DesignSpace, Knob, default_space
from mazeplan.tune.strategies import make_strategy
from mazeplan.tune.study import Evaluator, FrozenTrial, PointEvaluator, Study, StudyResult, Trial, create_study

__all__ = ["DesignSpace", "Evaluator", "FrozenTrial", "Knob", "OrdinalSampler", "PointEvaluator", "Scenario", "Study",
           "StudyResult", "Trial", "create_study", "default_space", "design_objective", "make_strategy"]


def __getattr__(name: str) -> Any:
    """``OrdinalSampler`` and ``design_objective`` load Optuna only when asked for."""
    if name in ("OrdinalSampler", "design_objective"):
        from mazeplan.tune import optuna_sampler

        return getattr(optuna_sampler, name)
    raise AttributeError(f"module 'mazeplan.tune' has no attribute {name!r}")
