"""Near-sighted against far-sighted (the paper's Figure 9): one set of reward policies R0..R11, the
auto-tuner's top 12 over eight large mazes of one size, each judged on every maze at a low and a
high discount factor.

The mazes are the tuner benchmark's test suite (48 x 48 braided trade-off mazes, each with its
site: oil slip, bump cost, deadline), regenerated from the seeds the shipped benchmark record
lists. Per tuner seed: the ordinal tuner searches each maze (``tuner_budget`` evaluations); the
three best distinct reward policies (the design point without gamma) of each maze form a pool;
every pool policy is judged on every maze at both discounts; R0..R11 are the 12 with the best
mean rank over those 16 (maze, discount) cells. The figure and the per-maze winners are the
first seed's; the table gives the spread of each maze's best accumulated reward over the seeds.
"""

from __future__ import annotations

import json
from collections.abc import Sequence

import numpy as np
from matplotlib.figure import Figure

from mazeplan.errors import MazeplanError
from mazeplan.experiments.config import PaperConfig
from mazeplan.experiments.numbers import Spread, fmt
from mazeplan.experiments.report import Section, Table
from mazeplan.plot.radar import plot_radar, radar_data
from mazeplan.tune.outcome import Outcome, sort_key
from mazeplan.tune.scenario import Scenario
from mazeplan.tune.space import DesignSpace, Point, default_space
from mazeplan.tune.strategies import make_strategy
from mazeplan.tune.study import Study

#: Distinct reward policies each maze's search adds to the pool.
PER_MAZE = 3


def study_mazes(config: PaperConfig) -> list[tuple[str, Scenario]]:
    """The first ``config.study_mazes`` mazes of the shipped benchmark record's test suite, with their sites."""
    from mazeplan.bench.tuner_report import load_record
    from mazeplan.bench.tuner_suites import Site, candidate

    entries = load_record().get("suites", {}).get("test", [])
    if len(entries) < config.study_mazes:
        raise MazeplanError(f"the shipped tuner benchmark record lists {len(entries)} test mazes, Figure 9 needs "
                            f"{config.study_mazes}; rerun 'make bench-tuner'")
    out = []
    for e in entries[:config.study_mazes]:
        maze, _ = candidate(e["kind"], e["seed"])
        site = Site(**e["site"])
        out.append((f"{maze.name} (slip {site.slip:g}, bump {site.bump:g}, deadline {site.slack:g}x)",
                    site.scenario(maze)))
    return out


def _reward_key(point: Point) -> str:
    return json.dumps({k: v for k, v in point.items() if k != "gamma"}, sort_keys=True)


def _pool(scenarios: Sequence[Scenario], space: DesignSpace, budget: int, seed: int) -> list[Point]:
    """The best ``PER_MAZE`` distinct reward policies of the ordinal tuner's search on each maze."""
    pool: dict[str, Point] = {}
    for sc in scenarios:
        trials = sorted(Study(sc, space, make_strategy("ordinal"), seed=seed).run(budget=budget).trials,
                        key=lambda t: sort_key(t.outcome))
        mine: dict[str, Point] = {}
        for t in trials:
            mine.setdefault(_reward_key(t.point), {k: v for k, v in t.point.items() if k != "gamma"})
            if len(mine) == PER_MAZE:
                break
        for k, p in mine.items():
            pool.setdefault(k, p)
    return list(pool.values())


def judge_pool(scenarios: Sequence[Scenario], space: DesignSpace, pool: Sequence[Point],
               gammas: Sequence[float]) -> list[list[list[Outcome]]]:
    """Outcomes [maze][gamma][policy] of every pool policy at every discount (one batch per maze)."""
    out = []
    for sc in scenarios:
        designs = [space.to_design({**p, "gamma": g}) for g in gammas for p in pool]
        flat = sc.evaluate_many(designs)
        out.append([flat[i * len(pool):(i + 1) * len(pool)] for i in range(len(gammas))])
    return out


def top_over_suite(outcomes: list[list[list[Outcome]]], n: int) -> list[int]:
    """Pool indices of the ``n`` policies with the best mean rank over the (maze, gamma) cells
    (rank by :func:`sort_key`, ties sharing the lower rank), best first.

    Example:
        >>> o = lambda c: Outcome(1.0, -c, c, {}, 1, True, 1, 1, 0.0)
        >>> top_over_suite([[[o(3), o(1), o(2)]], [[o(1), o(2), o(3)]]], 2)
        [1, 0]
    """
    n_pool = len(outcomes[0][0])
    ranks = np.zeros(n_pool)
    for maze in outcomes:
        for cell in maze:
            keys = [sort_key(o) for o in cell]
            ranks += [sum(k2 < k for k2 in keys) for k in keys]
    return sorted(range(n_pool), key=lambda i: (ranks[i], i))[:n]


