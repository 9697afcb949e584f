"""Design-space exploration speedup: ordinal regression against random, grid and TPE search."""

from __future__ import annotations

import math
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from mazeplan.experiments.agreement import PAPER_MEAN, PAPER_PEAK
from mazeplan.experiments.config import PaperConfig
from mazeplan.experiments.numbers import ratio
from mazeplan.experiments.report import Section, Table
from mazeplan.plot.curves import regret_figure
from mazeplan.provenance import commit_exists, commit_on_main, landed_on_main

#: The ground-truth cache of a rerun (the drawn suites' tables: exhaustive on the test and out-of-distribution mazes).
CACHE = Path("benchmarks/tuner/v2")


def _benchmark(config: PaperConfig) -> tuple[dict[str, Any], str]:
    """The tuner benchmark's record and where it comes from: rerun on the drawn suites with the shipped model
    (the full run), or the record shipped in the package (the quick run)."""
    from mazeplan.bench.tuner.record import RECORD_FILE, load_record, record, rule_of

    if config.rerun_tuner_benchmark:
        from mazeplan.bench.tuner.benchmark import run_benchmark
        from mazeplan.tune.ordinal.model import default_model

        with tempfile.TemporaryDirectory() as tmp:
            result = run_benchmark(CACHE, Path(tmp) / "tuner.json", seeds=config.tuner_seeds, progress=False,
                                   model=default_model())
        return record(result), f"rerun now with {config.tuner_seeds} seeds on {rule_of(result)}, the shipped model"
    rec = load_record()
    return rec, f"the recorded run shipped in the package (mazeplan/data/{RECORD_FILE}), on {rule_of(rec)}"


def seeds_text(result: dict[str, Any]) -> str:
    """How many seeds each strategy of a benchmark record ran.

    Example:
        >>> seeds_text({"seeds": 20}), seeds_text({"seeds": 30, "peer_seeds": {"qmc": 10, "tpe": 10}})
        ('20 seeds per strategy', '30 seeds per strategy (10 for qmc, tpe)')
    """
    peers: dict[int, list[str]] = {}
    for name, n in result.get("peer_seeds", {}).items():
        peers.setdefault(int(n), []).append(name)
    extra = "; ".join(f"{n} for {', '.join(names)}" for n, names in peers.items() if n != result["seeds"])
    return f"{result['seeds']} seeds per strategy" + (f" ({extra})" if extra else "")


def _landed() -> str | None:
    """The commit of main that holds the shipped benchmark record."""
    from mazeplan.bench.tuner.record import RECORD_FILE

    return landed_on_main(Path(__file__).resolve().parents[1] / "data" / RECORD_FILE)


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


@dataclass(frozen=True)
class Speedup:
    """A speedup (baseline's median evaluations / the strategy's) that may be a bound: a median capped by its
    strategy's budget (censored) is only a lower bound on that strategy's evaluations.

    Attributes:
        value: The ratio of the medians as recorded (capped medians at their cap).
        bound: "" (exact), ">=" (the baseline's median is censored: the true speedup is at least this), "<="
            (the strategy's is), or "?" (both: no ratio).
    """

    value: float
    bound: str = ""

    def __str__(self) -> str:
        return "-" if self.bound == "?" else ratio(self.value, self.bound)


def _bound(bounds: Sequence[str]) -> str:
    """The bound of a product or mean of ratios with these bounds."""
    kinds = set(bounds) - {""}
    return "" if not kinds else kinds.pop() if len(kinds) == 1 and "?" not in kinds else "?"


def maze_speedup(row: dict[str, Any], strategy: str, baseline: str, eps: str) -> Speedup:
    """One maze's speedup of ``strategy`` over ``baseline`` at ``eps`` from the unrounded median evaluations of
    the record (``summary.mazes``), with its bound.

    Example:
        >>> row = {"tpe": {"0.0": {"median_evals": 400.0, "censored": True}},
        ...        "ordinal": {"0.0": {"median_evals": 16.0, "censored": False}}}
        >>> str(maze_speedup(row, "ordinal", "tpe", "0.0"))
        '>= 25x'
    """
    b, a = row[baseline][eps], row[strategy][eps]
    bound = "?" if a["censored"] and b["censored"] else ">=" if b["censored"] else "<=" if a["censored"] else ""
    return Speedup(float(b["median_evals"]) / float(a["median_evals"]), bound)


