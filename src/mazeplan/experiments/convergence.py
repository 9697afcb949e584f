"""Convergence: residual per iteration of policy against value iteration, and cost against gamma."""

from __future__ import annotations

from typing import Any

import numpy as np

from mazeplan.dynamics import Dynamics
from mazeplan.experiments.config import PaperConfig
from mazeplan.experiments.numbers import Timing, fmt, timed
from mazeplan.experiments.paper_mazes import PAPER_GAMMA, PAPER_SOLVER, paper_mazes
from mazeplan.experiments.report import Section, Table
from mazeplan.generate import multi_modal
from mazeplan.mdp.grid import GridMDP
from mazeplan.plot.solver_curves import plot_against_gamma, plot_residuals, residual_curve
from mazeplan.rewards import RewardPolicy
from mazeplan.solve import ModifiedPolicyIteration, PolicyIteration, ValueIteration
from mazeplan.solve.hidden import hidden_goal

PAPER = "PI (paper: iterative evaluation)"
EXACT = "PI (exact evaluation)"
SOLVERS: dict[str, PolicyIteration | ModifiedPolicyIteration | ValueIteration] = {
    PAPER: PolicyIteration(evaluation="iterative", theta=1e-8),
    EXACT: PolicyIteration(evaluation="exact"),
    "modified PI (goal order)": ModifiedPolicyIteration(theta=1e-8),
    "VI (goal order)": ValueIteration(theta=1e-8),
    "VI (index order)": ValueIteration(theta=1e-8, order="index"),
}
#: Slip probability on oil in this study (our choice).
OIL_SLIP = 0.2


def convergence(config: PaperConfig) -> Section:
    """Residual curves at gamma 0.99 on the complex maze (with slip on oil), and a gamma sweep."""
    maze = paper_mazes(config)["complex"]
    dynamics = Dynamics(slip={"oil": OIL_SLIP})
    mdp = GridMDP(maze, RewardPolicy.high_penalty(), dynamics, 0.99)
    curves = [residual_curve(label, solver.solve(mdp)) for label, solver in SOLVERS.items()]
    figures = []
    for by in ("iterations", "sweeps"):
        ax = plot_residuals(curves, by=by)
        ax.set_title(f"residual against {by} (gamma 0.99)")
        figures.append((f"convergence_residual_{by}", ax.figure, f"Residual against {by}, gamma 0.99"))
    table = Table(["gamma", "solver", "iterations", "sweeps", "wall time"], [],
                  f"Iterations (PI, MPI: improvement steps; VI: sweeps), Bellman sweeps, and wall time (median "
                  f"[min-max] of {config.repeats} runs, at least 3 where they take over half a second)")
    cost: dict[str, dict[str, list[Any]]] = {k: {label: [] for label in SOLVERS} for k in ("iterations", "sweeps")}
    seconds: dict[str, list[Timing]] = {label: [] for label in SOLVERS}
    gap = dict.fromkeys(SOLVERS, 0.0)  # largest |V - V of exact PI| over the gammas
    hidden: list[dict[str, Any]] = []  # per gamma: cells that could reach the goal but whose policy does not head there
    for gamma in config.gammas:
        mdp = GridMDP(maze, RewardPolicy.high_penalty(), dynamics, gamma)
        best = SOLVERS[EXACT].solve(mdp)
        exact = best.values
        h = hidden_goal(mdp, best)
        hidden.append({"gamma": gamma, "cells": h.count, "cause": h.cause})
        for label, solver in SOLVERS.items():
            sol, t = timed(lambda: solver.solve(mdp), config.repeats)  # noqa: B023 - called at once
            cost["iterations"][label].append(sol.iterations)
            cost["sweeps"][label].append(sol.sweeps)
            seconds[label].append(t)
            table.rows.append([gamma, label, sol.iterations, sol.sweeps, t])
            gap[label] = max(gap[label], _gap(sol.values, exact))
    median = {label: [t.seconds.median for t in ts] for label, ts in seconds.items()}
    for name, series, ylabel in (("iterations", cost["iterations"], "iterations"),
                                 ("sweeps", cost["sweeps"], "Bellman sweeps"),
                                 ("seconds", median, "seconds (median)")):
        ax = plot_against_gamma(config.gammas, series, ylabel)
        ax.set_title(f"{name} against gamma")
        figures.append((f"convergence_{name}_vs_gamma", ax.figure, f"{ylabel} against gamma"))
    scaling = _scaling(config)
    walled = int(np.sum(SOLVERS[EXACT].solve(GridMDP(maze, RewardPolicy.high_penalty(), dynamics, 0.99)).unreachable))
    s = Section("convergence", "Convergence of policy iteration and value iteration",
                _text(config, cost, walled, scaling, hidden), tables=[table], figures=figures)  # type: ignore[arg-type]
    s.data.update({"residuals": {c.label: c.residuals.tolist() for c in curves}, "gammas": list(config.gammas),
                   "iterations": cost["iterations"], "sweeps": cost["sweeps"], "oil_slip": OIL_SLIP,
                   "seconds": {label: [t.to_dict() for t in ts] for label, ts in seconds.items()},
                   "max_value_gap_to_exact": gap, "scaling": scaling, "walled off": walled,
                   "goal hidden": hidden})
    return s


