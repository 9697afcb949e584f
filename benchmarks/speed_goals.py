"""Issue 30's open speed goals, every row measured in one run, each beside its peer in the same run.

The rows, their cases and their peers are fixed here, before any run, from the issue's table:

| row | ours | peer | goal |
|---|---|---|---|
| pi-512-cost-oil-g0.99 / -g1 | exact PI (the default solver), model build included | plain scipy.sparse VI | >= 20x |
| vi-512-cost-oil-g0.99 / -g1 | mazeplan's VI, model build included | the same scipy VI runs | >= 10x |
| solve-512-end-to-end | ``mazeplan solve`` (fresh process: start-up, read, build, solve, report) | scipy VI | >= 20x |
| startup-solve-64 | ``mazeplan solve`` on 64 x 64 | ``python -c "import numpy"`` | <= 3x every run |
| tune-budget-16-48 | ``mazeplan tune --budget 16`` on 48 x 48 (5 mazes) | (seconds) | <= 1.0 s |
| pi-4096-oil-g0.99 | exact PI, build included | (seconds) | <= 60 s |
| loitering-512 | exact PI with SciPy's SuperLU alone | the faster of scipy VI and scipy exact PI | >= 8x |
| batch-64-256-oil | ``solve_batch`` of 64 design points, default solver | the 64 one by one | >= 3x |
| two-cores-* | ``NUMBA_NUM_THREADS=2`` | ``NUMBA_NUM_THREADS=1`` (batch; 1024 x 1024 solve) | >= 1.7x |

The solver cases are :class:`mazeplan.bench.cases.Case` (seeded random mazes: 25 % walls, 10 % oil);
the 64 x 64 and 48 x 48 mazes are ``mazeplan generate multi-modal`` at seeds 0 (and 1-4 for tuning),
as in ``benchmarks/startup.py``. Solver entrants run in their own process through the benchmark worker
(``python -m mazeplan.bench.worker``: a 16 x 16 warm-up, then ``--repeat`` timed runs of build + solve);
commands run in fresh processes, in turns with their peer. Every row reports medians and the worst run.

Usage (alone on an idle machine, under the benchmarks' lock)::

    flock /tmp/mazeplan-bench.lock .venv/bin/python benchmarks/speed_goals.py [--repeat 3] [--only GROUP ...] [--seed K]

``--seed K`` draws every maze of the rows by the same rule with another seed (held-out cases: a claim must hold on
them too); write those runs to their own ``--out``.

Writes ``benchmarks/results/speed_goals.{json,md}``: each row names its run (the command, the commit measured, the
load before and after); with ``--only``, the rows of the other groups are kept from the file as they were.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import asdict
from pathlib import Path
from typing import Any

from mazeplan.bench.cases import Case

PI, VI, SUPERLU = "pi-exact-goal", "vi", "pi-exact-scipy"
BATCH_SIZE, BATCH_POINTS = 256, 64
TUNE_MAZES = 5


def cases(seed: int) -> dict[str, Any]:
    """The rows' solver cases, their random mazes drawn with ``seed`` (0: the suite's; others held out)."""
    def case(*args: Any, **kw: Any) -> Case:
        return Case(*args, **kw, seed=seed)

    return {"cost": [case(512, "oil", g, 1e-8, slip=0.1, cost=True) for g in (0.99, 1.0)],
            "end_to_end": case(512, "oil", 0.99, 1e-6, slip=0.1),  # the CLI's defaults: goal +200, theta 1e-6
            "loitering": case(512, "slip", 0.99, 1e-8, slip=0.1), "large": case(4096, "oil", 0.99, 1e-6, slip=0.2),
            "two_cores": case(1024, "oil", 0.99, 1e-6, slip=0.2),
            "batch": case(BATCH_SIZE, "oil", 0.99, 1e-8, slip=0.2)}


def worker(name: str, case: Case, repeat: int, env: dict[str, str] | None = None) -> dict[str, Any]:
    """Entrant ``name`` on ``case`` in its own process: the worker's JSON (median and every run's seconds)."""
    spec = json.dumps({"name": name, "case": asdict(case), "repeat": repeat})
    with tempfile.TemporaryDirectory() as tmp:
        done = subprocess.run([sys.executable, "-m", "mazeplan.bench.worker", spec, f"{tmp}/v.npy"], check=True,
                              capture_output=True, text=True, env={**os.environ, **(env or {})})
    out = json.loads(done.stdout.strip().splitlines()[-1])
    print(f"  {case.label:18s} {name:16s} {' '.join(f'{s:.3f}' for s in out['runs_s'])} s", file=sys.stderr)
    return out


def timed(argv: list[str], check: bool = True) -> float:
    """Wall seconds of ``argv`` in a fresh process (``check``: its exit code must be 0)."""
    t0 = time.perf_counter()
    subprocess.run(argv, check=check, capture_output=True)
    return time.perf_counter() - t0


def in_turns(commands: dict[str, list[str]], repeat: int) -> dict[str, list[float]]:
    """Each command run once untimed, then ``repeat`` timed turns of all of them (load drifts hit all alike)."""
    for argv in commands.values():
        subprocess.run(argv, check=True, capture_output=True)
    times: dict[str, list[float]] = {name: [] for name in commands}
    for _ in range(repeat):
        for name, argv in commands.items():
            times[name].append(timed(argv))
    return times


def row(name: str, goal: str, ours: list[float], peer: list[float] | None, met: Callable[[dict[str, Any]], bool],
        floor: bool = False, **extra: Any) -> dict[str, Any]:
    """One row: medians, the speed-up of medians (peer / ours) and the worst run's (slowest of ours against the
    fastest peer); with ``floor``, the peer is a floor and the ratio is ours / peer, the worst run by run."""
    r: dict[str, Any] = {"row": name, "goal": goal, "ours_s": ours, "ours_median_s": statistics.median(ours), **extra}
    if peer is not None and floor:
        r.update(floor=True, peer_s=peer, peer_median_s=statistics.median(peer),
                 ratio=statistics.median(ours) / statistics.median(peer),
                 worst_ratio=max(o / p for o, p in zip(ours, peer)))
    elif peer is not None:
        r.update(peer_s=peer, peer_median_s=statistics.median(peer),
                 ratio=statistics.median(peer) / statistics.median(ours), worst_ratio=min(peer) / max(ours))
    r["met"] = met(r)
    print(f"{name:26s} {format_row(r)}", file=sys.stderr)
    return r


def format_row(r: dict[str, Any]) -> str:
    """The row's figures in words."""
    text = f"ours {r['ours_median_s']:.3f} s"
    if "ratio" in r:
        text += f", peer {r['peer_median_s']:.3f} s: {r['ratio']:.2f}x (worst run {r['worst_ratio']:.2f}x)"
    return text + f"; goal {r['goal']}: {'met' if r['met'] else 'NOT met'}"


