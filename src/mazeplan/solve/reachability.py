"""Which states can reach a terminal state, and a policy that gets them there.

With gamma = 1 only states that reach a terminal state with probability 1 under some policy
have finite values; they are found here first (the rest get value -inf). The same pass gives
a goal-directed initial policy for policy iteration: from every such state it moves, with
positive probability, to a state strictly closer to the goal, and never leaves the set.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import dijkstra

from mazeplan.mdp.compact import CompactMDP


@dataclass(frozen=True, eq=False)
class Reach:
    """Result of the reachability analysis.

    Attributes:
        proper: States that reach a terminal state with probability 1 under some policy.  # [S] bool
        distance: Shortest expected-cost distance to a terminal state along possible moves (inf if none).  # [S]
        policy: Goal-directed proper policy on ``proper`` states, -1 on terminal states and
            0 elsewhere.  # [S] int64
    """

    proper: np.ndarray  # [S]
    distance: np.ndarray  # [S]
    policy: np.ndarray  # [S]


def analyse(mdp: CompactMDP) -> Reach:
    """Find the states that can surely reach a terminal state, and a proper policy for them."""
    n_states, n_actions = mdp.n_states, mdp.n_actions
    rows = mdp.outcome_rows()
    row_state = rows // n_actions
    cost = np.maximum(-mdp.reward.ravel(), 0.0) + 1e-9  # Dijkstra needs positive weights
    proper = np.ones(n_states, dtype=bool)
    while True:
        outside = np.bincount(rows[~proper[mdp.succ]], minlength=n_states * n_actions) > 0
        safe_row = ~outside & proper[np.arange(n_states * n_actions) // n_actions]
        safe_row &= ~mdp.terminal[np.arange(n_states * n_actions) // n_actions]
        distance = _distance_to_terminal(mdp, rows, row_state, safe_row, cost)
        now = np.isfinite(distance)
        if np.array_equal(now, proper):
            break
        proper = now
    policy = _descending_policy(mdp, rows, row_state, safe_row, cost, distance)
    return Reach(proper, distance, policy)


def _distance_to_terminal(mdp: CompactMDP, rows: np.ndarray, row_state: np.ndarray, safe_row: np.ndarray,
                          cost: np.ndarray) -> np.ndarray:
    n = mdp.n_states
    edge = safe_row[rows] & (mdp.prob > 0)
    src = np.r_[mdp.succ[edge], np.full(int(mdp.terminal.sum()), n)]  # reversed: successor -> state
    dst = np.r_[row_state[edge], np.flatnonzero(mdp.terminal)]
    weight = np.r_[cost[rows[edge]], np.full(int(mdp.terminal.sum()), 1e-9)]
    graph = sp.csr_matrix((weight, (src, dst)), shape=(n + 1, n + 1))  # duplicates summed: fine for a heuristic
    graph.sum_duplicates()
    return dijkstra(graph, directed=True, indices=n)[:n]


def _descending_policy(mdp: CompactMDP, rows: np.ndarray, row_state: np.ndarray, safe_row: np.ndarray,
                       cost: np.ndarray, distance: np.ndarray) -> np.ndarray:
    n_states, n_actions = mdp.n_states, mdp.n_actions
    d_succ = np.where(np.isfinite(distance), distance, 0.0)[mdp.succ]
    descends = np.bincount(rows, weights=(distance[mdp.succ] < distance[row_state]).astype(float),
                           minlength=n_states * n_actions) > 0
    expected = np.bincount(rows, weights=mdp.prob * d_succ, minlength=n_states * n_actions)
    score = np.where(safe_row & descends, cost + expected, np.inf).reshape(n_states, n_actions)
    policy = np.argmin(score, axis=1).astype(np.int64)
    policy[mdp.terminal] = -1
    return policy