def summarise_speedups(per_maze: Sequence[Speedup]) -> dict[str, Speedup]:
    """Geometric mean, peak and worst over the mazes, each a bound when a censored maze enters it (the geometric
    mean of bounds in one direction is a bound in that direction; mixed directions give no number)."""
    ok = [x for x in per_maze if x.bound != "?"]
    if not ok:
        return {k: Speedup(math.nan, "?") for k in ("geomean", "peak", "worst")}
    mean = Speedup(math.exp(sum(math.log(x.value) for x in ok) / len(ok)),
                   _bound([x.bound for x in per_maze]))
    peak, worst = max(ok, key=lambda x: x.value), min(ok, key=lambda x: x.value)
    return {"geomean": mean, "peak": peak, "worst": worst}


def speedup(config: PaperConfig) -> Section:
    """The speedup table with the paper's figures beside ours, and the anytime curves."""
    result, source = _benchmark(config)
    s_all = result["summary"]["speedup"]
    n_test = len(result["test"])
    mazes = result["summary"]["mazes"]
    groups = {"test": result["test"], "ood": result["ood"]}
    strategies = [k for k in mazes[result["test"][0]] if k != "targets"]
    eps_all = [str(e) for e in result["epsilons"]]
    # every ratio computed once, here, from the record's unrounded per-maze medians, censored ones as bounds
    bounded = {g: {f"{a}_vs_{b}": {e: [maze_speedup(mazes[m], a, b, e) for m in names] for e in eps_all}
                   for a, b in [("ordinal", x) for x in strategies if x not in ("ordinal", "oracle")]
                   + [("oracle", "random"), ("grid", "random")]}
               for g, names in groups.items()}
    for g, by in bounded.items():  # what the agreement rows read: the same numbers
        for name, per_eps in by.items():
            s_all[g][name] = {e: {**{k: v.value for k, v in summarise_speedups(xs).items()},
                                  "bounds": {k: v.bound for k, v in summarise_speedups(xs).items()},
                                  "per_maze": [x.value for x in xs], "per_maze_bounds": [x.bound for x in xs]}
                              for e, xs in per_eps.items()}
    s = Section("speedup", "Design-space exploration speedup (ordinal regression against heuristics)",
                f"Speedup = median evaluations of the baseline to reach the target / median evaluations of the "
                f"strategy, over {seeds_text(result)}, on {n_test} held-out test mazes (and "
                "out-of-distribution mazes), with the target 'within eps of the best' of "
                f"an exhaustive ground truth ({result['space_points']} design points per maze). Source: {source}. "
                f"The paper reports {PAPER_MEAN}x on average and {PAPER_PEAK}x at peak over heuristics; the oracle "
                "row is a strategy whose first evaluation always hits the target, the most any strategy can get here.")
    table = Table(["mazes", "comparison", "eps", "geometric mean", "peak", "worst", "wall-clock geometric mean",
                   "wall-clock peak"], [], f"Speedup at each target (evaluations, and wall-clock seconds with "
                  f"everything the tuner does included); the paper: {PAPER_MEAN}x mean, {PAPER_PEAK}x peak, over its "
                  "own heuristics on its own problem. Wall clock '-': the record has no wall-clock ratio for that "
                  "comparison at that eps (the rows over grid and QMC search are derived here from two ratios "
                  "against random, in evaluations only). Every ratio is computed from the record's per-maze median "
                  "evaluations; a median capped by its strategy's budget ("
                  + ", ".join(f"{k.upper()} {v:,}" for k, v in result.get("caps", {}).items())
                  + " evaluations) is censored, and a ratio that uses one is a bound: '>=' where the baseline was "
                  "capped, '<=' where the strategy was, '-' where both were; a mean over mazes with bounds in one "
                  "direction is a bound in that direction")
    seconds = result["summary"].get("speedup_seconds", {})
    for group, by in bounded.items():
        for name, per_eps in by.items():
            if name == "grid_vs_random":
                continue
            for eps, xs in per_eps.items():
                w = seconds.get(group, {}).get(name, {}).get(eps)
                summary = summarise_speedups(xs)
                table.rows.append([group, name.replace("_", " "), eps,
                                   *(str(summary[k]) for k in ("geomean", "peak", "worst")),
                                   ratio(w["geomean"]) if w else "-", ratio(w["peak"]) if w else "-"])
    censored = sum(x.bound != "" for by in bounded.values() for name, per in by.items() if name != "grid_vs_random"
                   for xs in per.values() for x in xs)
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
                      f"{seeds_text(result)}), {source}; {recorded_commit(result, _landed())}")
    s.data["censored ratios"] = censored
    return s