def solver_rows(repeat: int, folder: Path, seed: int) -> list[dict[str, Any]]:
    """Exact PI and VI against scipy VI on the 512 x 512 expected-cost cases."""
    rows = []
    for case in cases(seed)["cost"]:
        peer = worker("scipy-vi", case, repeat)["runs_s"]
        for name, target in ((PI, 20.0), (VI, 10.0)):
            label = f"{'pi' if name == PI else 'vi'}-{case.label}"
            rows.append(row(label, f">= {target:g}x", worker(name, case, repeat)["runs_s"], peer,
                            lambda r, t=target: r["worst_ratio"] >= t))
    return rows


def end_to_end_rows(repeat: int, folder: Path, seed: int) -> list[dict[str, Any]]:
    """``mazeplan solve`` on the 512 x 512 oil maze, a fresh process each run, against scipy VI's build + solve."""
    from mazeplan.formats.text import format_text

    case = cases(seed)["end_to_end"]
    maze = folder / "m512.txt"
    maze.write_text(format_text(case.maze()))
    argv = [sys.executable, "-m", "mazeplan.cli", "solve", str(maze), "--slip", "oil=0.1", "--gamma", "0.99",
            "--json"]
    # exit code 1 where the start loiters, which is the answer: not checked; the first run warms the caches
    ours = [timed(argv, check=False) for _ in range(repeat + 1)][1:]
    peer = worker("scipy-vi", case, repeat)["runs_s"]
    parts = [json.loads(subprocess.run([sys.executable, "-c", PHASES.format(maze=str(maze))], check=True,
                                       capture_output=True, text=True).stdout) for _ in range(repeat)]
    phases = {name: statistics.median(p[name] for p in parts) for name in parts[0]}
    return [row("solve-512-end-to-end", ">= 20x", ours, peer, lambda r: r["worst_ratio"] >= 20.0, phases_s=phases)]


