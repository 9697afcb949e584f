"""Exact policy evaluation by the policy's own structure.

The policy graph is split into strongly connected blocks (compiled Tarjan, O(S)), which are
evaluated in topological order from the terminal states, each from the exact values of the
blocks it leads to: a block of one state in closed form, a block of up to :data:`DENSE_MAX`
states by a dense solve, a larger one by a sparse LU factorization. Deterministic dynamics never
get here: their policy graph is a forest with cycles, evaluated in one pass
(:func:`mazeplan._kernels.bellman.evaluate_chain`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from mazeplan._kernels import blocks_np, pick

if TYPE_CHECKING:
    from mazeplan.solve._engine.factored import FactoredPolicies

#: Largest block solved densely. Its states in memory order make a nearly banded matrix, so
#: the elimination costs about n * band^2; on 512 x 512 slippery mazes at gamma = 1 the largest
#: blocks have a few hundred states, and a sparse solve through SciPy costs a millisecond or more
#: per call before any arithmetic.
DENSE_MAX = 512


#: A set of fewer than 1 / SUBSET of the states is evaluated on its own subsystem
#: (:func:`~mazeplan._kernels.blocks.policy_subsystem`), in time and memory of its size: policy
#: iteration's late steps re-evaluate a few thousand states of millions, where scratch arrays over
#: every state cost more than the evaluation (4096 x 4096 with oil at gamma 0.99: 1,324 such steps).
SUBSET = 16


def evaluate(indptr: np.ndarray, succ: np.ndarray, prob: np.ndarray, reward: np.ndarray, gamma: np.ndarray,
             values: np.ndarray, policy: np.ndarray, states: np.ndarray, live: np.ndarray,
             factored: FactoredPolicies | None = None) -> None:
    """Exact values of each live column's policy on ``states`` (others held fixed), in place.

    Args:
        indptr, succ, prob: The compact MDP's outcome lists.
        reward: [S, A, K] expected rewards; ``gamma`` [K]; ``values``, ``policy`` [S, K].
        states: The states to evaluate.  # [n] int64
        live: Columns to evaluate.  # [K] bool
        factored: Successive policies of one column on a superset of ``states``: a large block is
            solved with everything else by its kept factorization (:mod:`mazeplan.solve._engine.factored`),
            and so is every later call once it was (the large block stays, as where cells loiter).
    """
    n_states = reward.shape[0]
    if states.size * SUBSET < n_states:
        _evaluate_subsets(indptr, succ, prob, reward, gamma, values, policy, np.sort(states), live, factored)
        return
    inside = np.zeros(n_states, dtype=bool)
    inside[states] = True
    local = blocks_np.state_ids(n_states, n_states)
    for k in np.flatnonzero(live):
        if factored is not None and factored.engaged:
            values[factored.states, k] = factored.solve(reward, gamma, values, policy, int(k))
        elif _by_blocks(indptr, succ, prob, reward, gamma, values, policy, int(k), inside, states, local,
                        factored is not None):
            values[factored.states, k] = factored.solve(reward, gamma, values, policy, int(k))  # type: ignore[union-attr]


def _evaluate_subsets(indptr: np.ndarray, succ: np.ndarray, prob: np.ndarray, reward: np.ndarray,
                      gamma: np.ndarray, values: np.ndarray, policy: np.ndarray, states: np.ndarray,
                      live: np.ndarray, factored: FactoredPolicies | None) -> None:
    """:func:`evaluate` on a few ``states`` (ascending): each column on its policy's subsystem."""
    n = states.size
    inside = np.ones(n + 1, dtype=bool)
    inside[n] = False
    order = np.arange(n, dtype=np.int64)
    local = blocks_np.state_ids(n + 1, n + 1)
    blocks = pick("blocks", policy.shape[0])
    for k in np.flatnonzero(live):
        if factored is not None and factored.engaged:
            values[factored.states, k] = factored.solve(reward, gamma, values, policy, int(k))
            continue
        sub_ptr, sub_succ, sub_prob, sub_reward = blocks.policy_subsystem(indptr, succ, prob, reward, gamma, values,
                                                                          policy, int(k), states)
        sub_values = np.zeros((n + 1, 1))
        if _by_blocks(sub_ptr, sub_succ, sub_prob, sub_reward[:, None, None], gamma[k:k + 1], sub_values,
                      np.zeros((n + 1, 1), dtype=np.int64), 0, inside, order, local, factored is not None):
            values[factored.states, k] = factored.solve(reward, gamma, values, policy, int(k))  # type: ignore[union-attr]
        else:
            values[states, k] = sub_values[:n, 0]


