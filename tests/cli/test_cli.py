"""The ``mazeplan`` command: generate, show, solve, and one clear line for every error."""

from __future__ import annotations

import io
import json
import os
import stat
import subprocess
import sys

import pytest
from tests.cli import call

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
    err = capsys.readouterr().err
    assert "unrecognized arguments: --bogus" in err and err.count("\n") == 1


# The second round of abuse (issue 13): every command that went wrong, as a test.

JUNK = bytes(range(256)) * 4



@pytest.mark.parametrize(("argv", "message"), [
    (["solve", "{lanes}", "--gamma", "1", "--reward-step", "1"], "can repeat forever"),
    (["solve", "{lanes}", "--gamma", "1", "--reward-step", "1", "--evaluation", "exact"], "can repeat forever"),
    (["solve", "{lanes}", "--gamma", "1", "--reward-wall", "5"], "stays at (1, 1) (into a wall) earns 4"),
    (["solve", "{lanes}", "--gamma", "1", "--reward-step", "0", "--reward-wall", "0.001"], "can repeat forever"),
    (["solve", "{lanes}", "--gamma", "1", "--penalty", "speed_bump=3"], "(1, 2) -> (1, 3) -> (1, 2) earn 1 a round"),
    (["solve", "{lanes}", "--reward-step=-1e308"], "can sum past the largest float"),
    (["solve", "{lanes}", "--gamma", "1", "--reward-goal", "1e300"], "can sum past the largest float"),
    (["solve", "{lanes}", "--penalty", "wall=-1000"], "wall is impassable, so it is never entered"),
    (["solve", "{lanes}", "--slip", "wall=1"], "wall is impassable"),
    (["solve", "{lanes}", "--scen", "{lanes}"], "gives start and goal for a Moving AI .map"),
    (["solve", "{lanes}", "--start", "-1,1"], "start (-1, 1) is outside the 5 x 7 grid"),
    (["solve", "{lanes}", "--reward-wall", "-inf"], "reward wall_bump must be a finite number, got -inf"),
    (["solve", "{lanes}", "--gamma", "nan"], "--gamma must be in (0, 1], got nan"),
    (["solve", "{lanes}", "--plot", "{tmp}/none/v.png"], "the folder {tmp}/none does not exist"),
    (["solve", "{lanes}", "--plot", "{tmp}/v.jpg"], "expected a .png or .svg file name"),
    (["generate", "perfect", "-o", "{tmp}"], "is a folder; give a file name"),
    (["generate", "perfect", "-o", "{tmp}/none/x.txt"], "the folder {tmp}/none does not exist"),
    (["generate", "perfect", "-o", "{tmp}/store.db"], "the file exists and is not a maze; --force overwrites it"),
    (["generate", "multi-modal", "-o", "{tmp}/m.map"], "a Moving AI .map holds only free, wall, swamp, tree, water"),
    (["generate", "perfect", "--rows=-3", "-o", "{tmp}/x.txt"], "perfect: needs rows >= 3 and cols >= 3"),
    (["tune", "{lanes}", "--seed=-1"], "argument --seed: must be >= 0, got -1"),
    (["tune-train", "{lanes}", "{lanes}", "--seed=-1", "-o", "{tmp}/m.json"], "argument --seed: must be >= 0"),
    (["tune", "{lanes}", "--model", "{tmp}/junk.bin"], "not a UTF-8 text file"),
    (["tune", "{lanes}", "--scenario", "{tmp}/junk.bin"], "not a UTF-8 text file"),
    (["tune-train", "{lanes}", "{lanes}", "-o", "{tmp}"], "is a folder; give a file name"),
    (["tune-train", "{lanes}", "{lanes}", "-o", "{tmp}/none/m.json"], "the folder {tmp}/none does not exist"),
    (["show", "{lanes}", "--path", "--goal", "1,1"], "start and goal are the same cell"),
    (["bogus-command"], "invalid choice: 'bogus-command'"),
])
def test_bad_input_is_one_line_exit_2_and_writes_nothing(capsys, tmp_path, lanes, argv, message):
    (tmp_path / "junk.bin").write_bytes(JUNK)
    (tmp_path / "store.db").write_bytes(b"SQLite format 3\x00" + bytes(100))
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir() if p.is_file()}
    code, out, err = call(capsys, *[a.format(lanes=lanes, tmp=tmp_path) for a in argv])
    assert code == 2, (out, err)
    assert err.startswith("mazeplan: error: ") and err.count("\n") == 1, err
    assert message.format(tmp=tmp_path) in err, err
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir() if p.is_file()} == before
    assert not any(p.is_dir() for p in tmp_path.iterdir())


