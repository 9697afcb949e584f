"""Partial rankings and the ranking SVM (Joachims; as used by Cosenza et al., IPDPS 2017).

The model minimises ``1/2 w'w + C/m' sum xi_jk`` over the pairs (j, k) of each maze's partial
ranking P_i, subject to ``w'Phi(q_i, t_j) >= w'Phi(q_i, t_k) + 1 - xi_jk``: a linear SVM with
hinge loss and no intercept on the pair differences ``Phi_j - Phi_k`` (half of them negated and
labelled -1 so that both classes exist). It follows scikit-learn's estimator contract.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence

import numpy as np
from scipy.stats import kendalltau
from sklearn.base import BaseEstimator
from sklearn.exceptions import ConvergenceWarning
from sklearn.svm import LinearSVC

from mazeplan.errors import MazeplanError
from mazeplan.tune.outcome import SUCCESS_TOL, Outcome


def ranking_levels(outcomes: Sequence[Outcome]) -> np.ndarray:
    """A level per outcome, higher is better; two outcomes share a level exactly when they are
    incomparable (a tie, or both failures), so the pairs of a partial ranking are the pairs with
    different levels.  # [N] int64

    Success probabilities are grouped greedily from the top (a new group starts more than
    ``1e-3`` below the current group's best); inside a group, higher expected true return
    (to 9 significant digits), then fewer planning sweeps, is better. All failures share level 0.

    Example:
        >>> ok = Outcome(1.0, -40.0, 40.0, {}, 40, True, 5, 100, 0.01)
        >>> worse = Outcome(1.0, -50.0, 50.0, {}, 50, True, 5, 100, 0.01)
        >>> fail = Outcome(0.0, -90.0, 90.0, {}, 9, False, 5, 100, 0.01)
        >>> ranking_levels([ok, worse, ok, fail, fail]).tolist()
        [2, 1, 2, 0, 0]
    """
    n = len(outcomes)
    levels = np.zeros(n, dtype=np.int64)
    live = [i for i in range(n) if not outcomes[i].failed]
    if not live:
        return levels
    live.sort(key=lambda i: -outcomes[i].success_probability)
    group = np.zeros(n, dtype=np.int64)
    g, top = 0, outcomes[live[0]].success_probability
    for i in live:
        if outcomes[i].success_probability < top - SUCCESS_TOL:
            g, top = g + 1, outcomes[i].success_probability
        group[i] = g
    keys = sorted({(-int(group[i]), float(f"{outcomes[i].expected_true_return:.9g}"), -outcomes[i].sweeps)
                   for i in live})
    rank = {k: r + 1 for r, k in enumerate(keys)}
    for i in live:
        levels[i] = rank[(-int(group[i]), float(f"{outcomes[i].expected_true_return:.9g}"), -outcomes[i].sweeps)]
    return levels


def ranking_pairs(levels: np.ndarray, groups: np.ndarray, max_pairs_per_group: int = 4000,
                  seed: int = 0) -> np.ndarray:
    """(better, worse) row pairs inside each group.  # [M, 2] int64

    All pairs when a group has few; else a seeded sample, half of it with the better row among
    the group's top tenth (what matters most when searching for the best).
    """
    rng = np.random.default_rng(seed)
    out: list[np.ndarray] = []
    for g in np.unique(groups):
        rows = np.flatnonzero(groups == g)
        y = levels[rows]
        j, k = np.meshgrid(np.arange(rows.size), np.arange(rows.size), indexing="ij")
        if rows.size * rows.size <= 4 * max_pairs_per_group:
            sel = y[j] > y[k]
            out.append(np.stack([rows[j[sel]], rows[k[sel]]], axis=1))
            continue
        order = np.argsort(-y, kind="stable")
        top = order[: max(2, rows.size // 10)]
        draws = 4 * max_pairs_per_group
        bj = np.concatenate([rng.integers(rows.size, size=draws // 2), rng.choice(top, size=draws // 2)])
        bk = rng.integers(rows.size, size=draws)
        keep = np.flatnonzero(y[bj] != y[bk])[:max_pairs_per_group]
        a, b = bj[keep], bk[keep]
        swap = y[a] < y[b]
        a, b = np.where(swap, b, a), np.where(swap, a, b)
        out.append(np.stack([rows[a], rows[b]], axis=1))
    return np.concatenate(out) if out else np.zeros((0, 2), dtype=np.int64)


class RankSVM(BaseEstimator):  # type: ignore[misc]
    """Linear ranking SVM on partial rankings (hinge loss, or ``loss="squared_hinge"``).

    ``fit(X, y, groups)``: ``X`` [N, F] feature rows Phi(q_i, t_j), ``y`` [N] ranking levels
    (higher is better; equal levels are incomparable, see :func:`ranking_levels`), ``groups`` [N]
    the maze of each row. Pairs are only formed inside a group.

    Attributes:
        coef_: The weights w.  # [F]
        scale_: Feature scale used to standardise rows.  # [F]
        n_pairs_: Pairs m' the model was fitted on.

    Example:
        >>> X = np.array([[0.0], [1.0], [2.0]])
        >>> RankSVM(C=10.0).fit(X, np.array([0, 1, 2])).predict(X).argmax()
        np.int64(2)
    """

    def __init__(self, C: float = 1.0, max_pairs_per_group: int = 4000, max_iter: int = 3000,  # noqa: N803
                 random_state: int = 0, loss: str = "hinge"):
        self.C = C
        self.loss = loss
        self.max_pairs_per_group = max_pairs_per_group
        self.max_iter = max_iter
        self.random_state = random_state

    def fit(self, X: np.ndarray, y: np.ndarray, groups: np.ndarray | None = None) -> RankSVM:  # noqa: N803
        """Fit on the pairs of each group's partial ranking; returns self."""
        X = np.asarray(X, dtype=np.float64)  # noqa: N806
        y = np.asarray(y)
        groups = np.zeros(len(y), dtype=np.int64) if groups is None else np.asarray(groups)
        if X.ndim != 2 or len(X) != len(y) or len(y) != len(groups):
            raise MazeplanError(f"RankSVM.fit: X [N, F], y [N] and groups [N] must agree, got {X.shape}, "
                                f"{y.shape}, {groups.shape}")
        if not self.C > 0:
            raise MazeplanError(f"RankSVM: C must be positive, got {self.C}")
        if self.loss not in ("hinge", "squared_hinge"):
            raise MazeplanError(f"RankSVM: loss must be 'hinge' or 'squared_hinge', got {self.loss!r}")
        pairs = ranking_pairs(y, groups, self.max_pairs_per_group, self.random_state)
        if len(pairs) < 2:  # LinearSVC needs both signs: at least two pairs
            raise MazeplanError(f"RankSVM.fit: {'only 1 comparable pair' if len(pairs) else 'no comparable pairs'} "
                                "(every row ties or fails), at least 2 needed: evaluate more design points")
        scale = X.std(axis=0)
        self.scale_ = np.where(scale > 1e-12, scale, 1.0)
        diff = (X[pairs[:, 0]] - X[pairs[:, 1]]) / self.scale_
        sign = np.where(np.random.default_rng(self.random_state).random(len(diff)) < 0.5, -1.0, 1.0)
        sign[:2] = (1.0, -1.0)
        diff = diff * sign[:, None]
        # squared hinge: the L2-loss ranking SVM (Chapelle & Keerthi 2010), solved in the primal, much
        # faster than the dual on many pairs
        svm = LinearSVC(C=self.C / len(diff), loss=self.loss, fit_intercept=False, dual=self.loss == "hinge",
                        max_iter=self.max_iter, random_state=self.random_state)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ConvergenceWarning)
            svm.fit(diff, sign)
        self.coef_ = svm.coef_.ravel() / self.scale_
        self.n_pairs_ = len(diff)
        self.n_features_in_ = X.shape[1]
        return self

    def predict(self, X: np.ndarray) -> np.ndarray:  # noqa: N803
        """Ranking scores w'Phi, higher is better.  # [N]"""
        return np.asarray(X, dtype=np.float64) @ self.coef_

    decision_function = predict

    def score(self, X: np.ndarray, y: np.ndarray, groups: np.ndarray | None = None) -> float:  # noqa: N803
        """Mean Kendall tau (tau-b) of predicted scores against ``y`` over the groups."""
        return mean_kendall_tau(self.predict(X), y, groups)


