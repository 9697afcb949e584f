"""Planned paths out: a CSV of cells and metres, or a ``nav_msgs/Path``-shaped YAML or JSON document.

The ``nav_msgs/msg/Path`` layout (ROS 2): ``header`` (``stamp`` with ``sec`` and ``nanosec``,
``frame_id``) and ``poses``, a list of ``geometry_msgs/msg/PoseStamped`` (a header and a ``pose``
with ``position`` x, y, z and ``orientation`` as a quaternion x, y, z, w). Poses are cell centres
in the map frame; each faces along its next move (the last keeps the last move's heading).
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from mazeplan.errors import MazeplanError
from mazeplan.files import read_text, split_lines, write_atomic
from mazeplan.formats.frame import MapFrame
from mazeplan.maze import Cell

#: Suffixes :func:`write_path` writes, and the format of each.
PATH_FORMATS = {".csv": "csv", ".json": "json", ".yaml": "yaml", ".yml": "yaml"}
CSV_COLUMNS = ("step", "row", "col", "x", "y", "yaw")


def path_table(cells: Sequence[Cell], frame: MapFrame) -> list[dict[str, float]]:
    """One row per cell: step, row, col, and the cell centre's x, y (metres) and heading yaw (radians).

    Example:
        >>> path_table([(1, 0), (0, 0)], MapFrame(rows=2, cols=1, resolution=0.5))[1]
        {'step': 1, 'row': 0, 'col': 0, 'x': 0.25, 'y': 0.75, 'yaw': 1.570796326795}
    """
    xy, yaw = frame.xy_array(cells), frame.headings(cells)
    return [{"step": k, "row": int(r), "col": int(c), "x": round(float(x), 12), "y": round(float(y), 12),
             "yaw": round(float(a), 12)} for k, ((r, c), (x, y), a) in enumerate(zip(cells, xy, yaw))]


def nav_path(cells: Sequence[Cell], frame: MapFrame, stamp: float = 0.0) -> dict[str, Any]:
    """The path as a ``nav_msgs/msg/Path`` message in plain dicts and lists.

    Args:
        cells: The path's cells (row, col), start first.
        frame: The map frame the poses are in (its ``frame_id`` goes in every header).
        stamp: Seconds of the message's time stamp (0: "latest" to tf).

    Example:
        >>> msg = nav_path([(0, 0), (0, 1)], MapFrame(rows=1, cols=2))
        >>> msg["header"]["frame_id"], msg["poses"][1]["pose"]["position"]
        ('map', {'x': 1.5, 'y': 0.5, 'z': 0.0})
    """
    sec = math.floor(stamp)

    def header() -> dict[str, Any]:  # a new one each time: YAML would write a shared one as an alias
        return {"stamp": {"sec": sec, "nanosec": round((stamp - sec) * 1e9)}, "frame_id": frame.frame_id}

    poses = [{"header": header(), "pose": {"position": {"x": row["x"], "y": row["y"], "z": 0.0},
                                         "orientation": _quaternion(row["yaw"])}}
             for row in path_table(cells, frame)]
    return {"header": header(), "poses": poses}


def _quaternion(yaw: float) -> dict[str, float]:
    return {"x": 0.0, "y": 0.0, "z": round(math.sin(yaw / 2), 12), "w": round(math.cos(yaw / 2), 12)}


def check_path_file(path: str | os.PathLike[str]) -> Path:
    """``path`` if :func:`write_path` can write it (known suffix, existing folder), else a clear error."""
    p = Path(path)
    if p.suffix.lower() not in PATH_FORMATS:
        raise MazeplanError(f"--path-out {str(p)!r}: expected a .csv, .json or .yaml file name, got suffix "
                            f"{p.suffix!r}")
    if not p.resolve().parent.is_dir():
        raise MazeplanError(f"--path-out {str(p)!r}: the folder does not exist")
    return p


def is_path_file(path: str | os.PathLike[str]) -> bool:
    """Whether ``path`` holds a path as :func:`write_path` writes it: a CSV with its header, or a JSON / YAML
    document with exactly a ``nav_msgs/Path``'s ``header`` and ``poses`` (so a ``settings.json`` or a
    ``nav2_params.yaml`` is not one).

    Example:
        >>> import tempfile, pathlib
        >>> p = pathlib.Path(tempfile.mkdtemp()) / "settings.json"; _ = p.write_text('{"a": 1}')
        >>> is_path_file(p), is_path_file(write_path(p.with_name("p.json"), [(0, 0)], MapFrame(rows=1, cols=1)))
        (False, True)
    """
    p = Path(path)
    fmt = PATH_FORMATS.get(p.suffix.lower())
    if fmt is None:
        return False
    text = read_text(p)
    if fmt == "csv":
        return split_lines(text)[:1] == [",".join(CSV_COLUMNS)]
    try:
        if fmt == "json":
            doc = json.loads(text)
        else:
            import yaml

            doc = yaml.safe_load(text)
    except Exception:  # noqa: BLE001 - any parse error: not a path this module wrote
        return False
    return isinstance(doc, dict) and set(doc) == {"header", "poses"} and isinstance(doc["poses"], list)


def format_path(cells: Sequence[Cell], frame: MapFrame, fmt: str) -> str:
    """The path as ``csv``, ``json`` or ``yaml`` text (see the module's layouts).

    Example:
        >>> print(format_path([(0, 0), (0, 1)], MapFrame(rows=1, cols=2), "csv"), end="")
        step,row,col,x,y,yaw
        0,0,0,0.5,0.5,0.0
        1,0,1,1.5,0.5,0.0
    """
    if fmt == "csv":
        out = io.StringIO()
        writer = csv.DictWriter(out, fieldnames=CSV_COLUMNS, lineterminator="\n")
        writer.writeheader()
        writer.writerows(path_table(cells, frame))
        return out.getvalue()
    msg = nav_path(cells, frame)
    if fmt == "json":
        return json.dumps(msg, indent=1) + "\n"
    if fmt == "yaml":
        import yaml

        return str(yaml.safe_dump(msg, sort_keys=False))
    raise MazeplanError(f"unknown path format {fmt!r}; expected csv, json or yaml")


def write_path(path: str | os.PathLike[str], cells: Sequence[Cell], frame: MapFrame) -> Path:
    """Write the path by the file's suffix: ``.csv``, ``.json``, ``.yaml`` / ``.yml``.

    Example:
        >>> import tempfile, pathlib
        >>> out = write_path(pathlib.Path(tempfile.mkdtemp()) / "p.yaml", [(0, 0)], MapFrame(rows=1, cols=1))
        >>> out.read_text().splitlines()[:3]
        ['header:', '  stamp:', '    sec: 0']
    """
    p = check_path_file(path)
    write_atomic(p, format_path(cells, frame, PATH_FORMATS[p.suffix.lower()]))
    return p
