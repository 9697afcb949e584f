"""Plots: a pure function builds the plotted data, a thin renderer draws it (headless, no pyplot).

- :func:`heatmap_data` / :func:`plot_value_heatmap`: state values, policy arrows, terrain, path.
- :func:`path_plot_data` / :func:`plot_path`: the maze with one or more paths.
- :func:`save_figure` / :func:`save_plan_figure`: PNG or SVG by suffix.
"""

from mazeplan.plot.heatmap import (
    ArrowField,
    HeatmapData,
    arrow_field,
    arrow_stride,
    heatmap_data,
    plot_value_heatmap,
    value_range,
)
from mazeplan.plot.output import save_figure, save_plan_figure
from mazeplan.plot.path import PathPlotData, draw_path_plot, path_plot_data, path_xy, plot_path
from mazeplan.plot.style import TerrainStyle, figure_size, terrain_styles

__all__ = [
    "ArrowField",
    "HeatmapData",
    "PathPlotData",
    "TerrainStyle",
    "arrow_field",
    "arrow_stride",
    "draw_path_plot",
    "figure_size",
    "heatmap_data",
    "path_plot_data",
    "path_xy",
    "plot_path",
    "plot_value_heatmap",
    "save_figure",
    "save_plan_figure",
    "terrain_styles",
    "value_range",
]
