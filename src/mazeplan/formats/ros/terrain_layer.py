"""Terrain on ROS maps: a colour layer that paints speed bumps, oil or custom terrain, and coarser cells.

A colour table maps terrain names to RGB colours; the pixels of a layer image (or of the map
image itself) that have exactly such a colour, fully or partly opaque, get that terrain; others
keep what the occupancy says. Downsampling merges k x k cells into one, counted from the map's
lower-left corner (so the origin stays put), and keeps thin features: a merged cell is impassable
if any of its cells is, else the commonest terrain other than ``free`` among its cells if there is
one, else free.
"""

from __future__ import annotations

import colorsys
import math
from collections.abc import Mapping

import numpy as np

from mazeplan import palette
from mazeplan.errors import MazeplanError
from mazeplan.formats.frame import MapFrame
from mazeplan.terrain import Legend

RGB = tuple[int, int, int]

#: Colours of the built-in terrain in a terrain layer: those of mazeplan's figures (:mod:`mazeplan.palette`).
DEFAULT_COLORS: dict[str, RGB] = {name: palette.rgb(palette.TERRAIN_COLORS[name]) for name in ("speed_bump", "oil")}


def parse_color(text: object, what: str) -> RGB:
    """An RGB colour from ``#rrggbb``, ``#rgb``, ``rgb(r, g, b)`` or a colour name (Pillow's ImageColor).

    Example:
        >>> parse_color("#ff8c00", "speed_bump"), parse_color("white", "free")
        ((255, 140, 0), (255, 255, 255))
    """
    from PIL import ImageColor

    try:
        return ImageColor.getrgb(str(text))[:3]  # type: ignore[return-value]
    except ValueError:
        raise MazeplanError(f"{what}: {text!r} is not a colour (expected #rrggbb, rgb(r, g, b) or a name)") from None


def distinct_colors(names: list[str]) -> dict[str, RGB]:
    """A colour for each of ``names``: the built-in colour where there is one, else distinct generated hues.

    Example:
        >>> distinct_colors(["oil", "mud"])
        {'oil': (255, 51, 204), 'mud': (217, 181, 54)}
    """
    used = set(DEFAULT_COLORS.values()) | {(0, 0, 0), (255, 255, 255)}
    out: dict[str, RGB] = {}
    k = 0
    for name in names:
        if name in DEFAULT_COLORS:
            out[name] = DEFAULT_COLORS[name]
            continue
        while True:
            r, g, b = colorsys.hsv_to_rgb((0.13 + 0.618034 * k) % 1.0, 0.75, 0.85 - 0.1 * (k // 8 % 4))
            k += 1
            rgb = (round(255 * r), round(255 * g), round(255 * b))
            if rgb not in used:
                break
        used.add(rgb)
        out[name] = rgb
    return out


def paint(terrain: np.ndarray, layer: np.ndarray, opaque: np.ndarray | None, colors: Mapping[str, RGB],
          legend: Legend, source: str) -> np.ndarray:
    """``terrain`` with every pixel of ``layer`` whose colour is in ``colors`` set to that terrain.  # [H, W]

    Args:
        terrain: Terrain codes of the map.  # [H, W]
        layer: RGB of the layer image, 0..255.  # [H, W, 3]
        opaque: Which layer pixels are not fully transparent (None: all).  # [H, W] bool
        colors: Terrain name -> colour.
        legend: The map's legend (names must be in it).
        source: The layer's file name, for errors.

    Example:
        >>> layer = np.zeros((1, 3, 3)); layer[0, 1] = DEFAULT_COLORS["oil"]
        >>> paint(np.zeros((1, 3), np.int8), layer, None, DEFAULT_COLORS, Legend.default(), "t.png").tolist()
        [[0, 3, 0]]
    """
    if layer.shape[:2] != terrain.shape:
        raise MazeplanError(f"{source}: the terrain layer is {layer.shape[1]} x {layer.shape[0]} pixels, "
                            f"the map {terrain.shape[1]} x {terrain.shape[0]}")
    seen: dict[RGB, str] = {}
    for name, rgb in colors.items():
        if rgb in seen:
            raise MazeplanError(f"{source}: terrain {seen[rgb]!r} and {name!r} have the same colour {rgb}")
        seen[rgb] = name
    out = np.array(terrain)
    rounded = np.rint(layer).astype(np.int64)
    packed = (rounded[..., 0] << 16) | (rounded[..., 1] << 8) | rounded[..., 2]
    for name, (r, g, b) in colors.items():
        hit = packed == (r << 16 | g << 8 | b)
        if opaque is not None:
            hit &= opaque
        out[hit] = legend.code(name)
    return out


def cell_factor(cell_size: float, resolution: float) -> int:
    """How many map cells make one planning cell of ``cell_size`` metres; a whole number or a clear error.

    Example:
        >>> cell_factor(0.25, 0.05)
        5
    """
    if not (math.isfinite(cell_size) and cell_size > 0):
        raise MazeplanError(f"--cell-size must be a positive number of metres, got {cell_size}")
    k = round(cell_size / resolution)
    if k < 1 or abs(k * resolution - cell_size) > 1e-6 * cell_size:
        raise MazeplanError(f"--cell-size {cell_size:g} is not a whole multiple of the map's resolution "
                            f"{resolution:g} m")
    return int(k)


def downsample(terrain: np.ndarray, legend: Legend, frame: MapFrame, k: int) -> tuple[np.ndarray, MapFrame]:
    """Merge k x k cells (see the module's rule); returns the coarse grid and its frame.

    Example:
        >>> from mazeplan.terrain import Legend
        >>> grid = np.array([[0, 0, 0], [0, 2, 0], [1, 0, 0], [0, 0, 0]], dtype=np.int8)
        >>> coarse, f = downsample(grid, Legend.default(), MapFrame(4, 3, 0.5), 2)
        >>> coarse.tolist(), f.resolution, (f.rows, f.cols)
        ([[2, 0], [1, 0]], 1.0, (2, 2))
    """
    if k == 1:
        return terrain, frame
    h, w = terrain.shape
    hb, wb = -(-h // k), -(-w // k)
    up = np.full((hb * k, wb * k), -1, dtype=np.int16)  # row 0 = the map's bottom row; -1 = past the edge
    up[:h, :w] = terrain[::-1]
    blocks = up.reshape(hb, k, wb, k).transpose(0, 2, 1, 3).reshape(hb, wb, k * k)
    rank = np.array([2 if not t.passable else (0 if t.name == "free" else 1) for t in legend.terrains])
    best = np.full((hb, wb), -1.0)
    coarse = np.zeros((hb, wb), dtype=terrain.dtype)
    for code in np.unique(terrain).tolist():  # ascending: the lowest code wins a tie
        score = (blocks == code).sum(axis=2).astype(np.float64)
        score = np.where(score > 0, score + rank[code] * (k * k + 1), -1.0)
        better = score > best
        coarse[better], best[better] = code, score[better]
    return coarse[::-1].copy(), MapFrame(hb, wb, frame.resolution * k, frame.origin, frame.frame_id)
