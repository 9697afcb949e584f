"""The tuner benchmark's outputs: the compact record shipped as package data, and the tables."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from mazeplan.errors import MazeplanError

#: Format tag of the compact record (:func:`record`) shipped as package data.
RECORD_FORMAT = "mazeplan-tuner-benchmark/1"
#: The shipped record, in the package's data folder (what ``mazeplan paper --quick`` shows).
RECORD_FILE = "tuner_benchmark.json"
#: The paper's speedup of ordinal regression over heuristics.
PAPER = {"mean": 1.48, "peak": 1.82}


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

    keep = ("command", "commit", "tree", "space_points", "seeds", "batch", "epsilons", "caps", "ground_truth",
            "training", "summary", "test", "ood", "suites", "seconds")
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


def _cell(figures: dict[str, Any] | None) -> str:
    return "" if figures is None else f"{figures['geomean']}x / {figures['peak']}x / {figures['worst']}x"


def markdown_table(result: dict[str, Any]) -> str:
    """The speedup table (geometric mean / peak / worst over the mazes), the oracle's beside each row."""
    summary = result["summary"]
    evals, seconds = summary["speedup"], summary.get("speedup_seconds", {})
    lines = ["| mazes | comparison | eps | evaluations: geo. mean / peak / worst | oracle over random "
             "| seconds: geo. mean / peak / worst | oracle over random |", "|---|---|---|---|---|---|---|"]
    for group, comparisons in evals.items():
        oracle, oracle_s = comparisons.get("oracle_vs_random", {}), seconds.get(group, {}).get("oracle_vs_random", {})
        for name, by_eps in comparisons.items():
            if name == "oracle_vs_random":
                continue
            secs = seconds.get(group, {}).get(name, {})
            for eps, figures in by_eps.items():
                lines.append(f"| {group} | {name.replace('_', ' ')} | {float(eps):g} | {_cell(figures)} "
                             f"| {_cell(oracle.get(eps))} | {_cell(secs.get(eps))} | {_cell(oracle_s.get(eps))} |")
    lines.append(f"| paper | ordinal vs heuristics | | {PAPER['mean']}x / {PAPER['peak']}x | | | |")
    return "\n".join(lines)


def per_maze_table(result: dict[str, Any], eps: str = "0.01") -> str:
    """Median evaluations and seconds to ``eps`` per maze and strategy (censored medians marked >)."""
    mazes = result["summary"]["mazes"]
    strategies = [k for k in next(iter(mazes.values())) if k != "targets"]
    lines = ["| maze | points within eps | " + " | ".join(strategies) + " |", "|---|---:|" + "---:|" * len(strategies)]
    for name, row in mazes.items():
        cells = []
        for s in strategies:
            v = row[s][eps]
            secs = "" if v["median_seconds"] is None else f", {v['median_seconds']:.3g} s"
            cells.append(f"{'>' if v['censored'] else ''}{v['median_evals']:g}{secs}")
        lines.append(f"| {name} | {row['targets'][eps]} | " + " | ".join(cells) + " |")
    return "\n".join(lines)
