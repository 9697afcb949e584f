"""Exact values of a policy, by rational arithmetic (Python's fractions), for the solver-core tests."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from mazeplan import GridMDP


def policy_values(mdp: GridMDP, policy: np.ndarray, states: np.ndarray,
                  reward: np.ndarray | None = None) -> np.ndarray:
    """The exact solution, rounded once, of (I - gamma P_pi) v = r_pi on ``states`` (the rest 0).

    The system is defined by the transition probabilities: the diagonal is 1 - gamma p(self) =
    (1 - gamma) + gamma * (probability of the other outcomes), exactly. Solved by SuperLU, then
    refined with residuals computed exactly in rationals until the correction is below the last bit
    (converges while the condition number is below 1 / eps). ``reward`` [S, A] replaces the MDP's.
    """
    c = mdp.compact()
    out = np.zeros(c.n_states)
    if states.size == 0:
        return out
    r = c.reward if reward is None else reward
    g = Fraction(float(c.gamma))
    local = np.full(c.n_states, -1)
    local[states] = np.arange(states.size)
    rows: list[list[tuple[int, Fraction]]] = []
    for s in states:
        row = int(s) * c.n_actions + int(policy[s])
        leave = Fraction(0)
        entries: list[tuple[int, Fraction]] = []
        for e in range(int(c.indptr[row]), int(c.indptr[row + 1])):
            t, p = int(c.succ[e]), Fraction(float(c.prob[e]))
            if t != s:
                leave += p
                if local[t] >= 0:
                    entries.append((int(local[t]), -g * p))
        entries.append((int(local[s]), (1 - g) + g * leave))
        rows.append(entries)
    rhs = [Fraction(float(r[s, policy[s]])) for s in states]
    ii = [i for i, entries in enumerate(rows) for _ in entries]
    jj = [j for entries in rows for j, _ in entries]
    vv = [float(a) for entries in rows for _, a in entries]
    lu = spla.splu(sp.csc_matrix((vv, (ii, jj)), shape=(states.size, states.size)))
    x = [Fraction(0)] * states.size
    for _ in range(60):
        res = [b - sum((a * x[j] for j, a in entries), Fraction(0)) for b, entries in zip(rhs, rows, strict=True)]
        step = lu.solve(np.array([float(v) for v in res]))
        x = [xi + Fraction(float(d)) for xi, d in zip(x, step, strict=True)]
        if all(abs(d) <= 1e-18 * abs(float(xi)) for d, xi in zip(step, x, strict=True)):
            break
    out[states] = [float(v) for v in x]
    return out
