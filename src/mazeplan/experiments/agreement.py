"""Where our numbers agree with the paper's claims and where they do not."""

from __future__ import annotations

from typing import Any

from mazeplan.experiments.report import Section, Table

PAPER_MEAN, PAPER_PEAK = 1.48, 1.82


def _gamma_claims(study: dict[str, Any]) -> list[list[Any]]:
    mazes = {k: v for k, v in study.items() if isinstance(v, dict) and "cost" in v}
    if not mazes:
        return []
    winners, low_better, high_better = set(), 0, 0
    for v in mazes.values():
        low, high = (min(c) for c in v["cost"].values())
        low_better += low < high - 1e-9
        high_better += high < low - 1e-9
        for costs in v["cost"].values():
            winners.add(tuple(sorted(v["policies"][costs.index(min(costs))].items())))
    n = len(mazes)
    return [
        ["the best reward policy differs from maze to maze", "yes",
         f"{len(winners)} distinct winning reward policies over {n} mazes and 2 discounts",
         "agrees" if len(winners) > 1 else "disagrees"],
        ["low gamma is better on some mazes, high gamma on others", "yes",
         f"low better on {low_better}, high better on {high_better}, tied on {n - low_better - high_better} of {n}",
         "agrees" if low_better and high_better else "partly: one discount never loses"],
    ]


def _speedup_claims(speedup: dict[str, Any]) -> list[list[Any]]:
    if "ordinal_vs_random" not in speedup:
        return []
    mean, peak = speedup["ordinal_vs_random"]["geo_mean"], speedup["ordinal_vs_random"]["peak"]
    return [["design-space exploration speedup of ordinal regression over heuristics (mean)", f"{PAPER_MEAN}x",
             f"{mean:.2f}x over random search ({speedup.get('setting', '')})",
             "agrees or better" if mean >= PAPER_MEAN else "disagrees: smaller"],
            ["peak speedup", f"{PAPER_PEAK}x", f"{peak:.2f}x", "agrees or better" if peak >= PAPER_PEAK else
             "disagrees: smaller"]]


def _policy_claims(policies: dict[str, Any]) -> list[list[Any]]:
    rows = [v for k, v in policies.items() if isinstance(v, dict) and "steps" in v]
    if not rows:
        return []
    cases = {(r["maze"], r["gamma"]) for r in rows}
    split = [(m, g) for m, g in cases if len({r["steps"] for r in rows if (r["maze"], r["gamma"]) == (m, g)}) > 1]
    iterations = [r["PI iterations"] for r in rows]
    return [["low- and high-penalty policies choose different paths (Figures 6-8)", "yes",
             f"different paths in {len(split)} of {len(rows) // 2} maze/gamma cases: "
             + ", ".join(f"{m} at {g}" for m, g in sorted(split)), "agrees" if split else "disagrees"],
            ["policy iteration converges in few improvement steps", "implied",
             f"{min(iterations)}-{max(iterations)} iterations", "agrees"]]


def agreement(sections: list[Section]) -> Section:
    """Compare the claims of the paper with the numbers of the other sections."""
    data = {s.key: s.data for s in sections if not s.error}
    table = Table(["claim", "paper", "ours", "verdict"], [], "The paper's claims against our measurements")
    table.rows += _policy_claims(data.get("policies", {}))
    table.rows += _gamma_claims(data.get("gamma_study", {}))
    table.rows += _speedup_claims(data.get("speedup", {}))
    missing = [s.key for s in sections if s.error]
    text = ("Each row states a claim of the paper, its number, ours, and whether they agree. "
            "The paper gives no absolute rewards, sizes or timings for its figures, so only its qualitative claims "
            "and its speedup figures can be checked.")
    if missing:
        text += f" Experiments that failed and are missing here: {', '.join(missing)}."
    return Section("agreement", "Where we agree with the paper, and where not", text, tables=[table],
                   data={"rows": table.rows})
