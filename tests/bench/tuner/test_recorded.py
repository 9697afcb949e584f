"""The recorded tuner benchmark ships with the package: ``mazeplan paper --quick`` works from any folder."""

from __future__ import annotations

import json
import re
import subprocess
import sys
import tomllib
from fnmatch import fnmatch
from pathlib import Path

import pytest

from mazeplan.bench.tuner.record import FIRST_RULE, RECORD_FORMAT, load_record, record, rule_of, slim
from mazeplan.errors import MazeplanError

ROOT = Path(__file__).resolve().parents[3]


def test_package_data_globs_cover_the_data_folder():
    patterns = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["package-data"]["mazeplan"]
    files = [p.relative_to(ROOT / "src" / "mazeplan").as_posix() for p in (ROOT / "src/mazeplan/data").iterdir()]
    assert "data/tuner_benchmark.json" in files and "data/tuner_model.json" in files
    assert all(any(fnmatch(f, pat) for pat in patterns) for f in files)


def test_shipped_record_is_compact_and_complete():
    rec = load_record()
    assert rec["format"] == RECORD_FORMAT
    assert set(rec["curves"]) == set(rec["test"]) | set(rec["ood"])
    assert "ordinal_vs_random" in rec["summary"]["speedup"]["test"]
    assert "per_maze" not in rec


def test_the_shipped_record_is_labelled_as_the_first_rules_run():
    # its 16 training mazes are the first rule's (benchmarks/tuner/suites.json), not the shipped model's 36
    rec = load_record()
    decisions = json.loads((ROOT / "benchmarks" / "tuner" / "suites.json").read_text())
    assert rec["training"]["mazes"] == sum(bool(r.get("taken")) for r in decisions["training"]) == 16
    assert rule_of(rec) == FIRST_RULE and "not the shipped model" in FIRST_RULE
    model = json.loads((ROOT / "src" / "mazeplan" / "data" / "tuner_model.json").read_text())
    assert len(model["info"]["mazes"]) == 36


def test_the_package_docstring_names_every_module():
    import mazeplan.bench.tuner as package

    modules = {p.stem for p in Path(package.__file__).parent.glob("*.py")} - {"__init__"}
    named = set(re.findall(r"mazeplan\.bench\.tuner\.(\w+)", package.__doc__ or ""))
    assert named == modules


def test_record_keeps_summary_and_thins_curves():
    runs = [{"regret": [1.0] * 300 + [0.0], "times": [0.01 * (i + 1) for i in range(301)]}] * 3
    result = {"command": "x", "summary": {"s": 1}, "test": ["m"], "ood": [], "seeds": 3,
              "per_maze": [{"maze": "m", "runs": {"random": runs, "grid": [{"regret": [], "times": []}]}}]}
    rec = record(result, points=20)
    curve = rec["curves"]["m"]["random"]
    assert set(rec["curves"]["m"]) == {"random"}  # a strategy without evaluations has no curve
    assert curve["evals"]["x"][0] == 1 and curve["evals"]["x"][-1] == 301 and len(curve["evals"]["x"]) <= 22
    assert curve["evals"]["median"][-1] == 0.0 and curve["seconds"]["x"][-1] == pytest.approx(3.01)
    assert rec["summary"] == {"s": 1} and "per_maze" not in rec


def test_load_record_refuses_other_files(tmp_path):
    (tmp_path / "x.json").write_text(json.dumps({"format": "other"}))
    with pytest.raises(MazeplanError, match="not a tuner benchmark record"):
        load_record(tmp_path / "x.json")
    with pytest.raises(MazeplanError, match="no recorded tuner benchmark"):
        load_record(tmp_path / "missing.json")


def test_paper_quick_runs_outside_the_repository(tmp_path):
    run = subprocess.run([sys.executable, "-m", "mazeplan.cli", "paper", "--quick", "--out", "report",
                          "--no-progress"], cwd=tmp_path, capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "FAILED" not in run.stdout
    speedup = json.loads((tmp_path / "report" / "data" / "speedup.json").read_text())
    assert "package" in speedup["source"]
    assert (tmp_path / "report" / "report.html").is_file()


def test_a_slim_result_keeps_what_the_record_and_the_plots_read():
    runs = [{"evals": {"0.01": 3}, "seconds": {"0.01": 0.03}, "regret": [1.0, 0.5, 0.0], "times": [0.01, 0.02, 0.03]}]
    result = {"command": "x", "summary": {"s": 1}, "test": ["m"], "ood": [], "per_maze": [{"maze": "m", "runs": {
        "random": [dict(r) for r in runs]}}]}
    full = record(json.loads(json.dumps(result)))
    slim(result)
    assert result["per_maze"][0]["runs"]["random"] == [{"evals": {"0.01": 3}, "seconds": {"0.01": 0.03}}]
    assert record(result) == full and slim(result) == result  # slimming twice changes nothing


def test_ask_speed_suite_times_every_step():
    from mazeplan.bench.tuner.ask import space_of, time_space

    assert space_of("5600").size == 5600 and space_of("100000").size == 100000
    row = time_space("5600", repeat=2)
    assert row["candidates"] == 5600
    assert all(row[k]["median_ms"] > 0 for k in ("start", "ask_batch_8", "ask_with_refit", "tell"))
