"""mazeplan's own entrants: every solver configuration the benchmark times."""

from __future__ import annotations

import os
import time
from typing import Any

import numpy as np

from mazeplan.bench.cases import Case
from mazeplan.solve import ModifiedPolicyIteration, PolicyIteration, ValueIteration


def solver_for(name: str, case: Case) -> Any:
    """The configured solver of entrant ``name`` for ``case``."""
    tol = case.tol
    return {
        "pi-paper": PolicyIteration(evaluation="iterative", theta=tol),
        "pi-iterative-goal": PolicyIteration(evaluation="iterative", theta=tol, order="goal"),
        "pi-exact-goal": PolicyIteration.fast(theta=tol),
        "pi-exact-scipy": PolicyIteration.fast(theta=tol),
        "vi": ValueIteration(theta=tol),
        "mpi": ModifiedPolicyIteration(theta=tol),
    }[name]


OURS = ("pi-paper", "pi-iterative-goal", "pi-exact-goal", "pi-exact-scipy", "vi", "mpi")


def run_ours(name: str, case: Case) -> dict[str, Any]:
    """Build the grid MDP and solve it; times include the model build (end to end). ``pi-exact-scipy``
    is ``pi-exact-goal`` with SciPy's SuperLU for the kept factorizations even where the pardiso
    extra is installed (this process only)."""
    if name == "pi-exact-scipy":
        os.environ["MAZEPLAN_FACTORIZATION"] = "superlu"
    solver = solver_for(name, case)
    t0 = time.perf_counter()
    mdp = case.mdp()
    compact = mdp.compact()
    t1 = time.perf_counter()
    sol = solver.solve(compact)
    t2 = time.perf_counter()
    return {"build_s": t1 - t0, "solve_s": t2 - t1, "iterations": int(sol.iterations), "sweeps": int(sol.sweeps),
            "converged": bool(sol.converged), "values": np.asarray(sol.values), "states": mdp.n_states}
