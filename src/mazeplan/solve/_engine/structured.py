"""Exact policy evaluation by the policy's own structure.

The policy graph is split into strongly connected blocks (compiled Tarjan, O(S)), which are
evaluated in topological order from the terminal states, each from the exact values of the
blocks it leads to: a block of one state in closed form, a block of up to :data:`DENSE_MAX`
states by a dense solve, a larger one by a sparse LU factorization. Deterministic dynamics never
get here: their policy graph is a forest with cycles, evaluated in one pass
(:func:`mazeplan.solve._kernels.bellman.evaluate_chain`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from mazeplan.solve._kernels import blocks

if TYPE_CHECKING:
    from mazeplan.solve._engine.factored import FactoredPolicies

#: Largest block solved densely. Its states in memory order make a nearly banded matrix, so
#: the elimination costs about n * band^2; on 512 x 512 slippery mazes at gamma = 1 the largest
#: blocks have a few hundred states, and a sparse solve through SciPy costs a millisecond or more
#: per call before any arithmetic.
DENSE_MAX = 512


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
    n_states, n_actions = reward.shape[0], reward.shape[1]
    inside = np.zeros(n_states, dtype=bool)
    inside[states] = True
    local = blocks.state_ids(n_states, n_states)
    matrix = np.empty((DENSE_MAX, DENSE_MAX))
    rhs = np.empty((2, DENSE_MAX))
    profile = np.empty((2, DENSE_MAX), dtype=np.int64)
    no_rows = np.zeros(1, dtype=bool)  # the policy's rows only
    for k in np.flatnonzero(live):
        if factored is not None and factored.engaged:
            values[factored.states, k] = factored.solve(reward, gamma, values, policy, int(k))
            continue
        comp, n_comp, first = blocks.tarjan(indptr, succ, prob, reward, gamma, values, policy, int(k), no_rows,
                                             inside, states, n_actions, DENSE_MAX, local, matrix, rhs, profile)
        if first < n_comp and factored is not None:
            values[factored.states, k] = factored.solve(reward, gamma, values, policy, int(k))
        elif first < n_comp:  # a large block: it and the blocks upstream of it in one sparse solve
            rest = states[comp[states] >= first]
            values[rest, k] = _solve_sparse(indptr, succ, prob, reward, gamma, values, policy, int(k), rest, local)


def _solve_sparse(indptr: np.ndarray, succ: np.ndarray, prob: np.ndarray, reward: np.ndarray, gamma: np.ndarray,
                  values: np.ndarray, policy: np.ndarray, k: int, block: np.ndarray, local: np.ndarray) -> np.ndarray:
    """Exact values of column ``k``'s policy on ``block`` (its successors outside it known) by SuperLU."""
    import scipy.sparse as sp
    import scipy.sparse.linalg as spla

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
    from mazeplan.solve._kernels import graph

    none = np.zeros((1, 1))
    comp, _, _ = blocks.tarjan(indptr, succ, none[0], none[:, :, None], none[0], none, policy, k,
                                np.zeros(1, dtype=bool), inside, states, n_actions, 0,
                                blocks.state_ids(inside.shape[0], 1), none, none, np.zeros((2, 1), dtype=np.int64))
    order, block_ptr = graph.group_by_component(comp, states)
    return order, block_ptr
