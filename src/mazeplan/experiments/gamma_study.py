"""Near-sighted against far-sighted (the paper's Figure 9): one set of reward policies R0..R11, the
auto-tuner's top 12 over eight large mazes of one size, each judged on every maze at a low and a
high discount factor.

The mazes are the tuner benchmark's test suite (48 x 48 braided trade-off mazes, each with its
site: oil slip, bump cost, deadline), regenerated from the seeds the shipped benchmark record
lists. Per tuner seed: the ordinal tuner searches each maze at each discount alone (``tuner_budget``
evaluations each); the three best distinct reward policies (the design point without gamma) of each
search form a pool, drawn equally from both discounts;
every pool policy is judged on every maze at both discounts; R0..R11 are the 12 with the best
mean rank over those 16 (maze, discount) cells. Every ranking here (the pool, R0..R11, each maze's
best, the figure) is by one value, the maze's reference reward: its true costs plus a goal reward
for arriving within the deadline that dominates them (:func:`goal_reward`). The figure and the
per-maze winners are the first seed's; the table gives the spread of each maze's best reward over
the seeds, and ``data["per_seed"]`` every seed's panels, over which the agreement rows are judged.
The searches and the judging batches are items of a process pool (one process per core), on the
compiled kernels (hundreds of small solves); the results do not depend on the number of processes.
"""

from __future__ import annotations

import json
import os
from collections.abc import Sequence
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from mazeplan._kernels import expecting
from mazeplan.errors import MazeplanError
from mazeplan.experiments.config import PaperConfig
from mazeplan.experiments.numbers import Spread, fmt
from mazeplan.experiments.report import Section, Table
from mazeplan.plot.radar import plot_radar, radar_data
from mazeplan.tune.engines import Engine, LocalEngine
from mazeplan.tune.outcome import FAILURE_LEVEL, Outcome, sort_key
from mazeplan.tune.scenario import Scenario
from mazeplan.tune.space import DesignSpace, Knob, Point, default_space
from mazeplan.tune.strategies import make_strategy
from mazeplan.tune.study import create_study

#: Distinct reward policies each maze's search at each discount adds to the pool.
PER_MAZE = 3
#: Figure 9's shared radial axis, in % of each panel's best reference reward: its inner ring (values
#: below it are clipped to it and marked with their value) and outer edge.
AXIS_PERCENT = (80.0, 101.0)


def study_mazes(config: PaperConfig) -> list[tuple[str, Scenario]]:
    """The first ``config.study_mazes`` mazes of the shipped benchmark record's test suite, with their sites."""
    from mazeplan.bench.tuner.record import load_record
    from mazeplan.bench.tuner.suites import Site, candidate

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


def goal_reward(scenario: Scenario) -> float:
    """The reference reward's goal reward of a maze: its deadline (moves) times the largest cost one move can
    have (a move's length cost plus the dearest of a wall bump and a terrain entry), the most any trip can cost
    before the deadline. So every trip that arrives in time earns at least 0 and every trip that misses the
    deadline at most minus the deadline: arriving dominates.

    Example:
        >>> from mazeplan import parse_text
        >>> goal_reward(Scenario(parse_text("S.b.\\n....\\n...G"), horizon=10))  # 10 moves x (1 + 5 for a bump)
        60.0
    """
    ref, legend = scenario.reference, scenario.maze.legend
    entry = [r for r, t in zip(ref.entry_rewards(legend), legend.terrains) if t.passable]
    move = abs(ref.step) * (np.sqrt(2.0) if scenario.true_dynamics.connectivity == 8 else 1.0)
    return float(scenario.horizon * (move + max(0.0, -ref.wall_bump, *(-r for r in entry))))


def reference_reward(o: Outcome, goal: float) -> float:
    """Expected reference reward of a trip: ``goal`` times the probability of arriving within the deadline,
    minus the expected true cost within it (exactly the expected return of the true world with that goal
    reward, the return being linear in the reward).

    Example:
        >>> never = Outcome(0.0, -110.0, 110.0, {}, 0, False, 1, 1, 0.0)  # pays until the deadline, 110
        >>> arrives = Outcome(1.0, -153.0, 153.0, {}, 90, True, 1, 1, 0.0)
        >>> reference_reward(never, 1430.0), reference_reward(arrives, 1430.0)
        (-110.0, 1277.0)
    """
    return goal * o.success_probability + o.expected_true_return


def best_index(scores: Sequence[float]) -> int:
    """The section's one rule for "best": the largest reference reward, ties to the lower index (R0 first).

    Example:
        >>> best_index([3.0, 5.0, 5.0, 1.0])
        1
    """
    return max(range(len(scores)), key=lambda i: (scores[i], -i))


