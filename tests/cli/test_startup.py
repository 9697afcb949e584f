"""Start-up: ``--help``, ``generate``, ``show`` and a small ``solve`` or ``tune`` import nothing heavy (a small
problem runs on the numpy twins of the kernels, a small study in this process); the JIT cache never stops an
import."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

HEAVY = ("numba", "scipy.sparse", "sklearn", "optuna", "matplotlib")
RUN = """
import sys
from mazeplan.cli import main
try:
    code = main(sys.argv[1:])
except SystemExit as stop:
    code = stop.code
print("EXIT", code, *sorted(m for m in {heavy!r} if m in sys.modules))
"""


def _run(args: list[str], cwd: Path, env: dict[str, str] | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-c", RUN.format(heavy=HEAVY), *args], cwd=cwd, capture_output=True,
                          text=True, timeout=120, env=env)


@pytest.mark.parametrize("args", [
    ["--help"],
    ["solve", "--help"],
    ["generate", "perfect", "--rows", "15", "--cols", "17", "-o", "p.txt"],
    ["generate", "rooms", "-o", "r.json"],
    ["generate", "multi-lane", "-o", "l.txt"],
    ["show", "{maze}"],
    ["solve", "{maze}"],
    ["tune", "{maze}", "--budget", "9", "--no-progress"],
])
def test_light_commands_import_nothing_heavy(tmp_path, args):
    maze = tmp_path / "m.txt"
    maze.write_text("#####\n#S.b#\n#o.G#\n#####\n")
    done = _run([a.format(maze=maze) for a in args], tmp_path)
    last = done.stdout.strip().splitlines()[-1]
    assert last == "EXIT 0", (last, done.stderr)



def test_help_does_not_look_up_the_version(tmp_path):
    """``--version`` reads the installed version (importlib.metadata, tens of milliseconds) only when asked."""
    code = ("import sys; from mazeplan.cli import build_parser; build_parser(); "
            "print('importlib.metadata' in sys.modules)")
    done = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert done.stdout.strip() == "False", done.stderr


def test_solve_on_64_by_64_imports_nothing_heavy(tmp_path):
    """More than 2,000 states reach the goal and the discount hides it from some: the arrival figures and the
    hidden-goal diagnosis run on the numpy twins too."""
    from mazeplan import format_text, multi_modal

    maze = tmp_path / "m64.txt"
    maze.write_text(format_text(multi_modal(64, 64, seed=0)))
    done = _run(["solve", str(maze)], tmp_path)
    assert "discounting (gamma 0.95) hides the goal" in done.stdout
    assert done.stdout.strip().splitlines()[-1] == "EXIT 0", done.stderr


PROBE = """
from mazeplan.jitcache import njit

@njit(cache=True)
def add_one(x):
    return x + 1
"""
CALL = """
import sys, warnings
warnings.simplefilter("always")
sys.path.insert(0, {folder!r})
if {no_fallback}:
    import mazeplan.jitcache as jitcache
    from pathlib import Path
    jitcache.fallback_folder = lambda: Path("/dev/null/no-cache")
import probe
print(probe.add_one(41))
"""


@pytest.mark.parametrize("no_fallback", [False, True])
def test_jit_cache_falls_back_with_one_warning(tmp_path, no_fallback):
    """Install folder and $HOME unwritable (even for root: their cache paths run through a file)."""
    package = tmp_path / "pkg"
    package.mkdir()
    (package / "probe.py").write_text(PROBE)
    (package / "__pycache__").write_text("a file where numba wants its cache folder")
    temp = tmp_path / "tmp"
    temp.mkdir()
    env = {k: v for k, v in os.environ.items() if k not in ("NUMBA_CACHE_DIR", "XDG_CACHE_HOME")}
    env.update(HOME="/dev/null", TMPDIR=str(temp))
    done = subprocess.run([sys.executable, "-c", CALL.format(folder=str(package), no_fallback=no_fallback)],
                          capture_output=True, text=True, timeout=120, env=env)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "42"
    assert done.stderr.count("JitCacheWarning") == 1, done.stderr
    cached = list(temp.rglob("*.nbi"))
    if no_fallback:
        assert "compiled again in every process" in done.stderr and not cached
    else:
        assert "cached in" in done.stderr and cached
