"""Hypothesis fuzzing of the ROS map YAML parser: any text either parses or raises mazeplan's own error.

``MAZEPLAN_FUZZ_EXAMPLES`` scales the number of examples (default 150), as for the other parsers.
"""

from __future__ import annotations

import os

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from mazeplan import FormatError, MazeplanError
from mazeplan.formats.ros import parse_map_yaml

FUZZ = settings(max_examples=int(os.environ.get("MAZEPLAN_FUZZ_EXAMPLES", "150")), deadline=None, database=None,
                suppress_health_check=[HealthCheck.too_slow])
VALID = ("image: m.pgm\nmode: scale\nresolution: 0.05\norigin: [-1.0, 2.0, 0.5]\nnegate: 1\noccupied_thresh: 0.65\n"
         "free_thresh: 0.196\nmazeplan:\n  unknown: oil\n  terrain_image: t.png\n  start_xy: [0.1, 0.2]\n"
         "  terrain:\n  - {name: mud, color: '#8b4513', symbol: m, passable: true, penalty: -3, slip: 0.1}\n")
VALUES = st.one_of(st.none(), st.booleans(), st.integers(-3, 3), st.floats(allow_nan=True), st.text(max_size=8),
                   st.lists(st.floats(-5, 5), max_size=4), st.dictionaries(st.text(max_size=6), st.integers(),
                                                                            max_size=2))


def check(text: str) -> None:
    try:
        meta, section = parse_map_yaml(text, "fuzzed.yaml")
    except FormatError as err:
        assert str(err).startswith("fuzzed.yaml")
    except MazeplanError as err:
        assert "fuzzed.yaml" in str(err)
    else:
        assert meta.resolution > 0 and 0 <= meta.free_thresh <= meta.occupied_thresh <= 1
        assert meta.mode in ("trinary", "scale", "raw") and len(meta.origin) == 3
        assert section.unknown


@FUZZ
@given(st.text(max_size=200))
def test_random_text(text):
    check(text)


@FUZZ
@given(st.sampled_from(VALID.splitlines()), st.sampled_from(["image", "resolution", "origin", "negate", "mode",
                                                            "occupied_thresh", "free_thresh", "unknown",
                                                            "terrain_image", "start_xy"]), VALUES)
def test_one_field_replaced(line, key, value):
    import yaml

    doc = yaml.safe_load(VALID)
    target = doc["mazeplan"] if key in ("unknown", "terrain_image", "start_xy") else doc
    target[key] = value
    check(yaml.safe_dump(doc))
    check(VALID.replace(line, line[: len(line) // 2]))
