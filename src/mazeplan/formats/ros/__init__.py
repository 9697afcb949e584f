"""ROS map_server maps (``map.yaml`` and a PGM or PNG image): read as the map server does, written as map_saver does.

- :func:`read_ros_map` / :class:`RosMap`: the planning grid, its legend and metric frame;
  ``RosMap.maze(start_xy=..., goal_xy=...)`` places the endpoints in metres.
- :func:`write_ros_map`: a maze as a map (YAML, trinary PGM, terrain layer).
- :mod:`~mazeplan.formats.ros.occupancy`: the pixel rules (thresholds, ``negate``, trinary, scale, raw).
- :mod:`~mazeplan.formats.ros.terrain_layer`: colour layers for speed bumps, oil and custom terrain; downsampling.
"""

from mazeplan.formats.ros.maps import SUFFIXES, RosMap, load_ros_maze, read_ros_map, write_ros_map
from mazeplan.formats.ros.metadata import MapMetadata, parse_map_yaml
from mazeplan.formats.ros.occupancy import occupancy_grid, read_image, trinary_grid

__all__ = ["SUFFIXES", "MapMetadata", "RosMap", "load_ros_maze", "occupancy_grid", "parse_map_yaml", "read_image",
           "read_ros_map", "trinary_grid", "write_ros_map"]
