"""Tests for the seeded maze generators (mazeplan.generate)."""

from __future__ import annotations

import re
from collections import deque

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from mazeplan import Dynamics, GridMDP, Legend, Maze, MazeplanError, PolicyIteration, RewardPolicy
from mazeplan.generate import GENERATORS, multi_lane, multi_modal, perfect, rooms

LEGEND = Legend.default()
FREE, WALL, BUMP, OIL = (LEGEND.code(n) for n in ("free", "wall", "speed_bump", "oil"))
SEEDS = st.integers(0, 2**32 - 1)
FRACTION = st.floats(0.0, 0.3)


def reachable(maze: Maze) -> np.ndarray:
    """Cells reachable from the start with 4-connected moves (a plain BFS, independent of the module)."""
    passable = maze.passable
    seen = np.zeros_like(passable)
    seen[maze.start] = True
    queue = deque([maze.start])
    h, w = passable.shape
    while queue:
        r, c = queue.popleft()
        for rr, cc in ((r - 1, c), (r + 1, c), (r, c - 1), (r, c + 1)):
            if 0 <= rr < h and 0 <= cc < w and passable[rr, cc] and not seen[rr, cc]:
                seen[rr, cc] = True
                queue.append((rr, cc))
    return seen


def lane_rows(maze: Maze, lane_width: int) -> list[range]:
    """The rows of each lane, top first, read off the first column between the two corridors."""
    column = maze.terrain[:, 1 + lane_width] != WALL
    runs, r = [], 0
    while r < len(column):
        if column[r]:
            end = r
            while end < len(column) and column[end]:
                end += 1
            runs.append(range(r, end))
            r = end
        r += 1
    return runs


@st.composite
def multi_lane_args(draw: st.DrawFn) -> dict:
    lanes, width = draw(st.integers(2, 4)), draw(st.integers(1, 2))
    return {"rows": 2 + lanes * width + lanes - 1 + draw(st.integers(0, 6)),
            "cols": 2 * width + 3 + draw(st.integers(0, 20)), "lanes": lanes, "lane_width": width, "seed": draw(SEEDS)}


@st.composite
def multi_modal_args(draw: st.DrawFn) -> dict:
    return {"rows": draw(st.integers(4, 40)), "cols": draw(st.integers(4, 40)), "seed": draw(SEEDS),
            "wall_fraction": draw(st.floats(0.0, 0.6)), "bump_fraction": draw(FRACTION),
            "oil_fraction": draw(st.floats(0.0, 0.09))}


