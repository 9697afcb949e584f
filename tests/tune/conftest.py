import pytest
from tests.conftest import MAZE_TEXT

from mazeplan import parse_text
from mazeplan.tune.space import DesignSpace, Knob

OTHER = "S..b....\n.#.#.##.\n.o..b...\n.#o#.#b.\n...b..oG"
SMALL_KNOBS = (Knob("penalty.speed_bump", (0.0, -2.0, -8.0)), Knob("penalty.oil", (0.0, -4.0)),
               Knob("gamma", (0.5, 0.9, 0.99)), Knob("slip.oil", (0.0, 0.3)))


@pytest.fixture
def small_space():
    return DesignSpace(list(SMALL_KNOBS))


@pytest.fixture(scope="session")
def relative_model():
    """A relative ranking model trained on every point of the small space on two tiny mazes."""
    from mazeplan.tune.evaluators import PointEvaluator
    from mazeplan.tune.ordinal.model import TrainingMaze, train_model
    from mazeplan.tune.scenario import Scenario

    space = DesignSpace(list(SMALL_KNOBS))
    data = []
    for text in (MAZE_TEXT, OTHER):
        m = parse_text(text)
        sc = Scenario.default(m)
        points = list(space.points())
        data.append(TrainingMaze(m, points, [PointEvaluator(sc, space)(p) for p in points], sc))
    return train_model(data, space, cs=(1.0,))


@pytest.fixture(scope="session")
def ray_local():
    ray = pytest.importorskip("ray")
    ray.init(num_cpus=1, include_dashboard=False, log_to_driver=False, configure_logging=False)
    yield ray
    ray.shutdown()