def mean_kendall_tau(scores: np.ndarray, y: np.ndarray, groups: np.ndarray | None = None) -> float:
    """Mean over groups of Kendall's tau-b between ``scores`` and levels ``y`` (groups with one level skipped)."""
    groups = np.zeros(len(y), dtype=np.int64) if groups is None else np.asarray(groups)
    taus = []
    for g in np.unique(groups):
        rows = groups == g
        if len(np.unique(y[rows])) < 2:
            continue
        tau = kendalltau(scores[rows], y[rows]).statistic
        taus.append(0.0 if np.isnan(tau) else float(tau))
    return float(np.mean(taus)) if taus else 0.0


def select_c(X: np.ndarray, y: np.ndarray, groups: np.ndarray, cs: Sequence[float] = (1.0, 10.0, 100.0, 1e3, 1e4),  # noqa: N803
             n_splits: int = 4, **params: object) -> tuple[float, dict[float, float]]:
    """C by cross-validation across mazes (whole mazes held out) on mean Kendall tau: (best C, C -> tau)."""
    maze_ids = np.unique(groups)
    if maze_ids.size < 2:
        raise MazeplanError("choosing C by cross-validation needs at least 2 training mazes")
    folds = np.array_split(np.random.default_rng(0).permutation(maze_ids), min(n_splits, maze_ids.size))
    table: dict[float, float] = {}
    for c in cs:
        taus = []
        for held in folds:
            test = np.isin(groups, held)
            model = RankSVM(C=c, **params).fit(X[~test], y[~test], groups[~test])  # type: ignore[arg-type]
            taus.append(model.score(X[test], y[test], groups[test]))
        table[float(c)] = float(np.mean(taus))
    best = max(table, key=lambda c: (table[c], -c))
    return best, table