@st.composite
def lattice_args(draw: st.DrawFn, size_name: str, max_size: int) -> dict:
    size = draw(st.integers(1, max_size))
    rows, cols = size + 2 + draw(st.integers(0, 30)), size + 2 + draw(st.integers(0, 30))
    assume(((rows - 1) // (size + 1)) * ((cols - 1) // (size + 1)) * size * size >= 2)
    return {"rows": rows, "cols": cols, size_name: size, "seed": draw(SEEDS),
            "bump_fraction": draw(FRACTION), "oil_fraction": draw(FRACTION)}


ARGS = {"multi-lane": multi_lane_args(), "multi-modal": multi_modal_args(),
        "perfect": lattice_args("corridor_width", 3), "rooms": lattice_args("room_size", 6)}


@pytest.mark.parametrize("kind", sorted(ARGS))
@settings(max_examples=25, deadline=None)
@given(data=st.data())
def test_every_maze_is_solvable_walled_and_reproducible(kind: str, data: st.DataObject) -> None:
    kwargs = data.draw(ARGS[kind])
    maze = GENERATORS[kind](**kwargs)
    assert maze.shape == (kwargs["rows"], kwargs["cols"])
    assert maze.legend == LEGEND
    assert maze.name == f"{kind.replace('-', '_')}-{kwargs['rows']}x{kwargs['cols']}-s{kwargs['seed']}"
    assert maze.start != maze.goal
    assert maze.passable[maze.start] and maze.passable[maze.goal]
    assert maze.terrain_name(maze.start) == maze.terrain_name(maze.goal) == "free"
    t = maze.terrain
    assert (t[0] == WALL).all() and (t[-1] == WALL).all() and (t[:, 0] == WALL).all() and (t[:, -1] == WALL).all()
    assert reachable(maze)[maze.goal]
    again = GENERATORS[kind](**kwargs)
    assert again == maze and again.name == maze.name


@pytest.mark.parametrize("kind", sorted(GENERATORS))
def test_different_seeds_usually_differ(kind: str) -> None:
    extra = {"perfect": {"bump_fraction": 0.05}, "rooms": {"oil_fraction": 0.05}}.get(kind, {})
    layouts = {GENERATORS[kind](seed=seed, **extra).terrain.tobytes() for seed in range(6)}
    assert len(layouts) >= 5


def test_generators_table_defaults() -> None:
    assert sorted(GENERATORS) == ["multi-lane", "multi-modal", "perfect", "rooms"]
    for kind, make in GENERATORS.items():
        maze = make()
        assert isinstance(maze, Maze) and maze.name.startswith(kind.replace("-", "_") + "-")
        assert reachable(maze)[maze.goal]


# --- multi_lane ---------------------------------------------------------------------------------------------------

@settings(max_examples=40, deadline=None)
@given(data=st.data())
def test_multi_lane_structure(data: st.DataObject) -> None:
    kwargs = data.draw(multi_lane_args())
    rows, cols, lanes, width = kwargs["rows"], kwargs["cols"], kwargs["lanes"], kwargs["lane_width"]
    length = cols - 2 - 2 * width
    bumps = data.draw(st.none() | st.lists(st.integers(0, length), min_size=lanes, max_size=lanes))
    maze = multi_lane(**kwargs, bumps=bumps)
    t = maze.terrain
    assert set(np.unique(t)) <= {FREE, WALL, BUMP}
    runs = lane_rows(maze, width)
    assert len(runs) == lanes and runs[0].start == 1 and all(len(run) == width for run in runs)
    assert maze.start == (1, 1) and maze.goal == (1, cols - 2)
    bottom = runs[-1].stop
    corridors = np.r_[1:1 + width, cols - 1 - width:cols - 1]
    assert (t[1:bottom][:, corridors] == FREE).all()  # connecting corridors: free, never bumps
    counts = []
    for run in runs:
        lane = t[run.start:run.stop, 1 + width:cols - 1 - width]
        assert (lane != WALL).all()
        assert ((lane == BUMP).all(axis=0) | (lane != BUMP).all(axis=0)).all()  # a bump blocks the whole lane
        counts.append(int((lane[0] == BUMP).sum()))
    between = np.ones(rows, dtype=bool)
    between[[r for run in runs for r in run]] = False
    assert (t[between][:, 1 + width:cols - 1 - width] == WALL).all()  # lanes meet only in the corridors
    if bumps is not None:
        assert counts == bumps
    else:
        assert counts == sorted(counts, reverse=True) and counts[-1] == 0
        assert counts[0] > counts[-1] or counts[0] == length == 0


def greedy_lanes(maze: Maze, rewards: RewardPolicy) -> set[int]:
    """Which lanes the greedy path of the optimal policy runs through."""
    mdp = GridMDP(maze, rewards, Dynamics.deterministic(), gamma=0.99)
    solution = PolicyIteration(evaluation="exact").solve(mdp)
    runs = lane_rows(maze, 1)
    state, used = mdp.start_state, set()
    for _ in range(mdp.n_states):
        if state == mdp.goal_state:
            break
        state = int(mdp.moves.target[state, solution.policy[state]])
        r, c = mdp.cell_of(state)
        if 2 <= c <= maze.shape[1] - 3:
            used |= {i for i, run in enumerate(runs) if r in run}
    assert state == mdp.goal_state
    return used


@pytest.mark.parametrize("seed", range(4))
def test_multi_lane_low_penalty_takes_the_close_lane_high_penalty_a_far_one(seed: int) -> None:
    maze = multi_lane(seed=seed)
    assert greedy_lanes(maze, RewardPolicy.low_penalty()) == {0}
    far = greedy_lanes(maze, RewardPolicy.high_penalty())
    assert len(far) == 1 and far != {0}


# --- terrain fractions --------------------------------------------------------------------------------------------

@settings(max_examples=25, deadline=None)
@given(kwargs=multi_modal_args())
def test_multi_modal_fractions_are_upper_bounds(kwargs: dict) -> None:
    maze = multi_modal(**kwargs)
    inner = (kwargs["rows"] - 2) * (kwargs["cols"] - 2)
    counts = maze.counts()
    border = 2 * (kwargs["rows"] + kwargs["cols"]) - 4
    assert counts["wall"] - border <= round(kwargs["wall_fraction"] * inner)
    assert counts["speed_bump"] <= round(kwargs["bump_fraction"] * inner)
    assert counts["oil"] <= round(kwargs["oil_fraction"] * inner)


@pytest.mark.parametrize("seed", range(3))
@pytest.mark.parametrize(("walls", "bumps", "oil"), [(0.2, 0.06, 0.06), (0.35, 0.1, 0.02), (0.0, 0.0, 0.3)])
def test_multi_modal_fractions_roughly_as_requested(seed: int, walls: float, bumps: float, oil: float) -> None:
    maze = multi_modal(rows=40, cols=40, seed=seed, wall_fraction=walls, bump_fraction=bumps, oil_fraction=oil)
    inner = 38 * 38
    counts = maze.counts()
    assert counts["speed_bump"] == round(bumps * inner)
    assert counts["oil"] == round(oil * inner)
    assert round(walls * inner) - 0.05 * inner <= counts["wall"] - 4 * 39 <= round(walls * inner)
    assert not (maze.terrain[1:-1, 1:-1] == WALL).all(axis=1).any()  # segments, not solid rows


@pytest.mark.parametrize("kind", ["perfect", "rooms"])
@settings(max_examples=20, deadline=None)
@given(data=st.data())
def test_lattice_terrain_fractions_of_free_cells(kind: str, data: st.DataObject) -> None:
    kwargs = data.draw(ARGS[kind])
    maze = GENERATORS[kind](**kwargs)
    n = int(maze.passable.sum())
    want_bumps, want_oil = round(kwargs["bump_fraction"] * n), round(kwargs["oil_fraction"] * n)
    counts = maze.counts()
    assert counts["speed_bump"] <= want_bumps and counts["oil"] <= want_oil
    if want_bumps + want_oil <= n - 2:
        assert (counts["speed_bump"], counts["oil"]) == (want_bumps, want_oil)


# --- perfect and rooms --------------------------------------------------------------------------------------------

def adjacent_pairs(passable: np.ndarray) -> int:
    return int((passable[:, 1:] & passable[:, :-1]).sum() + (passable[1:] & passable[:-1]).sum())


@settings(max_examples=30, deadline=None)
@given(rows=st.integers(3, 60), cols=st.integers(5, 60), seed=SEEDS)
def test_perfect_width_one_is_a_spanning_tree(rows: int, cols: int, seed: int) -> None:
    maze = perfect(rows=rows, cols=cols, seed=seed)
    passable = maze.passable
    assert reachable(maze).sum() == passable.sum()  # connected ...
    assert adjacent_pairs(passable) == passable.sum() - 1  # ... and no cycles: exactly one path
    assert maze.start == (1, 1) and maze.goal == ((rows - 1) // 2 * 2 - 1, (cols - 1) // 2 * 2 - 1)
    assert not passable[(rows - 1) // 2 * 2 + 1:].any() and not passable[:, (cols - 1) // 2 * 2 + 1:].any()


@pytest.mark.parametrize("width", [1, 2, 3, 5])
def test_perfect_corridor_width_blocks_are_open(width: int) -> None:
    maze = perfect(rows=50, cols=47, corridor_width=width, seed=7)
    pitch = width + 1
    inside = (np.arange(50) % pitch > 0)[:, None] & (np.arange(47) % pitch > 0)[None, :]
    inside[(50 - 1) // pitch * pitch:] = False
    inside[:, (47 - 1) // pitch * pitch:] = False
    assert maze.passable[inside].all()
    assert not maze.passable[::pitch, ::pitch].any()  # lattice corners are wall
    assert reachable(maze).sum() == maze.passable.sum()


def test_perfect_512_is_quick_and_solvable() -> None:
    maze = perfect(rows=512, cols=512, seed=1, bump_fraction=0.02, oil_fraction=0.02)
    assert maze.shape == (512, 512) and maze.goal == (509, 509)
    assert reachable(maze).sum() == maze.passable.sum()


@pytest.mark.parametrize(("extra", "expect"), [(0.0, "tree"), (1.0, "all"), (0.3, "between")])
@pytest.mark.parametrize("seed", range(3))
def test_rooms_doors(extra: float, expect: str, seed: int) -> None:
    size, n_r, n_c = 5, 4, 6
    maze = rooms(rows=n_r * 6 + 1, cols=n_c * 6 + 1, room_size=size, seed=seed, extra_doors=extra)
    passable = maze.passable
    pitch = size + 1
    for i in range(n_r):
        for j in range(n_c):
            assert passable[1 + i * pitch:(i + 1) * pitch, 1 + j * pitch:(j + 1) * pitch].all()
    on_walls = (np.arange(passable.shape[0]) % pitch == 0)[:, None] | (np.arange(passable.shape[1]) % pitch == 0)
    doors = int(passable[on_walls].sum())
    tree, every = n_r * n_c - 1, n_r * (n_c - 1) + n_c * (n_r - 1)
    assert {"tree": doors == tree, "all": doors == every, "between": tree <= doors <= every}[expect]
    assert maze.goal == (n_r * pitch - 1, n_c * pitch - 1)
    assert reachable(maze).sum() == passable.sum()


# --- bad arguments ------------------------------------------------------------------------------------------------

@pytest.mark.parametrize(("make", "kwargs", "named"), [
    (multi_lane, {"rows": 6}, "rows"),
    (multi_lane, {"cols": 4}, "cols"),
    (multi_lane, {"lane_width": 3, "rows": 20, "cols": 8}, "cols"),
    (multi_lane, {"lanes": 1}, "lanes"),
    (multi_lane, {"lane_width": 0}, "lane_width"),
    (multi_lane, {"bumps": [3, 1]}, "bumps"),
    (multi_lane, {"bumps": [30, 0, 0]}, "bumps"),
    (multi_lane, {"bumps": [2, -1, 0]}, "bumps"),
    (multi_lane, {"seed": -1}, "seed"),
    (multi_lane, {"seed": 1.5}, "seed"),
    (multi_modal, {"rows": 3}, "rows"),
    (multi_modal, {"cols": "20"}, "cols"),
    (multi_modal, {"wall_fraction": 1.0}, "wall_fraction"),
    (multi_modal, {"bump_fraction": -0.1}, "bump_fraction"),
    (multi_modal, {"oil_fraction": float("nan")}, "oil_fraction"),
    (multi_modal, {"wall_fraction": 0.5, "bump_fraction": 0.3, "oil_fraction": 0.3},
     "wall_fraction + bump_fraction + oil_fraction"),
    (perfect, {"corridor_width": 0}, "corridor_width"),
    (perfect, {"rows": 3, "cols": 3}, "corridor_width"),
    (perfect, {"rows": 20, "cols": 5, "corridor_width": 4}, "cols"),
    (perfect, {"rows": 2}, "rows"),
    (perfect, {"bump_fraction": 0.6, "oil_fraction": 0.5}, "bump_fraction + oil_fraction"),
    (rooms, {"room_size": 0}, "room_size"),
    (rooms, {"rows": 8}, "rows"),
    (rooms, {"extra_doors": 1.5}, "extra_doors"),
    (rooms, {"oil_fraction": 1.0}, "oil_fraction"),
])
def test_bad_arguments_name_the_argument(make, kwargs: dict, named: str) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(MazeplanError, match=re.escape(named)):
        make(**kwargs)
