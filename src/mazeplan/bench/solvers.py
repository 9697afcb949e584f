"""The ``solvers`` suite: mazeplan's solvers against the peers and the BFS bound, size by size.

Every (case, entrant) runs in its own subprocess with a time limit, so a peer that hangs or
exhausts memory is reported with the reason and the suite goes on.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import subprocess
import sys
import tempfile
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np

from mazeplan.bench.cases import Case, default_cases
from mazeplan.bench.ours import OURS
from mazeplan.bench.peers import PEERS, why_not
from mazeplan.bench.solver_tables import markdown_table, ratio_lines, write_plot

DEFAULT_SIZES = [64, 128, 256, 512, 1024, 4096]
QUICK_SIZES = [32, 64]


def add_arguments(p: argparse.ArgumentParser) -> None:
    """Options of the suite."""
    p.add_argument("--sizes", type=int, nargs="+", help=f"grid sides (default {DEFAULT_SIZES})")
    p.add_argument("--quick", action="store_true", help=f"small sizes {QUICK_SIZES}, one run each")
    p.add_argument("--repeat", type=int, default=3, help="timed runs per entrant below 1024 (median reported; "
                   "default 3)")
    p.add_argument("--timeout", type=float, default=600.0, help="seconds per entrant and case (default 600)")
    p.add_argument("--peer-max-size", type=int, default=512, help="largest size the peers are run at (default 512)")
    p.add_argument("--toolbox-max-size", type=int, default=128,
                   help="largest size pymdptoolbox and mdptoolbox-hiive are run at (they build dense checks; "
                   "default 128)")
    p.add_argument("--paper-max-size", type=int, default=1024, help="largest size the paper's PI is run at "
                   "(default 1024)")
    p.add_argument("--only", nargs="+", help="run only these entrants")
    p.add_argument("--cases", nargs="+", help="run only these cases of the sizes (labels, e.g. 512-cost-oil-g1)")
    p.add_argument("--out", default="benchmarks/results", help="folder for solvers.json and solvers.png "
                   "(default benchmarks/results, relative to the current folder)")


def run(args: argparse.Namespace) -> int:
    """Run the suite, print the tables, write the JSON and the plot."""
    sizes = QUICK_SIZES if args.quick and not args.sizes else (args.sizes or DEFAULT_SIZES)
    rows: list[dict[str, Any]] = []
    for case in default_cases(sizes):
        if not args.cases or case.label in args.cases:
            rows.extend(run_case(case, args))
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    command = " ".join(["mazeplan", "bench", "solvers", *sys.argv[3:]])
    rows = merged(out / "solvers.json", rows, command)
    (out / "solvers.json").write_text(json.dumps({"commands": sorted({r["command"] for r in rows}), "rows": rows},
                                                 indent=1) + "\n")
    (out / "solvers.md").write_text(markdown_table(rows) + "\n\n" + "\n".join(ratio_lines(rows)) + "\n")
    print(markdown_table(rows))
    print()
    for line in ratio_lines(rows):
        print(line)
    with contextlib.suppress(ImportError):
        write_plot(rows, out / "solvers.png")
    print(f"\nwrote {out / 'solvers.json'}")
    return 1 if any(r.get("agree") is False for r in rows) else 0


def merged(path: Path, rows: list[dict[str, Any]], command: str) -> list[dict[str, Any]]:
    """This run's rows, and those of an earlier run at ``path`` for (case, entrant) pairs this run did
    not redo; each row keeps the command that produced it. Sorted by cells, then case, then entrant
    as listed."""
    for r in rows:
        r["command"] = command
    done = {(r["case"], r["entrant"]) for r in rows}
    old: list[dict[str, Any]] = []
    if path.exists():
        earlier = json.loads(path.read_text())
        old = [{"command": earlier.get("command", ""), **r} for r in earlier["rows"]
               if (r["case"], r["entrant"]) not in done]
    rank = {name: i for i, name in enumerate(list(OURS) + list(PEERS))}
    cases = list(dict.fromkeys(r["case"] for r in old + rows))
    return sorted(old + rows, key=lambda r: (r["cells"], cases.index(r["case"]), rank.get(r["entrant"], 99)))


def entrants(case: Case, args: argparse.Namespace) -> list[str]:
    """Who runs ``case``."""
    names = list(OURS) + list(PEERS)
    if args.only:
        names = [n for n in names if n in args.only]
    return names


def run_case(case: Case, args: argparse.Namespace) -> list[dict[str, Any]]:
    """All entrants on one case, then the agreement check against mazeplan's exact PI."""
    rows = []
    values: dict[str, np.ndarray] = {}
    n_states = int(case.maze().passable.sum())
    with tempfile.TemporaryDirectory() as tmp:
        for name in entrants(case, args):
            row: dict[str, Any] = {"case": case.label, **asdict(case), "entrant": name, "cells": case.size ** 2}
            reason = skip_reason(name, case, n_states, args)
            if reason:
                rows.append({**row, "status": "skipped", "reason": reason})
                continue
            repeat = 1 if args.quick or case.size >= 1024 or name not in OURS else args.repeat
            spec = json.dumps({"name": name, "case": asdict(case), "repeat": repeat})
            target = Path(tmp) / f"{name}.npy"
            try:
                done = subprocess.run([sys.executable, "-m", "mazeplan.bench.worker", spec, str(target)],
                                      capture_output=True, text=True, timeout=args.timeout)
            except subprocess.TimeoutExpired:
                rows.append({**row, "status": "timeout", "reason": f"past {args.timeout:g} s"})
                print(f"{case.label:18s} {name:18s} timeout", file=sys.stderr)
                continue
            if done.returncode != 0:
                tail = (done.stderr.strip().splitlines() or [f"exit code {done.returncode}"])[-1]
                rows.append({**row, "status": "failed", "reason": tail[:160]})
                print(f"{case.label:18s} {name:18s} failed: {tail[:100]}", file=sys.stderr)
                continue
            result = json.loads(done.stdout.strip().splitlines()[-1])
            if target.exists():
                values[name] = np.load(target)
            rows.append({**row, "status": "ok", **result})
            print(f"{case.label:18s} {name:18s} {result['total_s']:9.3f} s", file=sys.stderr)
    check_agreement(rows, values)
    return rows


