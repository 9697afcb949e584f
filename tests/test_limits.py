"""Limits: memory refused before allocating, with the estimate and the limit; bad counts, rewards and
discounts refused with a clear message."""

from __future__ import annotations

import math
import tracemalloc

import numpy as np
import pytest

from mazeplan import (
    Dynamics,
    GridMDP,
    Maze,
    MazeplanError,
    PolicyIteration,
    RewardPolicy,
    TabularMDP,
    Terrain,
    ValueIteration,
    load_maze,
    parse_text,
)
from mazeplan.cli import main
from mazeplan.limits import (
    MEMORY_LIMIT_ENV,
    ResourceLimitError,
    check_count,
    check_memory,
    estimate_bytes,
    estimate_for,
    memory_budget,
    parse_bytes,
)
from mazeplan.planning import plan
from mazeplan.rollout import policy_outcome


def _open_maze(n: int, walls: float = 0.0) -> Maze:
    rng = np.random.default_rng(0)
    terrain = np.where(rng.random((n, n)) < walls, 1, 0).astype(np.int8)
    terrain[0, :] = 0
    terrain[:, -1] = 0
    return Maze(terrain, (0, 0), (n - 1, n - 1), name=f"open{n}")


@pytest.mark.parametrize(("connectivity", "slip", "model", "walls"), [
    (4, 0.0, "sideways", 0.0), (4, 0.1, "sideways", 0.0), (4, 0.1, "uniform", 0.3),
    (8, 0.0, "sideways", 0.3), (8, 0.1, "sideways", 0.0), (8, 0.1, "uniform", 0.0),
])
def test_the_estimate_bounds_the_measured_peak_of_plan(connectivity: int, slip: float, model: str,
                                                        walls: float) -> None:
    maze = _open_maze(90, walls)
    dyn = Dynamics(connectivity=connectivity, slip={"free": slip}, slip_model=model)
    plan(_open_maze(4), dynamics=dyn)  # compile the kernels outside the measurement
    tracemalloc.start()
    try:
        plan(maze, dynamics=dyn)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    estimate = estimate_for(maze, dyn)
    # Never below the peak (a refusal must come before running out); loose above, since the solver core is
    # shrinking its memory use (re-measure the constants in mazeplan.limits when it settles).
    assert peak <= estimate <= 8 * peak, (peak, estimate)


def test_estimate_bytes_scales_with_the_grid() -> None:
    small, large = estimate_bytes((100, 100)), estimate_bytes((200, 200))
    assert large == pytest.approx(4 * small, rel=0.01)
    assert estimate_bytes((100, 100), 8, slippery=1.0, slip_model="uniform") > estimate_bytes((100, 100), 8, 0.0)
    assert estimate_bytes((100, 100), passable=0.5) < small
    with pytest.raises(MazeplanError, match="cannot estimate memory"):
        estimate_bytes((10, 10), connectivity=6)


def test_a_too_large_maze_is_refused_before_allocating(monkeypatch: pytest.MonkeyPatch) -> None:
    maze = _open_maze(2000)  # would need a few GiB
    monkeypatch.setenv(MEMORY_LIMIT_ENV, "64M")
    tracemalloc.start()
    try:
        with pytest.raises(ResourceLimitError) as err:
            plan(maze, dynamics=Dynamics(connectivity=8))
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    message = str(err.value)
    assert message.startswith("maze 'open2000' (2000 x 2000, 4000000 states, 8-connected, slip on 0 cells) "
                              "needs about ")
    assert " GiB to plan; the memory budget is 64.0 MiB (MAZEPLAN_MEMORY_LIMIT); set MAZEPLAN_MEMORY_LIMIT" in message
    assert peak < 40 * 2**20  # a few grid-sized temporaries, nothing of the model's size


def test_the_gym_environment_and_the_cli_refuse_too(monkeypatch: pytest.MonkeyPatch, tmp_path,  # type: ignore[no-untyped-def]
                                                    capsys: pytest.CaptureFixture[str]) -> None:
    from mazeplan.gym import MazeEnv

    monkeypatch.setenv(MEMORY_LIMIT_ENV, "1K")
    with pytest.raises(ResourceLimitError, match=r"maze 'exercise' .* needs about .* the memory budget is 1\.0 KiB"):
        MazeEnv("exercise")
    path = tmp_path / "m.txt"
    path.write_text("S..\n..G\n")
    assert main(["solve", str(path)]) == 2
    assert "needs about" in capsys.readouterr().err


