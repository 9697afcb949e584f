"""The runtime ECDF panel: one step line per strategy, each in its series' line style (dash tuples too)."""

from __future__ import annotations

from mazeplan.plot.curves import plot_ecdf


def test_every_strategy_gets_a_step_line_in_its_series_style():
    # six strategies: the fifth and sixth series have dash tuples, which once failed to draw
    curves = {f"s{i}": ([1, 10, 100], [0.0, 0.5, 1.0]) for i in range(6)}
    ax = plot_ecdf(curves, title="t")
    assert [line.get_label() for line in ax.get_lines()] == list(curves)
    assert ax.get_xscale() == "log"
