"""Maze file formats: mazeplan text, Moving AI .map/.scen, JSON, ROS map_server maps (.yaml), path files,
terrain changes for replanning."""

from mazeplan.formats.changes import load_changes, parse_changes
from mazeplan.formats.loading import is_maze_file, load_maze, save_maze
from mazeplan.formats.movingai import MovingAIScenario, parse_map, parse_scen, read_scen
from mazeplan.formats.text import format_text, parse_text

__all__ = ["MovingAIScenario", "format_text", "is_maze_file", "load_changes", "load_maze", "parse_changes",
           "parse_map", "parse_scen", "parse_text", "read_scen", "save_maze"]
