"""Partial rankings, their pairs, Kendall's tau and the small ranker a search refits on one maze's results.

Numpy only, so that a study scores, judges and refits without importing scikit-learn or
scipy.stats (about a second of start-up; issue 18). The ranking SVM trained on many mazes
(:class:`~mazeplan.tune.ordinal.ranksvm.RankSVM`, scikit-learn's LinearSVC) fits the same pairs.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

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


def pair_differences(X: np.ndarray, y: np.ndarray, groups: np.ndarray, max_pairs_per_group: int,  # noqa: N803
                     seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """What a ranking SVM fits: (standardised pair differences ``Phi_j - Phi_k``, half of them negated,
    their signs, the feature scale), over the pairs of each group's partial ranking.  # [M, F], [M], [F]"""
    pairs = ranking_pairs(y, groups, max_pairs_per_group, seed)
    if len(pairs) < 2:  # a classifier needs both signs: at least two pairs
        raise MazeplanError(f"RankSVM.fit: {'only 1 comparable pair' if len(pairs) else 'no comparable pairs'} "
                            "(every row ties or fails), at least 2 needed: evaluate more design points")
    std = X.std(axis=0)
    scale = np.where(std > 1e-12, std, 1.0)
    diff = (X[pairs[:, 0]] - X[pairs[:, 1]]) / scale
    sign = np.where(np.random.default_rng(seed).random(len(diff)) < 0.5, -1.0, 1.0)
    sign[:2] = (1.0, -1.0)
    return diff * sign[:, None], sign, scale


def squared_hinge(diff: np.ndarray, sign: np.ndarray, C: float, tol: float = 1e-10,  # noqa: N803
                  max_iter: int = 100) -> np.ndarray:
    """The minimiser of ``1/2 w'w + C sum_i max(0, 1 - s_i w'd_i)^2`` (LinearSVC's L2-loss primal,
    no intercept), by Newton steps with backtracking (Keerthi & DeCoste 2005).  # [F]"""
    w = np.zeros(diff.shape[1])

    def loss(v: np.ndarray) -> float:
        slack = np.maximum(0.0, 1.0 - sign * (diff @ v))
        return 0.5 * float(v @ v) + C * float(slack @ slack)

    f = loss(w)
    for _ in range(max_iter):
        slack = 1.0 - sign * (diff @ w)
        on = slack > 0
        d_on = diff[on]
        grad = w - 2.0 * C * d_on.T @ (sign[on] * slack[on])
        if float(np.abs(grad).max(initial=0.0)) <= tol * max(1.0, float(np.abs(w).max(initial=0.0))):
            break
        step = np.linalg.solve(np.eye(w.size) + 2.0 * C * d_on.T @ d_on, grad)
        t = 1.0
        while t > 1e-12 and loss(w - t * step) > f - 0.5 * t * float(grad @ step):
            t *= 0.5
        w, f = w - t * step, loss(w - t * step)
    return w


def fit_ranker(X: np.ndarray, y: np.ndarray, C: float, max_pairs_per_group: int = 4000,  # noqa: N803
               seed: int = 0) -> np.ndarray:
    """Weights w of the L2-loss ranking SVM on one group's partial ranking, as
    ``RankSVM(C, loss="squared_hinge").fit(X, y).coef_`` (the same pairs; its exact optimum, in numpy).  # [F]

    Example:
        >>> X = np.array([[0.0], [1.0], [2.0]])
        >>> bool(fit_ranker(X, np.array([0, 1, 2]), C=10.0)[0] > 0)
        True
    """
    X = np.asarray(X, dtype=np.float64)  # noqa: N806
    diff, sign, scale = pair_differences(X, np.asarray(y), np.zeros(len(y), dtype=np.int64), max_pairs_per_group,
                                         seed)
    return squared_hinge(diff, sign, C / len(diff)) / scale


def kendall_tau_b(x: np.ndarray, y: np.ndarray) -> float:
    """Kendall's tau-b of two score vectors (ties in either counted as scipy.stats.kendalltau does), from one
    product of their pairwise signs; 0 where either is constant.

    Example:
        >>> kendall_tau_b(np.array([1.0, 2.0, 3.0]), np.array([1, 3, 2]))
        0.3333333333333333
    """
    sx = np.sign(np.subtract.outer(x, x))
    sy = np.sign(np.subtract.outer(y, y))
    untied_x, untied_y = float(np.count_nonzero(sx)), float(np.count_nonzero(sy))
    if untied_x == 0 or untied_y == 0:
        return 0.0
    return float((sx * sy).sum() / np.sqrt(untied_x * untied_y))


def mean_kendall_tau(scores: np.ndarray, y: np.ndarray, groups: np.ndarray | None = None) -> float:
    """Mean over groups of Kendall's tau-b between ``scores`` and levels ``y`` (groups with one level skipped)."""
    groups = np.zeros(len(y), dtype=np.int64) if groups is None else np.asarray(groups)
    taus = []
    for g in np.unique(groups):
        rows = groups == g
        if len(np.unique(y[rows])) < 2:
            continue
        taus.append(kendall_tau_b(scores[rows], y[rows]))
    return float(np.mean(taus)) if taus else 0.0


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
