"""The map YAML: the map server's fields, and mazeplan's optional section (which ROS's tools ignore).

map_server needs ``image`` (relative to the YAML's folder), ``resolution`` (m per pixel), ``origin``
([x, y, yaw] of the lower-left pixel's corner), ``negate`` (0 or 1), ``occupied_thresh`` and
``free_thresh``; ``mode`` (``trinary``, ``scale`` or ``raw``) is optional. Other keys are ignored,
as by ROS, except ``mazeplan``: ``unknown`` (the terrain of unknown cells), ``terrain_image`` (a
colour layer), ``terrain`` (a list of ``{name, color}``, plus ``symbol``, ``passable``, ``penalty``
and ``slip`` for custom terrain), ``start_xy`` and ``goal_xy`` (metres).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from mazeplan.errors import FormatError
from mazeplan.files import split_lines
from mazeplan.formats.frame import Pose2D
from mazeplan.formats.json import terrain_entry
from mazeplan.formats.ros import terrain_layer
from mazeplan.terrain import DEFAULT_TERRAIN, Terrain

MODES = ("trinary", "scale", "raw")
XY = tuple[float, float]


@dataclass(frozen=True)
class MapMetadata:
    """The map server's fields of a map YAML.

    Attributes:
        image: The image file, resolved against the YAML's folder.
        resolution: Metres per pixel.
        origin: (x, y, yaw) of the lower-left corner of the lower-left pixel.
        negate: Whether black means free.
        occupied_thresh: Occupancy above this is occupied.
        free_thresh: Occupancy below this is free.
        mode: ``trinary``, ``scale`` or ``raw``.
    """

    image: Path
    resolution: float
    origin: Pose2D
    negate: bool
    occupied_thresh: float
    free_thresh: float
    mode: str = "trinary"


@dataclass(frozen=True)
class MazeplanSection:
    """The optional ``mazeplan`` section of a map YAML (ignored by ROS)."""

    unknown: str = "wall"
    terrain_image: Path | None = None
    colors: dict[str, terrain_layer.RGB] = field(default_factory=dict)
    terrains: tuple[Terrain, ...] = ()
    start_xy: XY | None = None
    goal_xy: XY | None = None


def _number(doc: dict[str, Any], key: str, source: str) -> float:
    value = doc.get(key)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise FormatError(f"{key!r} must be a finite number, got {value!r}", source)
    return float(value)


def _xy(value: Any, key: str, source: str) -> XY:
    if not (isinstance(value, list) and len(value) == 2):
        raise FormatError(f"mazeplan.{key} must be [x, y] in metres, got {value!r}", source)
    return (_number({"x": value[0]}, "x", source), _number({"y": value[1]}, "y", source))


def _loader() -> type:
    """PyYAML's safe loader, reading numbers as ROS's yaml-cpp does: ``5e-2`` and ``-2e0`` are floats
    (YAML 1.1, PyYAML's default, wants a dot and a signed exponent and reads them as strings)."""
    import re

    import yaml

    class Loader(yaml.SafeLoader):
        pass

    Loader.add_implicit_resolver("tag:yaml.org,2002:float", re.compile(
        r"^[-+]?(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9_]+)[eE][-+]?[0-9]+$"), list("-+0123456789."))
    return Loader


def parse_map_yaml(text: str, source: str = "<string>") -> tuple[MapMetadata, MazeplanSection]:
    """The metadata and mazeplan section of a map YAML; relative image paths stay relative.

    Example:
        >>> meta, _ = parse_map_yaml("image: m.pgm\\nresolution: 0.05\\norigin: [-1, -2, 0]\\nnegate: 0\\n"
        ...                          "occupied_thresh: 0.65\\nfree_thresh: 0.196\\n")
        >>> meta.mode, meta.origin, meta.resolution
        ('trinary', (-1.0, -2.0, 0.0), 0.05)
    """
    import yaml

    try:
        doc = yaml.load(text, Loader=_loader())  # noqa: S506 - a SafeLoader with one more number form
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        problem = getattr(err, "problem", None) or str(err).splitlines()[0]
        line = None if mark is None else min(mark.line + 1, len(split_lines(text)))  # not past the last line
        raise FormatError(f"not valid YAML: {problem}", source, line) from None
    if not isinstance(doc, dict):
        raise FormatError("expected a map_server YAML mapping (image, resolution, origin, ...)", source)
    missing = [k for k in ("image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh")
               if k not in doc]
    if missing:
        raise FormatError(f"missing {', '.join(repr(k) for k in missing)} (map_server needs image, resolution, "
                          "origin, negate, occupied_thresh and free_thresh)", source)
    if not isinstance(doc["image"], str) or not doc["image"]:
        raise FormatError(f"'image' must be a file name, got {doc['image']!r}", source)
    resolution = _number(doc, "resolution", source)
    origin = doc["origin"]
    if not (isinstance(origin, list) and len(origin) == 3):
        raise FormatError(f"'origin' must be [x, y, yaw], got {origin!r}", source)
    pose = tuple(_number({"origin": v}, "origin", source) for v in origin)
    if doc["negate"] not in (0, 1):  # 0, 1, false, true
        raise FormatError(f"'negate' must be 0 or 1, got {doc['negate']!r}", source)
    occ, free = _number(doc, "occupied_thresh", source), _number(doc, "free_thresh", source)
    if not 0.0 <= free <= occ <= 1.0:
        raise FormatError(f"thresholds must satisfy 0 <= free_thresh <= occupied_thresh <= 1, got "
                          f"free_thresh {free:g}, occupied_thresh {occ:g}", source)
    mode = doc.get("mode", "trinary")
    if mode not in MODES:
        raise FormatError(f"'mode' must be trinary, scale or raw, got {mode!r}", source)
    if not resolution > 0:
        raise FormatError(f"'resolution' must be positive, got {resolution:g}", source)
    meta = MapMetadata(Path(doc["image"]), resolution, pose, bool(doc["negate"]), occ, free, mode)  # type: ignore[arg-type]
    return meta, _section(doc.get("mazeplan") or {}, source)


def _section(sec: Any, source: str) -> MazeplanSection:
    keys = ("unknown", "terrain_image", "terrain", "start_xy", "goal_xy")
    if not isinstance(sec, dict) or set(sec) - set(keys):
        bad = sorted(set(sec) - set(keys)) if isinstance(sec, dict) else [type(sec).__name__]
        raise FormatError(f"'mazeplan' section: unexpected {bad[0]!r}; expected {', '.join(keys)}", source)
    colors, terrains = {}, []
    entries = sec.get("terrain", [])
    if not isinstance(entries, list):
        raise FormatError("mazeplan.terrain must be a list of {name, color, ...}", source)
    builtin = {t.name: t for t in DEFAULT_TERRAIN}
    for k, entry in enumerate(entries):
        if not isinstance(entry, dict) or "name" not in entry or "color" not in entry:
            raise FormatError(f"mazeplan.terrain entry {k}: needs 'name' and 'color'", source)
        rest = {key: v for key, v in entry.items() if key != "color"}
        name = str(entry["name"])
        colors[name] = terrain_layer.parse_color(entry["color"], f"{source}: mazeplan.terrain {name!r}")
        terrains.append(builtin[name] if set(rest) == {"name"} and name in builtin else terrain_entry(rest, k, source))
    image = sec.get("terrain_image")
    if image is not None and not (isinstance(image, str) and image):
        raise FormatError(f"mazeplan.terrain_image must be a file name, got {image!r}", source)
    unknown = sec.get("unknown", "wall")
    if not (isinstance(unknown, str) and unknown):
        raise FormatError(f"mazeplan.unknown must be a terrain name, got {unknown!r}", source)
    return MazeplanSection(unknown, None if image is None else Path(image), colors, tuple(terrains),
                           *(None if sec.get(k) is None else _xy(sec[k], k, source) for k in ("start_xy", "goal_xy")))


