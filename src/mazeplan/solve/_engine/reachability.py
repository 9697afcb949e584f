"""Which states can reach a terminal state, and a policy that gets them there.

With gamma = 1 only states that reach, with probability 1 under some policy, a terminal state or a
place to rest (a zero-reward end component, where a policy can stay forever at value 0: the
gambler's stake of 0, FrozenLake's absorbing holes when they are not marked terminal) have finite
values; they are found here first (the rest get value -inf). The same pass gives
a goal-directed initial policy for policy iteration: from every such state it moves, with
positive probability, to a state strictly closer to the goal, and never leaves the set; and
the order in which Dijkstra settles the states (nearest the goal first), which is the order
the fast sweeps use. Everything is O(nnz log S) in compiled code, with no S x S matrix.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mazeplan._kernels import pick
from mazeplan.mdp.compact import CompactMDP
from mazeplan.solve._engine.endcomponents import end_component_rows, staying_rows


@dataclass(frozen=True, eq=False)
class Reach:
    """Result of the reachability analysis.

    Attributes:
        proper: States that reach, with probability 1 under some policy, a terminal state or (gamma = 1) a
            zero-reward end component, where ``policy`` stays.  # [S] bool
        distance: Shortest expected-cost distance to a terminal state along possible moves (inf if none).  # [S]
        policy: Goal-directed proper policy on ``proper`` states, -1 on terminal states and
            0 elsewhere.  # [S] int64
        reaches: States that reach a terminal state with positive probability under some policy;
            the others form a closed set.  # [S] bool
    """

    proper: np.ndarray  # [S]
    distance: np.ndarray  # [S]
    policy: np.ndarray  # [S]
    reaches: np.ndarray  # [S]


def analyse(mdp: CompactMDP, row_reward: np.ndarray | None = None) -> Reach:
    """Find the states that can surely reach a terminal state, and a proper policy for them.

    Args:
        mdp: The compact MDP.
        row_reward: Reward of each row ``s * A + a`` that sets the Dijkstra costs
            (default ``mdp.reward``).  # [S * A]
    """
    n_states, n_actions = mdp.n_states, mdp.n_actions
    graph = pick("graph", n_states)
    reward = (mdp.reward if row_reward is None else row_reward).reshape(-1)
    rest_rows = resting_rows(mdp, reward)
    resting = np.zeros(n_states, dtype=bool)
    resting[np.flatnonzero(rest_rows) // n_actions] = True
    goal = mdp.terminal | resting
    safe_row = np.repeat(~goal, n_actions)
    scratch = np.empty(mdp.succ.shape[0], dtype=np.int32 if n_states * n_actions < 2**31 - 1 else np.int64)
    distance, _ = graph.dijkstra_to_terminal(mdp.indptr, mdp.succ, reward, safe_row, goal, n_actions, scratch)
    reaches = np.isfinite(distance)
    proper = reaches
    while graph.drop_unsafe_rows(mdp.indptr, mdp.succ, proper, safe_row, n_actions) > 0:
        distance, _ = graph.dijkstra_to_terminal(mdp.indptr, mdp.succ, reward, safe_row, goal, n_actions, scratch)
        proper = np.isfinite(distance)
    del scratch
    policy = graph.descending_policy(mdp.indptr, mdp.succ, mdp.prob, reward, safe_row, distance, goal, n_actions)
    if resting.any():
        stay = np.flatnonzero(rest_rows)
        first = np.unique(stay // n_actions, return_index=True)[1]
        policy[stay[first] // n_actions] = stay[first] % n_actions  # the first row that rests
    return Reach(proper, distance, policy, reaches)


def resting_rows(mdp: CompactMDP, reward: np.ndarray | None = None) -> np.ndarray:
    """The rows of zero-reward end components at gamma = 1 (none at gamma < 1): following any of them
    forever earns 0 and never leaves them.  # [S * A] bool"""
    reward = (mdp.reward if reward is None else reward).reshape(-1)
    if mdp.gamma < 1.0:
        return np.zeros(reward.size, dtype=bool)
    zero = staying_rows(mdp) & (reward == 0)
    if not zero.any():
        return zero
    return end_component_rows(mdp, zero, incoming(mdp))[0]


def incoming(m: CompactMDP) -> tuple[np.ndarray, np.ndarray]:
    """(ptr, rows): for each state t, the rows ``s * A + a`` that may lead to it are
    ``rows[ptr[t]:ptr[t + 1]]`` (int32 where that fits).  # [S + 1], [nnz]"""
    rows = np.empty(m.succ.shape[0], dtype=np.int32 if m.indptr.shape[0] < 2**31 else np.int64)
    ptr = np.zeros(m.n_states + 1, dtype=np.int32 if m.succ.shape[0] < 2**31 else np.int64)
    pick("upstream", m.n_states).incoming(m.indptr, m.succ, rows, ptr)
    return ptr, rows
