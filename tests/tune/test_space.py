import pytest

from mazeplan import Legend, MazeplanError
from mazeplan.tune.space import DesignSpace, Knob, default_space


def test_default_space_covers_the_papers_knobs():
    space = default_space()
    assert space.size == 3 * 3 * 10 * 5 * 8 * 3 == 10800
    assert set(space.names) == {"goal", "wall_bump", "penalty.speed_bump", "penalty.oil", "gamma", "slip.oil"}
    gammas = dict(zip(space.names, space.knobs))["gamma"].levels
    assert min(gammas) == 0.5 and max(gammas) == 0.999


def test_points_round_trip(small_space):
    for i, p in enumerate(small_space.points()):
        assert small_space.point_at(i) == p and small_space.index_of(p) == i
    design = small_space.to_design(small_space.point_at(small_space.size - 1))
    assert design.rewards.penalty == {"speed_bump": -8.0, "oil": -4.0}
    assert design.gamma == 0.99 and dict(design.dynamics.slip) == {"oil": 0.3}
    assert design.rewards.step == -1.0  # not in the space: the default


def test_encode_scales_to_unit_interval(small_space):
    import numpy as np

    t = np.array([small_space.encode(p) for p in small_space.points()])
    assert t.min() == 0.0 and t.max() == 1.0


@pytest.mark.parametrize("make, message", [
    (lambda: DesignSpace([]), "empty"),
    (lambda: Knob("gamma", (0.0, 0.9)), r"\(0, 1\]"),
    (lambda: Knob("gamma", (0.9, 1.5)), r"\(0, 1\]"),
    (lambda: Knob("theta", (0.0,)), "positive"),
    (lambda: Knob("slip.oil", (1.5,)), "probabilities"),
    (lambda: Knob("speed", (1.0,)), "unknown knob"),
    (lambda: Knob("goal", (1.0, 1.0)), "repeat"),
    (lambda: Knob("goal", low=5.0, high=1.0), "below"),
    (lambda: Knob("goal"), "needs levels"),
    (lambda: DesignSpace([Knob("goal", (1.0,)), Knob("goal", (2.0,))]), "twice"),
    (lambda: DesignSpace([Knob("penalty.lava", (1.0,))]).check_legend(Legend.default()), "unknown terrain 'lava'"),
    (lambda: DesignSpace([Knob("goal", low=1.0, high=2.0)]).size, "continuous"),
])
def test_bad_spaces_error_clearly(make, message):
    with pytest.raises(MazeplanError, match=message):
        make()


def test_continuous_space_samples_in_range():
    import numpy as np

    space = DesignSpace([Knob("goal", low=1.0, high=1000.0, log=True), Knob("penalty.oil", low=-20.0, high=-0.1,
                                                                           log=True)])
    rng = np.random.default_rng(0)
    pts = [space.sample(rng) for _ in range(200)]
    assert all(1.0 <= p["goal"] <= 1000.0 and -20.0 <= p["penalty.oil"] <= -0.1 for p in pts)