def _reward_key(point: Point) -> str:
    return json.dumps({k: v for k, v in point.items() if k != "gamma"}, sort_keys=True)


def at_gamma(space: DesignSpace, gamma: float) -> DesignSpace:
    """``space`` with its discount fixed at ``gamma`` (one arm of the study)."""
    return DesignSpace([Knob("gamma", (gamma,)) if k.name == "gamma" else k for k in space.knobs])


def _search(job: tuple[Scenario, DesignSpace, float, int, int]) -> list[Point]:
    """One search of the pool: the ordinal tuner on one maze at one discount (``budget`` evaluations, one tuner
    seed); its best ``PER_MAZE`` distinct reward policies (by reference reward), best first."""
    sc, space, gamma, budget, seed = job
    goal = goal_reward(sc)
    # the study declares its budget to the kernel choice: 40 solves of a 48 x 48 maze take the compiled kernels
    trials = sorted(create_study(sc, at_gamma(space, gamma), make_strategy("ordinal"), seed=seed)
                    .run(budget=budget).trials, key=lambda t: -reference_reward(t.outcome, goal))
    mine: dict[str, Point] = {}
    for t in trials:
        mine.setdefault(_reward_key(t.point), {k: v for k, v in t.point.items() if k != "gamma"})
        if len(mine) == PER_MAZE:
            break
    return list(mine.values())


def _judge(job: tuple[Scenario, DesignSpace, list[Point], tuple[float, ...]]) -> list[list[Outcome]]:
    """Outcomes [gamma][policy] of every pool policy on one maze at every discount (one batched solve)."""
    sc, space, pool, gammas = job
    with expecting(len(gammas) * len(pool)):
        flat = sc.evaluate_many([space.to_design({**p, "gamma": g}) for g in gammas for p in pool])
    return [flat[i * len(pool):(i + 1) * len(pool)] for i in range(len(gammas))]


def pools(scenarios: Sequence[Scenario], space: DesignSpace, gammas: Sequence[float], budget: int,
          seeds: Sequence[int], engine: Engine) -> list[tuple[list[Point], list[float]]]:
    """Per tuner seed, the pool, drawn equally from both arms: the ordinal tuner searches each maze at each
    discount alone (``budget`` evaluations per maze and discount) and adds the best ``PER_MAZE`` distinct reward
    policies (by reference reward) of each search. Returns, per seed, the pool and, per policy, the discount it
    was first tuned at. Every search is one item of ``engine`` (the results do not depend on it)."""
    jobs = [(sc, space, g, budget, seed) for seed in seeds for g in gammas for sc in scenarios]
    found = iter(engine.map(_search, jobs))
    out = []
    for _ in seeds:
        pool: dict[str, tuple[Point, float]] = {}
        for gamma in gammas:
            for _sc in scenarios:
                for p in next(found):
                    pool.setdefault(_reward_key(p), (p, gamma))
        out.append(([p for p, _ in pool.values()], [g for _, g in pool.values()]))
    return out


def judge_pools(scenarios: Sequence[Scenario], space: DesignSpace, pools: Sequence[Sequence[Point]],
                gammas: Sequence[float], engine: Engine) -> list[list[list[list[Outcome]]]]:
    """Outcomes [pool][maze][gamma][policy] of every policy of each pool at every discount (one item of
    ``engine`` per pool and maze)."""
    jobs = [(sc, space, list(pool), tuple(gammas)) for pool in pools for sc in scenarios]
    flat = engine.map(_judge, jobs)
    n = len(scenarios)
    return [flat[k * n:(k + 1) * n] for k in range(len(pools))]


def study_engine(jobs: int) -> LocalEngine:
    """The engine of the study's searches: a process per core this process may use (inline on one core)."""
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    return LocalEngine(workers=max(1, min(cores, jobs)))


def percent_of_best(rewards: dict[str, list[float]], failed: dict[str, list[bool]]) -> dict[str, list[float]]:
    """Each reward as % of the panel's best (the largest reward at either discount), Figure 9's shared scale;
    the failures (never arriving) do not count for the best.

    Example:
        >>> percent_of_best({"a": [50.0, 100.0], "b": [80.0, -10.0]}, {"a": [False, False], "b": [False, True]})
        {'a': [50.0, 100.0], 'b': [80.0, -10.0]}
    """
    good = [x for k, xs in rewards.items() for x, f in zip(xs, failed[k]) if not f]
    best = max(good) if good else 0.0
    if best <= 0:
        raise MazeplanError(f"Figure 9: a panel's best reference reward is {best:g}; % of it means nothing")
    return {k: [100.0 * x / best for x in xs] for k, xs in rewards.items()}


