"""Convergence: residual per iteration of policy against value iteration, and cost against gamma."""

from __future__ import annotations

import statistics
import time

from mazeplan.dynamics import Dynamics
from mazeplan.experiments.config import PaperConfig
from mazeplan.experiments.mazes import paper_mazes
from mazeplan.experiments.report import Section, Table
from mazeplan.mdp.grid import GridMDP
from mazeplan.plot.convergence import plot_against_gamma, plot_residuals, residual_curve
from mazeplan.rewards import RewardPolicy
from mazeplan.solve import ModifiedPolicyIteration, PolicyIteration, ValueIteration

SOLVERS: dict[str, PolicyIteration | ModifiedPolicyIteration | ValueIteration] = {
    "PI (paper: iterative evaluation)": PolicyIteration(evaluation="iterative", theta=1e-8),
    "PI (exact evaluation)": PolicyIteration(evaluation="exact"),
    "modified PI": ModifiedPolicyIteration(tol=1e-8),
    "VI": ValueIteration(tol=1e-8),
}


def _timed(solver, mdp: GridMDP, repeats: int = 3):  # type: ignore[no-untyped-def]
    """The solution and the median wall time of ``repeats`` solves."""
    times, sol = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        sol = solver.solve(mdp)
        times.append(time.perf_counter() - t0)
    return sol, statistics.median(times)


def convergence(config: PaperConfig) -> Section:
    """Residual curves at gamma 0.99 on the complex maze (with slip on oil), and a gamma sweep."""
    maze = paper_mazes(config)["complex"]
    dynamics = Dynamics(slip={"oil": 0.2})
    s = Section("convergence", "Convergence of policy iteration and value iteration",
                "Residual after each iteration on the complex maze (oil slips with probability 0.2, high-penalty "
                "rewards, gamma 0.99), then iterations and wall time (median of 3) against gamma. Policy iteration "
                "needs a handful of improvement steps at every gamma; value iteration's sweeps grow like "
                "1 / (1 - gamma).")
    mdp = GridMDP(maze, RewardPolicy.high_penalty(), dynamics, 0.99)
    curves = [residual_curve(label, solver.solve(mdp)) for label, solver in SOLVERS.items()]
    for by in ("iterations", "sweeps"):
        ax = plot_residuals(curves, by=by)
        ax.set_title(f"residual against {by} (gamma 0.99)")
        s.figures.append((f"convergence_residual_{by}", ax.figure, f"Residual against {by}"))  # type: ignore[arg-type]
    s.data["residuals"] = {c.label: c.residuals.tolist() for c in curves}
    iterations: dict[str, list[float]] = {label: [] for label in SOLVERS}
    seconds: dict[str, list[float]] = {label: [] for label in SOLVERS}
    table = Table(["gamma", *[f"{k} iterations" for k in SOLVERS], *[f"{k} s" for k in SOLVERS]], [],
                  "Iterations and median seconds against gamma")
    for gamma in config.gammas:
        mdp = GridMDP(maze, RewardPolicy.high_penalty(), dynamics, gamma)
        row: list[object] = [gamma]
        times = []
        for label, solver in SOLVERS.items():
            sol, t = _timed(solver, mdp)
            iterations[label].append(sol.iterations)
            seconds[label].append(t)
            row.append(sol.iterations)
            times.append(t)
        table.rows.append(row + times)
    s.tables.append(table)
    for name, series, label in (("iterations", iterations, "iterations"), ("seconds", seconds, "seconds (median)")):
        ax = plot_against_gamma(config.gammas, series, label)
        ax.set_title(f"{name} against gamma")
        s.figures.append((f"convergence_{name}_vs_gamma", ax.figure, f"{label} against gamma"))  # type: ignore[arg-type]
    s.data.update({"gammas": list(config.gammas), "iterations": iterations, "seconds": seconds})
    return s
