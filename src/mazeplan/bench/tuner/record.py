"""The tuner benchmark's result as written: slimmed for disk, and its compact record (shipped as
package data, what ``mazeplan paper --quick`` shows and Figure 9 takes its test mazes from)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from mazeplan.errors import MazeplanError

#: Format tag of the compact record (:func:`record`) shipped as package data.
RECORD_FORMAT = "mazeplan-tuner-benchmark/1"
#: The shipped record, in the package's data folder (what ``mazeplan paper --quick`` shows).
RECORD_FILE = "tuner_benchmark.json"
#: The rule of a record that names none: every record written before the drawn suites were the benchmark.
FIRST_RULE = ("the first rule of benchmarks/tuner/RULES.md (suites chosen for difficulty), with a model trained in "
              "that run on its 16 training mazes, not the shipped model")
#: Points per thinned anytime curve.
CURVE_POINTS = 80


def slim(result: dict[str, Any], points: int = CURVE_POINTS) -> dict[str, Any]:
    """``result`` as written to disk: the anytime curves thinned (``curves``, what the plots read)
    and each run's raw per-evaluation traces (``regret``, ``times``) dropped, its evaluations and
    seconds to every target kept (a few hundred kB instead of tens of MB). Slims in place; a slim
    result is returned unchanged.

    Example:
        >>> run = {"evals": {"0.01": 2}, "seconds": {"0.01": 0.1}, "regret": [1.0, 0.0], "times": [0.05, 0.1]}
        >>> r = slim({"per_maze": [{"maze": "m", "runs": {"random": [run]}}]})
        >>> r["per_maze"][0]["runs"]["random"][0], r["curves"]["m"]["random"]["evals"]["median"]
        ({'evals': {'0.01': 2}, 'seconds': {'0.01': 0.1}}, [1.0, 0.0])
    """
    from mazeplan.plot.curves import benchmark_curves

    if "curves" not in result:
        result["curves"] = benchmark_curves(result["per_maze"], points)
    for m in result["per_maze"]:
        for runs in m["runs"].values():
            for r in runs:
                r.pop("regret", None)
                r.pop("times", None)
    return result


def record(result: dict[str, Any], points: int = CURVE_POINTS) -> dict[str, Any]:
    """The compact record of a benchmark result: its summary and the thinned anytime curves,
    without the per-seed runs (what the paper report shows; tens of kB instead of megabytes)."""
    from mazeplan.plot.curves import benchmark_curves

    keep = ("command", "commit", "tree", "rule", "space_points", "seeds", "peer_seeds", "batch", "epsilons", "caps",
            "ground_truth", "training", "summary", "test", "ood", "suites", "seconds")
    curves = result["curves"] if "curves" in result else benchmark_curves(result["per_maze"], points)
    return {"format": RECORD_FORMAT, **{k: result[k] for k in keep if k in result}, "curves": curves}


def load_record(source: str | Path | None = None) -> dict[str, Any]:
    """A compact record (:func:`record`): the one shipped in the package unless ``source`` is a file."""
    from importlib import resources

    if source is None:
        ref = resources.files("mazeplan") / "data" / RECORD_FILE
        text, where = (ref.read_text() if ref.is_file() else ""), f"mazeplan/data/{RECORD_FILE}"
    else:
        text, where = (Path(source).read_text() if Path(source).is_file() else ""), str(source)
    if not text:
        raise MazeplanError(f"{where}: no recorded tuner benchmark; run 'mazeplan bench tuner --write-record PATH'")
    data = json.loads(text)
    if not isinstance(data, dict) or data.get("format") != RECORD_FORMAT:
        raise MazeplanError(f"{where}: not a tuner benchmark record (expected format {RECORD_FORMAT!r})")
    return data



def rule_of(rec: dict[str, Any]) -> str:
    """Which suite rule (and model) a record's runs used: its ``rule``, else :data:`FIRST_RULE`.

    Example:
        >>> rule_of({"rule": "the drawn suites"}), rule_of({})[:14]
        ('the drawn suites', 'the first rule')
    """
    return str(rec.get("rule") or FIRST_RULE)
