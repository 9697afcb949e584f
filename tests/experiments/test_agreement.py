"""The agreement section: its verdicts follow from the numbers it is given, by the rules of
mazeplan.experiments.verdicts (each on a small table here)."""

from __future__ import annotations

import numpy as np

from mazeplan.experiments.agreement import agreement
from mazeplan.experiments.report import Section


def _pair(low_it: int, high_it: int, low_sw: int, high_sw: int, differs: bool = True) -> list[dict]:
    base = {"maze": "complex", "gamma": 0.99, "steps": 18, "obstacles": 6, "reference reward": 122.0,
            "converged": True, "reached": True, "differs": differs, "path": [[0, 18]]}
    low = {**base, "rewards": "low_penalty", "iterations": low_it, "sweeps": low_sw,
           "random-start iterations": low_it, "random-start sweeps": low_sw}
    high = {**base, "rewards": "high_penalty", "steps": 34, "obstacles": 0, "reference reward": 166.0,
            "iterations": high_it, "sweeps": high_sw, "random-start iterations": high_it,
            "random-start sweeps": high_sw, "path": [[0, 34]]}
    return [low, high]


def _policies(pairs: list[tuple[int, int, int, int]], best: dict | None = None) -> Section:
    from mazeplan.experiments.policies import _faster

    runs = [r for p in pairs for r in _pair(*p)]
    best = best or {"seeds": 4, "paths_differ": 2, "best_is_shortest": 0}
    return Section("policies", "p", data={"runs": runs, "faster": _faster(runs), "best_path": best})


def _rows(section: Section) -> dict[str, list]:
    return {r[0]: r for r in agreement([section]).data["rows"]}


def _row(rows: dict[str, list], words: str) -> list:
    return next(r for k, r in rows.items() if words in k)


def test_more_quickly_is_judged_on_the_work_by_the_random_start_sign_test():
    # 'more quickly' is time: judged on the evaluation sweeps (low fewer in all 20: p = 2 / 2^20), with the
    # improvement steps (12 low fewer, 6 high fewer, 2 tied: p 0.24, not significant) shown beside
    table = [(2, 3, 10, 20)] * 12 + [(3, 2, 10, 20)] * 6 + [(2, 2, 10, 20)] * 2
    row = _row(_rows(_policies(table)), "more quickly")
    assert row[-1] == f"disagrees: the other arm needs fewer (sign test p = {2 / 2 ** 20:.2g})"
    assert "'more quickly' is time, so the work to converge" in row[1]
    assert "low fewer in 12, high fewer in 6, tied 2 of 20 (sign test p = 0.24)" in row[3]
    assert "sweeps: median 10 (low) against 20 (high); low fewer in 20" in row[3]
    flipped = [(2, 3, 20, 10)] * 20  # high needs fewer sweeps in every case: agrees, whatever the steps say
    assert _row(_rows(_policies(flipped)), "more quickly")[-1].startswith("agrees (sign test")
    row = _row(_rows(_policies([(5, 2, 20, 10)] * 16 + [(2, 5, 10, 20)] * 4)), "more quickly")
    assert row[-1] == "agrees (sign test p = 0.012)"  # high fewer sweeps in 16, low in 4


def test_best_path_claim_uses_the_numbers():
    rows = _rows(_policies([(2, 3, 1, 1)], best={"seeds": 20, "paths_differ": 5, "best_is_shortest": 0}))
    row = _row(rows, "fewest steps")
    assert row[3] == "0 of 5" and row[-1] == "disagrees" and "(of 20)" in row[1]


def test_suboptimal_and_non_convergence_are_named_apart():
    row = _row(_rows(_policies([(2, 3, 1, 1)] * 3)), "suboptimal solution")
    assert row[-1] == "partly: suboptimal seen, non-convergence never"
    assert row[3].startswith("3 of 3 suboptimal (44 to 44 judge reward apart)")


def _speedup(ood_eps0: float) -> Section:
    per = {"0.01": {"geomean": 8.13, "peak": 135.0}, "0.0": {"geomean": 2.0, "peak": 20.0}}
    summary = {"speedup": {"test": {"ordinal_vs_random": per, "ordinal_vs_tpe": {"0.01": {"geomean": 1.96,
                                                                                           "peak": 9.0}}},
                           "ood": {"ordinal_vs_random": {"0.0": {"geomean": ood_eps0, "peak": 3.0}}}}}
    return Section("speedup", "s", data={"summary": summary})


def test_speedup_reproduces_at_most_the_direction_with_its_range():
    row = _row(_rows(_speedup(0.61)), "1.48x")
    assert row[-1] == "partly: direction in 3 of 4, magnitude not comparable"
    assert "0.61x (random ood 0.0) to 8.1x (random test 0.01)" in row[3]
    assert _row(_rows(_speedup(1.43)), "1.48x")[-1] == "direction reproduced, magnitude not comparable"


