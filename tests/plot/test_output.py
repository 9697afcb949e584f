"""Saving figures: PNG and SVG by suffix, clear errors otherwise, headless (no pyplot)."""

from __future__ import annotations

import subprocess
import sys
import xml.etree.ElementTree as ET

import pytest
from matplotlib.figure import Figure

from mazeplan import Dynamics, MazeplanError, RewardPolicy, parse_text
from mazeplan.planning import plan
from mazeplan.plot import heatmap_data, plot_value_heatmap, save_figure, save_plan_figure

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
MAZE = "#######\n#S.b..#\n#.#o#.#\n#....G#\n#######"


def is_svg(path) -> bool:
    return ET.parse(path).getroot().tag == "{http://www.w3.org/2000/svg}svg"


def test_save_png_and_svg_creating_folders(tmp_path):
    ax = plot_value_heatmap(heatmap_data(plan(parse_text(MAZE), gamma=0.9)))
    png = save_figure(ax, tmp_path / "a" / "b" / "heat.png")
    svg = save_figure(ax.get_figure(), tmp_path / "c" / "heat.SVG")  # type: ignore[arg-type]
    assert png.read_bytes().startswith(PNG_MAGIC) and png.stat().st_size > 1000
    assert is_svg(svg)


def test_svg_output_is_reproducible(tmp_path):
    p = plan(parse_text(MAZE), gamma=0.9)
    a = save_plan_figure(p, tmp_path / "a.svg")
    b = save_plan_figure(p, tmp_path / "b.svg")
    assert a.read_bytes() == b.read_bytes()


@pytest.mark.parametrize("name", ["plot.pdf", "plot", "plot.png.txt"])
def test_other_suffixes_are_a_clear_error(tmp_path, name):
    fig = Figure()
    with pytest.raises(MazeplanError, match=r"expected a \.png or \.svg file name"):
        save_figure(fig, tmp_path / name)
    assert not (tmp_path / name).exists()


def test_unwritable_target_is_a_clear_error(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    with pytest.raises(MazeplanError, match="cannot write figure"):
        save_figure(Figure(), blocker / "plot.png")


@pytest.mark.parametrize("connectivity", [4, 8])
@pytest.mark.parametrize("suffix", [".png", ".svg"])
def test_save_plan_figure(tmp_path, connectivity, suffix):
    p = plan(parse_text(MAZE, name="m"), RewardPolicy.high_penalty(), Dynamics(connectivity=connectivity))
    out = save_plan_figure(p, tmp_path / f"plan{suffix}")
    assert out == tmp_path / f"plan{suffix}"
    if suffix == ".png":
        assert out.read_bytes().startswith(PNG_MAGIC)
    else:
        assert is_svg(out)


def test_save_plan_figure_with_unreachable_pocket(tmp_path):
    p = plan(parse_text("#######\n#S..#.#\n#.#.###\n#..G#.#\n#######"), gamma=1.0)
    assert save_plan_figure(p, tmp_path / "pocket.png").stat().st_size > 0


def test_plotting_stays_headless_without_pyplot(tmp_path):
    # Without pyplot no backend is chosen or forced: a user's interactive backend stays theirs.
    code = (
        "import sys\n"
        "from mazeplan import parse_text\n"
        "from mazeplan.planning import plan\n"
        "from mazeplan.plot import save_plan_figure\n"
        f"save_plan_figure(plan(parse_text({MAZE!r})), {str(tmp_path / 'x.png')!r})\n"
        "assert 'matplotlib.pyplot' not in sys.modules, 'pyplot was imported'\n"
    )
    run = subprocess.run([sys.executable, "-W", "error", "-c", code], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    assert (tmp_path / "x.png").stat().st_size > 0


def test_axes_on_a_subfigure_save_through_the_root_figure(tmp_path):
    fig = Figure(figsize=(14, 6), layout="constrained")
    left, right = fig.subfigures(1, 2)
    p = plan(parse_text(MAZE), gamma=0.9)
    plot_value_heatmap(heatmap_data(p), ax=left.add_subplot(), path=p.path)
    ax = plot_value_heatmap(heatmap_data(p), ax=right.add_subplot(), arrows=False)
    assert save_figure(ax, tmp_path / "two.png").read_bytes().startswith(PNG_MAGIC)
    assert is_svg(save_figure(right, tmp_path / "right.svg"))