def top_over_suite(rewards: list[list[list[float]]], n: int) -> list[int]:
    """Indices of the ``n`` policies with the best mean rank over the (maze, gamma) cells of ``rewards``
    [maze][gamma][policy] (rank by reference reward, larger first, ties sharing the lower rank), best first.

    Example:
        >>> top_over_suite([[[3.0, 1.0, 2.0]], [[1.0, 2.0, 3.0]]], 2)
        [2, 0]
    """
    n_pool = len(rewards[0][0])
    ranks = np.zeros(n_pool)
    for maze in rewards:
        for cell in maze:
            ranks += [sum(x2 > x for x2 in cell) for x in cell]
    return sorted(range(n_pool), key=lambda i: (ranks[i], i))[:n]


def panel(labels: Sequence[str], gammas: Sequence[float], cells: Sequence[Sequence[Outcome]],
          goal: float) -> dict[str, Any]:
    """One maze's data: reference reward, expected true cost and success of each policy at each gamma, the
    best by :func:`best_index`, and (``outcome_order_best``) the best by the tuner's outcome order.

    Example:
        >>> o = lambda p, c: Outcome(p, -c, c, {}, 1, p > 0, 1, 1, 0.0)
        >>> d = panel(["R0", "R1"], [0.9], [[o(1.0, 153.0), o(0.0, 110.0)]], goal=1430.0)
        >>> d["reward"], d["best"]
        ({'gamma 0.9': [1277.0, -110.0]}, {'gamma 0.9': 'R0'})
    """
    keys = [f"gamma {g}" for g in gammas]
    return {"goal_reward": goal,
            "reward": {k: [reference_reward(o, goal) for o in cell] for k, cell in zip(keys, cells)},
            "cost": {k: [o.expected_true_cost for o in cell] for k, cell in zip(keys, cells)},
            "success": {k: [o.success_probability for o in cell] for k, cell in zip(keys, cells)},
            "best": {k: labels[best_index([reference_reward(o, goal) for o in cell])] for k, cell in zip(keys, cells)},
            "outcome_order_best": {k: labels[min(range(len(cell)), key=lambda q: sort_key(cell[q]))]
                                   for k, cell in zip(keys, cells)}}