def _gamma(low: list[float], high: list[float], n: int = 8) -> Section:
    panel = {"policies": [{}, {}, {}], "reward": {"gamma 0.95": low, "gamma 0.995": high}}
    data = {f"m{i}": {**panel, "best": {"gamma 0.95": "R0", "gamma 0.995": f"R{i % 3}"}} for i in range(n)}
    return Section("gamma_study", "g", data=data)


def test_one_direction_only_disagrees():
    rows = _rows(_gamma([100.0, 90.0, 80.0], [110.0, 95.0, 85.0]))
    row = _row(rows, "better at low gamma on some mazes")
    assert row[3] == "low 0, high 8, tied or split 0 of 8" and row[-1] == "disagrees: only one direction seen"


def test_varied_significantly_is_a_stated_spread():
    wide = _row(_rows(_gamma([100.0, 90.0, 80.0], [110.0, 95.0, 85.0])), "varied significantly")
    assert wide[-1] == "agrees" and "at least 5 % of the panel's best" in wide[1]
    narrow = _row(_rows(_gamma([100.0, 99.0, 98.0], [100.0, 99.5, 99.0])), "varied significantly")
    assert narrow[-1] == "disagrees" and narrow[3].startswith("0 of 8")


def test_rows_say_where_their_numbers_come_from():
    s = _speedup(1.43)
    s.recorded = "from the recorded run"
    row = _row(_rows(s), "1.48x")
    assert row[-2] == "recorded run (see its section)"
    assert _row(_rows(_policies([(2, 3, 1, 1)])), "more quickly")[-2] == "this run"
    assert _row(_rows(_policies([(2, 3, 1, 1)])), "explores more")[-2] == "-"


def test_failed_experiments_are_named():
    s = agreement([Section("policies", "p", error="ValueError: boom")])
    assert s.data["missing"] == ["maze_kinds", "policies", "convergence", "gamma_study", "speedup"]
    assert "did not run: maze_kinds, policies" in s.text
    assert all(r[-1] == "not measurable" for r in s.data["rows"])


def _convergence(sweeps: list[int], seconds: list[float]) -> Section:
    states = [100, 400, 1600]
    gap = {"PI (paper: iterative evaluation)": 1e-9, "VI (index order)": 2e-9}
    scaling = {"states": states, "sweeps": sweeps, "seconds": seconds, "exponent": 0.5,
               "work exponent": float(np.polyfit(np.log(states), np.log(np.multiply(sweeps, states)), 1)[0])}
    return Section("convergence", "c", data={"max_value_gap_to_exact": gap, "scaling": scaling})


def test_scaling_is_judged_by_the_work_exponent():
    # work = sweeps x states: sweeps 10, 20, 40 on 100, 400, 1600 states grow as states^1.5; 10, 40, 160 as states^2
    row = _row(_rows(_convergence([10, 20, 40], [1e-3, 1.1e-3, 1.2e-3])), "quadratically")
    assert row[3].startswith("k = 1.50 (sweeps 10, 20, 40; by wall time k = 0.50)") and row[-1] == "ours is lower"
    assert _row(_rows(_convergence([10, 40, 160], [1e-3, 1e-3, 1e-3])), "quadratically")[-1] == "agrees"


def _seeded(per_seed: list[tuple[list[float], list[float]]], n: int = 8) -> Section:
    """Every maze the same in a seed: (low, high) rewards of 3 policies per seed."""
    data = {"per_seed": {f"seed {k}": {f"m{i}": {"policies": [{}, {}, {}],
                                                 "reward": {"gamma 0.95": lo, "gamma 0.995": hi}}
                                      for i in range(n)} for k, (lo, hi) in enumerate(per_seed)}}
    return Section("gamma_study", "g", data=data)


def test_figure_9_is_judged_over_all_seeds_by_majority():
    low_wins, high_wins = ([110.0, 95.0, 85.0], [100.0, 90.0, 80.0]), ([100.0, 90.0, 80.0], [110.0, 95.0, 85.0])
    # two of three seeds put every maze low: low counts, high does not (one seed alone does not flip a maze)
    row = _row(_rows(_seeded([low_wins, high_wins, low_wins])), "better at low gamma on some mazes")
    assert row[3].startswith("low 8, high 0, tied or split 0 of 8 (per seed: low 0-8, high 0-8)")
    assert row[-1] == "disagrees: only one direction seen"
    # a 1-1 split is no majority: the maze counts for neither arm
    split = _row(_rows(_seeded([low_wins, high_wins])), "better at low gamma on some mazes")
    assert split[3].startswith("low 0, high 0, tied or split 8 of 8")


def test_rows_that_hold_by_construction_are_marked_and_left_out_of_the_totals():
    s = agreement([_seeded([([110.0, 95.0, 85.0], [100.0, 90.0, 80.0])])])
    row = next(r for r in s.data["rows"] if "eight large mazes" in r[0])
    assert row[-1].startswith("by construction (set by the configuration; the rule would say: ")
    assert s.data["by construction"] == 1 and "by construction" not in s.data["verdicts"]
    assert "1 by construction, left out" in s.text