def test_a_map_file_too_large_to_read_is_refused_unread(monkeypatch: pytest.MonkeyPatch, tmp_path) -> None:  # type: ignore[no-untyped-def]
    path = tmp_path / "big.txt"
    path.write_text("S" + "." * 5000 + "G\n")
    monkeypatch.setenv(MEMORY_LIMIT_ENV, "4K")
    with pytest.raises(ResourceLimitError, match=r"big\.txt: a 4\.9 KiB map needs about 39\.1 KiB to read; "
                                                 r"the memory budget is 4\.0 KiB"):
        load_maze(path)
    monkeypatch.delenv(MEMORY_LIMIT_ENV)
    assert load_maze(path).shape == (1, 5002)


@pytest.mark.parametrize(("text", "expected"), [("1000", 1000), ("2k", 2048), ("1.5M", 1572864), ("3G", 3 * 2**30),
                                                ("1GiB", 2**30), (" 7 MB ", 7 * 2**20), ("1e6", 10**6)])
def test_parse_bytes(text: str, expected: int) -> None:
    assert parse_bytes(text) == expected


@pytest.mark.parametrize(("text", "message"), [
    ("lots", "expected a number of bytes"), ("-5M", "expected a number of bytes"), ("12X", "expected a number"),
    ("0", "the memory budget must be positive"), ("0.2", "the memory budget must be positive"),
    ("nan", "expected a number"),
])
def test_a_bad_memory_limit_is_refused(monkeypatch: pytest.MonkeyPatch, text: str, message: str) -> None:
    monkeypatch.setenv(MEMORY_LIMIT_ENV, text)
    with pytest.raises(MazeplanError, match=f"MAZEPLAN_MEMORY_LIMIT='{text}': {message}"):
        memory_budget()
    with pytest.raises(MazeplanError, match="MAZEPLAN_MEMORY_LIMIT"):
        plan(parse_text("S.G"))


