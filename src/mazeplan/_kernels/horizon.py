"""Exact finite-horizon propagation of a policy's state distribution (numba, cached on disk).

A policy fixed in a world is a Markov chain: from state s the robot lands in ``target[s, b]``
with probability ``weight[s, b]``. Starting from one state, the distribution is pushed forward
one move at a time for ``horizon`` moves; mass that enters the goal is counted as success and
leaves. Only the states that hold mass are visited (the support of the distribution, a band
along the policy's route), so a step costs the size of that band, not the maze. States without
an action (``live`` false) keep their mass in place.

:mod:`mazeplan._kernels.horizon_np` is its numpy twin (small problems, see :func:`mazeplan._kernels.pick`); the
tests run both and compare them with a plain sparse-matrix propagation of the whole state vector.
"""

from __future__ import annotations

import numpy as np

from mazeplan._kernels.horizon_np import MOVING_EPS
from mazeplan.jitcache import njit


@njit(cache=True)
def propagate(target, weight, step_reward, hit_rate, live, start, goal, horizon, gamma):  # type: ignore[no-untyped-def]
    """(success, discounted return, expected moves, expected hits [T]) within ``horizon`` moves.

    ``target`` [S, B] int, ``weight`` [S, B] (rows of live states sum to 1), ``step_reward`` [S]
    (expected reward of one move from s), ``hit_rate`` [S, T] (expected entries into each tracked
    terrain per move from s), ``live`` [S] bool.
    """
    n, n_out = target.shape
    n_hit = hit_rate.shape[1]
    hits = np.zeros(n_hit)
    if start == goal:
        return 1.0, 0.0, 0.0, hits
    dist = np.zeros(n)
    nxt = np.zeros(n)
    mark = np.zeros(n, dtype=np.bool_)
    active = np.empty(n, dtype=np.int64)
    new_active = np.empty(n, dtype=np.int64)
    dist[start] = 1.0
    active[0] = start
    n_active = 1
    success = ret = steps = 0.0
    discount = 1.0
    for _ in range(horizon):
        moving = 0.0
        for i in range(n_active):
            s = active[i]
            if live[s]:
                moving += dist[s]
        if moving <= MOVING_EPS:
            break
        steps += moving
        n_new = 0
        for i in range(n_active):
            s = active[i]
            d = dist[s]
            if live[s]:
                ret += discount * d * step_reward[s]
                for t in range(n_hit):
                    hits[t] += d * hit_rate[s, t]
                for b in range(n_out):
                    w = weight[s, b]
                    if w > 0.0:
                        u = target[s, b]
                        nxt[u] += d * w
                        if not mark[u]:
                            mark[u] = True
                            new_active[n_new] = u
                            n_new += 1
            else:
                nxt[s] += d
                if not mark[s]:
                    mark[s] = True
                    new_active[n_new] = s
                    n_new += 1
            dist[s] = 0.0
        success += nxt[goal]
        nxt[goal] = 0.0
        n_active = 0
        for i in range(n_new):
            u = new_active[i]
            mark[u] = False
            if u != goal:
                active[n_active] = u
                n_active += 1
        dist, nxt = nxt, dist
        discount *= gamma
    return min(success, 1.0), ret, steps, hits