def test_a_moving_ai_map_is_solved_8_connected_unless_told(capsys, tmp_path):
    """An open 3 x 6 map: the octile distance from (0, 0) to (2, 5) is 2 sqrt 2 + 3, the 4-connected one 7."""
    path = tmp_path / "open.map"
    path.write_text("type octile\nheight 3\nwidth 6\nmap\n......\n......\n......\n")
    recipe = ["solve", path, "--start", "0,0", "--goal", "2,5", "--reward-step", "-1", "--reward-goal", "0",
              "--gamma", "1"]
    code, out, _ = call(capsys, *recipe)
    assert code == 0 and "8-connected (the default for Moving AI maps" in out
    assert f"value at start {-(2 * 2 ** 0.5 + 3):.6g}" in out
    code, out, _ = call(capsys, *recipe, "--json", "--connectivity", "4")
    assert code == 0 and json.loads(out)["value_at_start"] == -7.0 and json.loads(out)["connectivity"] == 4


def test_generate_writes_the_format_its_suffix_names(capsys, tmp_path):
    for name in ("p.map", "p.json", "p.txt"):
        code, out, _ = call(capsys, "generate", "perfect", "--rows", "9", "--cols", "11", "-o", tmp_path / name)
        assert code == 0, out
    assert (tmp_path / "p.map").read_text().startswith("type octile\nheight 9\nwidth 11\nmap\n")
    assert json.loads((tmp_path / "p.json").read_text())["start"] == [1, 1]
    assert "--start 1,1 --goal 7,9" in out or (tmp_path / "p.txt").read_text().startswith("#")
    code, out, _ = call(capsys, "solve", tmp_path / "p.map", "--start", "1,1", "--goal", "7,9", "--json")
    assert code == 0 and json.loads(out)["reached_goal"]
    (tmp_path / "notes.db").write_text("a study store, say")
    assert call(capsys, "generate", "perfect", "-o", tmp_path / "notes.db")[0] == 2
    assert call(capsys, "generate", "perfect", "-o", tmp_path / "notes.db", "--force")[0] == 0
    assert (tmp_path / "notes.db").read_text().startswith("#####")
    assert call(capsys, "generate", "rooms", "-o", tmp_path / "p.txt")[0] == 0  # a maze file may be replaced


def test_a_path_that_misses_the_goal_says_why(capsys, lanes):
    code, out, err = call(capsys, "solve", lanes, "--reward-step", "1", "--reward-goal", "0", "--gamma", "0.9",
                          "--json")
    assert code == 1 and json.loads(out)["reached_goal"] is False
    assert err.startswith("mazeplan: the greedy path from the start does not reach the goal") and "exit code 1" in err


def test_the_summary_is_short_and_counts_are_whole(capsys, tmp_path):
    corridor = tmp_path / "long.txt"
    corridor.write_text("S" + "." * 2000 + "G\n")
    code, out, _ = call(capsys, "solve", corridor, "--gamma", "1", "--reward-goal", "0", "--reward-step", "-5000")
    assert code == 0 and "PolicyIteration(" not in out and "policy iteration, exact evaluation" in out
    assert "value at start -10005000" in out and "e+" not in out


