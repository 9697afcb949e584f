"""Convergence plots: log axes where the numbers span decades, and no series hidden under another."""

from __future__ import annotations

import numpy as np

from mazeplan.plot.solver_curves import ResidualCurve, plot_against_gamma, plot_residuals
from mazeplan.plot.style import series_style


def test_sweeps_axis_is_logarithmic_and_iterations_linear():
    curves = [ResidualCurve("a", np.arange(1, 4), np.array([1.0, 2.0, 3.0]), np.array([1.0, 1e-3, 1e-9])),
              ResidualCurve("b", np.arange(1, 4), np.array([100.0, 2000.0, 30000.0]), np.array([1.0, 1e-2, 1e-9]))]
    assert plot_residuals(curves, by="sweeps").get_xscale() == "log"
    ax = plot_residuals(curves, by="iterations")
    assert (ax.get_xscale(), ax.get_yscale()) == ("linear", "log")
    long = ResidualCurve("vi", np.arange(1, 2001), np.arange(1, 2001.0), np.geomspace(1.0, 1e-8, 2000))
    assert plot_residuals([*curves, long], by="iterations").get_xscale() == "log"  # 3 to 2000: decades


def test_series_that_coincide_stay_visible():
    ax = plot_against_gamma([0.5, 0.9, 0.99], {"PI (paper)": [3, 6, 4], "PI (exact)": [3, 6, 4], "VI": [9, 20, 11]},
                            "iterations")
    lines = ax.get_lines()
    styles = {(line.get_marker(), line.get_linestyle()) for line in lines}
    assert len(styles) == len(lines) == 3
    assert lines[0].get_markersize() > lines[1].get_markersize()  # the second shows inside the first
    assert ax.get_xscale() == "log"
    assert [t.get_text() for t in ax.get_xticklabels()] == ["0.5", "0.9", "0.99"]


def test_styles_differ_for_the_first_six_series():
    assert len({(series_style(i)["marker"], str(series_style(i)["linestyle"])) for i in range(6)}) == 6