def test_the_default_budget_is_half_the_available_memory(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv(MEMORY_LIMIT_ENV, raising=False)
    budget, origin = memory_budget()
    assert budget > 0 and origin in ("half the available memory", "the fallback (available memory unknown)")
    assert check_memory(parse_text("S.G"), Dynamics()) < budget


@pytest.mark.parametrize("bad", [0, -1, -10**9, 1.5, math.nan, math.inf, True, "10", None])
def test_counts_must_be_positive_whole_numbers(bad: object) -> None:
    with pytest.raises(ResourceLimitError, match=f"budget must be a positive whole number, got {bad!r}"):
        check_count("budget", bad)


def test_counts_that_are_fine() -> None:
    assert check_count("horizon", 5) == 5 and check_count("horizon", np.int32(3)) == 3 and check_count("n", 4.0) == 4


@pytest.mark.parametrize("horizon", [0, -3, 2.5])
def test_a_horizon_of_zero_or_less_is_refused(horizon: object) -> None:
    mdp = GridMDP(parse_text("S..G"), gamma=0.9)
    policy = PolicyIteration().solve(mdp).policy
    with pytest.raises(MazeplanError, match="horizon must be a positive whole number"):
        policy_outcome(mdp, policy, horizon=horizon)  # type: ignore[arg-type]


@pytest.mark.parametrize("field", ["step", "goal", "wall_bump"])
@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
def test_non_finite_rewards_are_refused(field: str, value: float) -> None:
    with pytest.raises(MazeplanError, match=f"reward {field} must be a finite number, got {value}"):
        RewardPolicy(**{field: value})


@pytest.mark.parametrize("value", [math.nan, math.inf])
def test_non_finite_penalties_are_refused(value: float) -> None:
    with pytest.raises(MazeplanError, match=f"penalty for 'oil' must be a finite number, got {value}"):
        RewardPolicy(penalty={"oil": value})
    with pytest.raises(MazeplanError, match=f"terrain 'mud': penalty must be finite, got {value}"):
        Terrain("mud", "m", penalty=value)
    with pytest.raises(MazeplanError, match="slip must be in"):
        Terrain("mud", "m", slip=value)
    with pytest.raises(MazeplanError, match="rewards must be finite numbers"):
        TabularMDP(np.ones((1, 1, 1)), np.array([[value]]), 0.9)


def test_non_finite_rewards_in_a_file_are_refused_with_the_line() -> None:
    with pytest.raises(MazeplanError, match=r"m\.txt, line 2: terrain 'mud': penalty must be finite, got nan"):
        parse_text("%terrain ice i\n%terrain mud m penalty=nan\nS.mG\n", source="m.txt")
    with pytest.raises(MazeplanError, match="m.json: bad 'terrain' entry: .*penalty must be finite"):
        from mazeplan.formats.json import parse_json

        parse_json('{"rows": ["S.mG"], "terrain": [{"name": "mud", "symbol": "m", "penalty": NaN}]}', "m.json")


@pytest.mark.parametrize("gamma", [0.0, -0.1, 1.0000001, 2.0, math.nan, math.inf, "high"])
def test_gamma_outside_the_unit_interval_is_refused(gamma: object) -> None:
    with pytest.raises(MazeplanError, match=r"gamma must be (in \(0, 1\]|a number in \(0, 1\])"):
        GridMDP(parse_text("S.G"), gamma=gamma)  # type: ignore[arg-type]
    with pytest.raises(MazeplanError, match=r"gamma must be"):
        plan(parse_text("S.G"), gamma=gamma)  # type: ignore[arg-type]
    with pytest.raises(MazeplanError, match=r"gamma must be"):
        TabularMDP(np.ones((1, 1, 1)), np.zeros((1, 1)), gamma)  # type: ignore[arg-type]


def test_gamma_of_one_is_accepted() -> None:
    assert GridMDP(parse_text("S.G"), gamma=1.0).gamma == 1.0


def test_the_cli_refuses_gamma_zero(tmp_path, capsys: pytest.CaptureFixture[str]) -> None:  # type: ignore[no-untyped-def]
    path = tmp_path / "m.txt"
    path.write_text("S..\n..G\n")
    assert main(["solve", str(path), "--gamma", "0"]) == 2
    assert r"--gamma must be in (0, 1], got 0.0" in capsys.readouterr().err


@pytest.mark.parametrize(("make", "message"), [
    (lambda: PolicyIteration(theta=0), "theta must be a positive number, got 0"),
    (lambda: PolicyIteration(theta=math.nan), "theta must be a positive number, got nan"),
    (lambda: PolicyIteration(max_iter=0), "max_iter must be a positive number, got 0"),
    (lambda: ValueIteration(theta=-1.0), "theta must be a positive number, got -1.0"),
    (lambda: Dynamics(slip={"oil": math.nan}), r"slip for 'oil' must be a finite number, got nan"),
    (lambda: Dynamics(slip={"oil": 1.5}), r"slip for 'oil' must be a probability in \[0, 1\], got 1.5"),
])
def test_solver_and_dynamics_parameters_are_checked(make, message: str) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(MazeplanError, match=message):
        make()


@pytest.mark.parametrize(("kind", "options"), [
    ("multi_lane", {}),
    ("multi_modal", {"wall_fraction": 0.6}),  # walls cut the goal off: the repair, the generator's worst case
    ("perfect", {}),
    ("rooms", {"room_size": 3}),
])
def test_the_generator_estimate_bounds_its_measured_peak(kind: str, options: dict[str, float]) -> None:
    from mazeplan.generate import BYTES_PER_CELL, multi_lane, multi_modal, perfect, rooms

    make = {"multi_lane": multi_lane, "multi_modal": multi_modal, "perfect": perfect, "rooms": rooms}[kind]
    make(rows=20, cols=21, **options)  # imports and first-call allocations outside the measurement
    rows, cols = 240, 250
    tracemalloc.start()
    try:
        make(rows=rows, cols=cols, **options)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    estimate = BYTES_PER_CELL[kind] * rows * cols
    assert peak <= estimate <= 3 * peak, (kind, peak / (rows * cols))


def test_generate_refuses_a_maze_too_large_before_allocating(monkeypatch: pytest.MonkeyPatch, tmp_path,  # type: ignore[no-untyped-def]
                                                            capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "big.txt"
    monkeypatch.setenv(MEMORY_LIMIT_ENV, "64M")
    tracemalloc.start()
    try:
        code = main(["generate", "perfect", "--rows", "100000", "--cols", "100000", "-o", str(out)])
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and "100000 x 100000 maze needs about 428.4 GiB to generate" in err
    assert "the memory budget is 64.0 MiB" in err and peak < 2**20 and not out.exists()
