"""TunerModel: a trained ranking model over (maze, design point), saved as JSON.

``train_model`` fits :class:`~mazeplan.tune.ordinal.ranksvm.RankSVM` on the joint feature map of
training mazes' partial rankings, with C = 100 by default (given several, C is chosen by
cross-validation across mazes on Kendall tau). Maze features are scaled robustly (median and
inter-quartile range of the training mazes, clipped to +-3), so a maze unlike every training one
is not scored 13 standard deviations out. Beside the global ranker a model holds, for transfer
(:mod:`mazeplan.tune.ordinal._transfer`), one small ranker per training maze (weights over design terms:
an ensemble weighted by how well each ranks the maze in front of it) and a zero-shot portfolio
(points chosen greedily so that one is near-best on as many training mazes as possible). The
package ships one trained on the built-in training suite (:func:`default_model`).
"""

from __future__ import annotations

import hashlib
import json
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from mazeplan.errors import MazeplanError
from mazeplan.files import read_text, write_atomic
from mazeplan.jsonfile import read_json
from mazeplan.maze import Maze
from mazeplan.tune.ordinal._transfer import fit_members, greedy_portfolio, portfolio_tables
from mazeplan.tune.ordinal.features import (
    CONTEXT_NAMES,
    FEATURE_NAMES,
    context_features,
    design_terms,
    fold_weights,
    joint_features,
    maze_features,
)
from mazeplan.tune.ordinal.ranking import REGRET_BOUNDS, ranking_levels, regret_levels
from mazeplan.tune.outcome import Outcome
from mazeplan.tune.scenario import Scenario
from mazeplan.tune.space import DesignSpace, Point

FORMAT = "mazeplan-tuner-model/4"
#: Robustly scaled maze features are clipped to this many scale units.
Q_CLIP = 3.0
DEFAULT_MODEL_FILE = "tuner_model.json"


def is_model_file(path: str | Path) -> bool:
    """Whether ``path`` holds a tuner model, of this version or an older one (its ``format`` says so)."""
    try:
        data = json.loads(read_text(path))
    except (MazeplanError, ValueError, RecursionError):
        return False
    return isinstance(data, dict) and str(data.get("format", "")).startswith(FORMAT.split("/")[0] + "/")


