"""Tables, goal ratios and the plot of the solvers suite (data first, thin renderer)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from mazeplan.bench.ours import OURS

_PEER_FAMILIES = ("mdpsolver", "scipy", "pymdptoolbox", "hiive")


def _fmt(x: Any, spec: str) -> str:
    return "" if x is None else format(x, spec)


def markdown_table(rows: list[dict[str, Any]]) -> str:
    """One line per (case, entrant): wall time, memory, iterations, agreement or why not run."""
    head = ("| case | entrant | total s | build s | solve s | peak MiB | B/cell | iter | max abs dV | agree |\n"
            "|---|---|---:|---:|---:|---:|---:|---:|---:|---|")
    lines = [head]
    for r in rows:
        if r["status"] != "ok":
            lines.append(f"| {r['case']} | {r['entrant']} | {r['status']}: {r.get('reason', '')} |||||||||")
            continue
        extra = r["peak_rss"] - r["base_rss"]
        agree = {True: "yes", False: "NO", None: ""}[r.get("agree")]
        lines.append(f"| {r['case']} | {r['entrant']} | {r['total_s']:.3f} | {r['build_s']:.3f} | {r['solve_s']:.3f} "
                     f"| {r['peak_rss'] / 2**20:.0f} | {extra / r['cells']:.0f} | {_fmt(r.get('iterations'), 'd')} "
                     f"| {_fmt(r.get('max_diff'), '.1e')} | {agree} |")
    return "\n".join(lines)


def goal_ratios(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Per case: each of mazeplan's entrants against the fastest peer and the BFS bound measured in
    the same run (rows kept from an earlier run are compared only with rows of that run)."""
    out = []
    for case in dict.fromkeys(r["case"] for r in rows):
        for r in rows:
            if r["case"] != case or r["status"] != "ok" or r["entrant"] not in OURS:
                continue
            ok = [p for p in rows if p["case"] == case and p["status"] == "ok" and p.get("command") == r.get("command")]
            peers = [p for p in ok if p["entrant"].split("-")[0] in _PEER_FAMILIES]
            fastest = min(peers, key=lambda p: p["total_s"], default=None)
            bfs = next((p for p in ok if p["entrant"] == "bfs-bound"), None)
            out.append({"case": case, "entrant": r["entrant"], "total_s": r["total_s"],
                        "fastest_peer": fastest["entrant"] if fastest else None,
                        "speedup_vs_fastest_peer": fastest["total_s"] / r["total_s"] if fastest else None,
                        "times_bfs_search": r["total_s"] / bfs["solve_s"] if bfs else None,
                        "times_bfs_build_and_search": r["total_s"] / bfs["total_s"] if bfs else None})
    return out


def ratio_lines(rows: list[dict[str, Any]]) -> list[str]:
    """The goal ratios as text lines."""
    lines = []
    for g in goal_ratios(rows):
        parts = [f"{g['case']:18s} {g['entrant']:18s} {g['total_s']:9.3f} s"]
        if g["speedup_vs_fastest_peer"] is not None:
            parts.append(f"{g['speedup_vs_fastest_peer']:8.1f}x faster than {g['fastest_peer']}")
        if g["times_bfs_search"] is not None:
            parts.append(f"{g['times_bfs_search']:6.1f}x the BFS search ({g['times_bfs_build_and_search']:.1f}x BFS "
                         "build + search)")
        lines.append("  ".join(parts))
    return lines


def plot_data(rows: list[dict[str, Any]]) -> dict[str, dict[str, list[tuple[int, float]]]]:
    """kind-gamma -> entrant -> [(cells, total seconds)] of the runs that finished."""
    data: dict[str, dict[str, list[tuple[int, float]]]] = {}
    for r in rows:
        if r["status"] == "ok":
            data.setdefault(f"{r['kind']}, gamma {r['gamma']:g}", {}).setdefault(r["entrant"], []).append(
                (r["cells"], r["total_s"]))
    return data


def write_plot(rows: list[dict[str, Any]], path: Path) -> None:
    """Wall time against cells, one panel per kind of case."""
    from matplotlib.figure import Figure

    data = plot_data(rows)
    fig = Figure(figsize=(5 * max(len(data), 1), 4.2))
    axes = fig.subplots(1, max(len(data), 1), squeeze=False)[0]
    for ax, (title, series) in zip(axes, data.items()):
        for name, pts in sorted(series.items()):
            xs, ys = zip(*sorted(pts))
            ax.loglog(xs, ys, marker="o", linestyle="-" if name in OURS else "--", label=name)
        ax.set_title(title)
        ax.set_xlabel("cells")
        ax.set_ylabel("wall time, build + solve (s)")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
