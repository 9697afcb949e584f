"""Reading a ROS map into a planning grid, and writing a maze as a ROS map."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from mazeplan.errors import FormatError, MazeplanError
from mazeplan.files import read_text, write_atomic
from mazeplan.formats.frame import MapFrame, Pose2D
from mazeplan.formats.ros import terrain_layer
from mazeplan.formats.ros.metadata import XY, MapMetadata, MazeplanSection, parse_map_yaml
from mazeplan.formats.ros.occupancy import FREE, OCCUPIED, read_image, trinary_grid
from mazeplan.maze import Cell, Maze
from mazeplan.terrain import DEFAULT_TERRAIN, Legend, Terrain

#: Suffixes read as ROS maps.
SUFFIXES = (".yaml", ".yml")
#: The grey levels ROS's map_saver writes in trinary mode, and the thresholds it writes with them.
FREE_PIXEL, UNKNOWN_PIXEL, OCCUPIED_PIXEL = 254, 205, 0
SAVER_THRESHOLDS = {"occupied_thresh": 0.65, "free_thresh": 0.196}


@dataclass(frozen=True, eq=False)
class RosMap:
    """A ROS map as a planning grid: terrain, its legend and its metric frame.

    Attributes:
        terrain: Terrain code of each planning cell, row 0 at the top (the map's largest y).  # [H, W]
        legend: Code -> terrain (the built-ins plus the map's custom terrain).
        frame: Where the cells lie in metres (after any downsampling).
        metadata: The map server's fields of the YAML.
        start_xy: The start the YAML's mazeplan section names, in metres, or None.
        goal_xy: The goal it names, or None.
        name: The YAML's file name without suffix.
    """

    terrain: np.ndarray  # [H, W]
    legend: Legend
    frame: MapFrame
    metadata: MapMetadata
    start_xy: XY | None = None
    goal_xy: XY | None = None
    name: str = "map"
    source: str = "<map>"

    def maze(self, start: Cell | None = None, goal: Cell | None = None, start_xy: XY | None = None,
             goal_xy: XY | None = None) -> Maze:
        """The maze between two endpoints given as cells or in metres (default: the YAML's own).

        Example:
            >>> import tempfile, pathlib
            >>> from mazeplan import parse_text
            >>> path = pathlib.Path(tempfile.mkdtemp()) / "m.yaml"
            >>> _ = write_ros_map(parse_text("S..\\n.#.\\n..G"), path, resolution=0.5)
            >>> read_ros_map(path).maze(start_xy=(0.25, 0.25)).start
            (2, 0)
        """
        ends = [self._endpoint(what, c, xy, own) for what, c, xy, own in
                (("start", start, start_xy, self.start_xy), ("goal", goal, goal_xy, self.goal_xy))]
        try:
            return Maze(self.terrain, ends[0], ends[1], self.legend, name=self.name)
        except MazeplanError as err:
            raise MazeplanError(f"{self.source}: {err}") from None

    def _endpoint(self, what: str, cell: Cell | None, xy: XY | None, own: XY | None) -> Cell:
        if cell is not None and xy is not None:
            raise MazeplanError(f"give the {what} as --{what} R,C or as --{what}-xy X,Y, not both")
        if cell is not None:
            return cell
        point = xy if xy is not None else own
        if point is None:
            raise MazeplanError(f"{self.source}: a ROS map has no {what}; give --{what}-xy X,Y (metres) or "
                                f"--{what} R,C")
        try:
            found = self.frame.cell(*point)
        except MazeplanError as err:
            raise MazeplanError(f"{self.source}: {what}: {err}") from None
        t = self.legend[int(self.terrain[found])]
        if not t.passable:
            raise MazeplanError(f"{self.source}: the {what} ({point[0]:g}, {point[1]:g}) m is in cell {found}, "
                                f"which is {t.name} (occupied, or unknown: --unknown sets the terrain of unknown "
                                "cells)")
        return found


def read_ros_map(path: str | Path, *, unknown: str | None = None, terrain_image: str | Path | None = None,
                 colors: Mapping[str, str] | None = None, cell_size: float | None = None) -> RosMap:
    """Read a map_server map (YAML and image) into a planning grid.

    Args:
        path: The map's YAML file.
        unknown: Terrain of unknown cells (default: the YAML's ``mazeplan.unknown``, else wall).
        terrain_image: A colour layer the size of the map image (default: the YAML's ``mazeplan.terrain_image``).
        colors: Terrain name -> colour, over the YAML's and the built-in colours. Colours paint the
            terrain layer; without one, colours given here or in the YAML paint the map image itself.
        cell_size: Plan on cells of this many metres, a whole multiple of the resolution.

    Example:
        >>> import tempfile, pathlib
        >>> from mazeplan import parse_text
        >>> path = pathlib.Path(tempfile.mkdtemp()) / "m.yaml"
        >>> _ = write_ros_map(parse_text("S.b.\\n.#..\\n...G"), path, resolution=0.05)
        >>> ros = read_ros_map(path)
        >>> ros.maze().counts(), ros.frame.resolution
        ({'free': 10, 'wall': 1, 'speed_bump': 1, 'oil': 0}, 0.05)
    """
    p = Path(path)
    meta, section = parse_map_yaml(read_text(p), str(p))
    meta = replace(meta, image=_beside(p, meta.image))
    rgb, alpha = read_image(meta.image)
    legend = _legend(section, str(p))
    state = trinary_grid(rgb, alpha, meta)
    try:
        fill = legend.code(unknown or section.unknown)
    except MazeplanError as err:
        raise MazeplanError(f"{p}: unknown cells: {err}") from None
    grid = np.where(state == OCCUPIED, legend.code("wall"), np.where(state == FREE, legend.code("free"), fill))
    grid = grid.astype(np.int16 if len(legend) > 127 else np.int8)
    explicit = {**section.colors, **{k: terrain_layer.parse_color(v, f"--terrain-color {k}")
                                     for k, v in (colors or {}).items()}}
    layer_path = Path(terrain_image) if terrain_image is not None else (
        None if section.terrain_image is None else _beside(p, section.terrain_image))
    if layer_path is not None or explicit:
        table = {k: v for k, v in terrain_layer.DEFAULT_COLORS.items() if k in legend.names} if layer_path else {}
        table.update(explicit)
        layer, layer_alpha = (rgb, alpha) if layer_path is None else read_image(layer_path)
        opaque = None if layer_alpha is None else layer_alpha > 0
        try:
            grid = terrain_layer.paint(grid, layer, opaque, table, legend, str(layer_path or meta.image))
        except MazeplanError as err:
            raise MazeplanError(f"{p}: {err}") from None
    frame = MapFrame(grid.shape[0], grid.shape[1], meta.resolution, meta.origin)
    if cell_size is not None:
        factor = terrain_layer.cell_factor(cell_size, meta.resolution)
        grid, frame = terrain_layer.downsample(grid, legend, frame, factor)
    grid.setflags(write=False)
    return RosMap(grid, legend, frame, meta, section.start_xy, section.goal_xy, p.stem, str(p))


def images_of(path: str | Path) -> list[Path]:
    """The image files the map YAML ``path`` reads (its image and terrain layer), so that no output replaces
    them; none if the YAML cannot be read (loading it says why).

    Example:
        >>> import tempfile, pathlib
        >>> from mazeplan import parse_text
        >>> yaml_path = write_ros_map(parse_text("S.oG"), pathlib.Path(tempfile.mkdtemp()) / "m.yaml")
        >>> [p.name for p in images_of(yaml_path)]
        ['m.pgm', 'm.terrain.png']
    """
    p = Path(path)
    try:
        meta, section = parse_map_yaml(read_text(p), str(p))
    except MazeplanError:
        return []
    return [_beside(p, meta.image)] + ([] if section.terrain_image is None else [_beside(p, section.terrain_image)])


def _beside(yaml_path: Path, name: Path) -> Path:
    return name if name.is_absolute() else yaml_path.parent / name


def _legend(section: MazeplanSection, source: str) -> Legend:
    try:
        return Legend.default().extended(section.terrains)
    except MazeplanError as err:
        raise FormatError(f"mazeplan.terrain: {err}", source) from None


def write_ros_map(maze: Maze, path: str | Path, *, resolution: float = 0.05, origin: Pose2D = (0.0, 0.0, 0.0),
                  image_format: str = "pgm") -> Path:
    """Write ``maze`` as a map_server map: ``path`` (YAML), a trinary image beside it, and a terrain layer.

    Impassable cells are black (occupied), others near-white (free), with map_saver's grey levels
    and thresholds. Terrain other than free and wall goes to ``<stem>.terrain.png`` with its colours in
    the YAML's ``mazeplan`` section, as do the start and goal (cell centres, in metres). Reading it
    back gives an equal maze for any legend that begins with free and wall (every built-in one).

    Returns:
        The YAML's path.
    """
    import yaml
    from PIL import Image

    p = Path(path)
    if p.suffix not in SUFFIXES:
        raise MazeplanError(f"{p}: a ROS map is written as a .yaml file")
    if image_format not in ("pgm", "png"):
        raise MazeplanError(f"image_format must be 'pgm' or 'png', got {image_format!r}")
    frame = MapFrame(maze.shape[0], maze.shape[1], resolution, origin)
    image, layer_path = written_beside(p, image_format)
    _save_image(Image.fromarray(np.where(maze.passable, FREE_PIXEL, OCCUPIED_PIXEL).astype(np.uint8), "L"), image,
                image_format)
    doc = {"image": image.name, "mode": "trinary", "resolution": resolution, "origin": list(frame.origin),
           "negate": 0, **SAVER_THRESHOLDS}
    section: dict[str, object] = {"start_xy": list(frame.xy(maze.start)), "goal_xy": list(frame.xy(maze.goal))}
    painted = [t for t in maze.legend.terrains if t.name not in ("free", "wall")]
    if painted:
        colors = terrain_layer.distinct_colors([t.name for t in painted])
        layer = np.zeros(maze.shape + (4,), dtype=np.uint8)
        for t in painted:
            layer[maze.terrain == maze.legend.code(t.name)] = (*colors[t.name], 255)
        _save_image(Image.fromarray(layer, "RGBA"), layer_path, "png")
        section["terrain_image"] = layer_path.name
        section["terrain"] = [_entry(t, colors[t.name]) for t in painted]
    doc["mazeplan"] = section
    write_atomic(p, yaml.safe_dump(doc, sort_keys=False, default_flow_style=None))
    return p


def written_beside(path: Path, image_format: str = "pgm") -> tuple[Path, Path]:
    """The image and the terrain layer :func:`write_ros_map` writes beside the YAML ``path``.

    Example:
        >>> [p.name for p in written_beside(Path("robot.yaml"))]
        ['robot.pgm', 'robot.terrain.png']
    """
    return path.with_suffix("." + image_format), path.with_name(path.stem + ".terrain.png")


def is_map_image(path: str | Path) -> bool:
    """Whether ``path`` holds an image a map could be drawn in (PGM or PNG, by its header, not its name)."""
    with Path(path).open("rb") as f:
        head = f.read(8)
    return head.startswith(b"\x89PNG\r\n\x1a\n") or head[:2] in (b"P2", b"P5")


def _save_image(image: object, path: Path, fmt: str) -> None:
    import io

    buf = io.BytesIO()
    image.save(buf, format="PPM" if fmt == "pgm" else "PNG")  # type: ignore[attr-defined]
    write_atomic(path, buf.getvalue())


def _entry(t: Terrain, rgb: terrain_layer.RGB) -> dict[str, object]:
    color = "#{:02x}{:02x}{:02x}".format(*rgb)
    if t in DEFAULT_TERRAIN:
        return {"name": t.name, "color": color}
    return {"name": t.name, "color": color, "symbol": t.symbol, "passable": t.passable, "penalty": t.penalty,
            "slip": t.slip}


def load_ros_maze(path: str | Path, start: Cell | None = None, goal: Cell | None = None) -> Maze:
    """:func:`mazeplan.formats.load_maze` for a ``.yaml`` map: endpoints as cells or from the YAML."""
    return read_ros_map(path).maze(start, goal)
