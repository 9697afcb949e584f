"""The benchmark machinery at a tiny size (no timing assertions)."""

from __future__ import annotations

import json

import numpy as np

from mazeplan.bench.batching import SOLVERS
from mazeplan.bench.cases import Case, default_cases, random_maze
from mazeplan.bench.ours import OURS, run_ours
from mazeplan.bench.peers import absorbing, run_peer, why_not
from mazeplan.bench.solver_tables import goal_ratios, markdown_table, plot_data
from mazeplan.cli import main
from mazeplan.cli.bench_command import SUITES


def test_mazes_are_seeded() -> None:
    assert (random_maze(12).terrain == random_maze(12).terrain).all()
    assert {c.kind for c in default_cases([16, 4096])} == {"det", "slip", "oil"}


def test_every_entrant_agrees_on_a_tiny_case() -> None:
    case = Case(10, "slip", 0.95, 1e-9)
    ref = run_ours("pi-exact-goal", case)["values"]
    for name in OURS:
        np.testing.assert_allclose(run_ours(name, case)["values"], ref, atol=1e-6)
    for name in ("scipy-vi", "scipy-pi-exact"):
        np.testing.assert_allclose(run_peer(name, case)["values"], ref, atol=1e-6)
    assert why_not("bfs-bound", case, 80) is not None
    assert run_peer("bfs-bound", Case(10, "det", 1.0, 1e-8))["reached"] > 1


def test_absorbing_rows_sum_to_one() -> None:
    stacked, reward = absorbing(Case(8, "slip", 0.9, 1e-8).mdp().compact())
    np.testing.assert_allclose(np.asarray(stacked.sum(axis=1)).ravel(), 1.0)
    assert reward.shape[1] == 4


def test_suite_runs_end_to_end(tmp_path, capsys) -> None:  # type: ignore[no-untyped-def]
    assert "solvers" in SUITES
    code = main(["bench", "solvers", "--sizes", "8", "--repeat", "1", "--only", "vi", "pi-exact-goal", "scipy-vi",
                 "bfs-bound", "--out", str(tmp_path)])
    assert code == 0
    data = json.loads((tmp_path / "solvers.json").read_text())
    rows = data["rows"]
    assert {r["entrant"] for r in rows} == {"vi", "pi-exact-goal", "scipy-vi", "bfs-bound"}
    assert all(r["status"] in ("ok", "skipped") for r in rows)
    assert all(r["agree"] for r in rows if "agree" in r)
    assert "| case |" in markdown_table(rows) and goal_ratios(rows)
    assert plot_data(rows)
    assert (tmp_path / "solvers.png").stat().st_size > 0
    assert "8-slip-g0.99" in capsys.readouterr().out


def test_batch_suite_runs_end_to_end(tmp_path, capsys) -> None:  # type: ignore[no-untyped-def]
    assert "batch" in SUITES
    code = main(["bench", "batch", "--size", "12", "-k", "10", "--repeat", "1", "--out", str(tmp_path)])
    assert code == 0
    rows = json.loads((tmp_path / "batch.json").read_text())["rows"]
    assert {(r["maze"], r["solver"]) for r in rows} == {(f"12-{k}", s) for k in ("det", "oil") for s in SOLVERS}
    assert all(r["agree"] and r["speedup"] > 0 for r in rows)
    assert "| 12-oil | pi-exact-goal | 10 |" in (tmp_path / "batch.md").read_text()
    assert "separate" in capsys.readouterr().err
