"""Pixels to occupancy, by the rules of ROS 2's map server (Nav2 ``map_io``).

A pixel's shade is the mean of its red, green and blue (in trinary mode with the alpha channel
averaged in too) over 255; its occupancy is ``1 - shade`` (``shade`` when negated).

- trinary: occupancy above ``occupied_thresh`` is occupied (100), below ``free_thresh`` free (0),
  anything else unknown (-1);
- scale: a pixel that is not fully opaque is unknown; otherwise as trinary, except that between
  the thresholds the value is ``rint(100 (occ - free_thresh) / (occupied_thresh - free_thresh))``;
- raw: the value is ``round(255 shade)`` (``negate`` is not applied), unknown outside 0..100.

For planning (:func:`trinary_grid`) every cell is free, occupied or unknown: in scale mode the
values between the thresholds are unknown, in raw mode a value is read as a percentage against
the thresholds. Grids keep the image's orientation: row 0 is the image's top row.
"""

from __future__ import annotations

import warnings
from pathlib import Path
from typing import Any

import numpy as np

from mazeplan.errors import MazeplanError
from mazeplan.formats.ros.metadata import MapMetadata
from mazeplan.limits import memory_budget

#: Occupancy grid values.
FREE, OCCUPIED, UNKNOWN = 0, 100, -1
_BYTES_PER_PIXEL = 64  # the decoded image as float64 RGB + alpha, occupancy, masks, terrain


def read_image(path: str | Path) -> tuple[np.ndarray, np.ndarray | None]:
    """An image's RGB on a 0..255 scale and its alpha (None without one), by Pillow.  # [H, W, 3], [H, W]"""
    from PIL import Image, UnidentifiedImageError

    p = Path(path)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", Image.DecompressionBombWarning)  # the memory check below decides
            with Image.open(p) as img:
                budget, why = memory_budget()
                if img.width * img.height * _BYTES_PER_PIXEL > budget:
                    raise MazeplanError(f"{p}: a {img.width} x {img.height} image does not fit the memory budget "
                                        f"({why}); use a smaller map")
                img.load()
                return _pixels(img, p)
    except FileNotFoundError:
        raise MazeplanError(f"{p}: no such image file") from None
    except (UnidentifiedImageError, Image.DecompressionBombError, OSError, SyntaxError, ValueError) as err:
        if isinstance(err, MazeplanError):
            raise
        raise MazeplanError(f"{p}: not a readable image ({err})") from None


def _pixels(img: Any, p: Path) -> tuple[np.ndarray, np.ndarray | None]:
    if img.mode in ("I;16", "I;16B", "I;16L", "I"):
        grey = np.asarray(img, dtype=np.float64) / 257.0  # 16-bit grey
        return np.repeat(grey[..., None], 3, axis=2), None
    if img.mode == "P" or "transparency" in img.info:
        img = img.convert("RGBA" if "transparency" in img.info else "RGB")
    elif img.mode not in ("L", "LA", "RGB", "RGBA"):
        img = img.convert("RGBA" if "A" in img.mode else "RGB")
    a = np.asarray(img, dtype=np.float64)
    if a.ndim == 2:
        a = a[..., None]
    colour = a[..., :3] if a.shape[2] >= 3 else np.repeat(a[..., :1], 3, axis=2)
    alpha = a[..., -1] if img.mode in ("LA", "RGBA") else None
    return colour, alpha


def _occupancy(rgb: np.ndarray, alpha: np.ndarray | None, meta: MapMetadata) -> tuple[np.ndarray, np.ndarray]:
    """The shade and the occupancy of each pixel (see the module's rules)."""
    if meta.mode == "trinary" and alpha is not None:
        shade = (rgb.sum(axis=2) + alpha) / 4.0 / 255.0
    else:
        shade = rgb.sum(axis=2) / 3.0 / 255.0
    return shade, (shade if meta.negate else 1.0 - shade)


def occupancy_grid(rgb: np.ndarray, alpha: np.ndarray | None, meta: MapMetadata) -> np.ndarray:
    """The map server's OccupancyGrid values of an image, row 0 the image's top row.  # [H, W] int8

    Example:
        >>> meta = MapMetadata(Path("m.pgm"), 0.05, (0.0, 0.0, 0.0), False, 0.65, 0.196)
        >>> occupancy_grid(np.array([[[254.0] * 3, [205.0] * 3, [0.0] * 3]]), None, meta).tolist()
        [[0, -1, 100]]
    """
    shade, occ = _occupancy(rgb, alpha, meta)
    if meta.mode == "raw":
        raw = np.round(shade * 255.0)
        return np.where(raw <= 100, raw, UNKNOWN).astype(np.int8)
    out = np.full(occ.shape, UNKNOWN, dtype=np.int8)
    out[occ > meta.occupied_thresh] = OCCUPIED
    out[occ < meta.free_thresh] = FREE
    if meta.mode == "scale":
        between = (occ <= meta.occupied_thresh) & (occ >= meta.free_thresh)
        span = meta.occupied_thresh - meta.free_thresh
        out[between] = np.rint((occ[between] - meta.free_thresh) / (span if span > 0 else 1.0) * 100.0)
        if alpha is not None:
            out[alpha < 255] = UNKNOWN
    return out


def trinary_grid(rgb: np.ndarray, alpha: np.ndarray | None, meta: MapMetadata) -> np.ndarray:
    """Each pixel as planning reads it: free (0), occupied (100) or unknown (-1).  # [H, W] int8"""
    if meta.mode == "raw":
        values = occupancy_grid(rgb, alpha, meta).astype(np.float64)
        occ, known = values / 100.0, values >= 0
    else:
        occ, known = _occupancy(rgb, alpha, meta)[1], np.ones(rgb.shape[:2], dtype=bool)
        if meta.mode == "scale" and alpha is not None:
            known = alpha >= 255
    out = np.full(occ.shape, UNKNOWN, dtype=np.int8)
    out[known & (occ > meta.occupied_thresh)] = OCCUPIED
    out[known & (occ < meta.free_thresh)] = FREE
    return out
