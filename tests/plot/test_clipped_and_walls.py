"""Figure 9's clipped values: one series' mark never hides another's, and each value sits by its own mark;
value heatmaps draw walls in a colour the value map does not use."""

from __future__ import annotations

import numpy as np
from matplotlib import colormaps
from matplotlib.colors import to_rgb
from matplotlib.figure import Figure

from mazeplan.plot.radar import plot_radar, radar_data
from mazeplan.plot.style import VALUE_CMAP, VALUE_WALL_COLOR


def test_clipped_marks_of_two_series_on_one_spoke_do_not_overlap():
    ax = Figure().add_subplot(projection="polar")
    data = radar_data(["R0", "R1", "R2"], {"low": [50.0, 99.0, 95.0], "high": [60.0, 98.0, 97.0]})
    plot_radar(data, ax=ax, limits=(80.0, 101.0), legend=False)
    marks = [line for line in ax.lines if line.get_marker() == "v"]
    angles = [float(np.asarray(m.get_xdata())[0]) for m in marks]
    assert len(marks) == 2 and abs(angles[0] - angles[1]) > 0.1  # both clipped at R0, apart along the ring
    labels = {t.get_text(): t.get_position()[0] for t in ax.texts}
    assert set(labels) == {"50", "60"}
    assert abs(labels["50"] - angles[0]) < 1e-9 and abs(labels["60"] - angles[1]) < 1e-9  # each by its mark


def test_walls_on_a_value_heatmap_are_outside_the_value_colormap():
    cmap = colormaps[VALUE_CMAP]
    wall = np.array(to_rgb(VALUE_WALL_COLOR))
    nearest = min(float(np.linalg.norm(np.array(cmap(x)[:3]) - wall)) for x in np.linspace(0, 1, 256))
    assert nearest > 0.2, nearest
