"""The README's images, drawn by the code (``make figures``), and a manifest that says when they are stale.

Each image is listed in ``docs/figures.json`` with the checksum of its PNG and of what drew it: the
source of every mazeplan module loaded while drawing it and the matplotlib version. :func:`stale`
recomputes both, so a test fails as soon as the code that draws an image (or the image) changes
without the image being drawn again.

Run ``python -m mazeplan.experiments.docs_figures [FOLDER]`` (``make figures``) to redraw them.
"""

from __future__ import annotations

import hashlib
import json
import sys
from collections.abc import Callable
from pathlib import Path

import matplotlib
from matplotlib.figure import Figure

#: The repository's docs folder (the images the README shows, and their manifest).
DOCS = Path(__file__).resolve().parents[3] / "docs"
MANIFEST = "figures.json"


def complex_high_penalty_values() -> Figure:
    """The README's first image: the quick report's multi-modal maze (20 x 20, seed 0), high penalty,
    gamma 0.99, deterministic moves, solved by :func:`mazeplan.plan` (exact policy iteration)."""
    from mazeplan.generate import multi_modal
    from mazeplan.planning import plan
    from mazeplan.plot import heatmap_data, plot_value_heatmap
    from mazeplan.plot.heatmap import hidden_goal_grid
    from mazeplan.rewards import RewardPolicy

    p = plan(multi_modal(rows=20, cols=20, seed=0), RewardPolicy.high_penalty(), gamma=0.99)
    ax = plot_value_heatmap(heatmap_data(p), path=p.path, hidden=hidden_goal_grid(p))
    return ax.figure  # type: ignore[return-value]


def fig9_spider_gamma() -> Figure:
    """Figure 9 of the quick report (``mazeplan paper --quick``): the gamma study's spider plots."""
    from mazeplan.experiments.config import PaperConfig
    from mazeplan.experiments.gamma_study import gamma_study

    figures = {stem: fig for stem, fig, _ in gamma_study(PaperConfig.quick()).figures if fig is not None}
    return figures["fig9_spider_gamma"]


def ros_robot_radius() -> Figure:
    """The README's ROS map: the TurtleBot3 world (ROBOTIS, vendored in tests/data/ros), the issue's trip from
    (-2.0, -0.5) to (0.0, 1.6) m planned 8-connected for a point (left) and for a TurtleBot3 Waffle (right:
    radius 0.22 m, Nav2's inflation layer out to 0.55 m, on the inflated map), both cropped to the world."""
    import numpy as np

    from mazeplan.dynamics import Dynamics
    from mazeplan.formats.ros import read_ros_map
    from mazeplan.maze import Maze
    from mazeplan.planning import plan
    from mazeplan.plot import plot_path
    from mazeplan.rewards import RewardPolicy

    ros = read_ros_map(DOCS.parent / "tests" / "data" / "ros" / "turtlebot3_world" / "map.yaml")
    maze = ros.maze(start_xy=(-2.0, -0.5), goal_xy=(0.0, 1.6))
    robot = maze.inflated(0.22, inflation_radius=0.55, frame=ros.frame)
    rewards = RewardPolicy(step=-1.0, goal=0.0, wall_bump=-1.0)
    moves = Dynamics(connectivity=8, deterministic_all=True)
    paths = [plan(m, rewards, moves, 1.0).path.cells for m in (maze, robot)]
    rows, cols = np.nonzero(maze.passable)
    r0, c0 = rows.min() - 4, cols.min() - 4

    def shift(cell: tuple[int, int]) -> tuple[int, int]:
        return (cell[0] - r0, cell[1] - c0)

    fig = Figure(figsize=(12.0, 6.2), layout="constrained")
    for ax, m, cells, title in zip(fig.subplots(1, 2), (maze, robot), paths,
                                   ("a point robot", "radius 0.22 m, inflation to 0.55 m")):
        window = np.asarray(m.terrain)[r0:rows.max() + 5, c0:cols.max() + 5]
        crop = Maze(window, shift(m.start), shift(m.goal), m.legend, name="TurtleBot3 world")
        plot_path(crop, [[shift(c) for c in cells]], ax=ax, labels=[title], title=f"TurtleBot3 world: {title}")
    return fig


#: README image (file stem under docs/) -> what draws it.
FIGURES: dict[str, Callable[[], Figure]] = {
    "complex_high_penalty_values": complex_high_penalty_values,
    "fig9_spider_gamma": fig9_spider_gamma,
    "ros_robot_radius": ros_robot_radius,
}


def _sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def _root() -> Path:
    return Path(__file__).resolve().parents[1]


def loaded_sources() -> list[str]:
    """The source files (relative to the package) of every mazeplan module loaded now, sorted."""
    root = _root()
    files = {Path(f).resolve() for name, m in list(sys.modules.items())
             if (name == "mazeplan" or name.startswith("mazeplan.")) and (f := getattr(m, "__file__", None))}
    files.add(Path(__file__).resolve())  # this module, also when it runs as __main__ (`make figures`)
    return sorted(str(f.relative_to(root)) for f in files if f.is_relative_to(root))


def code_checksum(sources: list[str]) -> str:
    """Checksum of ``sources`` (package-relative files, a missing one counting as empty) and matplotlib's version.

    Example:
        >>> len(code_checksum(["experiments/docs_figures.py"]))
        64
    """
    h = hashlib.sha256(matplotlib.__version__.encode())
    for name in sources:
        path = _root() / name
        h.update(name.encode() + b"\0" + (path.read_bytes() if path.exists() else b"") + b"\0")
    return h.hexdigest()


def regenerate(folder: Path = DOCS, names: list[str] | None = None) -> dict[str, dict[str, object]]:
    """Draw the README's images (all, or ``names``) into ``folder`` and write its manifest."""
    from mazeplan.plot import save_figure

    path = folder / MANIFEST
    manifest = json.loads(path.read_text()) if path.exists() else {}
    for stem in names or list(FIGURES):
        png = save_figure(FIGURES[stem](), folder / f"{stem}.png")
        sources = loaded_sources()
        manifest[stem] = {"drawn by": f"mazeplan.experiments.docs_figures.{FIGURES[stem].__name__}",
                          "png sha256": _sha256(png.read_bytes()), "code sha256": code_checksum(sources),
                          "matplotlib": matplotlib.__version__, "sources": sources}
    path.write_text(json.dumps(manifest, indent=1) + "\n")
    return manifest


def stale(folder: Path = DOCS) -> list[str]:
    """What is out of date in ``folder``: one line per image missing from the manifest, changed since it was
    drawn, or drawn by code that has changed since (empty when every image is what the code now draws)."""
    path = folder / MANIFEST
    manifest = json.loads(path.read_text()) if path.exists() else {}
    out = []
    for stem in FIGURES:
        entry, png = manifest.get(stem), folder / f"{stem}.png"
        if entry is None or not png.exists():
            out.append(f"{stem}.png: not drawn by `make figures` (no entry in {path})")
        elif _sha256(png.read_bytes()) != entry["png sha256"]:
            out.append(f"{stem}.png: the image differs from the one `make figures` drew")
        elif code_checksum(entry["sources"]) != entry["code sha256"]:
            out.append(f"{stem}.png: the code that drew it has changed since (run `make figures`)")
    return out


if __name__ == "__main__":
    regenerate(Path(sys.argv[1]) if len(sys.argv) > 1 else DOCS)
