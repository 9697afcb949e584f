"""The ``mazeplan`` command: generate, show, solve, and one clear line for every error."""

from __future__ import annotations

import json

import pytest

from mazeplan.cli import main

LANES = "#######\n#S.b.G#\n#.###.#\n#.....#\n#######\n"


@pytest.fixture
def lanes(tmp_path):
    path = tmp_path / "lanes.txt"
    path.write_text(LANES)
    return path


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_solve_json_has_the_contract_fields(capsys, lanes):
    code, out, _ = run(capsys, "solve", lanes, "--json", "--gamma", "1", "--preset", "high_penalty",
                       "--deterministic")
    assert code == 0
    report = json.loads(out)
    for key in ("algorithm", "gamma", "converged", "iterations", "sweeps", "seconds", "start", "goal",
                "value_at_start", "reached_goal", "path", "path_steps", "path_length", "terrain_hits",
                "accumulated_reward"):
        assert key in report
    assert report["start"] == [1, 1] and report["goal"] == [1, 5]
    assert report["path"][0] == [1, 1] and report["path"][-1] == [1, 5]
    assert report["path_steps"] == 8 and report["terrain_hits"] == {}
    assert report["accumulated_reward"] == pytest.approx(200 - 8)


@pytest.mark.parametrize("algorithm", ["pi", "vi", "mpi"])
def test_algorithms_agree(capsys, lanes, algorithm):
    code, out, _ = run(capsys, "solve", lanes, "--json", "--algorithm", algorithm, "--penalty", "speed_bump=-1",
                       "--gamma", "0.99", "--theta", "1e-10")
    assert code == 0 and json.loads(out)["path_steps"] == 4


def test_solve_movingai_with_scenario(capsys, movingai_dir):
    code, out, _ = run(capsys, "solve", movingai_dir / "maps/dao/arena.map", "--scen",
                       movingai_dir / "scenarios/dao/arena.map.scen", "--scen-index", "150", "--connectivity", "8",
                       "--gamma", "1", "--reward-goal", "0", "--evaluation", "exact", "--json")
    line = (movingai_dir / "scenarios/dao/arena.map.scen").read_text().splitlines()[151]
    printed = line.split("\t")[-1]
    optimal, unit = float(printed), 10.0 ** -len(printed.partition(".")[2])  # one unit in the last digit
    report = json.loads(out)
    assert code == 0 and abs(-report["value_at_start"] - optimal) <= unit
    assert abs(report["path_length"] - optimal) <= unit


def test_generate_is_seeded_and_show_draws_the_path(capsys, tmp_path):
    a, b = tmp_path / "a.txt", tmp_path / "b.txt"
    assert run(capsys, "generate", "multi-modal", "--rows", "12", "--cols", "14", "--seed", "3", "-o", a)[0] == 0
    assert run(capsys, "generate", "multi-modal", "--rows", "12", "--cols", "14", "--seed", "3", "-o", b)[0] == 0
    assert a.read_text() == b.read_text()
    code, out, _ = run(capsys, "show", a, "--path")
    assert code == 0 and "*" in out and len(out.splitlines()) == 12


def test_plot_writes_png_and_svg(capsys, lanes, tmp_path):
    for name in ("heat.png", "heat.svg"):
        code, out, _ = run(capsys, "solve", lanes, "--plot", tmp_path / name)
        assert code == 0 and (tmp_path / name).stat().st_size > 1000


@pytest.mark.parametrize(("argv", "message"), [
    (["solve", "missing.txt"], "missing.txt: no such file"),
    (["solve", "{bad}"], "bad.txt, line 2: row has 3 cells, expected 4"),
    (["solve", "{nogoal}"], "no goal G"),
    (["solve", "{blocked}"], "the goal (0, 3) cannot be reached from the start (0, 0)"),
    (["solve", "{lanes}", "--gamma", "1.5"], "--gamma must be in (0, 1], got 1.5"),
    (["solve", "{lanes}", "--gamma", "0"], "--gamma must be in (0, 1], got 0.0"),
    (["solve", "{lanes}", "--penalty", "lava=-3"], "unknown terrain 'lava'; known: free, wall, speed_bump, oil"),
    (["solve", "{lanes}", "--slip", "oil=1.5"], "slip for 'oil' must be a probability in [0, 1], got 1.5"),
    (["solve", "{lanes}", "--start", "0,0"], "start (0, 0) is on impassable terrain 'wall'"),
    (["solve", "{lanes}", "--goal", "9,9"], "goal (9, 9) is outside the 5 x 7 grid"),
    (["generate", "perfect", "--lanes", "3", "-o", "x.txt"], "perfect does not take --lanes"),
])
def test_errors_print_one_clear_line(capsys, tmp_path, lanes, argv, message):
    files = {"bad": "S...\n.G.\n", "nogoal": "S..\n", "blocked": "S.#G\n"}
    for name, text in files.items():
        (tmp_path / f"{name}.txt").write_text(text)
    args = [a.format(lanes=lanes, **{k: tmp_path / f"{k}.txt" for k in files}) for a in argv]
    code, _, err = run(capsys, *args)
    assert code == 2
    assert err.startswith("mazeplan: error: ") and message in err and err.count("\n") == 1


def test_unknown_option_is_refused(capsys, lanes):
    with pytest.raises(SystemExit) as exit_info:
        main(["solve", str(lanes), "--bogus"])
    assert exit_info.value.code == 2
    assert "unrecognized arguments: --bogus" in capsys.readouterr().err
