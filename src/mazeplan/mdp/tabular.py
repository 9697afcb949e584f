"""TabularMDP: any finite MDP given as arrays in pymdptoolbox's layout."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.sparse as sp

from mazeplan.errors import MazeplanError
from mazeplan.mdp.compact import CompactMDP, check_discount


def _as_action_matrices(transitions: Any) -> list[sp.csr_matrix]:
    if sp.issparse(transitions):
        raise MazeplanError("transitions must be [A, S, S]: a 3-D array or a sequence of A sparse S x S matrices")
    if isinstance(transitions, np.ndarray) and transitions.dtype != object:
        if transitions.ndim != 3 or transitions.shape[1] != transitions.shape[2]:
            raise MazeplanError(f"transitions must have shape [A, S, S], got {transitions.shape}")
        return [sp.csr_matrix(p, dtype=np.float64) for p in transitions]
    if isinstance(transitions, Sequence) or isinstance(transitions, np.ndarray):
        mats = [sp.csr_matrix(p, dtype=np.float64) for p in transitions]
        if not mats:
            raise MazeplanError("transitions must hold at least one action")
        shapes = {m.shape for m in mats}
        if len(shapes) != 1 or mats[0].shape[0] != mats[0].shape[1]:
            raise MazeplanError(f"every action's transition matrix must be the same S x S, got {sorted(shapes)}")
        return mats
    raise MazeplanError(f"transitions must be an [A, S, S] array or a list of matrices, got {type(transitions).__name__}")


@dataclass(frozen=True, eq=False)
class TabularMDP:
    """A finite MDP as transition matrices and rewards (pymdptoolbox's array layout).

    Args:
        transitions: P[a][s, s'], dense [A, S, S] or a sequence of A scipy.sparse S x S matrices;
            each row a probability distribution.
        rewards: [S, A] expected rewards, or [A, S, S] reward of each transition.
        discount: gamma in (0, 1].
        terminal: [S] bool, states whose value is 0 (the reward of entering one is earned,
            nothing after it).

    Example:
        >>> import numpy as np
        >>> P = np.array([[[0.0, 1.0], [0.0, 1.0]]])
        >>> mdp = TabularMDP(P, np.array([[-1.0], [0.0]]), 1.0, terminal=np.array([False, True]))
        >>> mdp.n_states, mdp.n_actions
        (2, 1)
    """

    transitions: Any
    rewards: Any
    discount: float
    terminal: Any = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "discount", check_discount(self.discount))
        mats = _as_action_matrices(self.transitions)
        n_actions, n_states = len(mats), mats[0].shape[0]
        for a, m in enumerate(mats):
            if m.nnz and (not np.all(np.isfinite(m.data)) or m.data.min() < 0):
                raise MazeplanError(f"transitions[{a}] has negative or non-finite probabilities")
            sums = np.asarray(m.sum(axis=1)).ravel()
            bad = np.flatnonzero(np.abs(sums - 1.0) > 1e-8)
            if bad.size:
                raise MazeplanError(f"transitions[{a}] row {bad[0]} sums to {sums[bad[0]]:.6g}, expected 1")
        object.__setattr__(self, "_mats", mats)
        expected = self._expected_rewards(mats, n_states, n_actions)
        object.__setattr__(self, "_expected", expected)
        terminal = np.zeros(n_states, dtype=bool) if self.terminal is None else np.asarray(self.terminal, dtype=bool)
        if terminal.shape != (n_states,):
            raise MazeplanError(f"terminal must have shape [S] = ({n_states},), got {terminal.shape}")
        object.__setattr__(self, "_terminal", terminal)

    def _expected_rewards(self, mats: list[sp.csr_matrix], n_states: int, n_actions: int) -> np.ndarray:
        def expect(per_action: Sequence[Any]) -> np.ndarray:
            return np.column_stack([np.asarray(mats[a].multiply(per_action[a]).sum(axis=1)).ravel()
                                    for a in range(n_actions)])

        rewards = self.rewards
        if not isinstance(rewards, np.ndarray) or rewards.dtype == object:
            if sp.issparse(rewards) or not isinstance(rewards, (Sequence, np.ndarray)):
                raise MazeplanError("rewards must be an [S, A] array or [A, S, S] (array or list of matrices)")
            per_action = [sp.csr_matrix(r, dtype=np.float64) for r in rewards]
            if len(per_action) != n_actions or any(r.shape != (n_states, n_states) for r in per_action):
                raise MazeplanError(f"rewards given per action must be {n_actions} matrices of {n_states} x {n_states}")
            if any(r.nnz and not np.all(np.isfinite(r.data)) for r in per_action):
                raise MazeplanError("rewards must be finite numbers (found NaN or infinity)")
            return expect(per_action)
        r = np.asarray(rewards, dtype=np.float64)
        if not np.all(np.isfinite(r)):
            raise MazeplanError("rewards must be finite numbers (found NaN or infinity)")
        if r.shape == (n_states, n_actions):
            return r.copy()
        if r.shape == (n_actions, n_states, n_states):
            return expect(list(r))
        if r.shape == (n_states,):
            return np.repeat(r[:, None], n_actions, axis=1)
        raise MazeplanError(
            f"rewards must have shape [S, A] = ({n_states}, {n_actions}) or [A, S, S], got {r.shape}"
        )

    @property
    def n_states(self) -> int:
        """Number of states S."""
        return int(self._mats[0].shape[0])  # type: ignore[attr-defined]

    @property
    def n_actions(self) -> int:
        """Number of actions A."""
        return len(self._mats)  # type: ignore[attr-defined]

    def compact(self) -> CompactMDP:
        """The compact form for the solvers."""
        mats: list[sp.csr_matrix] = self._mats  # type: ignore[attr-defined]
        n_states, n_actions = self.n_states, self.n_actions
        stacked = sp.vstack(mats, format="coo")  # row = a*S + s
        keep = stacked.data > 0
        a_idx, s_idx = np.divmod(stacked.row[keep], n_states)
        order = np.lexsort((stacked.col[keep], a_idx, s_idx))
        rows = (s_idx * n_actions + a_idx)[order]
        counts = np.bincount(rows, minlength=n_states * n_actions)
        indptr = np.r_[0, np.cumsum(counts)].astype(np.int64)
        reward = self._expected.copy()  # type: ignore[attr-defined]
        terminal = self._terminal  # type: ignore[attr-defined]
        reward[terminal] = 0.0
        return CompactMDP(indptr, stacked.col[keep][order].astype(np.int64), stacked.data[keep][order].astype(np.float64),
                          reward, terminal.copy(), self.discount)

    @classmethod
    def from_compact(cls, mdp: CompactMDP) -> TabularMDP:
        """Build from the compact form (transitions become sparse matrices)."""
        rows = mdp.outcome_rows()
        s_idx, a_idx = np.divmod(rows, mdp.n_actions)
        mats = [sp.csr_matrix((mdp.prob[a_idx == a], (s_idx[a_idx == a], mdp.succ[a_idx == a])),
                              shape=(mdp.n_states, mdp.n_states)) for a in range(mdp.n_actions)]
        return cls(mats, mdp.reward.copy(), mdp.discount, terminal=mdp.terminal.copy())
