"""Numpy twin of :mod:`mazeplan._kernels.horizon` (same arguments, same results; no numba).

The whole state vector is pushed forward one move at a time (one :func:`numpy.bincount` per move)
instead of only the states that hold mass: on a small maze that costs less than importing numba.
"""

from __future__ import annotations

import numpy as np

#: Moving mass at or below this ends the propagation early (nothing left that can change the totals).
MOVING_EPS = 1e-15


def propagate(target, weight, step_reward, hit_rate, live, start, goal, horizon, gamma):  # type: ignore[no-untyped-def]
    """Twin of :func:`mazeplan._kernels.horizon.propagate`."""
    n = target.shape[0]
    hits = np.zeros(hit_rate.shape[1])
    if start == goal:
        return 1.0, 0.0, 0.0, hits
    flat_target = target.ravel()
    dist = np.zeros(n)
    dist[start] = 1.0
    success = ret = steps = 0.0
    discount = 1.0
    for _ in range(int(horizon)):
        moving_mass = np.where(live, dist, 0.0)
        moving = float(moving_mass.sum())
        if moving <= MOVING_EPS:
            break
        steps += moving
        ret += discount * float(moving_mass @ step_reward)
        hits += moving_mass @ hit_rate
        stays = np.where(live, 0.0, dist)  # states without an action keep their mass
        dist = np.bincount(flat_target, weights=(moving_mass[:, None] * weight).ravel(), minlength=n) + stays
        success += float(dist[goal])
        dist[goal] = 0.0
        discount *= gamma
    return min(success, 1.0), ret, steps, hits
