"""Compiled Bellman kernels over the compact MDP (numba, cached on disk).

Every kernel has a plain-numpy twin in :mod:`mazeplan.solve._reference`, which the tests
compare against. ``order`` lists the states to update (non-terminal, value finite); all
other states keep their value.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, inline="always")
def _q(indptr, succ, prob, reward, values, gamma, s, a, n_actions):  # type: ignore[no-untyped-def]
    row = s * n_actions + a
    acc = 0.0
    for k in range(indptr[row], indptr[row + 1]):
        acc += prob[k] * values[succ[k]]
    return reward[s, a] + gamma * acc


@njit(cache=True)
def evaluate_in_place(indptr, succ, prob, reward, gamma, policy, values, order, theta, max_sweeps, alternate):  # type: ignore[no-untyped-def]
    """Gauss-Seidel evaluation of a deterministic policy until the largest change is below theta.

    Returns (sweeps, last largest change). Sweeps go forward, or forward then backward when
    ``alternate``.
    """
    n_actions = reward.shape[1]
    n = order.shape[0]
    delta = np.inf
    sweeps = 0
    while sweeps < max_sweeps:
        delta = 0.0
        backward = alternate and (sweeps % 2 == 1)
        for i in range(n):
            s = order[n - 1 - i] if backward else order[i]
            v = _q(indptr, succ, prob, reward, values, gamma, s, policy[s], n_actions)
            d = abs(v - values[s])
            if d > delta:
                delta = d
            values[s] = v
        sweeps += 1
        if delta < theta:
            break
    return sweeps, delta


@njit(cache=True)
def improve(indptr, succ, prob, reward, gamma, values, policy, order, tie_tol):  # type: ignore[no-untyped-def]
    """Greedy improvement in place; keeps an action unless another beats it by more than tie_tol.

    A replaced action becomes the lowest-index action within tie_tol of the best.
    Returns (number of changed states, Bellman residual max_s |max_a Q(s, a) - V(s)|).
    """
    n_actions = reward.shape[1]
    changed = 0
    residual = 0.0
    q = np.empty(n_actions)
    for i in range(order.shape[0]):
        s = order[i]
        best = -np.inf
        for a in range(n_actions):
            q[a] = _q(indptr, succ, prob, reward, values, gamma, s, a, n_actions)
            if q[a] > best:
                best = q[a]
        r = abs(best - values[s])
        if r > residual:
            residual = r
        cur = policy[s]
        tol = tie_tol * max(1.0, abs(best))
        if cur < 0 or q[cur] < best - tol:
            for a in range(n_actions):
                if q[a] >= best - tol:
                    policy[s] = a
                    break
            if policy[s] != cur:
                changed += 1
    return changed, residual


@njit(cache=True)
def bellman_in_place(indptr, succ, prob, reward, gamma, values, order, backward):  # type: ignore[no-untyped-def]
    """One Gauss-Seidel value-iteration sweep; returns the largest change."""
    n_actions = reward.shape[1]
    n = order.shape[0]
    delta = 0.0
    for i in range(n):
        s = order[n - 1 - i] if backward else order[i]
        best = -np.inf
        for a in range(n_actions):
            v = _q(indptr, succ, prob, reward, values, gamma, s, a, n_actions)
            if v > best:
                best = v
        d = abs(best - values[s])
        if d > delta:
            delta = d
        values[s] = best
    return delta
