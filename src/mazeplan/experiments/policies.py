"""Low- against high-penalty rewards (the paper's Figures 6, 7 and 8): the table the paper
describes for the figures' mazes, and the same measurements over several maze seeds."""

from __future__ import annotations

from typing import Any

import numpy as np

from mazeplan.experiments.config import PaperConfig
from mazeplan.experiments.numbers import Spread, fmt, jsonable, timed
from mazeplan.experiments.paper_mazes import (
    KINDS,
    PAPER_GAMMA,
    PAPER_SOLVER,
    PRESETS,
    obstacles,
    paper_mazes,
    seeds,
    solve_presets,
)
from mazeplan.experiments.report import Section, Table
from mazeplan.experiments.verdicts import claimed_fewer, sign_test
from mazeplan.planning import Plan
from mazeplan.plot import heatmap_data, plot_path, plot_value_heatmap, value_range
from mazeplan.rewards import RewardPolicy

#: The discounts of the table (both our choice: 0.95 is the course exercise's, 0.99 the figures').
TABLE_GAMMAS = (0.95, PAPER_GAMMA)
LABEL = {"low_penalty": "low penalty", "high_penalty": "high penalty"}
#: The measurements of the table over seeds, in its column order.
MEASURED = ("final reward", "reference reward", "steps", "obstacles", "iterations", "random-start iterations",
            "random-start sweeps")
#: The judge of both paths (our choice): neither arm's rewards, each penalty halfway between the two
#: presets', so that the best path is not the high-penalty one by construction.
JUDGE = RewardPolicy(step=-1.0, goal=200.0, wall_bump=-1.0, penalty={"speed_bump": -6.0, "oil": -3.0}, name="judge")


def _measure(p: Plan, seed: int) -> dict[str, Any]:
    """What the paper measures of one plan, plus the improvement steps from a random start policy."""
    rng = np.random.default_rng([seed, 17])
    start = rng.integers(0, p.mdp.n_actions, size=p.mdp.n_states)
    random_start = PAPER_SOLVER.solve(p.mdp, initial_policy=start)
    reference = p.accumulated_reward(JUDGE)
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
    order = sorted(PRESETS, key=lambda p: -plans[p].accumulated_reward(JUDGE))  # the best first: drawn red
    caption = "Figure 8: the low- and high-penalty paths on the multi-modal maze (red: the best by the judge reward)"
    ax = plot_path(mazes["complex"], [plans[p].path for p in order],
                   labels=[f"{LABEL[p]}, judge reward {fmt(plans[p].accumulated_reward(JUDGE))}" for p in order],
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
                                   p.accumulated_reward(JUDGE), p.path.steps,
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
                    "PI improvement steps", "same, random start", "evaluation sweeps, random start",
                    "seeds where the paths differ"], [],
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
              "best_path": _best_path(config)}
    return s


def _faster(runs: list[dict[str, Any]]) -> dict[str, Any]:
    """How often each penalty level needs fewer improvement steps (and evaluation sweeps) than the other,
    per start policy, with the two-sided sign test of that split (ties left out)."""
    out: dict[str, Any] = {}
    for start, prefix in (("goal-directed", ""), ("random", "random-start ")):
        out[start] = {}
        for what in ("iterations", "sweeps"):
            pairs = [(lo[prefix + what], hi[prefix + what]) for lo, hi in zip(runs[0::2], runs[1::2])]
            low, high = sum(a < b for a, b in pairs), sum(b < a for a, b in pairs)
            out[start][what] = {"low_fewer": low, "high_fewer": high, "cases": len(pairs),
                                "p": sign_test(high, low), "low": Spread.of([a for a, _ in pairs]).to_dict(),
                                "high": Spread.of([b for _, b in pairs]).to_dict()}
    return out


