"""Design-space exploration speedup: ordinal regression against random, grid and TPE search."""

from __future__ import annotations

import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from mazeplan.experiments.agreement import PAPER_MEAN, PAPER_PEAK
from mazeplan.experiments.config import PaperConfig
from mazeplan.experiments.numbers import fmt
from mazeplan.experiments.report import Section, Table
from mazeplan.plot.curves import regret_figure
from mazeplan.provenance import commit_exists, commit_on_main, landed_on_main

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


def _landed() -> str | None:
    """The commit of main that holds the shipped benchmark record."""
    from mazeplan.bench.tuner.report import RECORD_FILE

    return landed_on_main(Path(__file__).resolve().parents[1] / "data" / RECORD_FILE)


def _ratio(a: dict[str, Any], b: dict[str, Any]) -> dict[str, Any]:
    """Per maze a / b (e.g. (random/ordinal) / (random/grid) = grid/ordinal), summarised like the benchmark."""
    out = {}
    for eps in a:
        per = [x / y for x, y in zip(a[eps]["per_maze"], b[eps]["per_maze"])]
        out[eps] = {"geomean": round(float(np.exp(np.mean(np.log(per)))), 3), "peak": round(max(per), 3),
                    "worst": round(min(per), 3), "per_maze": [round(x, 3) for x in per]}
    return out


def recorded_commit(record: dict[str, Any], landed: str | None = None) -> str:
    """The source commit a benchmark record names, checked against this repository (resolved through the
    record's source tree when it has one), and ``landed``, the commit of main that holds the record, when the
    record's own commit is not one of this repository.

    Example:
        >>> recorded_commit({"commit": "0000000000"}).split(" (")[1][:34]
        'not a commit of this repository, e'
        >>> recorded_commit({"commit": "0000000000"}, landed="68b9edf000").endswith("on main in 68b9edf000")
        True
    """
    commit = str(record.get("commit", "unknown"))
    found = commit_on_main(record["tree"]) if record.get("tree") else None
    if found:
        return f"source commit {found} on main (source tree {record['tree'][:10]})"
    if commit_exists(commit):
        return f"source commit {commit}"
    why = ("its source tree is on no commit of main" if record.get("tree") else
           "the record has no source tree to resolve it by")
    where = f"; the record itself landed on main in {landed}" if landed else ""
    return f"source commit {commit} (not a commit of this repository, e.g. a hash from before a rebase; {why}){where}"


def ratio(x: float) -> str:
    """A speedup to 3 significant figures (whole numbers from 1,000 up).

    Example:
        >>> ratio(8.133), ratio(0.6114), ratio(1191.474)
        ('8.13x', '0.611x', '1191x')
    """
    return f"{fmt(x)}x"


def speedup(config: PaperConfig) -> Section:
    """The speedup table with the paper's figures beside ours, and the anytime curves."""
    result, source = _benchmark(config)
    s_all = result["summary"]["speedup"]
    n_test = len(result["test"])
    for group in s_all.values():  # the ordinal tuner over every baseline measured against random
        for name in [k for k in group if k.endswith("_vs_random") and not k.startswith(("ordinal", "oracle"))]:
            base = name.removesuffix("_vs_random")
            group.setdefault(f"ordinal_vs_{base}", _ratio(group["ordinal_vs_random"], group[name]))
    s = Section("speedup", "Design-space exploration speedup (ordinal regression against heuristics)",
                f"Speedup = median evaluations of the baseline to reach the target / median evaluations of the "
                f"strategy, over {result['seeds']} seeds per strategy, on {n_test} held-out test mazes (and "
                "out-of-distribution mazes), with the target 'within eps of the best' of "
                f"an exhaustive ground truth ({result['space_points']} design points per maze). Source: {source}. "
                f"The paper reports {PAPER_MEAN}x on average and {PAPER_PEAK}x at peak over heuristics; the oracle "
                "row is a strategy whose first evaluation always hits the target, the most any strategy can get here.")
    table = Table(["mazes", "comparison", "eps", "geometric mean", "peak", "worst", "wall-clock geometric mean",
                   "wall-clock peak"], [], f"Speedup at each target (evaluations, and wall-clock seconds with "
                  f"everything the tuner does included); the paper: {PAPER_MEAN}x mean, {PAPER_PEAK}x peak, over its "
                  "own heuristics on its own problem. Wall clock '-': the record has no wall-clock ratio for that "
                  "comparison at that eps (the rows over grid and QMC search are derived here from two ratios "
                  "against random, in evaluations only)")
    seconds = result["summary"].get("speedup_seconds", {})
    for group in ("test", "ood"):
        for name, by_eps in s_all[group].items():
            if not any(k in name for k in ("ordinal", "oracle")):
                continue
            for eps, v in by_eps.items():
                w = seconds.get(group, {}).get(name, {}).get(eps)
                table.rows.append([group, name.replace("_", " "), eps,
                                   *(ratio(v[k]) for k in ("geomean", "peak", "worst")),
                                   ratio(w["geomean"]) if w else "-", ratio(w["peak"]) if w else "-"])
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
                      f"{result['seeds']} seeds), {source}; {recorded_commit(result, _landed())}")
    return s
