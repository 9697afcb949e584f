"""Every script in examples/ runs to completion, quickly, and prints what it promises."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
EXPECTED = {
    "quickstart.py": ["reached goal: True", "value at start:", "P(goal within 200 steps)"],
    "custom_terrain.py": ["defaults: 7 steps, entered {'mud': 4}", "hates mud: 11 steps, entered {'ice': 6}",
                          "hates mud and ice: 15 steps"],
    "gym_rollouts.py": ["planned value at the start", "frame: (320, 320, 3)"],
    "tune_new_map.py": ["54 design points; evaluated 12, then resumed 13 stored trials", "#1: {"],
    "ray_cluster.py": ["Ray with 2 CPUs: 16 evaluations, same proposals as one process: True", "best: {"],
}

# Ray's own start-up code (pydantic config, its helper processes) warns; our code still may not.
THIRD_PARTY_WARNINGS = {"ray_cluster.py": "error,ignore::DeprecationWarning,ignore::ResourceWarning"}


def test_every_example_is_listed() -> None:
    assert sorted(p.name for p in EXAMPLES.glob("*.py")) == sorted(EXPECTED)


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_example_runs(name: str) -> None:
    env = {**os.environ, "MPLBACKEND": "Agg", "PYTHONWARNINGS": THIRD_PARTY_WARNINGS.get(name, "error")}
    env.pop("RAY_ADDRESS", None)
    done = subprocess.run([sys.executable, str(EXAMPLES / name)], capture_output=True, text=True, timeout=120,
                          env=env, cwd=EXAMPLES.parent)
    assert done.returncode == 0, done.stderr[-3000:]
    for text in EXPECTED[name]:
        assert text in done.stdout, done.stdout
