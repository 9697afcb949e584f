"""What the tuner benchmark's runs sum up to, and its Markdown tables.

- :func:`summarise`: per maze and strategy the median evaluations and seconds to each target, and
  the speedups over random and TPE per group of mazes (the record's ``summary``, what the paper's
  speedup section reads);
- :func:`drawn_summary`: per maze and per suite and stratum, speedups with bootstrap 90 %
  intervals, aRT, runtime ECDFs, regret at budgets 8-64, the best peer and the oracle (the
  result's ``drawn``), and its tables (:func:`summary_table`, :func:`maze_table`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from mazeplan.bench.tuner.runs import EPSILONS
from mazeplan.bench.tuner.stats import BUDGETS, art, ecdf, geomean_interval, log_grid, regret_at

#: The target the headline figures use (within 1 % of the best).
EPS = "0.01"
#: The strategy the report is about; every other one is a peer.
OURS = "ordinal"


def _median(values: Sequence[float | None], cap: float) -> tuple[float, bool]:
    """Median with censored runs (None) counted as ``cap``; whether the median itself is censored."""
    xs = sorted(cap if v is None else v for v in values)
    return float(np.median(xs)), sum(v is None for v in values) >= len(values) / 2


def geo(ratios: Sequence[float]) -> dict[str, Any]:
    """Geometric mean, peak and worst of per-maze ratios."""
    return {"geomean": round(math.exp(float(np.mean(np.log(ratios)))), 3), "peak": round(max(ratios), 3),
            "worst": round(min(ratios), 3), "per_maze": [round(r, 3) for r in ratios]}


def summarise(per_maze: list[dict[str, Any]], groups: Mapping[str, Sequence[str]]) -> dict[str, Any]:
    """Medians per maze and strategy; speedups of each strategy over random and TPE and of the oracle
    over random, per group of mazes, with geometric means and peaks: ``speedup`` in evaluations,
    ``speedup_seconds`` in wall-clock seconds (group -> comparison -> eps -> figures)."""
    summary: dict[str, Any] = {"mazes": {}, "speedup": {}, "speedup_seconds": {}}
    for m in per_maze:
        row: dict[str, Any] = {"targets": m["oracle"]["targets"]}
        for s, runs in m["runs"].items():
            row[s] = {}
            for e in map(str, EPSILONS):
                evals, censored = _median([r["evals"][e] for r in runs], m["caps"][s])
                secs, _ = _median([r["seconds"][e] for r in runs], math.inf)
                row[s][e] = {"median_evals": evals, "censored": censored,
                             "median_seconds": None if math.isinf(secs) else round(secs, 5)}
        row["oracle"] = {e: {"median_evals": 1.0, "censored": False, "median_seconds": m["oracle"]["seconds"][e]}
                         for e in map(str, EPSILONS)}
        summary["mazes"][m["maze"]] = row
    strategies = [*per_maze[0]["runs"], "oracle"]
    pairs = [(s, b) for s in strategies for b in ("random", "tpe")
             if s != b and b in per_maze[0]["runs"] and not (s == "oracle" and b != "random")]
    for group, names in groups.items():
        rows = [summary["mazes"][n] for n in names]
        for out_key, key in (("speedup", "median_evals"), ("speedup_seconds", "median_seconds")):
            out: dict[str, Any] = {}
            for s, base in pairs:
                for e in map(str, EPSILONS):
                    if rows and all(r[base][e][key] is not None and r[s][e][key] is not None for r in rows):
                        out.setdefault(f"{s}_vs_{base}", {})[e] = geo([r[base][e][key] / r[s][e][key] for r in rows])
            summary[out_key][group] = out
    return summary


def maze_figures(m: Mapping[str, Any], eps: str = EPS) -> dict[str, Any]:
    """One maze's figures per strategy (from its runs with their regret traces): median evaluations
    to ``eps`` (a missed run counted at its cap), whether that median is censored, aRT, the share of
    runs within ``eps`` by 16 evaluations, and the median regret at :data:`BUDGETS`; the oracle's
    beside them, and the best peer (smallest median)."""
    out: dict[str, Any] = {}
    for s, runs in m["runs"].items():
        evals = [r["evals"][eps] for r in runs]
        cap = m["caps"][s]
        xs = sorted(cap if e is None else e for e in evals)
        out[s] = {"median": float(np.median(xs)), "censored": sum(e is None for e in evals) >= len(evals) / 2,
                  "art": round(art(evals, cap), 2), "within_16": round(sum(e is not None and e <= 16 for e in evals)
                                                                     / len(evals), 4),
                  "regret": {str(b): round(float(np.median([regret_at(r["regret"], b) for r in runs])), 5)
                             for b in BUDGETS}}
    out["oracle"] = {"median": 1.0, "censored": False, "art": 1.0, "within_16": 1.0,
                     "regret": {str(b): 0.0 for b in BUDGETS}}
    peers = [s for s in m["runs"] if s != OURS]
    if peers:
        out["best_peer"] = min(peers, key=lambda s: out[s]["median"])
    return out


def _ratio_block(rows: Sequence[Mapping[str, Any]], num: str, den: str) -> dict[str, Any] | None:
    """Geometric mean (90 % interval), worst and per-maze values of ``rows[num] / rows[den]`` medians
    (``num`` may be ``best_peer``)."""
    ratios = []
    for r in rows:
        top = r[r[num]]["median"] if num == "best_peer" else r[num]["median"]
        ratios.append(top / r[den]["median"])
    if not ratios:
        return None
    return {**geomean_interval(ratios), "worst": round(min(ratios), 3), "peak": round(max(ratios), 3),
            "below_0.8": sum(x < 0.8 for x in ratios), "per_maze": [round(x, 3) for x in ratios]}


def group_summary(per_maze: Sequence[Mapping[str, Any]], figures: Mapping[str, Mapping[str, Any]],
                  names: Sequence[str], eps: str = EPS) -> dict[str, Any]:
    """The figures of one group of mazes (a suite's stratum): per strategy, speedup over random and
    (ordinal) over the best peer, aRT ratio over random, pooled regret at budgets, share within
    ``eps`` at 16, and the pooled runtime ECDF; the oracle ceiling beside them."""
    rows = [figures[n] for n in names]
    runs = {m["maze"]: m for m in per_maze if m["maze"] in names}
    if not rows:
        return {"mazes": 0}
    strategies = [s for s in rows[0] if s not in ("best_peer",)]
    out: dict[str, Any] = {"mazes": len(rows), "strategies": {}}
    for s in strategies:
        entry: dict[str, Any] = {}
        if s != "random":
            entry["over_random"] = _ratio_block(rows, "random", s)
            arts = [r["random"]["art"] / r[s]["art"] for r in rows if math.isfinite(r[s]["art"])
                    and math.isfinite(r["random"]["art"])]
            entry["art_over_random"] = geomean_interval(arts) if arts else None
        if s == OURS and "best_peer" in rows[0]:
            entry["over_best_peer"] = _ratio_block(rows, "best_peer", s)
            ceiling = _ratio_block(rows, "random", "oracle")
            ours = entry["over_random"]
            entry["share_of_oracle_log_speedup"] = round(math.log(ours["geomean"]) / math.log(ceiling["geomean"]), 3) \
                if ceiling and ceiling["geomean"] > 1 else None
        pooled = [r for n in names for r in runs[n]["runs"].get(s, [])] if s != "oracle" else []
        entry["within_16"] = round(float(np.mean([r[s]["within_16"] for r in rows])), 4)
        entry["regret_median"] = {str(b): round(float(np.median([regret_at(r["regret"], b) for r in pooled])), 5)
                                  for b in BUDGETS} if pooled else {str(b): 0.0 for b in BUDGETS}
        entry["regret_mean"] = {str(b): round(float(np.mean([regret_at(r["regret"], b) for r in pooled])), 5)
                                for b in BUDGETS} if pooled else {str(b): 0.0 for b in BUDGETS}
        grid = log_grid(10800)
        entry["ecdf"] = {"evals": grid, "share": ecdf([r["evals"][eps] for r in pooled], grid) if pooled
                         else [1.0] * len(grid)}
        out["strategies"][s] = entry
    return out


def drawn_summary(per_maze: Sequence[Mapping[str, Any]], suites: Mapping[str, Sequence[Mapping[str, Any]]],
                  eps: str = EPS) -> dict[str, Any]:
    """Figures per maze, and per suite and stratum (``all``, ``hard``); ``suites`` maps a suite to
    its drawn records (:func:`~mazeplan.bench.tuner.drawn.build_suite`: name, stratum...)."""
    figures = {m["maze"]: maze_figures(m, eps) for m in per_maze}
    groups: dict[str, Any] = {}
    for suite, records in suites.items():
        names = [r["maze"] for r in records if r["maze"] in figures]
        hard = [r["maze"] for r in records if r["maze"] in figures and r["stratum"] == "hard"]
        groups[suite] = {"all": group_summary(per_maze, figures, names, eps),
                         "hard": group_summary(per_maze, figures, hard, eps)}
    return {"eps": eps, "mazes": figures, "groups": groups}


def _interval(block: Mapping[str, Any] | None) -> str:
    if not block:
        return ""
    return f"{block['geomean']}x [{block['low']}, {block['high']}]"


def summary_table(summary: Mapping[str, Any]) -> str:
    """One row per suite, stratum and strategy: speedup over random (90 % interval), worst maze,
    mazes below 0.8x, over the best peer, aRT ratio, within 1 % at 16, regret at 8/16/32/64."""
    lines = ["| suite | stratum | mazes | strategy | over random (90 % CI) | worst | < 0.8x | over best peer (90 % CI) "
             "| aRT over random | within 1 % at 16 | median regret at 8 / 16 / 32 / 64 |",
             "|---|---|---:|---|---|---:|---:|---|---|---:|---|"]
    for suite, strata in summary["groups"].items():
        for stratum, g in strata.items():
            for s, e in g.get("strategies", {}).items():
                over = e.get("over_random")
                regret = " / ".join(f"{e['regret_median'][str(b)]:.3g}" for b in BUDGETS)
                lines.append(f"| {suite} | {stratum} | {g['mazes']} | {s} | {_interval(over)} "
                             f"| {over['worst'] if over else ''} | {over['below_0.8'] if over else ''} "
                             f"| {_interval(e.get('over_best_peer'))} | {_interval(e.get('art_over_random'))} "
                             f"| {e['within_16']:.2f} | {regret} |")
    return "\n".join(lines)


def maze_table(summary: Mapping[str, Any], records: Mapping[str, Sequence[Mapping[str, Any]]]) -> str:
    """Per maze: kind, world, stratum, points within 1 %, median evaluations of each strategy
    (> censored), the best peer, ordinal over random and over the best peer."""
    mazes = summary["mazes"]
    strategies = [s for s in next(iter(mazes.values())) if s not in ("best_peer", "oracle")]
    lines = ["| suite | maze | world | stratum | within 1 % | " + " | ".join(strategies) + " | best peer "
             "| ordinal / random | ordinal / best peer |", "|---|---|---|---|---:|" + "---:|" * len(strategies)
             + "---|---:|---:|"]
    for suite, recs in records.items():
        for rec in recs:
            row = mazes.get(rec["maze"])
            if row is None:
                continue
            cells = [f"{'>' if row[s]['censored'] else ''}{row[s]['median']:g}" for s in strategies]
            peer = row.get("best_peer", "")
            ours = row.get(OURS)
            ratio = f"{row['random']['median'] / ours['median']:.2f}" if ours else ""
            vs_peer = f"{row[peer]['median'] / ours['median']:.2f}" if ours and peer else ""
            share = rec["figures"].get("share_1pct", "")
            lines.append(f"| {suite} | {rec['maze']} | {'CLI default' if rec['default_world'] else 'site'} "
                         f"| {rec['stratum']} | {share} | " + " | ".join(cells) + f" | {peer} | {ratio} | {vs_peer} |")
    return "\n".join(lines)
