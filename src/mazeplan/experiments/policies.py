"""Low- against high-penalty rewards (the paper's Figures 6, 7 and 8): the table the paper
describes for the figures' mazes, and the same measurements over several maze seeds."""

from __future__ import annotations

from typing import Any

import numpy as np

from mazeplan.experiments.config import PaperConfig
from mazeplan.experiments.mazes import (
    KINDS,
    PAPER_GAMMA,
    PAPER_SOLVER,
    PRESETS,
    obstacles,
    paper_mazes,
    seeds,
    solve_presets,
)
from mazeplan.experiments.numbers import Spread, fmt, jsonable, timed
from mazeplan.experiments.report import Section, Table
from mazeplan.planning import Plan
from mazeplan.plot import heatmap_data, plot_path, plot_value_heatmap, value_range
from mazeplan.rewards import RewardPolicy

#: The discounts of the table (both our choice: 0.95 is the course exercise's, 0.99 the figures').
TABLE_GAMMAS = (0.95, PAPER_GAMMA)
LABEL = {"low_penalty": "low penalty", "high_penalty": "high penalty"}
#: The measurements of the table over seeds, in its column order.
MEASURED = ("final reward", "reference reward", "steps", "obstacles", "iterations", "random-start iterations")


def _measure(p: Plan, seed: int) -> dict[str, Any]:
    """What the paper measures of one plan, plus the improvement steps from a random start policy."""
    rng = np.random.default_rng([seed, 17])
    start = rng.integers(0, p.mdp.n_actions, size=p.mdp.n_states)
    random_start = PAPER_SOLVER.solve(p.mdp, initial_policy=start)
    reference = p.accumulated_reward(RewardPolicy.high_penalty())
    return {"final reward": p.accumulated_reward(), "reference reward": reference, "steps": p.path.steps,
            "obstacles": obstacles(p.path), "iterations": p.solution.iterations, "sweeps": p.solution.sweeps,
            "random-start iterations": random_start.iterations,
            "random-start sweeps": random_start.sweeps, "converged": p.solution.converged and random_start.converged,
            "reached": p.path.reached, "path": [list(c) for c in p.path.cells]}


def _figures(s: Section, config: PaperConfig) -> None:
    mazes = paper_mazes(config)
    plans = solve_presets(mazes["simple"], PAPER_GAMMA)
    data = {p: heatmap_data(plans[p]) for p in PRESETS}
    ranges = [value_range(d) for d in data.values()]
    shared = (min(r[0] for r in ranges), max(r[1] for r in ranges))
    for n, preset in ((6, "high_penalty"), (7, "low_penalty")):
        caption = f"Figure {n}: the {LABEL[preset]} path on the multi-lane maze (colour: its state values)"
        ax = plot_value_heatmap(data[preset], path=plans[preset].path, arrows=False, title=caption, vlim=shared)
        s.figures.append((f"fig{n}_simple_{preset}", ax.figure, caption))  # type: ignore[arg-type]
    plans = solve_presets(mazes["complex"], PAPER_GAMMA)
    caption = "Figure 8: the low- and high-penalty paths on the multi-modal maze"
    ax = plot_path(mazes["complex"], [plans[p].path for p in PRESETS], labels=[LABEL[p] for p in PRESETS],
                   title=caption)
    s.figures.append(("fig8_complex_policies", ax.figure, caption))  # type: ignore[arg-type]


def _figure_table(config: PaperConfig) -> Table:
    table = Table(["maze", "gamma", "rewards", "final reward", "reference reward", "steps", "obstacles hit",
                   "PI improvement steps", "evaluation sweeps", "planning time"], [],
                  f"The figures' mazes (seed {config.seed}); planning time: median [min-max] of {config.repeats} runs")
    for key, maze in paper_mazes(config).items():
        for gamma in TABLE_GAMMAS:
            for preset, p in solve_presets(maze, gamma).items():
                _, t = timed(lambda: PAPER_SOLVER.solve(p.mdp), config.repeats)  # noqa: B023 - called at once
                table.rows.append([KINDS[key], gamma, LABEL[preset], p.accumulated_reward(),
                                   p.accumulated_reward(RewardPolicy.high_penalty()), p.path.steps,
                                   p.path.terrain_hits, p.solution.iterations, p.solution.sweeps, t])
    return table