#: Where one ``mazeplan solve`` of the end-to-end row spends its time, phase by phase in one process (the same
#: calls as the command): the imports, the first solve (numba's start-up and its cached kernels' load
#: included), the same solve again (warm: the solver's own work), the arrival figures and the hidden-goal check.
PHASES = """
import json, time
t0 = time.perf_counter()
from mazeplan.dynamics import Dynamics
from mazeplan.formats.loading import load_maze
from mazeplan.planning import plan
from mazeplan.rewards import RewardPolicy
from mazeplan.solve.hidden import hidden_goal
t1 = time.perf_counter()
maze = load_maze({maze!r})
args = (maze, RewardPolicy(), Dynamics(slip={{"oil": 0.1}}), 0.99)
t2 = time.perf_counter()
first = plan(*args)
t3 = time.perf_counter()
again = plan(*args)
t4 = time.perf_counter()
first.arrival
t5 = time.perf_counter()
hidden_goal(first.mdp, first.solution)
t6 = time.perf_counter()
print(json.dumps({{"imports": t1 - t0, "read": t2 - t1, "first_plan": t3 - t2, "warm_plan": t4 - t3,
                  "arrival": t5 - t4, "hidden_goal": t6 - t5}}))
"""


def command_rows(repeat: int, folder: Path, seed: int) -> list[dict[str, Any]]:
    """Start-up of ``mazeplan solve`` on 64 x 64 beside ``import numpy``; ``tune --budget 16`` on 48 x 48 (the
    layouts' seeds: ``seed`` for the 64 x 64, the next :data:`TUNE_MAZES` from ``seed * TUNE_MAZES`` for tuning)."""
    cli = [sys.executable, "-m", "mazeplan.cli"]
    subprocess.run([*cli, "generate", "multi-modal", "--rows", "64", "--cols", "64", "--seed", str(seed), "-o",
                    f"{folder}/m64.txt"], check=True, capture_output=True)
    tunes = {}
    for layout in range(seed * TUNE_MAZES, (seed + 1) * TUNE_MAZES):
        subprocess.run([*cli, "generate", "multi-modal", "--rows", "48", "--cols", "48", "--seed", str(layout),
                        "-o", f"{folder}/t{layout}.txt"], check=True, capture_output=True)
        tunes[f"tune-budget-16-48-seed{layout}"] = [*cli, "tune", f"{folder}/t{layout}.txt", "--budget", "16",
                                                    "--no-progress"]
    times = in_turns({"numpy": [sys.executable, "-c", "import numpy"], "solve": [*cli, "solve", f"{folder}/m64.txt"],
                      **tunes}, repeat)
    rows = [row("startup-solve-64", "<= 3x every run", times["solve"], times["numpy"],
                lambda r: r["worst_ratio"] <= 3.0, floor=True)]
    rows += [row(name, "<= 1.0 s", t, None, lambda r: r["ours_median_s"] <= 1.0) for name, t in times.items()
             if name.startswith("tune")]
    return rows


