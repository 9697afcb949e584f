"""Adapters for the peers: pymdptoolbox, mdptoolbox-hiive, mdpsolver, plain scipy.sparse, and the
breadth-first-search bound. Each takes the case's own compact MDP (goal made absorbing with
reward 0, the same as terminal for gamma < 1) and returns values on mazeplan's state order.
"""

from __future__ import annotations

import importlib.util
import time
from typing import Any

import numpy as np
import scipy.sparse as sp

from mazeplan.bench.cases import Case
from mazeplan.mdp.compact import CompactMDP

PEERS = ("pymdptoolbox-vi", "pymdptoolbox-pi", "hiive-vi", "hiive-pi", "mdpsolver-vi", "mdpsolver-pi",
         "mdpsolver-mpi", "scipy-vi", "scipy-pi-exact", "bfs-bound")
_MODULE = {"pymdptoolbox": "mdptoolbox", "hiive": "hiive.mdptoolbox", "mdpsolver": "mdpsolver"}
#: The toolboxes check stochasticity on dense S x S arrays: refuse past this many bytes.
DENSE_LIMIT = 8 * 1024**3


def why_not(name: str, case: Case, n_states: int) -> str | None:
    """Why peer ``name`` cannot run ``case`` (None if it can)."""
    family = name.split("-")[0]
    module = _MODULE.get(family)
    if module and importlib.util.find_spec(module.split(".")[0]) is None:
        return f"not installed (pip install {'mdptoolbox-hiive' if family == 'hiive' else family})"
    if name == "bfs-bound":
        return None if case.kind == "det" else "bound is for deterministic mazes"
    if case.gamma >= 1.0 and name != "scipy-vi":
        return "needs gamma < 1"
    if family in ("pymdptoolbox", "hiive"):
        dense = 8 * 4 * n_states**2
        if dense > DENSE_LIMIT:
            return f"dense S x S model ({dense / 1024**3:.0f} GiB)"
    return None