def _by_blocks(indptr: np.ndarray, succ: np.ndarray, prob: np.ndarray, reward: np.ndarray, gamma: np.ndarray,
               values: np.ndarray, policy: np.ndarray, k: int, inside: np.ndarray, states: np.ndarray,
               local: np.ndarray, defer: bool) -> bool:
    """Column ``k`` on ``states`` block by block, a large block (and what is upstream of it) by one
    sparse solve; with ``defer``, a large block is left to the caller instead. Returns whether it was."""
    matrix = np.empty((DENSE_MAX, DENSE_MAX))
    rhs = np.empty((2, DENSE_MAX))
    profile = np.empty((2, DENSE_MAX), dtype=np.int64)
    blocks = pick("blocks", inside.shape[0])
    comp, n_comp, first = blocks.tarjan(indptr, succ, prob, reward, gamma, values, policy, k, np.zeros(1, dtype=bool),
                                         inside, states, reward.shape[1], DENSE_MAX, local, matrix, rhs, profile)
    if first == n_comp:
        return False
    if defer:
        return True
    rest = states[comp[states] >= first]
    values[rest, k] = _solve_sparse(indptr, succ, prob, reward, gamma, values, policy, k, rest, local)
    return False


def _solve_sparse(indptr: np.ndarray, succ: np.ndarray, prob: np.ndarray, reward: np.ndarray, gamma: np.ndarray,
                  values: np.ndarray, policy: np.ndarray, k: int, block: np.ndarray, local: np.ndarray) -> np.ndarray:
    """Exact values of column ``k``'s policy on ``block`` (its successors outside it known) by SuperLU."""
    import scipy.sparse as sp
    import scipy.sparse.linalg as spla

    blocks = pick("blocks", reward.shape[0])
    ptr, idx, data, rhs, exit_mass = blocks.block_system(indptr, succ, prob, reward, gamma, values, policy, k, block,
                                                          local)
    if gamma[k] >= 1.0 and exit_mass <= 1e-12:  # closed: worth 0 if it earns nothing, else -inf
        return np.zeros(block.size) if not np.any(rhs) else np.full(block.size, -np.inf)
    n = block.size
    system = sp.csr_matrix((data, idx, ptr), shape=(n, n))
    system.sum_duplicates()
    # an M-matrix needs no pivoting: diagonal pivots (measured on 512 x 512 with slip and loitering cells,
    # COLAMD with them beat COLAMD with partial pivoting, MMD on A'A and MMD on A' + A)
    lu = spla.splu(system.tocsc(), diag_pivot_thresh=0.0)
    return np.asarray(lu.solve(rhs))


def policy_blocks(indptr: np.ndarray, succ: np.ndarray, policy: np.ndarray, k: int, inside: np.ndarray,
                  states: np.ndarray, n_actions: int) -> tuple[np.ndarray, np.ndarray]:
    """(order, block_ptr): ``states`` grouped into the strongly connected blocks of column ``k``'s
    policy graph, downstream blocks first, each in ``states`` order.  # [n], [B + 1]"""
    n_states = inside.shape[0]
    none = np.zeros((1, 1))
    comp, _, _ = pick("blocks", n_states).tarjan(indptr, succ, none[0], none[:, :, None], none[0], none, policy, k,
                                                 np.zeros(1, dtype=bool), inside, states, n_actions, 0,
                                                 blocks_np.state_ids(n_states, 1), none, none,
                                                 np.zeros((2, 1), dtype=np.int64))
    order, block_ptr = pick("graph", n_states).group_by_component(comp, states)
    return order, block_ptr