@dataclass
class TunerModel:
    """Ranking weights over Phi(q, t), with the scaling of q and the space that defines t.

    Attributes:
        space: The design space whose knobs encode t (points outside its levels are fine).
        q_mean: Centre of the training mazes' features (their median).  # [Q]
        q_scale: Their spread (inter-quartile range / 1.349; 1 where constant).  # [Q]
        coef: Weights w over Phi.  # [F]
        C: The chosen C.
        kind: ``joint`` or ``concat`` feature map.
        info: Training record (mazes, evaluations, pairs, seconds, the C -> tau table).
        members: One ranker per training maze, weights over design terms (``relative`` only).  # [M, D]
        portfolio: Zero-shot first points, in order.
    """

    space: DesignSpace
    q_mean: np.ndarray
    q_scale: np.ndarray
    coef: np.ndarray
    C: float = 1.0  # noqa: N815
    kind: str = "joint"
    info: dict[str, Any] = field(default_factory=dict)
    members: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    portfolio: list[Point] = field(default_factory=list)

    def maze_q(self, maze: Maze, from_start: np.ndarray | None = None) -> np.ndarray:
        """Robustly scaled maze features (``from_start``: as :func:`~mazeplan.tune.ordinal.features.maze_features`
        takes it), clipped to +-:data:`Q_CLIP`.  # [Q]"""
        return np.clip((maze_features(maze, from_start) - self.q_mean) / self.q_scale, -Q_CLIP, Q_CLIP)

    @property
    def pairs(self) -> int | None:
        """Leading columns of t whose pairwise products the ``relative`` map keeps (the knobs)."""
        return len(self.space.knobs) if self.kind == "relative" else None

    def encode_values(self, space: DesignSpace, values: np.ndarray, scenario: Scenario | None = None) -> np.ndarray:
        """Design encodings t of knob-value rows of ``space`` (:meth:`DesignSpace.values`) on this model's
        knob scales, followed (``kind="relative"``) by their
        :func:`~mazeplan.tune.ordinal.features.context_features` in ``scenario``.  # [N, K (+ R)]"""
        missing = set(self.space.names) - set(space.names)
        if missing:
            raise MazeplanError(f"the model was trained on knobs {list(self.space.names)}; "
                                f"the points lack {sorted(missing)}")
        own = values[:, [space.names.index(n) for n in self.space.names]]
        t = self.space.encode_values(own)
        if self.kind != "relative":
            return t
        if scenario is None:
            raise MazeplanError("a 'relative' tuner model needs the scenario to encode design points")
        return np.hstack([t, context_features(self.space, own, scenario)])

    def encode(self, points: Sequence[Mapping[str, float]], scenario: Scenario | None = None) -> np.ndarray:
        """:meth:`encode_values` of points of this model's space.  # [N, K (+ R)]"""
        return self.encode_values(self.space, self.space.values(points) if points else
                                  np.zeros((0, len(self.space.names))), scenario)

    def phi(self, q: np.ndarray, t: np.ndarray) -> np.ndarray:
        """Phi(q, t).  # [N, F]"""
        return joint_features(q, t, self.kind, self.pairs)

    @property
    def n_design(self) -> int:
        """Number of design terms of a ``relative`` model (the length of :meth:`design_weights`)."""
        return int(design_terms(np.zeros((1, len(self.space.knobs) + len(CONTEXT_NAMES))), self.pairs).shape[1])

    def design_weights(self, maze: Maze, from_start: np.ndarray | None = None) -> np.ndarray:
        """Weights over ``design_terms(t)`` that score ``maze``'s candidates in one product
        (:func:`~mazeplan.tune.ordinal.features.fold_weights`; a ``relative`` model only; ``from_start`` as
        :meth:`maze_q` takes it).  # [D]"""
        if self.kind != "relative":
            raise MazeplanError(f"only a 'relative' model scores by design terms alone, this one is {self.kind!r}")
        return fold_weights(self.coef, self.maze_q(maze, from_start), self.n_design,
                            len(self.space.knobs) + len(CONTEXT_NAMES))

    def scores(self, maze: Maze, points: Sequence[Mapping[str, float]], scenario: Scenario | None = None
               ) -> np.ndarray:
        """Predicted ranking scores of ``points`` on ``maze`` (higher is better; the default
        scenario unless ``scenario`` is given).  # [N]"""
        sc = scenario if scenario is not None else Scenario.default(maze)
        return self.phi(self.maze_q(maze), self.encode(points, sc)) @ self.coef

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {"format": FORMAT, "space": self.space.to_dict(), "features": list(FEATURE_NAMES),
                "context": list(CONTEXT_NAMES) if self.kind == "relative" else [],
                "q_mean": self.q_mean.tolist(), "q_scale": self.q_scale.tolist(), "coef": self.coef.tolist(),
                "C": self.C, "kind": self.kind, "info": self.info, "members": self.members.tolist(),
                "portfolio": self.portfolio}

    def digest(self) -> str:
        """A short hash of the model's content (not of a file name): a study run with it is keyed on this."""
        return hashlib.sha1(json.dumps(self.to_dict(), sort_keys=True).encode()).hexdigest()[:12]

    def save(self, path: str | Path) -> None:
        """Write the model as JSON (whole: see :func:`~mazeplan.files.write_atomic`)."""
        write_atomic(path, json.dumps(self.to_dict(), indent=1))

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], source: str = "<model>") -> TunerModel:
        """Inverse of :meth:`to_dict`, with clear errors."""
        if not isinstance(data, Mapping) or data.get("format") != FORMAT:
            raise MazeplanError(f"{source}: not a mazeplan tuner model (expected format {FORMAT!r})")
        if list(data.get("features", [])) != list(FEATURE_NAMES):
            raise MazeplanError(f"{source}: the model's maze features differ from this version's; retrain it")
        try:
            model = cls(DesignSpace.from_dict(data["space"]), np.asarray(data["q_mean"], float),
                        np.asarray(data["q_scale"], float), np.asarray(data["coef"], float), float(data["C"]),
                        str(data["kind"]), dict(data.get("info", {})),
                        np.asarray(data.get("members", []), float).reshape(-1, len(data["members"][0])
                                                                           if data.get("members") else 0),
                        [{str(k): float(v) for k, v in p.items()} for p in data.get("portfolio", [])])
        except (KeyError, TypeError, ValueError, AttributeError) as err:
            raise MazeplanError(f"{source}: broken tuner model ({err})") from None
        if model.kind == "relative" and list(data.get("context", [])) != list(CONTEXT_NAMES):
            raise MazeplanError(f"{source}: the model's design-context features differ from this version's; retrain it")
        k, q = len(model.space.knobs) + (len(CONTEXT_NAMES) if model.kind == "relative" else 0), len(FEATURE_NAMES)
        expected = joint_features(np.zeros(q), np.zeros((1, k)), model.kind, model.pairs).shape[1]
        if model.coef.shape != (expected,):
            raise MazeplanError(f"{source}: the model has {model.coef.size} weights, expected {expected}")
        if model.members.size and model.members.shape[1] != model.n_design:
            raise MazeplanError(f"{source}: the model's per-maze rankers have {model.members.shape[1]} weights, "
                                f"expected {model.n_design}")
        return model

    @classmethod
    def load(cls, path: str | Path) -> TunerModel:
        """Read a model file."""
        return cls.from_dict(read_json(path, "the model"), str(path))