#: What each cause of :func:`~mazeplan.solve.hidden.hidden_goal` means, in the report's words.
CAUSES = {"discount": "the discount hides the goal (discounted over the way, it is worth less than the way costs; "
                      "a higher gamma makes them head for it)",
          "costs": "the costs on the short way outweigh a long way round or circling, whatever the discount",
          "reward": "their moves earn reward, so circling pays more than arriving at any gamma"}


def hidden_text(hidden: list[dict[str, Any]]) -> str:
    """The sentence on cells that could reach the goal but whose optimal policy does not head for it, from the
    cause :func:`~mazeplan.solve.hidden.hidden_goal` found at each gamma (none: no sentence).

    Example:
        >>> hidden_text([{"gamma": 0.5, "cells": 3, "cause": "costs"}, {"gamma": 0.9, "cells": 0, "cause": ""}])[:63]
        ' At gamma 0.5 3 cells that could reach the goal do not head for'
    """
    parts = []
    for h in hidden:
        if h["cells"]:
            g = h["gamma"]
            settle = (f"; such cells settle only at rate gamma, ln 1e-8 / ln gamma = {np.log(1e-8) / np.log(g):.0f} "
                      "sweeps")
            parts.append(f"At gamma {g} {h['cells']} cells that could reach the goal do not head for it: "
                         f"{CAUSES.get(h['cause'], h['cause'])}" + (settle if h["cause"] == "discount" else ""))
    return "".join(f" {p}." for p in parts)


def _gap(values: np.ndarray, exact: np.ndarray) -> float:
    """Largest |difference| over the states with finite values."""
    ok = np.isfinite(exact)
    return float(np.max(np.abs(values[ok] - exact[ok]), initial=0.0))


def _scaling(config: PaperConfig) -> dict[str, Any]:
    """Wall time (and sweeps) of the paper's policy iteration (Figures 4-8's settings) on multi-modal mazes of
    once, twice and four times the complex maze's side, and the exponent k of time ~ states^k."""
    rows, cols = config.complex_shape
    states, times, sweeps, walled = [], [], [], []
    for f in (1, 2, 4):
        maze = multi_modal(rows=rows * f, cols=cols * f, seed=config.seed)
        mdp = GridMDP(maze, RewardPolicy.high_penalty(), Dynamics.deterministic(), PAPER_GAMMA)
        sol, t = timed(lambda: PAPER_SOLVER.solve(mdp), config.repeats)  # noqa: B023 - called at once
        states.append(mdp.n_states)
        times.append(t.seconds.median)
        sweeps.append(sol.sweeps)
        walled.append(int(np.sum(sol.unreachable)))
    k = float(np.polyfit(np.log(states), np.log(times), 1)[0])
    # the same exponent of the work (sweeps x states, each sweep visits every state): free of timing noise
    work = float(np.polyfit(np.log(states), np.log(np.multiply(sweeps, states)), 1)[0])
    return {"states": states, "seconds": times, "sweeps": sweeps, "walled off": walled, "exponent": k,
            "work exponent": work}