def large_rows(repeat: int, folder: Path, seed: int) -> list[dict[str, Any]]:
    """4096 x 4096 oil at gamma 0.99, one run per process (each run is minutes of the machine)."""
    large = cases(seed)["large"]
    runs = [worker(PI, large, 1)["runs_s"][0] for _ in range(repeat)]
    return [row(f"pi-{large.label}", "<= 60 s", runs, None, lambda r: r["ours_median_s"] <= 60.0)]


def loitering_rows(repeat: int, folder: Path, seed: int) -> list[dict[str, Any]]:
    """The loitering case, our exact PI on SuperLU alone against the faster scipy peer."""
    loitering = cases(seed)["loitering"]
    peers = {name: worker(name, loitering, repeat)["runs_s"] for name in ("scipy-vi", "scipy-pi-exact")}
    fastest = min(peers, key=lambda n: statistics.median(peers[n]))
    return [row(f"loitering-{loitering.label}", ">= 8x", worker(SUPERLU, loitering, repeat)["runs_s"],
                peers[fastest], lambda r: r["worst_ratio"] >= 8.0, peer_name=fastest)]


#: The batch rows' process: the 64 points one by one and in one batch, in turns (``time_both``), after a 16 x 16
#: warm-up on the compiled kernels the 256 x 256 solves run on.
BATCH = ("from mazeplan._kernels import expecting; from mazeplan.bench.batching import design_points, time_both; "
         "from mazeplan.bench.cases import Case; from mazeplan.bench.ours import solver_for; import dataclasses, json; "
         "case = Case(**{case!r}); p, g = design_points({k}); s = solver_for({name!r}, case); "
         "warm = dataclasses.replace(case, size=16)\n"
         "with expecting(10**9): time_both(warm.mdp(), s, p[:2], g[:2], 1)\n"
         "print(json.dumps(time_both(case.mdp(), s, p, g, {repeat})))")


def batch_rows(repeat: int, folder: Path, seed: int) -> list[dict[str, Any]]:
    """64 design points of one 256 x 256 oil maze: one batch against one by one; then on one core and on two."""
    rows = []
    by_threads = {}
    drawn = cases(seed)
    for threads in ("2", "1"):
        code = BATCH.format(case=asdict(drawn["batch"]), k=BATCH_POINTS, name=PI, repeat=repeat)
        done = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True,
                              env={**os.environ, "NUMBA_NUM_THREADS": threads})
        by_threads[threads] = json.loads(done.stdout.strip().splitlines()[-1])
    both = by_threads["2"]
    assert both["agree"], "the batch's values differ from the one-by-one solves"
    label = drawn["batch"].label.replace("-g0.99", "")
    rows.append(row(f"batch-{BATCH_POINTS}-{label}", ">= 3x", both["batch_runs_s"], both["separate_runs_s"],
                    lambda r: r["worst_ratio"] >= 3.0))
    rows.append(row(f"two-cores-batch-{BATCH_POINTS}-{label}", ">= 1.7x", both["batch_runs_s"],
                    by_threads["1"]["batch_runs_s"], lambda r: r["ratio"] >= 1.7))
    one = drawn["two_cores"]
    solve = {t: worker(PI, one, repeat, {"NUMBA_NUM_THREADS": t})["runs_s"] for t in ("2", "1")}
    rows.append(row(f"two-cores-{one.label}", ">= 1.7x", solve["2"], solve["1"], lambda r: r["ratio"] >= 1.7))
    return rows


GROUPS: dict[str, Callable[[int, Path, int], list[dict[str, Any]]]] = {
    "solvers": solver_rows, "end-to-end": end_to_end_rows, "commands": command_rows, "loitering": loitering_rows,
    "batch": batch_rows, "large": large_rows}