def default_model() -> TunerModel:
    """The model shipped in the package (trained on the built-in training suite)."""
    ref = resources.files("mazeplan") / "data" / DEFAULT_MODEL_FILE
    if not ref.is_file():
        raise MazeplanError("the shipped tuner model is missing; train one with `mazeplan tune-train`")
    return TunerModel.from_dict(json.loads(ref.read_text()), f"mazeplan/data/{DEFAULT_MODEL_FILE}")


@dataclass(frozen=True)
class TrainingMaze:
    """One training maze's evaluated points and outcomes."""

    maze: Maze
    points: list[Point]
    outcomes: list[Outcome]
    scenario: Scenario | None = None  # None: the default true world on ``maze``


def training_matrix(data: Sequence[TrainingMaze], space: DesignSpace, features: np.ndarray, q_mean: np.ndarray,
                    q_scale: np.ndarray, kind: str = "joint") -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(X [N, F], levels y [N], groups [N]) of the training data, whose mazes' :func:`maze_features` are the
    rows of ``features`` [M, Q]."""
    xs, ys, gs = [], [], []
    for g, d in enumerate(data):
        q = np.clip((features[g] - q_mean) / q_scale, -Q_CLIP, Q_CLIP)
        sc = d.scenario if d.scenario is not None else Scenario.default(d.maze)
        values = space.values(d.points)
        t = space.encode_values(values)
        if kind == "relative":
            t = np.hstack([t, context_features(space, values, sc)])
        xs.append(joint_features(q, t, kind, len(space.knobs) if kind == "relative" else None))
        ys.append(ranking_levels(d.outcomes))
        gs.append(np.full(len(d.points), g))
    return np.vstack(xs), np.concatenate(ys), np.concatenate(gs)


def robust_scale(qs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(median, inter-quartile range / 1.349) of feature rows ``qs`` [M, Q], the spread falling back
    to the standard deviation, then 1, where the quartiles (then every value) agree.

    Example:
        >>> centre, scale = robust_scale(np.array([[0.0, 1.0], [1.0, 1.0], [2.0, 1.0], [3.0, 1.0], [100.0, 1.0]]))
        >>> centre.tolist(), round(scale[0].item(), 3), scale[1].item()  # the outlier moves neither
        ([2.0, 1.0], 1.483, 1.0)
    """
    centre = np.median(qs, axis=0)
    q1, q3 = np.percentile(qs, [25, 75], axis=0)
    iqr = (q3 - q1) / 1.349
    std = qs.std(axis=0)
    return centre, np.where(iqr > 1e-12, iqr, np.where(std > 1e-12, std, 1.0))


