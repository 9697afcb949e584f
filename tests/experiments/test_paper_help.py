"""Defaults that write say where they write."""

from __future__ import annotations

import subprocess
import sys

import pytest


@pytest.mark.parametrize("command", [["paper"], ["bench", "solvers"], ["bench", "batch"], ["bench", "tuner"],
                                     ["bench", "tuner-ask"]])
def test_default_output_folders_are_named_in_help(command, tmp_path):
    run = subprocess.run([sys.executable, "-m", "mazeplan.cli", *command, "--help"], cwd=tmp_path,
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    text = " ".join(run.stdout.split())
    assert text.count("relative to the current folder") >= (2 if command == ["bench", "tuner"] else 1)
    assert list(tmp_path.iterdir()) == []  # --help writes nothing
