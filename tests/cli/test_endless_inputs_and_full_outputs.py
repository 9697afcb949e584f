"""Issue 28 (round 4): endless inputs, full disks, zero rewards, loose tolerances, and messages that lied.
Each test failed on the code before."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from tests.cli import call

from mazeplan.limits import ResourceLimitError

ROOT = Path(__file__).resolve().parents[2]
MAZE = "#####\n#S.G#\n#####\n"
LAB = ROOT / "tests" / "data" / "ros" / "lab.yaml"


def run(*argv: str, stdin: object = subprocess.DEVNULL, stdout: object = subprocess.PIPE, limit: str = "256M",
        timeout: float = 60) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src"), "MAZEPLAN_MEMORY_LIMIT": limit}
    return subprocess.run([sys.executable, "-m", "mazeplan.cli", *argv], stdin=stdin, stdout=stdout,
                          stderr=subprocess.PIPE, text=True, env=env, timeout=timeout)


@pytest.fixture
def folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "m.txt").write_text(MAZE)
    return tmp_path


# item 1: every file read is bounded, and SIGTERM is honoured while reading
@pytest.mark.parametrize("device", ["/dev/zero", "/dev/urandom"])
def test_an_endless_device_is_refused_at_the_budget(device):
    t0 = time.perf_counter()
    done = run("solve", device, limit="64M")
    assert done.returncode == 2 and done.stderr.count("\n") == 1, done.stderr
    assert "a map of over 8.0 MiB needs about" in done.stderr and time.perf_counter() - t0 < 30


def test_a_fifo_fed_forever_is_refused(tmp_path):
    fifo = tmp_path / "endless"
    os.mkfifo(fifo)
    feeder = subprocess.Popen(f"yes > {fifo}", shell=True, stderr=subprocess.DEVNULL)
    try:
        done = run("show", str(fifo), limit="64M")
    finally:
        feeder.kill()
        feeder.wait()
    assert done.returncode == 2 and done.stderr.count("\n") == 1 and "MemoryError" not in done.stderr


def test_sigterm_while_reading_an_endless_file_ends_it():
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src"), "MAZEPLAN_MEMORY_LIMIT": "1T"}
    proc = subprocess.Popen([sys.executable, "-m", "mazeplan.cli", "solve", "/dev/zero"], stderr=subprocess.PIPE,
                            text=True, env=env)
    time.sleep(2.0)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=20)
    assert proc.returncode == 143 and err == "mazeplan: terminated\n", err


def test_read_text_bounds_any_stream():
    import io

    from mazeplan.files import read_bounded

    with pytest.raises(ResourceLimitError, match="a map of over 128 B"):
        read_bounded(io.BytesIO(b"." * 10_000), "x", budget=1024)
    assert read_bounded(io.BytesIO(b"." * 128), "x", budget=1024) == b"." * 128


# item 2: a huge text maze is refused from the shape its first row and size imply
def test_a_huge_text_maze_is_refused_before_it_is_read(tmp_path):
    big = tmp_path / "big.txt"
    with big.open("w") as f:
        f.write("S" + "." * 3999 + "\n")
        f.truncate(4001 * 4000)  # a sparse file of 4000 rows' size: reading it would fail on the NUL bytes
    done = run("solve", str(big), limit="256M")  # the file's 16 MB fit; 16 M cells do not
    assert done.returncode == 2 and "a 4000 x 4000 maze (as its first row and its size imply) needs at least" \
        in done.stderr, done.stderr


def test_the_text_parser_reports_the_first_problem_as_before():
    from mazeplan.errors import FormatError
    from mazeplan.formats import parse_text

    for text, where in [("S.G\n.x.\n", "line 2: unknown cell 'x' at column 1"),
                        ("S.G\n..\nx..\n", "line 2: row has 2 cells"), ("S.S\n..G\n", "line 1: a second start"),
                        ("S.G\n.G.\n", "line 2: a second goal 'G' at column 1")]:
        with pytest.raises(FormatError, match=where):
            parse_text(text, "m.txt")
    maze = parse_text("%terrain mud \u00b5 penalty=-3\nS\u00b5b\n.oG\n")
    assert maze.terrain.tolist() == [[0, 4, 2], [0, 3, 0]] and (maze.start, maze.goal) == ((0, 0), (1, 2))


# item 3: an output that cannot be written is one line and a non-zero exit
@pytest.mark.parametrize("argv", [["--help"], ["solve", "--help"], ["--version"], ["solve", "m.txt"],
                                  ["solve", "m.txt", "--json"], ["show", "m.txt", "--path"],
                                  ["generate", "rooms", "-o", "-"],
                                  ["tune", "m.txt", "--strategy", "random", "--budget", "1", "--no-progress"]])
def test_a_full_standard_output_is_an_error(folder, argv):
    with open("/dev/full", "w") as full:
        done = run(*argv, stdout=full)
    assert done.returncode == 2 and done.stderr == "mazeplan: error: cannot write the output (No space left on " \
        "device)\n", done.stderr


# item 7: rewards that give no reason to move say so
@pytest.mark.parametrize("rewards", [["--reward-step", "0", "--reward-goal", "0", "--reward-wall", "0"],
                                     ["--reward-step", "1", "--penalty", "free=-1", "--reward-goal", "0",
                                      "--reward-wall", "-2"]])
def test_zero_rewards_say_there_is_no_reason_to_move(capsys, folder, rewards):
    for command in (["solve", "m.txt"], ["show", "m.txt", "--path"]):
        code, _, err = call(capsys, *command, "--gamma", "1", *rewards)
        assert code == 1 and "the rewards give no reason to move" in err, err


# item 8: tune refuses a goal on the start, as solve and show do
def test_tune_refuses_the_goal_on_the_start(capsys, folder):
    for command in (["solve", "m.txt"], ["show", "m.txt", "--path"], ["tune", "m.txt", "--budget", "1",
                                                                      "--no-progress"]):
        code, _, err = call(capsys, *command, "--goal", "1,1")
        assert code == 2 and "start and goal are the same cell (1, 1)" in err, (command, err)


# item 9: a tolerance that cannot give the answer's digits is refused; a loose one diagnoses from exact values
@pytest.mark.parametrize("theta", ["1e9", "100", "1"])
def test_a_tolerance_not_below_the_smallest_reward_is_refused(capsys, folder, theta):
    code, _, err = call(capsys, "solve", "m.txt", "--algorithm", "mpi", "--theta", theta)
    assert code == 2 and "cannot give the values' digits" in err and "smallest reward of the problem, 1" in err


def test_tiny_rewards_under_the_default_tolerance_are_solved(capsys, folder):
    code, out, err = call(capsys, "solve", "m.txt", "--reward-step", "-1e-9", "--reward-wall", "-1e-9")
    assert code == 0 and "reached the goal" in out, err


def test_a_loose_tolerance_diagnoses_from_a_converged_solve(capsys, tmp_path):
    import json

    from mazeplan.formats import save_maze
    from mazeplan.generate import multi_modal

    save_maze(multi_modal(rows=12, cols=12, seed=3), tmp_path / "mm.txt")
    answers = []
    for theta in ("1e-6", "0.5"):
        code, out, err = call(capsys, "solve", tmp_path / "mm.txt", "--algorithm", "mpi", "--theta", theta, "--json")
        answers.append(json.loads(out)["hidden_goal"])
    assert answers[0] == answers[1]


# item 10: show takes the ROS map options solve takes
def test_show_takes_the_ros_map_options(capsys):
    code, out, err = call(capsys, "show", LAB, "--start-xy", "-1.5,0.5", "--goal-xy", "1.5,1.0", "--cell-size", "0.1",
                          "--unknown", "free", "--path")
    assert code == 0 and "*" in out, err
    code, out, _ = call(capsys, "show", "--help")
    for option in ("--start-xy", "--goal-xy", "--cell-size", "--unknown", "--terrain-layer", "--terrain-color"):
        assert f"{option} " in out


# item 11: one size limit per generator, stated once
@pytest.mark.parametrize(("kind", "rule", "refused", "smallest"), [
    ("perfect", "needs rows >= 3 and cols >= 3", [(2, 21), (3, 3), (4, 4)], (3, 5)),
    ("rooms", "needs rows >= 9 and cols >= 9", [(3, 33), (8, 9)], (9, 9)),
    ("multi-lane", "needs rows >= 7 and cols >= 5", [(2, 21), (6, 21), (7, 4)], (7, 5)),
    ("multi-modal", "needs rows >= 4 and cols >= 4", [(3, 20), (-1, 20)], (4, 4)),
])
def test_a_generator_states_one_limit(capsys, folder, kind, rule, refused, smallest):
    for rows, cols in refused:
        code, _, err = call(capsys, "generate", kind, "--rows", rows, "--cols", cols, "-o", "x.txt")
        assert code == 2 and rule in err and f"got {rows} x {cols}" in err, err
    code, _, err = call(capsys, "generate", kind, "--rows", smallest[0], "--cols", smallest[1], "-o", "x.txt")
    assert code == 0, err


# item 14: standard input and output
def test_generate_writes_standard_output_and_stdin_has_one_name(capsys, folder, monkeypatch):
    import io
    import json

    code, out, _ = call(capsys, "generate", "perfect", "--rows", "7", "--cols", "9", "-o", "-")
    assert code == 0 and not Path("-").exists() and out.count("S") == 1
    names = []
    for body in (out, json.dumps({"rows": out.split()})):
        monkeypatch.setattr("sys.stdin", io.StringIO(body))
        code, text, _ = call(capsys, "solve", "-")
        names.append(text.split(":")[0])
    assert names == ["<stdin>", "<stdin>"]


# item 15
def test_version(capsys):
    from mazeplan import __version__

    assert call(capsys, "--version")[:2] == (0, f"mazeplan {__version__}\n")


# item 16
def test_help_states_the_per_terrain_defaults_and_standard_input(capsys):
    flat = " ".join(call(capsys, "solve", "--help")[1].split())
    assert "speed_bump -10, oil -5" in flat and "oil 0.2" in flat and "- for mazeplan text or JSON on standard" in flat
    assert "seed of the point sample and the pair sample (default 0)" in " ".join(call(capsys, "tune-train",
                                                                                       "--help")[1].split())
    assert "maze file:" in call(capsys, "show", "--help")[1]


# item 17
@pytest.mark.parametrize("cols", [2, 167])
def test_plot_ticks_of_a_one_row_maze_are_whole_cells(tmp_path, cols):
    from mazeplan import parse_text
    from mazeplan.planning import plan
    from mazeplan.plot import plot_value_heatmap
    from mazeplan.plot.heatmap import heatmap_data

    p = plan(parse_text("S" + "." * (cols - 2) + "G"))
    ax = plot_value_heatmap(heatmap_data(p), path=p.path)
    assert ax.get_yticks().tolist() == [0.0]
    xs = ax.get_xticks()
    assert np.all(xs == np.round(xs)) and len(xs) <= 9 and xs.min() >= 0 and xs.max() <= cols - 1
    fig = ax.get_figure()
    fig.canvas.draw()
    bar = ax.images[0].colorbar.ax.get_window_extent()
    height, width = bar.height / fig.dpi, bar.width / fig.dpi
    assert max(height, width) > 1.0  # inches: a bar one cell tall was unreadable
