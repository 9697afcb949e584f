"""TabularMDP: any finite MDP given as arrays in pymdptoolbox's layout."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.sparse as sp

from mazeplan.errors import MazeplanError
from mazeplan.mdp.compact import CompactMDP, check_gamma
from mazeplan.values import as_array


def _as_action_matrices(transitions: Any) -> list[sp.csr_matrix]:
    try:
        return _convert_action_matrices(transitions)
    except (TypeError, ValueError) as err:
        if isinstance(err, MazeplanError):
            raise
        raise MazeplanError(f"transitions must be [A, S, S] numbers: {err}") from None


def _convert_action_matrices(transitions: Any) -> list[sp.csr_matrix]:
    if sp.issparse(transitions) or isinstance(transitions, (str, bytes)):
        raise MazeplanError("transitions must be [A, S, S]: a 3-D array or a sequence of A sparse S x S matrices")
    if isinstance(transitions, np.ndarray) and transitions.dtype != object:
        if transitions.ndim != 3 or transitions.shape[1] != transitions.shape[2]:
            raise MazeplanError(f"transitions must have shape [A, S, S], got {transitions.shape}")
        mats = [sp.csr_matrix(p, dtype=np.float64) for p in transitions]
    elif isinstance(transitions, (Sequence, np.ndarray)):
        mats = [sp.csr_matrix(p, dtype=np.float64) for p in transitions]
        shapes = {m.shape for m in mats}
        if len(shapes) > 1 or (mats and mats[0].shape[0] != mats[0].shape[1]):
            raise MazeplanError(f"every action's transition matrix must be the same S x S, got {sorted(shapes)}")
    else:
        raise MazeplanError("transitions must be an [A, S, S] array or a list of matrices, "
                            f"got {type(transitions).__name__}")
    if not mats:
        raise MazeplanError("transitions must hold at least one action, got 0 (shape [0, S, S])")
    if not mats[0].shape[0]:
        raise MazeplanError("transitions must hold at least one state, got 0 (shape [A, 0, 0])")
    return mats


@dataclass(frozen=True, eq=False)
class TabularMDP:
    """A finite MDP as transition matrices and rewards (pymdptoolbox's array layout).

    Args:
        transitions: P[a][s, s'], dense [A, S, S] or a sequence of A scipy.sparse S x S matrices;
            each row a probability distribution.
        rewards: [S, A] expected rewards, or [A, S, S] reward of each transition.
        gamma: The discount factor, in (0, 1].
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
    gamma: float
    terminal: Any = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "gamma", check_gamma(self.gamma))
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
        try:
            expected = self._expected_rewards(mats, n_states, n_actions)
        except (TypeError, ValueError) as err:
            if isinstance(err, MazeplanError):
                raise
            raise MazeplanError(f"rewards must be [S, A] or [A, S, S] numbers: {err}") from None
        object.__setattr__(self, "_expected", expected)
        terminal = np.zeros(n_states, dtype=bool) if self.terminal is None \
            else as_array("terminal", self.terminal, bool)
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
        return CompactMDP(indptr, stacked.col[keep][order].astype(np.int64),
                          stacked.data[keep][order].astype(np.float64), reward, terminal.copy(), self.gamma)

    @classmethod
    def from_pymdptoolbox(cls, P: Any, R: Any, gamma: float, terminal: Any = None) -> TabularMDP:  # noqa: N803
        """Build from the arrays pymdptoolbox and mdptoolbox-hiive solvers take.

        Accepts every layout ``mdptoolbox.util.check`` accepts: ``P`` as a dense [A, S, S]
        array or a sequence (list, tuple, object array) of A dense or sparse S x S matrices;
        ``R`` as [S], [S, A] (dense or sparse) or [A, S, S] (an array or A matrices). A
        pymdptoolbox MDP has no terminal states; ``terminal`` [S] bool marks them (the absorbing
        states of an episodic task, e.g. for gamma = 1), as for the constructor. The switch is one line::

            mdptoolbox.mdp.PolicyIteration(P, R, 0.9).run()                   # before
            PolicyIteration().solve(TabularMDP.from_pymdptoolbox(P, R, 0.9))  # after

        Example:
            >>> import numpy as np
            >>> P = np.array([[[0.5, 0.5], [0.0, 1.0]], [[1.0, 0.0], [0.5, 0.5]]])
            >>> R = np.array([[5.0, 10.0], [-1.0, 2.0]])
            >>> TabularMDP.from_pymdptoolbox(P, R, 0.9).n_states
            2
        """
        if isinstance(P, np.ndarray) and P.dtype != object:
            transitions: Any = P
        elif isinstance(P, (Sequence, np.ndarray)) and not isinstance(P, (str, bytes)):
            transitions = list(P)
        else:
            raise MazeplanError(f"P must be an [A, S, S] array or a sequence of A S x S matrices, "
                                f"got {type(P).__name__}")
        rewards = R.toarray() if sp.issparse(R) else R
        if isinstance(rewards, np.ndarray) and rewards.dtype == object:
            rewards = list(rewards)
        if isinstance(rewards, (list, tuple)) and rewards and all(np.ndim(r) == 0 for r in rewards):
            rewards = np.asarray(rewards, dtype=np.float64)  # a plain list of numbers: [S]
        return cls(transitions, rewards, gamma, terminal=terminal)

    def to_arrays(self, sparse: bool = False) -> tuple[Any, np.ndarray, float]:
        """``(P, R, gamma)`` in pymdptoolbox's layout, for its solvers or another toolbox.

        ``P`` is a dense [A, S, S] array, or with ``sparse=True`` a tuple of A scipy.sparse CSR
        matrices (what pymdptoolbox takes for large MDPs); ``R`` is the [S, A] expected reward.
        pymdptoolbox has no terminal states, so a terminal state becomes an absorbing state with
        reward 0: its value is 0 there too.

        Example:
            >>> import numpy as np
            >>> mdp = TabularMDP(np.array([[[0.0, 1.0], [0.0, 1.0]]]), np.array([[-1.0], [5.0]]), 0.9,
            ...                  terminal=np.array([False, True]))
            >>> P, R, gamma = mdp.to_arrays()
            >>> P[0].tolist(), R.tolist(), gamma
            ([[0.0, 1.0], [0.0, 1.0]], [[-1.0], [0.0]], 0.9)
        """
        mats: list[sp.csr_matrix] = self._mats  # type: ignore[attr-defined]
        terminal: np.ndarray = self._terminal  # type: ignore[attr-defined]
        reward = np.array(self._expected, dtype=np.float64)  # type: ignore[attr-defined]
        reward[terminal] = 0.0
        out = []
        if terminal.any():
            keep = sp.diags((~terminal).astype(np.float64))
            loops = sp.diags(terminal.astype(np.float64))
            for m in mats:
                out.append(sp.csr_matrix(keep @ m + loops))
        else:
            out = [sp.csr_matrix(m, copy=True) for m in mats]
        if sparse:
            return tuple(out), reward, self.gamma
        return np.stack([m.toarray() for m in out]), reward, self.gamma

    @classmethod
    def from_compact(cls, mdp: CompactMDP) -> TabularMDP:
        """Build from the compact form (transitions become sparse matrices)."""
        rows = mdp.outcome_rows()
        s_idx, a_idx = np.divmod(rows, mdp.n_actions)
        mats = [sp.csr_matrix((mdp.prob[a_idx == a], (s_idx[a_idx == a], mdp.succ[a_idx == a])),
                              shape=(mdp.n_states, mdp.n_states)) for a in range(mdp.n_actions)]
        return cls(mats, mdp.reward.copy(), mdp.gamma, terminal=mdp.terminal.copy())
