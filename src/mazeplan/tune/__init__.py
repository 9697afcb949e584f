"""The auto-tuner: design spaces, studies, strategies, the ranking model and engines."""

from mazeplan.tune.space import DesignSpace, Knob, default_space
from mazeplan.tune.study import PointEvaluator, Study, StudyResult, Trial

__all__ = ["DesignSpace", "Knob", "PointEvaluator", "Study", "StudyResult", "Trial", "default_space"]
