"""Near-sighted against far-sighted (the paper's Figure 9): the auto-tuner's top reward policies
R0..R11 on 8 mazes of one size, each judged at a low and a high discount factor."""

from __future__ import annotations

import json
import math

import numpy as np
from matplotlib.figure import Figure

from mazeplan.experiments.config import PaperConfig
from mazeplan.experiments.report import Section, Table
from mazeplan.generate import multi_lane, multi_modal
from mazeplan.maze import Maze
from mazeplan.plot.radar import plot_radar, radar_data
from mazeplan.tune import Study, default_space
from mazeplan.tune.outcome import sort_key
from mazeplan.tune.scenario import Scenario
from mazeplan.tune.strategies import make_strategy


def study_mazes(config: PaperConfig) -> list[Maze]:
    """8 mazes of one size: multi-modal and multi-lane in turn, seeds from the config's."""
    rows, cols = config.study_shape
    out = []
    for i in range(config.study_mazes):
        seed = config.seed + 100 + i
        out.append(multi_modal(rows=rows, cols=cols, seed=seed) if i % 2 == 0 else
                   multi_lane(rows=rows, cols=cols, lanes=3 + i % 3, seed=seed))
    return out


def top_reward_policies(scenario: Scenario, n: int, budget: int, seed: int) -> list[dict[str, float]]:
    """The ``n`` best distinct reward designs (the point without gamma) the ordinal tuner finds."""
    study = Study(scenario, default_space(), make_strategy("ordinal"), seed=seed)
    trials = sorted(study.run(budget=budget).trials, key=lambda t: sort_key(t.outcome))
    seen: dict[str, dict[str, float]] = {}
    for t in trials:
        reward = {k: v for k, v in t.point.items() if k != "gamma"}
        seen.setdefault(json.dumps(reward, sort_keys=True), reward)
    return list(seen.values())[:n]


def gamma_study(config: PaperConfig) -> Section:
    """Spider plots of the expected true cost of R0..R11 at low and high gamma, per maze."""
    low, high = config.low_gamma, config.high_gamma
    s = Section("gamma_study", f"Near-sighted (gamma {low}) against far-sighted (gamma {high}) planning (Figure 9)",
                f"{config.study_mazes} mazes of {config.study_shape[0]} x {config.study_shape[1]} cells. On each, the "
                f"ordinal auto-tuner explores the default design space and its top {config.top_policies} distinct "
                "reward policies R0..R11 (best first) are each planned at the low and at the high discount and judged "
                "in the scenario's true world (oil slips, reference costs): the expected true cost within the "
                "horizon, so that policies are comparable; a plan that fails keeps paying until the horizon. "
                "Lower is better.")
    space = default_space()
    fig = Figure(figsize=(16, 8.5))
    table = Table(["maze", f"best at gamma {low}", "its cost", "its success", f"best at gamma {high}", "its cost",
                   "its success", "high gamma cheaper for"], [], "Which reward policy wins where")
    for i, maze in enumerate(study_mazes(config)):
        scenario = Scenario.default(maze)
        policies = top_reward_policies(scenario, config.top_policies, config.tuner_budget, config.seed)
        labels = [f"R{k}" for k in range(len(policies))]
        costs: dict[str, list[float]] = {}
        best: dict[float, tuple[str, float, float]] = {}
        for gamma in (low, high):
            outcomes = [scenario.evaluate(space.to_design({**p, "gamma": gamma})) for p in policies]
            costs[f"gamma {gamma}"] = [o.expected_true_cost for o in outcomes]
            k = min(range(len(outcomes)), key=lambda j: sort_key(outcomes[j]))
            best[gamma] = (labels[k], outcomes[k].expected_true_cost, outcomes[k].success_probability)
        ax = fig.add_subplot(2, math.ceil(config.study_mazes / 2), i + 1, projection="polar")
        plot_radar(radar_data(labels, costs), ax=ax, title=maze.name)
        wins = int(np.sum(np.array(costs[f"gamma {high}"]) < np.array(costs[f"gamma {low}"])))
        table.rows.append([maze.name, *best[low], *best[high], f"{wins} of {len(policies)}"])
        s.data[maze.name] = {"policies": policies, "cost": costs,
                             "best": {f"gamma {g}": best[g][0] for g in best}}  # the table's winners
    fig.suptitle(f"Expected true cost (lower is better) of the top reward policies at gamma {low} and {high}")
    fig.subplots_adjust(wspace=0.6, hspace=0.45)
    s.figures.append(("fig9_spider_gamma", fig, "Figure 9: spider plots of R0..R11 per maze at low and high gamma"))
    s.tables.append(table)
    return s
