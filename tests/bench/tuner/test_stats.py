"""The report's statistics against hand-computed values and an independent bootstrap (scipy)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.stats import bootstrap, gmean

from mazeplan.bench.tuner.stats import art, ecdf, geomean_interval, log_grid, regret_at
from mazeplan.bench.tuner.summary import drawn_summary, maze_figures, maze_table, summary_table


def test_art_counts_capped_runs_at_their_cap():
    # COCO: (sum of evaluations of successes + caps of failures) / successes
    assert art([10, None, 30], 100) == pytest.approx((10 + 100 + 30) / 2)
    assert art([5, None], [50, 70]) == pytest.approx(75.0)
    assert math.isinf(art([None, None], 10))


def test_geomean_interval_on_a_known_sample_agrees_with_scipys_percentile_bootstrap():
    ratios = np.array([0.5, 1.0, 2.0, 4.0, 8.0, 3.0, 1.5, 6.0])
    g = geomean_interval(ratios, resamples=4000)
    assert g["geomean"] == pytest.approx(gmean(ratios), abs=1e-3)
    ref = bootstrap((np.log(ratios),), np.mean, confidence_level=0.9, n_resamples=4000, method="percentile",
                    random_state=1).confidence_interval
    assert g["low"] == pytest.approx(math.exp(ref.low), rel=0.05)
    assert g["high"] == pytest.approx(math.exp(ref.high), rel=0.05)
    assert g["low"] < g["geomean"] < g["high"]


def test_ecdf_regret_at_and_the_log_grid():
    assert ecdf([1, 4, None, 9], [1, 4, 10]) == [0.25, 0.5, 0.75]
    assert regret_at([1.0, 0.5, 0.0], 8) == 0.0  # stopped at the exact best
    assert regret_at([1.0, 0.5, 0.2], 2) == 0.5
    assert log_grid(10800)[0] == 1 and log_grid(10800)[-1] == 10800


def _maze(name, random_evals, ordinal_evals, tpe_evals):
    def runs(evals):
        return [{"evals": {"0.01": e}, "regret": [1.0] * ((e or 50) - 1) + [0.005]} for e in evals]
    return {"maze": name, "caps": {"random": 100, "tpe": 40, "ordinal": 100},
            "runs": {"random": runs(random_evals), "tpe": runs(tpe_evals), "ordinal": runs(ordinal_evals)}}


def test_summary_speedups_best_peer_and_strata_by_hand():
    per_maze = [_maze("a", [40, 40, 40], [4, 4, 4], [20, 20, 20]), _maze("b", [10, 10, 10], [20, 20, 20],
                                                                           [None, None, 30])]
    fig = maze_figures(per_maze[1])
    assert fig["tpe"]["median"] == 40 and fig["tpe"]["censored"]  # two of three capped at 40
    assert fig["best_peer"] == "random" and fig["ordinal"]["within_16"] == 0.0
    records = {"test": [{"maze": "a", "stratum": "hard", "default_world": False, "figures": {"share_1pct": 0.01}},
                        {"maze": "b", "stratum": "easy", "default_world": True, "figures": {"share_1pct": 0.1}}]}
    s = drawn_summary(per_maze, records)
    ours = s["groups"]["test"]["all"]["strategies"]["ordinal"]
    assert ours["over_random"]["per_maze"] == [10.0, 0.5]
    assert ours["over_random"]["geomean"] == pytest.approx(math.sqrt(5.0), abs=1e-3)
    assert ours["over_random"]["below_0.8"] == 1
    assert ours["over_best_peer"]["per_maze"] == [5.0, 0.5]  # a: tpe (20) is the best peer, b: random (10)
    assert s["groups"]["test"]["hard"]["mazes"] == 1
    assert s["groups"]["test"]["hard"]["strategies"]["ordinal"]["over_random"]["geomean"] == 10.0
    assert ours["regret_median"]["8"] == pytest.approx((0.005 + 1.0) / 2)  # pooled runs: 3 near the best, 3 not
    assert ours["within_16"] == 0.5
    assert "| test | all | 2 | ordinal |" in summary_table(s)
    assert "| test | b | CLI default | easy |" in maze_table(s, records)
