"""The tuner benchmark's machinery at a tiny size: generators, ground truth, runs, summary; the first rule's
suites read back from their data."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from mazeplan import MazeplanError
from mazeplan.bench.tuner.first_rule import SUITES, chosen, taken, training_data
from mazeplan.bench.tuner.runs import oracle, run_one
from mazeplan.bench.tuner.suites import SITE_BUMP, SITE_SLACK, SITE_SLIP, Site, candidate
from mazeplan.bench.tuner.summary import summarise
from mazeplan.bench.tuner.truth import CHUNK, LookupEvaluator, OutcomeTable, difficulty, evaluate_table, table_path
from mazeplan.distances import bfs_distances, shortest_steps
from mazeplan.generate.tradeoff import braided
from mazeplan.terrain import Legend
from mazeplan.tune.evaluators import PointEvaluator
from mazeplan.tune.outcome import Outcome
from mazeplan.tune.space import DesignSpace, Knob, default_space

SPACE = DesignSpace([Knob("penalty.speed_bump", (0.0, -3.0, -12.0)), Knob("penalty.oil", (0.0, -5.0)),
                     Knob("gamma", (0.8, 0.95, 0.99)), Knob("slip.oil", (0.0, 0.3))])
CODES = {n: Legend.default().code(n) for n in ("wall", "speed_bump", "oil")}


def tiny(kind: str, seed: int) -> tuple:
    return braided(13, 13, corridor_width=1 + seed % 2, seed=seed, bump_bands=0.3, oil_spills=0.2), \
        Site(0.3, 6.0, 1.35)


@pytest.mark.parametrize("width", [1, 2])
def test_braided_is_seeded_solvable_and_its_passages_span_the_corridor(width):
    a = braided(25, 25, corridor_width=width, seed=9, loops=0.4, bump_bands=1.0, oil_spills=0.0)
    assert np.array_equal(a.terrain, braided(25, 25, corridor_width=width, seed=9, loops=0.4, bump_bands=1.0,
                                             oil_spills=0.0).terrain)
    assert not np.array_equal(a.terrain, braided(25, 25, corridor_width=width, seed=10, loops=0.4).terrain)
    assert bfs_distances(a, a.start)[a.goal] > 0
    # every passage is a bump band: no way from start to goal avoids the bumps
    no_bumps = a.passable & (a.terrain != CODES["speed_bump"])
    assert bfs_distances(a, a.start, no_bumps)[a.goal] < 0
    free = braided(25, 25, corridor_width=width, seed=9, loops=0.0, bump_bands=0.0, oil_spills=0.0)
    assert int(free.passable.sum()) < int(a.passable.sum())  # braiding opened walls: loops
    with pytest.raises(MazeplanError, match="bump_bands \\+ oil_spills must be at most 1"):
        braided(13, 13, bump_bands=0.7, oil_spills=0.5)
    with pytest.raises(MazeplanError, match="loops must be a number in \\[0, 1\\]"):
        braided(13, 13, loops=1.5)


def test_candidates_are_seeded_with_a_site_and_a_deadline():
    maze, site = candidate("braided", 2001)
    again, same = candidate("braided", 2001)
    assert np.array_equal(maze.terrain, again.terrain) and site == same
    assert site.slip in SITE_SLIP and site.bump in SITE_BUMP and site.slack in SITE_SLACK
    sc = site.scenario(maze)
    assert sc.horizon == int(np.ceil(site.slack * shortest_steps(maze)))
    assert sc.true_dynamics.slip_model == "uniform" and sc.reference.penalty["speed_bump"] == -site.bump
    for kind, seed in (("braided", 2002), ("rooms", 3000), ("multi_modal", 3001)):
        m, s = candidate(kind, seed)
        again, _ = candidate(kind, seed)
        assert m.shape == (48, 48) and m.name.startswith(kind) and np.array_equal(m.terrain, again.terrain)
        assert bfs_distances(m, m.start)[m.goal] > 0 and s.scenario(m).horizon >= shortest_steps(m)  # solvable


def outcome(sp, cost):
    return Outcome(sp, -cost, cost, {}, 1, sp > 0, 1, 1, 0.0)


def test_difficulty_figures_of_a_known_table():
    outs = [outcome(1.0, 100.0), outcome(1.0, 100.5), outcome(0.9995, 100.8), outcome(1.0, 102.0),
            outcome(0.9, 50.0), outcome(0.0, 10.0), outcome(0.0, 10.0), outcome(1.0, 100.0)]
    cols = {"success_probability": np.array([o.success_probability for o in outs]),
            "expected_true_return": np.array([o.expected_true_return for o in outs]),
            **{k: np.zeros(len(outs)) for k in ("expected_steps", "path_steps", "iterations", "sweeps", "seconds",
                                                "cost")}}
    fig = difficulty(OutcomeTable("m", np.arange(len(outs)), cols, 1.0))
    # within 1 % of the best (cost 100, success 1): 100, 100.5, 100.8 (success within 1e-3), 100 again
    assert fig["share_1pct"] == 4 / 8 and fig["share_0"] == 2 / 8
    assert fig["distinct"] == 6 and fig["best_success"] == 1.0 and fig["failed"] == 2 / 8


def test_difficulty_figures_of_a_small_maze_are_what_its_outcomes_give():
    maze, site = tiny("braided", 5)
    table = evaluate_table(site.scenario(maze), SPACE)
    ev = PointEvaluator(site.scenario(maze), SPACE)
    outs = [ev(p) for p in SPACE.points()]  # evaluated one by one, not from the table
    top = max(o.success_probability for o in outs)  # the best: within 1e-3 of the top success, then cheapest
    best = min((o for o in outs if o.success_probability >= top - 1e-3), key=lambda o: o.expected_true_cost)
    near = [o.success_probability >= best.success_probability - 1e-3
            and o.expected_true_cost <= 1.01 * best.expected_true_cost for o in outs]
    fig = difficulty(table)
    assert fig["share_1pct"] == round(sum(near) / len(outs), 5) and 0 < sum(near) < len(outs)
    assert fig["distinct"] == len({(f"{o.success_probability:.6g}", f"{o.expected_true_cost:.6g}") for o in outs})
    assert fig["best_success"] == pytest.approx(best.success_probability, abs=1e-3)


def test_ground_truth_table_is_what_evaluating_each_point_gives(maze):
    sc = Site(0.3, 6.0, 1.35).scenario(maze)
    table = evaluate_table(sc, SPACE)
    ev = PointEvaluator(sc, SPACE)
    for i in (0, 5, 17, SPACE.size - 1):
        o, t = ev(SPACE.point_at(i)), table.outcome(i)
        assert (o.success_probability, o.expected_true_return) == pytest.approx(
            (t.success_probability, t.expected_true_return), rel=1e-9)
    assert (table.columns["cost"] > 0).all() and CHUNK == 8


def test_the_first_rules_suites_read_back_from_their_data():
    cache = Path(__file__).resolve().parents[3] / "benchmarks" / "tuner"
    decisions = json.loads((cache / "suites.json").read_text())
    for suite, (_, _, wanted) in SUITES.items():
        mazes = chosen(cache, suite)
        names = [r["maze"] for r in decisions[suite] if r.get("taken")]
        assert [m.name for m, _ in mazes] == names and len(names) == wanted
        assert all(Site(**r["site"]) == s for r, (_, s) in zip(taken(cache, suite), mazes))  # the recorded worlds
        which = "screen" if suite == "training" else "full"
        assert all(table_path(cache, suite, m, which).is_file() for m, _ in mazes)
    data = training_data(cache, default_space())
    assert len(data) == 16 and all(len(d.points) == len(d.outcomes) == 10800 // 8 for d in data)


def test_runs_count_evaluations_and_seconds_and_summarise(maze):
    sc = Site(0.3, 6.0, 1.35).scenario(maze)
    table = evaluate_table(sc, SPACE)
    grid = run_one(sc, table, SPACE, "grid", 0, None, SPACE.size, batch=4)
    # grid search evaluates in index order: the first point within eps of the best is the count
    lookup = LookupEvaluator(table, SPACE)
    ora = oracle(table)
    for eps in ("0.01", "0.0"):
        first = next(i for i in range(SPACE.size) if _within(lookup(SPACE.point_at(i)), table, float(eps)))
        assert grid["evals"][eps] == first + 1
        # seconds include every point of the batches evaluated so far
        batches = -(-(first + 1) // 4)
        assert grid["seconds"][eps] >= table.columns["cost"][: 4 * batches].sum() - 1e-9
        assert ora["evals"][eps] == 1 and ora["targets"][eps] >= 1
    runs = {s: [run_one(sc, table, SPACE, s, seed, None, SPACE.size, batch=4) for seed in range(3)]
            for s in ("random", "qmc")}
    per_maze = [{"maze": "m", "runs": {**runs, "grid": [grid]}, "caps": dict.fromkeys(("random", "qmc", "grid"),
                                                                                       SPACE.size), "oracle": ora}]
    summary = summarise(per_maze, {"test": ["m"]})
    row = summary["mazes"]["m"]
    assert row["random"]["0.0"]["median_evals"] == np.median([r["evals"]["0.0"] for r in runs["random"]])
    speed = summary["speedup"]["test"]["grid_vs_random"]["0.0"]["geomean"]
    assert speed == pytest.approx(row["random"]["0.0"]["median_evals"] / row["grid"]["0.0"]["median_evals"], rel=1e-3)


def _within(o, table, eps):
    from mazeplan.tune.outcome import best_outcome, within

    return within(o, best_outcome(table.outcomes()), eps)
