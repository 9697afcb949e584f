"""The README's shell blocks (```sh) run as written, in order, in a scratch folder holding what a fresh clone
holds for them (the virtual environment at ``.venv`` and ``tests/data``), as the doctests run its Python: a
command that a fresh clone cannot run (``mazeplan: command not found``) fails here.

Skipped, explicitly: ``make ...`` lines (``make demo`` and ``make test`` install the environment and run the
whole suite; this test runs inside that suite).
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
#: Lines not run, by their first word, and why.
SKIPPED = {"make": "installs the environment / runs the whole suite, which runs this test"}


def shell_blocks(text: str) -> list[list[str]]:
    """The commands of each ```sh block: continuation lines joined, comment-only lines dropped."""
    blocks = []
    for body in re.findall(r"^```sh\n(.*?)^```", text, flags=re.S | re.M):
        joined = re.sub(r"\s*\\\n\s*", " ", body)
        blocks.append([line for line in joined.splitlines() if line.strip() and not line.lstrip().startswith("#")])
    return blocks


def test_shell_blocks_are_found():
    blocks = shell_blocks((ROOT / "README.md").read_text())
    assert len(blocks) >= 4 and any(line.startswith("make demo") for b in blocks for line in b)
    assert shell_blocks("```sh\na \\\n  b\n# c\n```\n") == [["a b"]]


def test_every_readme_command_runs_as_written(tmp_path):
    (tmp_path / ".venv").symlink_to(Path(sys.prefix), target_is_directory=True)
    (tmp_path / "tests").mkdir()
    (tmp_path / "tests" / "data").symlink_to(ROOT / "tests" / "data", target_is_directory=True)
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src"), "PATH": "/usr/bin:/bin"}  # no mazeplan on the PATH
    ran = 0
    for block in shell_blocks((ROOT / "README.md").read_text()):
        for line in block:
            if line.split()[0] in SKIPPED:
                continue
            done = subprocess.run(["bash", "-e", "-o", "pipefail", "-c", line], cwd=tmp_path, env=env,
                                  capture_output=True, text=True, timeout=300)
            assert done.returncode == 0, f"{line}\n{done.stderr[-2000:]}"
            ran += 1
    assert ran >= 10
