"""The ordinal model's wing: the ranking model trained on partial rankings and the strategy and sampler
that search with it (after Cosenza et al., IPDPS 2017).

A new tuner feature of the model goes here: a maze or design feature in ``features``, a ranking rule in
``ranking``, the model and its training in ``model``, a search rule in ``search`` (``OrdinalSearch``, the
``ordinal`` strategy of the :mod:`~mazeplan.tune.strategies` registry), Optuna's side in ``optuna_sampler``;
``ranksvm`` is the scikit-learn estimator the training cross-validates with. Private: ``_candidates`` (every
candidate's design terms, computed once per study) and ``_transfer`` (portfolio, per-maze rankers, their
weights, the exploration share). The wing reads the tuner's terms (scenario, space, outcome), the strategy
base and the store's attribute names, never the study: a study runs it through the ``Strategy`` interface.
"""

from typing import Any

from mazeplan.tune.ordinal._candidates import Candidates, build_candidates
from mazeplan.tune.ordinal.features import CONTEXT_NAMES, FEATURE_NAMES, context_features, joint_features, maze_features
from mazeplan.tune.ordinal.model import TrainingMaze, TunerModel, default_model, is_model_file, train_model
from mazeplan.tune.ordinal.search import OrdinalSearch

#: Names that load a heavy dependency only when asked for: Optuna (the sampler) and scikit-learn (the estimator).
_LAZY = {"OrdinalSampler": "optuna_sampler", "design_objective": "optuna_sampler", "RankSVM": "ranksvm",
         "select_c": "ranksvm"}

__all__ = ["CONTEXT_NAMES", "FEATURE_NAMES", "Candidates", "OrdinalSampler", "OrdinalSearch", "RankSVM",
           "TrainingMaze", "TunerModel", "build_candidates", "context_features", "default_model", "design_objective",
           "is_model_file", "joint_features", "maze_features", "select_c", "train_model"]


def __getattr__(name: str) -> Any:
    """``OrdinalSampler``, ``design_objective`` (Optuna), ``RankSVM`` and ``select_c`` (scikit-learn) on first use."""
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(f"mazeplan.tune.ordinal.{_LAZY[name]}"), name)
    raise AttributeError(f"module 'mazeplan.tune.ordinal' has no attribute {name!r}")