def markdown(rows: list[dict[str, Any]]) -> str:
    """The goals table."""
    lines = ["| row | ours, median s [runs] | peer, median s | peer / ours (worst run) | goal | met | run |",
             "|---|---:|---:|---:|---|---|---:|"]
    for r in rows:
        runs = ", ".join(f"{s:.3f}" for s in r["ours_s"])
        peer = f"{r['peer_median_s']:.3f}" if "peer_s" in r else ""
        peer += f" ({r['peer_name']})" if "peer_name" in r else ""
        ratio = f"{r['ratio']:.2f}x ({r['worst_ratio']:.2f}x)" if "ratio" in r else ""
        ratio += " of the peer" if r.get("floor") else ""
        lines.append(f"| {r['row']} | {r['ours_median_s']:.3f} [{runs}] | {peer} | {ratio} | {r['goal']} "
                     f"| {'yes' if r['met'] else 'NO'} | {r.get('run', '')} |")
    return "\n".join(lines)


def main() -> None:
    """Run the chosen groups of rows; print and write the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3, help="timed runs of each entrant (default 3)")
    ap.add_argument("--command-repeat", type=int, default=9, help="timed runs of each command (default 9)")
    ap.add_argument("--only", nargs="+", choices=list(GROUPS), help="groups of rows to run (default all)")
    ap.add_argument("--seed", type=int, default=0, help="draw the mazes with this seed (default 0, the suite's; "
                    "others are held-out mazes drawn by the same rule)")
    ap.add_argument("--out", default="benchmarks/results/speed_goals")
    args = ap.parse_args()
    from mazeplan.provenance import source_commit

    load_before = os.getloadavg()
    run = {"command": " ".join([Path(sys.executable).name, *sys.argv]), "commit": source_commit(),
           "cores": len(os.sched_getaffinity(0)), "load_average_before": load_before,
           "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())}
    groups = args.only or list(GROUPS)
    rows: list[dict[str, Any]] = []
    with tempfile.TemporaryDirectory() as tmp:
        for group in groups:
            print(f"{group}:", file=sys.stderr)
            repeat = args.command_repeat if group == "commands" else args.repeat
            new = GROUPS[group](repeat, Path(tmp), args.seed)
            rows += [{**r, "group": group} for r in new]
    run["load_average_after"] = os.getloadavg()
    out = Path(args.out)
    runs, rows = kept(out.with_suffix(".json"), groups, rows, run)
    record = {"runs": runs, "rows": rows}
    table = markdown(rows)
    for r in rows:
        if "phases_s" in r:
            table += (f"\n\n{r['row']}, phase by phase in one process (median s): "
                      + ", ".join(f"{k} {v:.3f}" for k, v in r["phases_s"].items()))
    print(table)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.with_suffix(".json").write_text(json.dumps(record, indent=1) + "\n")
    lines = [f"- run {i}: `{r['command']}` at code {r['commit']} on {r['date']}, {r['cores']} cores, load average "
             f"{r['load_average_before'][0]:.2f} before and {r['load_average_after'][0]:.2f} after"
             for i, r in enumerate(runs, start=1)]
    out.with_suffix(".md").write_text("Each row comes from the run named in its last column:\n\n" + "\n".join(lines)
                                      + f"\n\n{table}\n")


def kept(path: Path, groups: list[str], rows: list[dict[str, Any]],
         run: dict[str, Any]) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """The runs and rows to write: this run's rows, and an earlier file's rows of the groups this run did not redo
    (each row names its run); the runs no row comes from any more are dropped."""
    old = json.loads(path.read_text()) if path.exists() else {"runs": [], "rows": []}
    runs = [r for r in old.get("runs", [])]
    earlier = [r for r in old.get("rows", []) if r.get("group") not in groups]
    used = sorted({r["run"] for r in earlier})
    renumber = {n: i for i, n in enumerate(used, start=1)}
    runs = [runs[n - 1] for n in used] + [run]
    rows = [{**r, "run": renumber[r["run"]]} for r in earlier] + [{**r, "run": len(runs)} for r in rows]
    order = list(GROUPS)
    return runs, sorted(rows, key=lambda r: order.index(r["group"]))


if __name__ == "__main__":
    main()