def skip_reason(name: str, case: Case, n_states: int, args: argparse.Namespace) -> str | None:
    """Why ``name`` does not run ``case`` here."""
    if name in OURS:
        if name == "pi-paper" and case.size > args.paper_max_size:
            return f"paper's PI run up to {args.paper_max_size} (--paper-max-size)"
        return None
    if name.split("-")[0] in ("pymdptoolbox", "hiive") and case.size > args.toolbox_max_size:
        return f"toolboxes run up to {args.toolbox_max_size} (--toolbox-max-size)"
    if name != "bfs-bound" and case.size > args.peer_max_size:
        return f"peers run up to {args.peer_max_size} (--peer-max-size)"
    return why_not(name, case, n_states)


def check_agreement(rows: list[dict[str, Any]], values: dict[str, np.ndarray]) -> None:
    """Max ``|V - V_ref|`` on states the reference finds finite; -inf must match. The reference is
    mazeplan's exact PI (else VI). Agreement: within 1e-4 relative to ``max(1, max |V|)``."""
    ref_name = "pi-exact-goal" if "pi-exact-goal" in values else "vi" if "vi" in values else None
    if ref_name is None:
        return
    ref = values[ref_name]
    finite = np.isfinite(ref)
    scale = max(1.0, float(np.abs(ref[finite]).max(initial=0.0)))
    for row in rows:
        v = values.get(row["entrant"])
        if v is None or v.shape != ref.shape:
            continue
        same_inf = bool(np.array_equal(np.isfinite(v), finite))
        diff = float(np.abs(v[finite] - ref[finite]).max(initial=0.0))
        row["max_diff"] = diff
        row["agree"] = bool(same_inf and diff <= 1e-4 * scale)
        row["reference"] = ref_name
