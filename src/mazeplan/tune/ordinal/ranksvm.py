"""The ranking SVM (Joachims; as used by Cosenza et al., IPDPS 2017), trained across mazes.

The model minimises ``1/2 w'w + C/m' sum xi_jk`` over the pairs (j, k) of each maze's partial
ranking P_i, subject to ``w'Phi(q_i, t_j) >= w'Phi(q_i, t_k) + 1 - xi_jk``: a linear SVM with
hinge loss and no intercept on the pair differences ``Phi_j - Phi_k`` (half of them negated and
labelled -1 so that both classes exist). It follows scikit-learn's estimator contract; only
training imports it (a study scores and refits with :mod:`mazeplan.tune.ordinal.ranking`, numpy alone).
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence

import numpy as np
from sklearn.base import BaseEstimator
from sklearn.exceptions import ConvergenceWarning
from sklearn.svm import LinearSVC

from mazeplan.errors import MazeplanError
from mazeplan.tune.ordinal.ranking import mean_kendall_tau, pair_differences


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
        diff, sign, self.scale_ = pair_differences(X, y, groups, self.max_pairs_per_group, self.random_state)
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