def test_show_takes_start_and_goal_and_reads_stdin(capsys, monkeypatch, movingai_dir, lanes):
    code, out, _ = call(capsys, "show", movingai_dir / "maps/dao/arena.map", "--start", "11,1", "--goal", "12,1")
    assert code == 0 and "%terrain" not in out and out.endswith("legend: T tree\n")
    monkeypatch.setattr("sys.stdin", io.StringIO(LANES))
    code, out, _ = call(capsys, "solve", "-", "--json", "--deterministic")
    assert code == 0 and json.loads(out)["path_steps"] == 4


def test_a_closed_pipe_ends_quietly(lanes):
    """``mazeplan show maze | head -0`` (the reader gone before the first line): exit 141, no traceback."""
    proc = subprocess.Popen([sys.executable, "-m", "mazeplan.cli", "show", str(lanes)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE)
    assert proc.stdout is not None and proc.stderr is not None
    proc.stdout.close()
    with proc.stderr:
        err = proc.stderr.read()
    assert proc.wait(timeout=60) == 141 and err == b""


def test_generate_writes_into_a_pipe_without_replacing_it(capsys, tmp_path):
    """``-o /dev/stdout`` or a named pipe: written to as it is (as root, replacing it would replace the device)."""
    import threading

    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    received: list[bytes] = []
    reader = threading.Thread(target=lambda: received.append(fifo.read_bytes()))
    reader.start()
    code, out, err = call(capsys, "generate", "perfect", "--rows", "7", "--cols", "9", "-o", fifo)
    reader.join(timeout=30)
    assert code == 0, err
    assert received and received[0].decode().splitlines()[1].startswith("#S")
    assert stat.S_ISFIFO(fifo.stat().st_mode) and sorted(p.name for p in tmp_path.iterdir()) == ["pipe"]


def test_changes_are_replayed_one_replan_per_batch(capsys, tmp_path, lanes):
    """The lanes maze, deterministic, gamma 1 (step -1, goal +200): the top lane is 4 steps past a speed bump;
    with (1, 2) walled the bottom lane is 8 steps (200 - 8 = 192); opened again and (3, 3) oil, the top again."""
    changes = tmp_path / "changes.txt"
    changes.write_text("# a robot finds an obstacle\n1,2 wall\n---\n1,2 free\n3,3 oil\n")
    base = ["solve", lanes, "--gamma", "1", "--deterministic", "--penalty", "speed_bump=-1"]
    code, out, _ = run(capsys, *base, "--changes", changes, "--json")
    report = json.loads(out)
    assert code == 0 and [(r["changed"], r["value_at_start"], r["path_steps"]) for r in report["replans"]] == \
        [(1, 192.0, 8), (2, 195.0, 4)]
    assert all(r["touched"] >= r["changed"] and r["seconds"] >= 0 for r in report["replans"])
    changed = tmp_path / "changed.txt"
    changed.write_text(LANES.replace("#.....#", "#..o..#"))
    fresh = json.loads(run(capsys, *base[:1], changed, *base[2:], "--json")[1])
    for key in ("value_at_start", "path", "accumulated_reward"):
        assert report[key] == fresh[key]
    code, out, _ = run(capsys, *base, "--changes", changes)
    assert code == 0 and "replan 1: 1 cells changed" in out and "replan 2: 2 cells changed" in out


@pytest.mark.parametrize(("text", "message"), [
    ("1,2 lava\n", "changes.txt, line 1: unknown terrain 'lava'"),
    ("1,1 wall\n", "changes.txt, line 1: cell (1, 1) is the start"),
    ("1,2 lava-2\n", "changes.txt, line 1: expected 'ROW,COL TERRAIN'"),
])
def test_bad_changes_are_one_line_exit_2(capsys, tmp_path, lanes, text, message):
    (tmp_path / "changes.txt").write_text(text)
    code, out, err = call(capsys, "solve", lanes, "--gamma", "1", "--changes", tmp_path / "changes.txt")
    assert code == 2 and out == "" and err.startswith("mazeplan: error: ") and err.count("\n") == 1, err
    assert message in err, err


def test_a_batch_that_cuts_the_goal_off_is_reported_and_the_replay_goes_on(capsys, tmp_path, lanes):
    """Lanes, deterministic, gamma 1: (1, 3) and (3, 3) walled cut both lanes; (3, 3) oil reopens the bottom lane,
    8 steps with the oil entered once: 200 - 8 - 5 = 187."""
    changes = tmp_path / "changes.txt"
    changes.write_text("1,3 wall\n3,3 wall\n---\n3,3 oil\n")
    base = ["solve", lanes, "--gamma", "1", "--deterministic", "--changes", changes]
    code, out, _ = run(capsys, *base, "--json")
    report = json.loads(out)
    assert code == 0 and [(r["reached"], r["value_at_start"], r["path_steps"]) for r in report["replans"]] == \
        [(False, None, None), (True, 187.0, 8)]
    assert report["value_at_start"] == 187.0 and report["reached_goal"]
    code, out, _ = run(capsys, *base)
    assert code == 0 and "replan 1: 2 cells changed" in out and "the goal is cut off from the start" in out
    changes.write_text("1,3 wall\n---\n3,3 wall\n")  # cut off at the end: exit 1, the report still printed
    code, out, err = run(capsys, *base, "--json")
    report = json.loads(out)
    assert code == 1 and [r["reached"] for r in report["replans"]] == [True, False]
    assert report["value_at_start"] is None and not report["reached_goal"]
    assert "after the last batch of" in err and "the goal (1, 5) cannot be reached from the start (1, 1)" in err


def test_changes_name_the_terrain_a_maze_declares_and_come_from_stdin(capsys, monkeypatch, tmp_path):
    """Terrain names as ``%terrain`` accepts them (not only ASCII, may start with a digit); ``--changes -``."""
    maze = tmp_path / "mud.txt"
    maze.write_text("%terrain ümud u penalty=-1\n%terrain 9mud n penalty=-4\n" + LANES)
    base = ["solve", maze, "--gamma", "1", "--deterministic", "--penalty", "speed_bump=-1"]
    (tmp_path / "changes.txt").write_text("1,2 ümud\n---\n1,4 9mud\n")
    code, out, _ = run(capsys, *base, "--changes", tmp_path / "changes.txt", "--json")
    steps = [(r["value_at_start"], r["path_steps"]) for r in json.loads(out)["replans"]]
    assert code == 0 and steps == [(200 - 4 - 1 - 1, 4), (200 - 8, 8)]  # the top lane, then (-4 more) the bottom
    monkeypatch.setattr("sys.stdin", io.StringIO("1,2 ümud\n"))
    code, out, _ = run(capsys, *base, "--changes", "-", "--json")
    assert code == 0 and json.loads(out)["value_at_start"] == 200 - 4 - 1 - 1
    monkeypatch.setattr("sys.stdin", io.StringIO(LANES))
    code, out, err = call(capsys, "solve", "-", "--changes", "-")
    assert code == 2 and out == "" and "cannot both be read from standard input" in err


def test_a_policy_that_slips_to_the_goal_is_reported_as_arriving(capsys, tmp_path):
    """Issue 20: with sure slips on oil the policy aims at walls and slips on; its intended moves loop,
    yet it always arrives (the start's value is 175 = 200 minus the expected moves and penalties)."""
    maze = tmp_path / "oil.txt"
    maze.write_text("#####\n#S..#\n#.#.#\n#.ooG\n#####\n")
    code, out, err = call(capsys, "solve", maze, "--slip", "oil=1", "--gamma", "1", "--json")
    report = json.loads(out)
    assert code == 0 and err == ""
    assert report["value_at_start"] == pytest.approx(175.0)
    assert report["reached_goal"] and report["path_kind"] == "most_likely" and report["path"][-1] == [3, 4]
    assert report["success_probability"] == pytest.approx(1.0) and report["expected_steps"] == pytest.approx(10.0)
    code, out, _ = call(capsys, "solve", maze, "--slip", "oil=1", "--gamma", "1")
    assert code == 0 and "the policy arrives with probability 1, in 10 moves on average" in out
    assert "most likely trajectory" in out