def gamma_study(config: PaperConfig) -> Section:
    """Spider plots of the accumulated true reward of one set R0..R11 on every maze at low and high gamma."""
    low, high = config.low_gamma, config.high_gamma
    gammas = (low, high)
    space = default_space()
    mazes = study_mazes(config)
    names, scenarios = [n for n, _ in mazes], [s for _, s in mazes]
    seeds = [config.seed + k for k in range(3 if config.quick_mode else 5)]
    per_seed = []
    for seed in seeds:
        pool = _pool(scenarios, space, config.tuner_budget, seed)
        judged = judge_pool(scenarios, space, pool, gammas)
        top = top_over_suite(judged, config.top_policies)
        per_seed.append(([pool[i] for i in top], [[[cell[i] for i in top] for cell in maze] for maze in judged]))
    policies, outcomes = per_seed[0]
    labels = [f"R{k}" for k in range(len(policies))]
    s = Section("gamma_study", f"Near-sighted (gamma {low}) against far-sighted (gamma {high}) planning (Figure 9)",
                f"{len(mazes)} mazes of 48 x 48 cells, the tuner benchmark's held-out test suite, each in its own "
                "true world (how slippery its oil is, what a speed bump costs, its deadline). One set of reward "
                f"policies R0..R{len(policies) - 1} for every panel: the ordinal auto-tuner searches each maze "
                f"({config.tuner_budget} evaluations), the {PER_MAZE} best distinct reward policies of each maze "
                "form a pool, every pool policy is judged on every maze at both discounts, and R0..R11 are the 12 "
                "with the best mean rank over the mazes and discounts (R0 best). Plotted: the accumulated reward "
                "under the maze's true costs (minus the expected true cost within the deadline; larger is "
                "better, as in the paper). The table gives each maze's winners with their cost and success "
                f"probability, and the spread of the best accumulated reward over {len(seeds)} tuner seeds "
                f"({', '.join(map(str, seeds))}: each seed picks its own R0..R11).")
    fig = Figure(figsize=(11, 21), layout="constrained")
    table = Table(["maze", f"best at gamma {low}", "its reward", "its cost", "its success",
                   f"best at gamma {high}", "its reward", "its cost", "its success",
                   f"best reward at gamma {low} over seeds", f"best reward at gamma {high} over seeds"], [],
                  "Which reward policy wins where (first seed), and how much the best moves with the tuner's seed")
    for i, name in enumerate(names):
        reward = {f"gamma {g}": [o.expected_true_return for o in outcomes[i][j]] for j, g in enumerate(gammas)}
        best, row = {}, [name]
        for j, g in enumerate(gammas):
            k = min(range(len(policies)), key=lambda q: sort_key(outcomes[i][j][q]))
            o = outcomes[i][j][k]
            best[f"gamma {g}"] = labels[k]
            row += [labels[k], fmt(o.expected_true_return), fmt(o.expected_true_cost), fmt(o.success_probability)]
        spreads = [Spread.of([min((o for o in outs[i][j]), key=sort_key).expected_true_return
                              for _, outs in per_seed]) for j in range(len(gammas))]
        table.rows.append(row + [str(sp) for sp in spreads])
        ax = fig.add_subplot(4, 2, i + 1, projection="polar")
        plot_radar(radar_data(labels, reward), ax=ax, title=name, legend=i == 0)
        s.data[name] = {"policies": policies, "reward": reward, "best": best,
                        "cost": {k: [-v for v in vs] for k, vs in reward.items()},
                        "success": {f"gamma {g}": [o.success_probability for o in outcomes[i][j]]
                                    for j, g in enumerate(gammas)},
                        "best_reward_over_seeds": {f"gamma {g}": sp.to_dict() for g, sp in zip(gammas, spreads)}}
    s.data["seeds"] = seeds
    fig.suptitle(f"Accumulated true reward (larger is better) of R0..R{len(policies) - 1} at gamma {low} and {high}")
    s.figures.append(("fig9_spider_gamma", fig, "Figure 9: spider plots of one set R0..R11 on each maze at low and "
                                                "high gamma (one panel per maze, two per row)"))
    policy_table = Table(["policy", *[k for k in policies[0]]], [[labels[k], *p.values()] for k, p in
                                                                  enumerate(policies)], "The reward policies R0..R11")
    s.tables += [table, policy_table]
    return s