def absorbing(c: CompactMDP) -> tuple[sp.csr_matrix, np.ndarray]:
    """Stacked transitions [(S * A) x S] with terminal states made absorbing, and rewards [S, A]."""
    s_count, a_count = c.n_states, c.n_actions
    rows = c.outcome_rows()
    keep = ~c.terminal[rows // a_count]
    term_rows = (np.flatnonzero(c.terminal)[:, None] * a_count + np.arange(a_count)).ravel()
    r = np.r_[rows[keep], term_rows]
    col = np.r_[c.succ[keep], np.repeat(np.flatnonzero(c.terminal), a_count)]
    p = np.r_[c.prob[keep], np.ones(term_rows.size)]
    stacked = sp.csr_matrix((p, (r, col)), shape=(s_count * a_count, s_count))
    reward = c.reward.copy()
    reward[c.terminal] = 0.0
    return stacked, reward


def per_action(stacked: sp.csr_matrix, a_count: int) -> list[sp.csr_matrix]:
    """The [A] list of S x S matrices (pymdptoolbox's layout)."""
    return [stacked[a::a_count].tocsr() for a in range(a_count)]


def run_peer(name: str, case: Case) -> dict[str, Any]:
    """Build the peer's model from the maze and solve it (times: build, solve)."""
    t0 = time.perf_counter()
    mdp = case.mdp()
    c = mdp.compact()
    if name == "bfs-bound":
        return _bfs(c, t0)
    stacked, reward = absorbing(c)
    fn = {"pymdptoolbox": _toolbox, "hiive": _toolbox, "mdpsolver": _mdpsolver, "scipy": _scipy}[name.split("-")[0]]
    out = fn(name, c, stacked, reward, case, t0)
    out["states"] = c.n_states
    return out


def _toolbox(name: str, c: CompactMDP, stacked: sp.csr_matrix, reward: np.ndarray, case: Case,
             t0: float) -> dict[str, Any]:
    if name.startswith("hiive"):
        from hiive.mdptoolbox import mdp as tb
    else:
        from mdptoolbox import mdp as tb  # type: ignore[no-redef]
    mats = per_action(stacked, c.n_actions)
    if name.endswith("vi"):
        model = tb.ValueIteration(mats, reward, case.gamma, epsilon=case.tol, max_iter=1_000_000)
    else:
        model = tb.PolicyIteration(mats, reward, case.gamma, max_iter=10_000)
    t1 = time.perf_counter()
    model.run()
    t2 = time.perf_counter()
    return {"build_s": t1 - t0, "solve_s": t2 - t1, "iterations": int(model.iter), "values": np.asarray(model.V)}


def _mdpsolver(name: str, c: CompactMDP, stacked: sp.csr_matrix, reward: np.ndarray, case: Case,
               t0: float) -> dict[str, Any]:
    import mdpsolver

    coo = stacked.tocoo()
    s_idx, a_idx = np.divmod(coo.row, c.n_actions)
    elementwise = np.column_stack([s_idx, a_idx, coo.col, coo.data]).tolist()
    for row in elementwise:
        row[0], row[1], row[2] = int(row[0]), int(row[1]), int(row[2])
    model = mdpsolver.model()
    model.mdp(discount=case.gamma, rewards=reward.tolist(), tranMatElementwise=elementwise)
    t1 = time.perf_counter()
    model.solve(algorithm=name.split("-")[1], tolerance=case.tol, update="standard", parallel=True)
    t2 = time.perf_counter()
    return {"build_s": t1 - t0, "solve_s": t2 - t1, "iterations": -1, "values": np.asarray(model.getValueVector())}


def _scipy(name: str, c: CompactMDP, stacked: sp.csr_matrix, reward: np.ndarray, case: Case,
           t0: float) -> dict[str, Any]:
    s_count, a_count = c.n_states, c.n_actions
    t1 = time.perf_counter()
    v = np.zeros(s_count)
    it = 0
    if name == "scipy-vi":  # plain Jacobi value iteration, same stopping rule as mazeplan's
        keep = _can_reach(c, stacked) if case.gamma >= 1.0 else np.ones(s_count, dtype=bool)
        kept = np.flatnonzero(keep)
        rows = (kept[:, None] * a_count + np.arange(a_count)).ravel()
        sub = stacked[rows][:, kept].tocsr()
        r = reward[kept]
        r = np.where((sub @ np.ones(kept.size)).reshape(-1, a_count) > 1.0 - 1e-12, r, -np.inf)  # no way out
        u = np.zeros(kept.size)
        while True:
            it += 1
            new = (r + case.gamma * (sub @ u).reshape(-1, a_count)).max(axis=1)
            delta = np.abs(new - u).max()
            u = new
            if delta < case.tol:
                break
        v = np.full(s_count, -np.inf)
        v[kept] = u
    else:  # exact policy iteration: sparse direct solve, improvement with a tie tolerance
        import scipy.sparse.linalg as spla

        policy = np.zeros(s_count, dtype=np.int64)
        eye = sp.identity(s_count, format="csc")
        while True:
            it += 1
            p_pi = stacked[np.arange(s_count) * a_count + policy]
            v = spla.spsolve((eye - case.gamma * p_pi).tocsc(), reward[np.arange(s_count), policy])
            q = reward + case.gamma * (stacked @ v).reshape(s_count, a_count)
            best = q.max(axis=1)
            keep = q[np.arange(s_count), policy] >= best - 1e-9 * np.maximum(1.0, np.abs(best))
            if keep.all():
                break
            policy = np.where(keep, policy, q.argmax(axis=1))
    t2 = time.perf_counter()
    return {"build_s": t1 - t0, "solve_s": t2 - t1, "iterations": it, "values": v}


def _can_reach(c: CompactMDP, stacked: sp.csr_matrix) -> np.ndarray:
    """States that reach the goal with positive probability (a breadth-first search backwards from it,
    scipy.sparse.csgraph); at gamma = 1 the others have value -inf and are left out."""
    from scipy.sparse.csgraph import breadth_first_order

    graph = stacked.tocoo()
    back = sp.csr_matrix((np.ones(graph.nnz, dtype=np.int8), (graph.col, graph.row // c.n_actions)),
                         shape=(c.n_states, c.n_states))
    found = breadth_first_order(back, int(np.flatnonzero(c.terminal)[0]), directed=True, return_predecessors=False)
    keep = np.zeros(c.n_states, dtype=bool)
    keep[found] = True
    return keep


def _bfs(c: CompactMDP, t0: float) -> dict[str, Any]:
    from scipy.sparse.csgraph import breadth_first_order

    rows = c.outcome_rows() // c.n_actions
    graph = sp.csr_matrix((np.ones(rows.size, dtype=np.int8), (c.succ, rows)), shape=(c.n_states, c.n_states))
    goal = int(np.flatnonzero(c.terminal)[0])
    t1 = time.perf_counter()
    order = breadth_first_order(graph, goal, directed=True, return_predecessors=False)
    t2 = time.perf_counter()
    return {"build_s": t1 - t0, "solve_s": t2 - t1, "iterations": 1, "values": None, "states": c.n_states,
            "reached": int(order.size)}
