"""Places to rest at gamma = 1: a policy that attains the values where staying put ties with moving on.

Where a zero-reward end component exists (the gambler's stake of 0, FrozenLake's holes left
unmarked), staying there is worth 0 and its Q-value equals the state's value, so a greedy policy
can tie on it and stay forever short of what the values promise. In a positive model a greedy
policy attains the values exactly when it also reaches, with probability 1, a terminal state or a
state worth 0 where it rests (Puterman, ch. 7.2: conserving and equalizing). :func:`settle` picks
such a policy among the greedy actions: from each state, an action that may step closer to those
targets along greedy actions (the goal-directed construction of
:mod:`mazeplan.solve._engine.reachability`, restricted to the greedy rows).
"""

from __future__ import annotations

import numpy as np

from mazeplan._kernels import pick
from mazeplan.mdp.compact import CompactMDP
from mazeplan.solve._engine.endcomponents import staying_rows
from mazeplan.solve._engine.reachability import resting_rows

#: Relative margin within which a Q-value counts as greedy (beside the values' own error).
MARGIN = 1e-9


def may_rest(mdp: CompactMDP, reward: np.ndarray, gamma: float) -> bool:
    """Whether a policy can stay forever on zero-reward rows (gamma = 1, ``reward`` [S, A]). O(S A) where no
    move of a non-terminal state earns exactly 0 (the usual maze, with a cost per step), else O(nnz)."""
    if gamma < 1.0:
        return False
    zero = (reward.reshape(-1) == 0) & np.repeat(~mdp.terminal, mdp.n_actions)
    return bool(zero.any() and (staying_rows(mdp) & zero).any())


def settle(mdp: CompactMDP, reward: np.ndarray, values: np.ndarray, policy: np.ndarray, slack: float) -> None:
    """Make ``policy`` [S] attain ``values`` [S] (in place) where it rests short of them: among the rows
    within ``slack`` (plus :data:`MARGIN` relative) of the best Q-value, one that may step closer to a
    terminal state or to a zero-valued state that rests on a greedy row. ``reward``: [S, A]."""
    n_actions = mdp.n_actions
    flat = np.ascontiguousarray(reward, dtype=np.float64).reshape(-1)
    finite = np.where(np.isfinite(values), values, -np.inf)
    q = flat + np.add.reduceat(mdp.prob * finite[mdp.succ], mdp.indptr[:-1])
    best = q.reshape(-1, n_actions).max(axis=1)
    margin = slack + MARGIN * np.maximum(1.0, np.abs(best))
    greedy = np.isfinite(q) & (q >= np.repeat(best - margin, n_actions))
    rest = resting_rows(mdp.with_rewards(reward, 1.0), flat) & greedy
    rest &= np.repeat(np.abs(finite) <= margin, n_actions)
    target = mdp.terminal.copy()
    target[np.flatnonzero(rest) // n_actions] = True
    safe = greedy & ~np.repeat(target, n_actions)
    scratch = np.empty(mdp.succ.shape[0], dtype=np.int64)
    graph = pick("graph", mdp.n_states)
    distance, _ = graph.dijkstra_to_terminal(mdp.indptr, mdp.succ, flat, safe, target, n_actions, scratch)
    chosen = graph.descending_policy(mdp.indptr, mdp.succ, mdp.prob, flat, safe, distance, target, n_actions)
    move = np.isfinite(distance) & ~target
    policy[move] = chosen[move]
    rows = np.flatnonzero(rest & ~np.repeat(mdp.terminal, n_actions))
    first = np.unique(rows // n_actions, return_index=True)[1]
    policy[rows[first] // n_actions] = rows[first] % n_actions  # rest where staying is worth the value, 0


__all__ = ["MARGIN", "may_rest", "settle"]