def _best_path(config: PaperConfig) -> dict[str, Any]:
    """Figure 8's claim on ``config.judge_seeds`` multi-modal mazes at the figures' gamma: where the two paths
    differ, is the path of the higher judge reward (:data:`JUDGE`) also the one with fewer steps?"""
    cases = []
    for seed in range(config.seed, config.seed + config.judge_seeds):
        plans = solve_presets(paper_mazes(config, seed)["complex"], PAPER_GAMMA)
        low, high = plans["low_penalty"], plans["high_penalty"]
        if low.path.cells != high.path.cells:
            best = max((low, high), key=lambda p: p.accumulated_reward(JUDGE))
            cases.append({"seed": seed, "best": best.mdp.rewards.name, "best_steps": best.path.steps,
                          "fewest_steps": min(low.path.steps, high.path.steps)})
    return {"seeds": config.judge_seeds, "paths_differ": len(cases), "judge": JUDGE.name,
            "best_is_shortest": sum(c["best_steps"] == c["fewest_steps"] for c in cases), "cases": cases}


def split(d: dict[str, Any]) -> str:
    """One comparison in words: 'median 18 (low) against 19 (high); low fewer in 12, high fewer in 6, tied 2 of
    20 (sign test p = 0.24)'."""
    tied = d["cases"] - d["low_fewer"] - d["high_fewer"]
    return (f"median {fmt(d['low']['median'])} (low) against {fmt(d['high']['median'])} (high); low fewer in "
            f"{d['low_fewer']}, high fewer in {d['high_fewer']}, tied {tied} of {d['cases']} (sign test p = "
            f"{d['p']:.2g})")


def _text(config: PaperConfig, speed: dict[str, Any], cases: dict[str, Any]) -> str:
    g, r = speed["goal-directed"], speed["random"]
    lanes = ", ".join(f"on {cases[f'simple/{gamma}/low_penalty']['paths_differ']} of {config.seeds} seeds at gamma "
                      f"{gamma}" for gamma in TABLE_GAMMAS)
    first = ("Each maze solved with the low- and the high-penalty rewards (the paper names the two policies but "
             "gives no numbers; ours are in 'Our choices' below) by the paper's policy iteration (iterative "
             f"evaluation, theta = {PAPER_SOLVER.theta}), deterministic moves. Figures 6 and 7 share one colour "
             "scale (darker: higher value, as in the paper). The final reward is accumulated along the path under "
             "each plan's own rewards; the reference reward judges both paths by one judge that is neither arm's "
             f"rewards ({describe(JUDGE)}), so that they are comparable and neither wins by construction. On the "
             f"multi-lane maze the two take different lanes {lanes}.")
    lo, hi = (cases[f"simple/{gamma}/low_penalty"]["paths_differ"] for gamma in TABLE_GAMMAS)
    if lo < hi:
        first += (f" At gamma {TABLE_GAMMAS[0]} a detour loses more of the discounted goal reward than the speed "
                  "bumps of the closest lane cost, even under the high penalty.")
    verdict = claimed_fewer(r["sweeps"]["high_fewer"], r["sweeps"]["low_fewer"])
    flag = ("The paper says the high-penalty policy finds the optimal path more quickly and the low-penalty one may "
            "take longer to converge. 'More quickly' is time, so we judge the work: the evaluation sweeps (each "
            "visits every state; the wall time follows them). From the paper's start (a random policy), evaluation "
            f"sweeps: {split(r['sweeps'])}; improvement steps: {split(r['iterations'])}. Verdict on the sweeps: "
            f"{verdict}. From our goal-directed start (a shortest-path tree, close to the low-penalty optimum by "
            f"construction, so it favours low penalty) improvement steps: {split(g['iterations'])}; sweeps: "
            f"{split(g['sweeps'])}.")
    return f"{first}\n\n{flag}"


def describe(r: RewardPolicy) -> str:
    """'bump -6, oil -3, step -1, goal +200' of a reward policy."""
    terrain = ", ".join(f"{k.replace('speed_bump', 'bump')} {fmt(v)}" for k, v in r.penalty.items())
    return f"{terrain}, step {fmt(r.step)}, goal {r.goal:+g}"
