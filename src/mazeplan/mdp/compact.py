"""The compact form every solver runs on: successor lists per (state, action).

Axis order, used throughout: states S, actions A, outcomes. Row ``s * A + a`` of the CSR
arrays lists the outcomes of action ``a`` in state ``s``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mazeplan.errors import MazeplanError
from mazeplan.values import is_number, shown


@dataclass(frozen=True, eq=False)
class CompactMDP:
    """A finite MDP as flat arrays (no S x S matrix).

    Attributes:
        indptr: Row starts; outcomes of (s, a) are ``indptr[s*A+a] : indptr[s*A+a+1]``.  # [S*A + 1] int32 or int64
        succ: Successor state of each outcome.  # [nnz] int32 or int64
        prob: Probability of each outcome; each row sums to 1.  # [nnz] float64
        reward: Expected immediate reward of (s, a).  # [S, A] float64
        terminal: States whose value is 0 and after which nothing is earned.  # [S] bool
        gamma: The discount factor, in (0, 1].
    """

    indptr: np.ndarray  # [S*A + 1]
    succ: np.ndarray  # [nnz]
    prob: np.ndarray  # [nnz]
    reward: np.ndarray  # [S, A]
    terminal: np.ndarray  # [S]
    gamma: float

    @property
    def n_states(self) -> int:
        """Number of states S."""
        return int(self.reward.shape[0])

    @property
    def n_actions(self) -> int:
        """Number of actions A."""
        return int(self.reward.shape[1])

    def compact(self) -> CompactMDP:
        """Itself (a CompactMDP is :class:`~mazeplan.mdp.protocol.MDPLike`)."""
        return self

    def with_rewards(self, reward: np.ndarray, gamma: float | None = None) -> CompactMDP:
        """The same transitions with other expected rewards (and gamma)."""
        return CompactMDP(self.indptr, self.succ, self.prob, np.ascontiguousarray(reward, dtype=np.float64),
                          self.terminal, self.gamma if gamma is None else check_gamma(gamma))

    def outcome_rows(self) -> np.ndarray:
        """The (s*A + a) row of each outcome.  # [nnz]"""
        return np.repeat(np.arange(self.n_states * self.n_actions), np.diff(self.indptr))

    def policy_matrix(self, policy: np.ndarray):  # type: ignore[no-untyped-def]
        """P_pi as a scipy.sparse CSR matrix for a deterministic policy ([S] actions; -1 rows stay empty)."""
        import scipy.sparse as sp

        s_count, a_count = self.n_states, self.n_actions
        rows = np.arange(s_count)
        acts = np.where(policy < 0, 0, policy)
        starts = self.indptr[rows * a_count + acts]
        ends = self.indptr[rows * a_count + acts + 1]
        ends = np.where(policy < 0, starts, ends)
        counts = ends - starts
        idx = np.repeat(starts - np.cumsum(np.r_[0, counts[:-1]]), counts) + np.arange(counts.sum())
        indptr = np.r_[0, np.cumsum(counts)]
        return sp.csr_matrix((self.prob[idx], self.succ[idx], indptr), shape=(s_count, s_count))


def check_gamma(gamma: float) -> float:
    """Return gamma as a float, or raise a clear error if it is not in (0, 1]."""
    if isinstance(gamma, np.ndarray) and gamma.ndim == 0:
        gamma = gamma.item()
    if not is_number(gamma):
        raise MazeplanError(f"gamma must be a number in (0, 1], got {shown(gamma)}")
    g = float(gamma)
    if not (0.0 < g <= 1.0):
        raise MazeplanError(f"gamma must be in (0, 1], got {gamma}")
    return g
