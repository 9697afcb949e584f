import pytest

from mazeplan import parse_text
from mazeplan.tune.space import DesignSpace, Knob

MAZE_TEXT = "S...#....\n.##.#.b#.\n.o..b..o.\n.#b##.#..\n...o...bG"


@pytest.fixture
def maze():
    return parse_text(MAZE_TEXT)


@pytest.fixture
def small_space():
    return DesignSpace([Knob("penalty.speed_bump", (0.0, -2.0, -8.0)), Knob("penalty.oil", (0.0, -4.0)),
                        Knob("gamma", (0.5, 0.9, 0.99)), Knob("slip.oil", (0.0, 0.3))])


@pytest.fixture(scope="session")
def ray_local():
    ray = pytest.importorskip("ray")
    ray.init(num_cpus=1, include_dashboard=False, log_to_driver=False, configure_logging=False)
    yield ray
    ray.shutdown()
