"""Plain-numpy reference implementations of the kernels (slow, obviously correct)."""

from __future__ import annotations

import numpy as np

from mazeplan.mdp.compact import CompactMDP


def q_values(mdp: CompactMDP, values: np.ndarray) -> np.ndarray:
    """Q(s, a) = r(s, a) + gamma * sum_s' P(s' | s, a) V(s').  # [S, A]"""
    contrib = mdp.prob * values[mdp.succ]
    expect = np.add.reduceat(contrib, mdp.indptr[:-1]) if contrib.size else np.zeros(mdp.n_states * mdp.n_actions)
    expect = np.where(np.diff(mdp.indptr) > 0, expect, 0.0)
    return mdp.reward + mdp.discount * expect.reshape(mdp.n_states, mdp.n_actions)


def evaluate_in_place(mdp: CompactMDP, policy: np.ndarray, values: np.ndarray, order: np.ndarray,
                      theta: float, max_sweeps: int, alternate: bool) -> tuple[int, float]:
    """Gauss-Seidel policy evaluation, one state at a time (as the paper's Algorithm 1)."""
    a_count = mdp.n_actions
    sweeps, delta = 0, np.inf
    while sweeps < max_sweeps:
        delta = 0.0
        seq = order[::-1] if alternate and sweeps % 2 == 1 else order
        for s in seq:
            row = s * a_count + policy[s]
            lo, hi = mdp.indptr[row], mdp.indptr[row + 1]
            v = mdp.reward[s, policy[s]] + mdp.discount * float(np.dot(mdp.prob[lo:hi], values[mdp.succ[lo:hi]]))
            delta = max(delta, abs(v - values[s]))
            values[s] = v
        sweeps += 1
        if delta < theta:
            break
    return sweeps, delta


def improve(mdp: CompactMDP, values: np.ndarray, policy: np.ndarray, order: np.ndarray,
            tie_tol: float) -> tuple[int, float]:
    """Greedy improvement with the same tie rule as the compiled kernel."""
    q = q_values(mdp, values)[order]
    best = q.max(axis=1)
    residual = float(np.abs(best - values[order]).max()) if order.size else 0.0
    tol = tie_tol * np.maximum(1.0, np.abs(best))
    cur = policy[order]
    q_cur = np.where(cur >= 0, q[np.arange(order.size), np.maximum(cur, 0)], -np.inf)
    replace = (cur < 0) | (q_cur < best - tol)
    first_good = np.argmax(q >= (best - tol)[:, None], axis=1)
    new = np.where(replace, first_good, cur)
    changed = int(np.count_nonzero(new != cur))
    policy[order] = new
    return changed, residual


def bellman_in_place(mdp: CompactMDP, values: np.ndarray, order: np.ndarray, backward: bool) -> float:
    """One Gauss-Seidel value-iteration sweep."""
    a_count = mdp.n_actions
    delta = 0.0
    for s in order[::-1] if backward else order:
        best = -np.inf
        for a in range(a_count):
            row = s * a_count + a
            lo, hi = mdp.indptr[row], mdp.indptr[row + 1]
            best = max(best, mdp.reward[s, a] + mdp.discount * float(np.dot(mdp.prob[lo:hi], values[mdp.succ[lo:hi]])))
        delta = max(delta, abs(best - values[s]))
        values[s] = best
    return delta