#: Relative regret bounds of :func:`regret_levels` (within 0.1 %, 1 %, 3 %, 10 %, 30 % of the best).
REGRET_BOUNDS: tuple[float, ...] = (0.001, 0.01, 0.03, 0.1, 0.3)


def regret_levels(outcomes: Sequence[Outcome], bounds: Sequence[float] = REGRET_BOUNDS) -> np.ndarray:
    """Coarse levels by regret to the best outcome, higher is better.  # [N] int64

    A point's level says how close it comes to the best of ``outcomes``: the best level for
    success within ``1e-3`` of the best and true cost within ``bounds[0]``, one lower per bound
    passed, then the other points that reach the goal, and failures at level 0. Points in one
    level are incomparable, so the pairs of this partial ranking say only what matters when
    searching for the best (is a point closer to it), not the order among far-off points.

    Example:
        >>> best = Outcome(1.0, -40.0, 40.0, {}, 40, True, 5, 100, 0.01)
        >>> near = Outcome(1.0, -40.2, 40.0, {}, 40, True, 5, 100, 0.01)
        >>> far = Outcome(1.0, -90.0, 90.0, {}, 90, True, 5, 100, 0.01)
        >>> fail = Outcome(0.0, -90.0, 90.0, {}, 9, False, 5, 100, 0.01)
        >>> regret_levels([best, near, far, fail]).tolist()
        [7, 6, 2, 0]
    """
    from mazeplan.tune.outcome import best_outcome, within

    n = len(outcomes)
    levels = np.zeros(n, dtype=np.int64)
    if n == 0 or all(o.failed for o in outcomes):
        return levels
    best = best_outcome(list(outcomes))
    top = len(bounds) + 2
    for i, o in enumerate(outcomes):
        if o.failed:
            continue
        level = 1
        for k, eps in enumerate(bounds):
            if within(o, best, eps):
                level = top - k
                break
        else:
            level = 1 if o.success_probability < best.success_probability - SUCCESS_TOL else 2
        levels[i] = level
    return levels
