"""The speedup section's ratios: computed once from the record's unrounded medians, a capped (censored)
median never gives a bare ratio."""

from __future__ import annotations

import math

from mazeplan.experiments.numbers import ratio
from mazeplan.experiments.speedup import maze_speedup, summarise_speedups


def _row(**medians: tuple[float, bool]) -> dict:
    return {s: {"0.0": {"median_evals": m, "censored": c}} for s, (m, c) in medians.items()}


def test_a_capped_median_gives_a_bound_never_a_bare_ratio():
    # TPE capped at 400: its true median is >= 400, so ordinal's speedup over it is >= 400 / 16
    assert str(maze_speedup(_row(tpe=(400.0, True), ordinal=(16.0, False)), "ordinal", "tpe", "0.0")) == ">= 25x"
    # the strategy capped: at most
    assert str(maze_speedup(_row(tpe=(50.0, False), ordinal=(400.0, True)), "ordinal", "tpe", "0.0")) == "<= 0.125x"
    # both capped: nothing
    assert str(maze_speedup(_row(tpe=(400.0, True), ordinal=(400.0, True)), "ordinal", "tpe", "0.0")) == "-"


def test_the_mean_over_mazes_carries_the_bound_of_its_parts():
    exact = maze_speedup(_row(tpe=(40.0, False), ordinal=(10.0, False)), "ordinal", "tpe", "0.0")  # 4
    low = maze_speedup(_row(tpe=(400.0, True), ordinal=(25.0, False)), "ordinal", "tpe", "0.0")  # >= 16
    high = maze_speedup(_row(tpe=(10.0, False), ordinal=(400.0, True)), "ordinal", "tpe", "0.0")  # <= 0.025
    s = summarise_speedups([exact, low])
    assert math.isclose(s["geomean"].value, 8.0) and s["geomean"].bound == ">="  # sqrt(4 * 16)
    assert str(s["peak"]) == ">= 16x" and str(s["worst"]) == "4x"
    assert summarise_speedups([exact, low, high])["geomean"].bound == "?"  # bounds both ways: no number


def test_ratios_have_three_significant_figures_from_the_unrounded_medians():
    # the per-maze medians 2416 and 1 give 2,420x, not the 2411x of a ratio of rounded ratios
    assert str(maze_speedup(_row(grid=(2416.0, False), ordinal=(1.0, False)), "ordinal", "grid", "0.0")) == "2,420x"
    assert [ratio(x) for x in (1191.474, 7450.2, 0.04567, 12.0)] == ["1,190x", "7,450x", "0.0457x", "12x"]
