"""The ranking model's training sample (:mod:`mazeplan.tune.training`)."""

from __future__ import annotations

from mazeplan import parse_text
from mazeplan.tune.engines import InlineEngine
from mazeplan.tune.scenario import Scenario
from mazeplan.tune.space import DesignSpace, Knob
from mazeplan.tune.training import sample_points, training_data

SPACE = DesignSpace([Knob("gamma", (0.5, 0.9, 0.99)), Knob("penalty.speed_bump", (0.0, -2.0, -8.0))])


def test_a_sample_is_distinct_points_of_the_space_and_its_seed_decides_it():
    every = [tuple(sorted(p.items())) for p in SPACE.points()]
    drawn = [tuple(sorted(p.items())) for p in sample_points(SPACE, 5, seed=3)]
    assert len(set(drawn)) == 5 and set(drawn) <= set(every)
    assert sample_points(SPACE, 5, seed=3) == sample_points(SPACE, 5, seed=3)
    assert {tuple(sorted(p.items())) for p in sample_points(SPACE, 50, seed=0)} == set(every)  # more than there are
    assert len({str(sample_points(SPACE, 9, seed=0, index=i)) for i in range(4)}) > 1  # each maze its own order


def test_training_data_on_an_open_maze_is_the_shortest_path_for_every_point():
    """No terrain, deterministic true world: every point's plan walks the 5 moves of the Manhattan distance."""
    sc = Scenario.default(parse_text("S...\n....\n...G"))
    seen = []
    data = training_data([sc, sc], SPACE, 7, seed=1, engine=InlineEngine(), progress=seen.append)
    assert sum(seen) == 14 and [len(d.points) for d in data] == [7, 7]
    assert [d.points for d in data] == [sample_points(SPACE, 7, 1, i) for i in range(2)]
    for d in data:
        assert d.maze is sc.maze and d.scenario is sc
        walks = [(o.path_steps, o.success_probability, o.expected_true_return) for o in d.outcomes]
        assert walks == [(5, 1.0, -5.0)] * 7