def train_model(data: Sequence[TrainingMaze], space: DesignSpace, cs: Sequence[float] = (100.0,),
                kind: str = "relative", max_pairs_per_group: int = 3000, seed: int = 0, levels: str = "regret",
                loss: str = "squared_hinge", regret_bounds: Sequence[float] = REGRET_BOUNDS,
                members: bool = True, portfolio: int = 8) -> TunerModel:
    """Fit the ranking model on training mazes; C from ``cs``, by cross-validation across mazes on
    Kendall tau when there are several.

    The default C = 100 (weak regularisation) was chosen on the tuner benchmark's training suite
    by search speed (``benchmarks/tuner/dev.py``: 9.5x over random against 5.9-6.9x with C picked
    from 0.1-10 by Kendall tau, which prefers C = 10 although its top picks are worse).

    ``levels="regret"`` trains on :func:`~mazeplan.tune.ordinal.ranking.regret_levels` (how close each
    point comes to the maze's best), ``"ranking"`` on the full partial ranking
    (:func:`~mazeplan.tune.ordinal.ranking.ranking_levels`); ``regret_bounds`` are the regret levels'
    bounds, ``kind`` the feature map (:func:`~mazeplan.tune.ordinal.features.joint_features`), ``loss``
    the RankSVM loss; ``members`` whether to fit one ranker per training maze, ``portfolio`` how
    many zero-shot points to choose (:mod:`mazeplan.tune.ordinal._transfer`; both need ``kind="relative"``).
    """
    if levels not in ("regret", "ranking"):
        raise MazeplanError(f"levels must be 'regret' or 'ranking', got {levels!r}")
    if len(data) < 2:
        raise MazeplanError(f"training needs at least 2 mazes, got {len(data)}")
    t0 = time.perf_counter()
    features = np.array([maze_features(d.maze) for d in data])
    q_mean, q_scale = robust_scale(features)
    X, y, groups = training_matrix(data, space, features, q_mean, q_scale, kind)  # noqa: N806
    if levels == "regret":
        y = np.concatenate([regret_levels(d.outcomes, regret_bounds) for d in data])
    from mazeplan.tune.ordinal.ranksvm import RankSVM, select_c  # scikit-learn: training only

    params = {"max_pairs_per_group": max_pairs_per_group, "random_state": seed, "loss": loss}
    best_c, table = select_c(X, y, groups, cs, **params)  # type: ignore[arg-type]
    svm = RankSVM(C=best_c, **params).fit(X, y, groups)  # type: ignore[arg-type]
    info = {"mazes": [d.maze.name for d in data], "points": int(len(y)), "pairs": int(svm.n_pairs_),
            "levels": levels, "regret_bounds": list(regret_bounds), "loss": loss,
            "cv_kendall_tau": {str(c): round(t, 4) for c, t in table.items()},
            "c_choice": "cross-validation" if len(cs) > 1 else "fixed",
            "train_kendall_tau": round(svm.score(X, y, groups), 4)}
    model = TunerModel(space, q_mean, q_scale, svm.coef_, best_c, kind, info)
    if kind == "relative" and members:
        terms = [design_terms(model.encode(d.points, d.scenario or Scenario.default(d.maze)), model.pairs)
                 for d in data]
        model.members = fit_members(terms, [regret_levels(d.outcomes, regret_bounds) for d in data],
                                    model.n_design, seed)
    if kind == "relative" and portfolio:
        keys, hits, quality = portfolio_tables([([space.key(p) for p in d.points], d.outcomes) for d in data])
        points = {space.key(p): p for p in data[0].points}
        model.portfolio = [dict(points[keys[j]]) for j in greedy_portfolio(hits, quality, portfolio)] if keys else []
    info["fit_seconds"] = round(time.perf_counter() - t0, 3)
    return model