def policy_comparison(config: PaperConfig) -> Section:
    """Figures 6-8, the table of what the paper measures per policy, and the same over seeds."""
    runs: list[dict[str, Any]] = []
    for seed in seeds(config):
        for key, maze in paper_mazes(config, seed).items():
            for gamma in TABLE_GAMMAS:
                for preset, p in solve_presets(maze, gamma).items():
                    runs.append({"seed": seed, "maze": key, "gamma": gamma, "rewards": preset, **_measure(p, seed)})
    for low, high in zip(runs[0::2], runs[1::2]):  # the two presets of one maze, seed and gamma, in PRESETS order
        low["differs"] = high["differs"] = low["path"] != high["path"]
    robust = Table(["maze", "gamma", "rewards", "final reward", "reference reward", "steps", "obstacles hit",
                    "PI improvement steps", "same, random start", "seeds where the paths differ"], [],
                   f"The same over {config.seeds} maze seeds: median [min-max]")
    cases: dict[str, Any] = {}
    for key in KINDS:
        for gamma in TABLE_GAMMAS:
            pair = {pr: [r for r in runs if (r["maze"], r["gamma"], r["rewards"]) == (key, gamma, pr)]
                    for pr in PRESETS}
            differ = sum(a["path"] != b["path"] for a, b in zip(pair["low_penalty"], pair["high_penalty"]))
            for preset, rows in pair.items():
                col = {k: Spread.of([r[k] for r in rows]) for k in MEASURED}
                robust.rows.append([KINDS[key], gamma, LABEL[preset], *col.values(), f"{differ} of {len(rows)}"])
                cases[f"{key}/{gamma}/{preset}"] = {**jsonable(col), "paths_differ": differ, "seeds": len(rows)}
    speed = _faster(runs)
    s = Section("policies", "Low- against high-penalty rewards (Figures 6, 7 and 8)", _text(config, speed, cases))
    s.tables += [_figure_table(config), robust]
    _figures(s, config)
    s.data = {"cases": cases, "faster": speed, "runs": [{k: v for k, v in r.items() if k != "path"} for r in runs],
              "best_path": _best_path(runs)}
    return s


def _faster(runs: list[dict[str, Any]]) -> dict[str, Any]:
    """How often each penalty level needs fewer improvement steps than the other, per start."""
    out: dict[str, Any] = {}
    for start, key in (("goal-directed", "iterations"), ("random", "random-start iterations")):
        pairs = [(lo[key], hi[key]) for lo, hi in zip(runs[0::2], runs[1::2])]
        out[start] = {"low_fewer": sum(a < b for a, b in pairs), "high_fewer": sum(b < a for a, b in pairs),
                      "cases": len(pairs), "low": Spread.of([a for a, _ in pairs]).to_dict(),
                      "high": Spread.of([b for _, b in pairs]).to_dict()}
    return out


def _best_path(runs: list[dict[str, Any]]) -> dict[str, int]:
    """On the multi-modal maze at the figures' gamma: is the path with the highest (reference)
    reward also the one with the fewest steps?"""
    low = [r for r in runs if (r["maze"], r["gamma"], r["rewards"]) == ("complex", PAPER_GAMMA, "low_penalty")]
    high = [r for r in runs if (r["maze"], r["gamma"], r["rewards"]) == ("complex", PAPER_GAMMA, "high_penalty")]
    both = sum(max((a, b), key=lambda r: r["reference reward"])["steps"] == min(a["steps"], b["steps"])
               for a, b in zip(low, high) if a["path"] != b["path"])
    differ = sum(a["path"] != b["path"] for a, b in zip(low, high))
    return {"seeds": len(low), "paths_differ": differ, "best_is_shortest": both}


def _text(config: PaperConfig, speed: dict[str, Any], cases: dict[str, Any]) -> str:
    g, r = speed["goal-directed"], speed["random"]
    lanes = ", ".join(f"on {cases[f'simple/{gamma}/low_penalty']['paths_differ']} of {config.seeds} seeds at gamma "
                      f"{gamma}" for gamma in TABLE_GAMMAS)
    first = ("Each maze solved with the low- and the high-penalty rewards (the paper names the two policies but "
             "gives no numbers; ours are in 'Our choices' below) by the paper's policy iteration (iterative "
             f"evaluation, theta = {PAPER_SOLVER.theta}), deterministic moves. Figures 6 and 7 share one colour "
             "scale. The final reward is accumulated along the path under each plan's own rewards; the reference "
             "reward judges both paths by the high-penalty rewards, so that they are comparable. On the multi-lane "
             f"maze the two take different lanes {lanes}.")
    lo, hi = (cases[f"simple/{gamma}/low_penalty"]["paths_differ"] for gamma in TABLE_GAMMAS)
    if lo < hi:
        first += (f" At gamma {TABLE_GAMMAS[0]} a detour loses more of the discounted goal reward than the speed "
                  "bumps of the closest lane cost, even under the high penalty.")
    flag = (f"Contradiction with the paper: it says the high-penalty policy finds the optimal path more quickly and "
            f"the low-penalty one may take longer to converge. Here the high-penalty rewards need more improvement "
            f"steps: median {fmt(g['high']['median'])} against {fmt(g['low']['median'])} from our goal-directed "
            f"start (fewer for low penalty in {g['low_fewer']} of {g['cases']} maze/seed/gamma cases, fewer for high "
            f"in {g['high_fewer']}), and {fmt(r['high']['median'])} against {fmt(r['low']['median'])} from a random "
            f"start policy as the paper describes (low fewer in {r['low_fewer']}, high fewer in {r['high_fewer']}).")
    if g["high_fewer"] + r["high_fewer"] > g["low_fewer"] + r["low_fewer"]:
        flag = ("As the paper says, the high-penalty rewards need fewer improvement steps: median "
                f"{fmt(g['high']['median'])} against {fmt(g['low']['median'])} (goal-directed start), "
                f"{fmt(r['high']['median'])} against {fmt(r['low']['median'])} (random start).")
    return f"{first}\n\n{flag}"
