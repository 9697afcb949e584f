"""The commands' failure messages: a path that does not reach the goal, a goal hidden by a reward loop or by the
discount, a Ray address nobody answers at: one line saying why, and the exit code."""

from __future__ import annotations

import pytest
from tests.cli import call


@pytest.fixture
def folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "m.txt").write_text("#####\n#S.G#\n#####\n")
    (tmp_path / "gold.txt").write_text("%terrain gold g penalty=50\n#######\n#S.g..#\n#.###.#\n#....G#\n#######\n")
    return tmp_path


def test_show_path_of_a_failing_path_says_so_and_exits_1(capsys, folder):
    """A path that circles on gold (+50 a move) never reaches the goal: the old show drew it, exited 0 and
    said nothing; solve exits 1 on the same path."""
    code, out, err = call(capsys, "show", "gold.txt", "--path")
    assert code == 1
    assert "S" in out and "the path drawn does not reach the goal" in err and err.count("\n") == 1


def test_the_hidden_goal_message_names_a_reward_loop_not_the_discount(capsys, folder):
    """Old message: 'discounting (gamma 0.95) hides the goal ...; try --gamma 0.9'."""
    code, out, err = call(capsys, "solve", "gold.txt")
    line = next(x for x in out.splitlines() if "cells that can reach the goal" in x)
    assert "their moves earn reward (up to +49 a move, at (1, 2))" in line
    assert "--gamma" not in line and "discount" not in line


def test_the_hidden_goal_message_suggests_only_a_higher_gamma(capsys, folder):
    """A -1000 bump on the only lane at gamma 0.95: the old message said 'try --gamma 0.9'."""
    (folder / "lane.txt").write_text("########\n#S.b..G#\n########\n")
    code, out, err = call(capsys, "solve", "lane.txt", "--penalty", "speed_bump=-1000", "--gamma", "0.95", "--json")
    import json

    hidden = json.loads(out)["hidden_goal"]
    assert hidden["cause"] == "discount" and hidden["suggested_gamma"] > 0.95
    code, out, err = call(capsys, "solve", "lane.txt", "--penalty", "speed_bump=-1000",
                          "--gamma", str(hidden["suggested_gamma"]), "--json")
    assert json.loads(out)["hidden_goal"]["cells"] == 0 and code == 0


def _closed_port() -> int:
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.mark.parametrize(("address", "message"), [
    ("bogus.invalid:1234", "--address bogus.invalid:1234: no Ray cluster answers there"),
    ("127.0.0.1:{port}", "no Ray cluster answers there (Connection refused)"),
    ("bogus", "expected HOST:PORT"),
])
def test_a_ray_address_nobody_answers_at_fails_fast_with_one_line(capsys, folder, address, message):
    """It hung past 120 s printing Ray's raw log lines (Ray retries to connect for minutes)."""
    import time

    t0 = time.perf_counter()
    code, out, err = call(capsys, "tune", "m.txt", "--engine", "ray", "--address", address.format(port=_closed_port()))
    assert code == 2 and err.count("\n") == 1 and message.format(port="") in err, err
    assert time.perf_counter() - t0 < 60


def test_a_ray_client_address_without_ray_client_is_one_line(capsys, folder):
    """It ended in Ray's ValueError traceback."""
    import importlib.util

    if importlib.util.find_spec("grpc") is not None:
        pytest.skip("ray[client] is installed here")
    code, out, err = call(capsys, "tune", "m.txt", "--engine", "ray", "--address", "ray://127.0.0.1:10001")
    assert code == 2 and err.count("\n") == 1 and "pip install 'ray[client]'" in err, err