def gamma_study(config: PaperConfig) -> Section:
    """Spider plots of the reference reward of one set R0..R11 on every maze at low and high gamma."""
    low, high = config.low_gamma, config.high_gamma
    gammas = (low, high)
    space = default_space()
    mazes = study_mazes(config)
    names, scenarios = [n for n, _ in mazes], [s for _, s in mazes]
    goals = [goal_reward(sc) for sc in scenarios]
    seeds = [config.seed + k for k in range(config.study_seeds)]
    per_seed = []
    tuned_at = []
    with study_engine(len(seeds) * len(gammas) * len(scenarios)) as engine:
        found = pools(scenarios, space, gammas, config.tuner_budget, seeds, engine)
        all_judged = judge_pools(scenarios, space, [pool for pool, _ in found], gammas, engine)
    for (pool, origin), judged in zip(found, all_judged):
        top = top_over_suite([[[reference_reward(o, g) for o in cell] for cell in maze]
                              for maze, g in zip(judged, goals)], config.top_policies)
        per_seed.append(([pool[i] for i in top], [[[cell[i] for i in top] for cell in maze] for maze in judged]))
        tuned_at.append([origin[i] for i in top])
    policies, outcomes = per_seed[0]
    labels = [f"R{k}" for k in range(len(policies))]
    fig = Figure(figsize=(12, 23), layout="constrained")
    table = Table(["maze", "goal reward", f"best at gamma {low}", "its reward", "its cost", "its success",
                   f"best at gamma {high}", "its reward", "its cost", "its success",
                   f"best reward at gamma {low} over seeds", f"best reward at gamma {high} over seeds"], [],
                  "Which reward policy wins where (first seed; the largest reference reward), and how much the best "
                  "moves with the tuner's seed")
    section = Section("gamma_study", f"Near-sighted (gamma {low}) against far-sighted (gamma {high}) planning "
                      "(Figure 9)", _text(len(mazes), len(policies), config.tuner_budget, seeds))
    same = 0
    for i, name in enumerate(names):
        d = panel(labels, gammas, outcomes[i], goals[i])
        row = [name, fmt(goals[i])]
        for key in d["best"]:
            k = labels.index(d["best"][key])
            row += [d["best"][key], fmt(d["reward"][key][k]), fmt(d["cost"][key][k]), fmt(d["success"][key][k])]
            same += d["best"][key] == d["outcome_order_best"][key]
        spreads = [Spread.of([max(reference_reward(o, goals[i]) for o in outs[i][j]) for _, outs in per_seed])
                   for j in range(len(gammas))]
        table.rows.append(row + [str(sp) for sp in spreads])
        ax = fig.add_subplot(4, 2, i + 1, projection="polar")
        failed = {k: [p <= FAILURE_LEVEL for p in ps] for k, ps in d["success"].items()}
        best = max(x for k, xs in d["reward"].items() for x, f in zip(xs, failed[k]) if not f)
        plot_radar(radar_data(labels, percent_of_best(d["reward"], failed)), ax=ax, limits=AXIS_PERCENT, unit=" %",
                   title=f"{name}\nbest (100 %): {fmt(best)}, goal reward {fmt(goals[i])}", legend=False,
                   failed=failed)
        section.data[name] = {"policies": policies, **d, "best_reward_over_seeds": {
            f"gamma {g}": sp.to_dict() for g, sp in zip(gammas, spreads)}}
    handles = {lab: h for a in fig.axes for h, lab in zip(*a.get_legend_handles_labels())}
    fig.legend(handles.values(), handles.keys(), loc="outside upper center", ncol=2, fontsize=12,
               title=f"Reference reward of R0..R{len(policies) - 1} at gamma {low} and {high}, in % of each panel's "
                     f"best (one radial axis for all panels, {fmt(AXIS_PERCENT[0])}-{fmt(AXIS_PERCENT[1])} %)",
               title_fontsize=14)
    section.text += (f" In this run the largest reference reward and the tuner's outcome order pick the same best "
                     f"policy in {same} of {2 * len(names)} (maze, gamma) cells.")
    section.data["seeds"] = seeds
    section.data["per_seed"] = {  # every seed's panels: the agreement rows are judged over all of them
        f"seed {sd}": {name: {"policies": pols, **panel([f"R{k}" for k in range(len(pols))], gammas, outs[i], goals[i])}
                       for i, name in enumerate(names)} for sd, (pols, outs) in zip(seeds, per_seed)}
    section.data["tuned_at"] = {f"seed {sd}": [f"gamma {g}" for g in origin] for sd, origin in zip(seeds, tuned_at)}
    section.text += (" R0..R11 of the figure were first found by the searches at gamma "
                     + ", ".join(f"{g}: {tuned_at[0].count(g)}" for g in gammas) + ".")
    section.figures.append(("fig9_spider_gamma", fig, "Figure 9: spider plots of one set R0..R11 on each maze at low "
                                                      "and high gamma, in % of each panel's best (one panel per "
                                                      "maze, two per row; a triangle: below the axis, clipped, its "
                                                      "value inside the ring; an X on the inner ring: the policy never "
                                                      "arrives in time)"))
    policy_table = Table(["policy", *[k for k in policies[0]], "found by the search at"],
                         [[labels[k], *p.values(), f"gamma {tuned_at[0][k]}"] for k, p in enumerate(policies)],
                         "The reward policies R0..R11")
    section.tables += [table, policy_table]
    return section


def _text(n_mazes: int, n_policies: int, budget: int, seeds: Sequence[int]) -> str:
    return (f"{n_mazes} mazes of 48 x 48 cells, the tuner benchmark's held-out test suite, each in its own true world "
            "(how slippery its oil is, what a speed bump costs, its deadline). One set of reward policies "
            f"R0..R{n_policies - 1} for every panel, drawn equally from both discounts: the ordinal auto-tuner "
            f"searches each maze at each of the two discounts alone (the discount fixed, {budget} evaluations each), "
            f"the {PER_MAZE} best distinct reward policies of each search form a pool (so each discount contributes "
            "alike: each arm is searched at its own discount), every pool policy is then judged on every maze at "
            "both discounts, and R0..R11 are the 12 with the best mean rank over "
            "the mazes and discounts (R0 best). Plotted: the accumulated reward under the maze's reference reward, its "
            "true costs (1 a move, the maze's bump cost on entering a speed bump, 2 more for a wall bump) plus a goal "
            "reward for arriving within the deadline, G = the deadline in moves times the largest cost of one move "
            "(the most any trip can cost before the deadline; 1,430 for a 110-move deadline and bump cost 12). So "
            "every trip that arrives in time earns at least 0 and every trip that misses it at most minus the "
            "deadline: arriving dominates, and a policy that never arrives (drawn as an X on the inner ring) cannot "
            "score above one that always arrives. The expected reward is G x (probability of arriving in time) - "
            "expected true cost within the deadline. One rule throughout: 'best' (the table, the figure's largest "
            "value, the agreement section, the choice of R0..R11) is the largest reference reward, ties to the lower "
            "R. It differs from the tuner's outcome order (success probability first, then cost) only where a policy "
            "arrives more often by some dp but costs more than G x dp extra. The table gives each maze's winners with "
            "their cost and success probability, and the spread of the best reference reward over "
            f"{len(seeds)} tuner seeds ({', '.join(map(str, seeds))}: each seed picks its own R0..R11).")
