"""Design-space exploration speedup: ordinal regression against random, grid and TPE search."""

from __future__ import annotations

import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from mazeplan.experiments.agreement import PAPER_MEAN, PAPER_PEAK
from mazeplan.experiments.config import PaperConfig
from mazeplan.experiments.report import Section, Table
from mazeplan.plot.curves import regret_figure

#: The ground-truth cache of a rerun (exhaustive evaluation of the space on the test mazes).
CACHE = Path("benchmarks/tuner")


def _benchmark(config: PaperConfig) -> tuple[dict[str, Any], str]:
    from mazeplan.bench.tuner.benchmark import run_benchmark
    from mazeplan.bench.tuner.report import RECORD_FILE, load_record, record

    if config.rerun_tuner_benchmark:
        with tempfile.TemporaryDirectory() as tmp:
            result = run_benchmark(CACHE, Path(tmp) / "tuner.json", seeds=config.tuner_seeds, progress=False)
        return record(result), f"rerun now with {config.tuner_seeds} seeds"
    return load_record(), f"the recorded run shipped in the package (mazeplan/data/{RECORD_FILE})"


def _ratio(a: dict[str, Any], b: dict[str, Any]) -> dict[str, Any]:
    """Per maze a / b (e.g. (random/ordinal) / (random/grid) = grid/ordinal), summarised like the benchmark."""
    out = {}
    for eps in a:
        per = [x / y for x, y in zip(a[eps]["per_maze"], b[eps]["per_maze"])]
        out[eps] = {"geomean": round(float(np.exp(np.mean(np.log(per)))), 3), "peak": round(max(per), 3),
                    "worst": round(min(per), 3), "per_maze": [round(x, 3) for x in per]}
    return out


def speedup(config: PaperConfig) -> Section:
    """The speedup table with the paper's figures beside ours, and the anytime curves."""
    result, source = _benchmark(config)
    s_all = result["summary"]["speedup"]
    n_test = len(result["test"])
    for group in s_all.values():
        if "grid_vs_random" in group:
            group["ordinal_vs_grid"] = _ratio(group["ordinal_vs_random"], group["grid_vs_random"])
    s = Section("speedup", "Design-space exploration speedup (ordinal regression against heuristics)",
                f"Speedup = median evaluations of the baseline to reach the target / median evaluations of the "
                f"strategy, over {result['seeds']} seeds per strategy, on {n_test} held-out test mazes (and "
                "out-of-distribution mazes), with the target 'within eps of the best' of "
                f"an exhaustive ground truth ({result['space_points']} design points per maze). Source: {source}. "
                f"The paper reports {PAPER_MEAN}x on average and {PAPER_PEAK}x at peak over heuristics; the oracle "
                "row is a strategy whose first evaluation always hits the target, the most any strategy can get here.")
    table = Table(["mazes", "comparison", "eps", "geometric mean", "peak", "worst", "wall-clock geometric mean",
                   "wall-clock peak", "paper mean", "paper peak"], [], "Speedup at each target (evaluations, and "
                  "wall-clock seconds with everything the tuner does included)")
    seconds = result["summary"].get("speedup_seconds", {})
    for group in ("test", "ood"):
        for name, by_eps in s_all[group].items():
            if not any(k in name for k in ("ordinal", "oracle")):
                continue
            for eps, v in by_eps.items():
                w = seconds.get(group, {}).get(name, {}).get(eps)
                table.rows.append([group, name.replace("_", " "), float(eps), v["geomean"], v["peak"], v["worst"],
                                   w["geomean"] if w else "", w["peak"] if w else "", PAPER_MEAN, PAPER_PEAK])
    s.tables.append(table)
    test, ood = result["test"], result["ood"]
    for what, caption in (("evals", "Best-so-far regret against evaluations (median and quartiles over seeds)"),
                          ("seconds", "Best-so-far regret against wall time, tuner overhead included")):
        s.figures.append((f"tuner_regret_{what}", regret_figure(result["curves"], test, ood, what), caption))
    main = s_all["test"]["ordinal_vs_random"]["0.01"]
    s.data = {"ordinal_vs_random": {"geo_mean": main["geomean"], "peak": main["peak"]},
              "setting": "held-out mazes, eps = 1%", "summary": result["summary"], "source": source,
              "training": result.get("training"), "ground_truth": result.get("ground_truth")}
    if not config.rerun_tuner_benchmark:
        s.recorded = (f"every number of this section is from the recorded full run ('{result.get('command', '?')}', "
                      f"{result['seeds']} seeds), {source}; commit that recorded it: "
                      f"{result.get('commit', 'not stated in the record')}")
    return s