def _span(xs: list[Any]) -> str:
    return fmt(min(xs)) if min(xs) == max(xs) else f"{fmt(min(xs))}-{fmt(max(xs))}"


def _text(config: PaperConfig, cost: dict[str, dict[str, list[Any]]], walled: int,
          scaling: dict[str, Any], hidden: list[dict[str, Any]]) -> str:
    g0, g1 = config.gammas[0], config.gammas[-1]
    it, sw = cost["iterations"], cost["sweeps"]
    horizon = (1 - g0) / (1 - g1)
    growth = {label: max(xs) / xs[0] for label, xs in sw.items()}  # the most above the count at the first gamma
    most = max(growth, key=growth.__getitem__)
    peak = config.gammas[sw[most].index(max(sw[most]))]
    n, secs = scaling["states"], scaling["seconds"]
    return (f"The complex maze with oil that slips with probability {OIL_SLIP} and the high-penalty rewards (our "
            "choices); every solver to the tolerance 1e-8 (the paper's theta of the other sections, 0.01, would "
            "stop its evaluations early). First the residual after each iteration at gamma 0.99, then the cost "
            f"at each gamma from {g0} to {g1}, over which 1 / (1 - gamma) grows {fmt(horizon)}x. "
            + (f"{walled} of the maze's cells cannot reach the goal (grey in Figure 5)" if walled else
               "None of the maze's cells is walled off from the goal here")
            + "; every solver settles such cells apart, exactly (their "
            "value is the discounted sum of their own rewards, independent of the rest), and sweeps only the cells "
            "that reach the goal; otherwise such a pocket, which settles only at rate gamma, would dominate every "
            "sweep count near gamma 1 and the table would measure the pocket.\n\n"
            f"What the table shows: the paper's policy iteration needs {_span(it[PAPER])} improvement steps and "
            f"{_span(sw[PAPER])} evaluation sweeps over the gammas; value iteration in index order (the textbook "
            f"sweep) {_span(sw['VI (index order)'])} sweeps, in goal order (blocks nearest the goal first, "
            f"mazeplan's default) {_span(sw['VI (goal order)'])}, modified policy iteration "
            f"{_span(sw['modified PI (goal order)'])}, and exact policy evaluation {_span(it[EXACT])} improvement "
            f"steps ({_span(sw[EXACT])} sweeps). No solver's sweeps rise more than {fmt(growth[most])}x above "
            f"their count at gamma {g0} ({most}, at gamma {peak}), against the {fmt(horizon)}x of 1 / (1 - gamma)"
            + (": with the pockets settled apart, the sweep counts do not follow the horizon 1 / (1 - gamma)."
               if growth[most] < 0.1 * horizon else ".")
            + hidden_text(hidden) + "\n\n"
            f"Scaling: the paper's policy iteration (deterministic moves, gamma {PAPER_GAMMA}, theta "
            f"{PAPER_SOLVER.theta}) on multi-modal mazes of {', '.join(map(str, n))} states (of which "
            f"{', '.join(map(str, scaling['walled off']))} walled off, settled apart) takes "
            f"{', '.join(fmt(x) for x in scaling['sweeps'])} sweeps and {', '.join(fmt(1e3 * x) for x in secs)} ms "
            f"(median of {config.repeats} runs): from the smallest to the largest maze the states grow "
            f"{fmt(n[-1] / n[0])}x, the sweeps {fmt(scaling['sweeps'][-1] / scaling['sweeps'][0])}x and the time "
            f"{fmt(secs[-1] / secs[0])}x, time ~ states^{scaling['exponent']:.2f}"
            + (" (on the milliseconds of a quick run's small mazes fixed costs and a shared machine's noise weigh "
               "in)" if config.quick_mode else "")
            + f"; the work, sweeps x states, grows as states^{scaling['work exponent']:.2f}, the exponent the "
            "agreement section judges (it does not vary from run to run).")
