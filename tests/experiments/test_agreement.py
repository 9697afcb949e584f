"""The agreement section: its verdicts follow from the numbers it is given."""

from __future__ import annotations

from mazeplan.experiments.agreement import agreement
from mazeplan.experiments.report import Section


def _run(low_iterations: int, high_iterations: int, differs: bool = True) -> list[dict]:
    base = {"steps": 18, "obstacles": 6, "reference reward": 122.0, "converged": True, "reached": True,
            "differs": differs}
    low = {**base, "iterations": low_iterations, "random-start iterations": low_iterations + 10}
    high = {**base, "steps": 34, "obstacles": 0, "reference reward": 166.0, "iterations": high_iterations,
            "random-start iterations": high_iterations + 10}
    return [low, high]


def _policies(low_iterations: int, high_iterations: int) -> Section:
    from mazeplan.experiments.policies import _best_path, _faster

    runs = _run(low_iterations, high_iterations) * 3
    for r in runs:
        r.update({"maze": "complex", "gamma": 0.99, "rewards": "low_penalty" if r["steps"] == 18 else "high_penalty",
                  "path": [[0, r["steps"]]]})
    return Section("policies", "p", data={"runs": runs, "faster": _faster(runs), "best_path": _best_path(runs)})


def _rows(section: Section) -> dict[str, list]:
    return {r[0]: r for r in agreement([section]).data["rows"]}


def test_high_penalty_converging_slower_is_flagged_as_a_contradiction():
    rows = _rows(_policies(low_iterations=2, high_iterations=8))
    row = next(r for k, r in rows.items() if "more quickly" in k)
    assert row[-1].startswith("disagrees") and "contradiction" in row[-1]
    assert "2 against 8" in row[3]
    rows = _rows(_policies(low_iterations=9, high_iterations=3))
    assert next(r for k, r in rows.items() if "more quickly" in k)[-1] == "agrees"


def test_best_path_claim_uses_the_numbers():
    # the high-penalty path has the higher reference reward (166) but more steps (34 > 18)
    rows = _rows(_policies(2, 8))
    assert next(r for k, r in rows.items() if "fewest steps" in k)[-1] == "disagrees"


def test_speedup_verdict_says_which_is_higher():
    summary = {"speedup": {"test": {"ordinal_vs_random": {"0.01": {"geomean": 2.13, "peak": 1.8}}}}}
    rows = _rows(Section("speedup", "s", data={"summary": summary}))
    assert next(r for k, r in rows.items() if "1.48x" in k)[-1] == "ours is higher"
    assert next(r for k, r in rows.items() if "1.82x" in k)[-1] == "agrees"


def test_figure_9_winners_are_the_tables_not_recomputed():
    # every policy costs the same: a 3-way tie at each gamma, decided in the table by planning sweeps
    panel = {"policies": [{}, {}, {}], "cost": {"gamma 0.55": [5.0, 5.0, 5.0], "gamma 0.95": [5.0, 5.0, 5.0]}}
    data = {f"m{i}": {**panel, "best": {"gamma 0.55": f"R{i % 3}", "gamma 0.95": "R0"}} for i in range(8)}
    rows = _rows(Section("gamma_study", "g", data=data))
    row = next(r for k, r in rows.items() if "differs from maze to maze" in k)
    assert "gamma 0.55: 3 distinct, 0 untied" in row[3]
    assert row[-1] == "partly: some winners are decided by ties"
    assert next(r for k, r in rows.items() if "varied significantly" in k)[3] == "8 of 8 flat"


def test_failed_experiments_are_named():
    s = agreement([Section("policies", "p", error="ValueError: boom")])
    assert s.data["missing"] == ["maze_kinds", "policies", "convergence", "gamma_study", "speedup"]
    assert "did not run: maze_kinds, policies" in s.text
    assert all(r[-1] == "not measurable" for r in s.data["rows"])
