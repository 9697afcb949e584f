"""The drawn suites' rule (RULES.md, second rule): seeded, every maze kept, the worlds and kinds it says."""

from __future__ import annotations

import numpy as np

from mazeplan.bench.tuner.drawn import DRAWN, stratum
from mazeplan.bench.tuner.suites import DEFAULT_SITE, candidate
from mazeplan.distances import bfs_distances
from mazeplan.tune.scenario import Scenario


def test_the_rule_draws_the_same_mazes_and_worlds_every_time():
    rule = DRAWN["ood"]
    first, again = rule.mazes(), rule.mazes()
    assert [m.name for m, _ in first] == [m.name for m, _ in again]
    assert all(np.array_equal(a.terrain, b.terrain) and sa == sb for (a, sa), (b, sb) in zip(first, again))


def test_suites_hold_what_the_rules_say():
    for suite, rule in DRAWN.items():
        mazes = rule.mazes()
        assert len(mazes) == rule.count, suite  # every drawn maze kept
        for i, (maze, _) in enumerate(mazes):
            kind, size, seed = rule.draw(i)
            assert maze.name == f"{kind}-{size}x{size}-s{seed}"
    assert len(DRAWN["test"].mazes()) >= 16 and len(DRAWN["ood"].mazes()) >= 8
    train_kinds = {rule for rule in DRAWN["training"].kinds}
    train_sizes = set(DRAWN["training"].sizes)
    assert not train_kinds & set(DRAWN["ood"].kinds) and not train_sizes & set(DRAWN["ood"].sizes)
    assert len(set(DRAWN["ood"].kinds)) >= 3 and {32, 96} <= set(DRAWN["ood"].sizes)


def test_about_a_third_of_the_mazes_is_judged_in_the_clis_default_world():
    sites = [s for rule in DRAWN.values() for _, s in rule.mazes()]
    share = sum(s.is_default for s in sites) / len(sites)
    assert 0.2 < share < 0.45
    maze, _ = candidate("braided", 20000, 48, "mixed")
    default = DEFAULT_SITE.scenario(maze)
    cli = Scenario.default(maze)
    assert default.to_dict() == cli.to_dict()
    # the maze does not depend on the worlds rule
    assert np.array_equal(maze.terrain, candidate("braided", 20000, 48)[0].terrain)


def test_game_map_windows_are_one_region_with_start_and_goal_in_it():
    for seed in (1, 2, 3):
        maze, _ = candidate("movingai", seed, 32)
        assert maze.shape == (32, 32)
        reach = bfs_distances(maze, maze.start)
        assert reach[maze.goal] > 0
        assert bool((reach[maze.passable] >= 0).all())  # nothing cut off from the start
        assert maze.counts()["speed_bump"] > 0 and maze.counts()["oil"] > 0


def test_stratum_is_the_first_rules_criteria():
    hard = {"share_1pct": 0.01, "distinct": 40, "best_success": 0.9}
    assert stratum(hard) == "hard"
    assert stratum({**hard, "share_1pct": 0.05}) == "easy"
    assert stratum({**hard, "distinct": 10}) == "easy"
