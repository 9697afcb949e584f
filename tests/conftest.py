"""Shared test fixtures and paths."""

from __future__ import annotations

from pathlib import Path

import matplotlib
import pytest
from hypothesis import settings

matplotlib.use("Agg")

# No per-example deadline: an example's first call of a compiled kernel compiles it (or loads it from numba's
# cache), which takes a fresh clone over a second; tests check answers, the benchmarks check time.
settings.register_profile("mazeplan", deadline=None)
settings.load_profile("mazeplan")

#: Outside reference data vendored with the tests (Moving AI maps and scenarios; see its README.md).
MOVINGAI = Path(__file__).resolve().parent / "data" / "movingai"


#: A small maze with walls, speed bumps and oil, for tuner and benchmark tests.
MAZE_TEXT = "S...#....\n.##.#.b#.\n.o..b..o.\n.#b##.#..\n...o...bG"


@pytest.fixture
def maze():
    """The small maze of :data:`MAZE_TEXT`."""
    from mazeplan import parse_text

    return parse_text(MAZE_TEXT)


@pytest.fixture(scope="session")
def movingai_dir() -> Path:
    """The vendored Moving AI data folder."""
    if not MOVINGAI.is_dir():
        pytest.fail(f"reference data not found at {MOVINGAI}")
    return MOVINGAI
