"""``solve``'s options for ROS maps (endpoints in metres, unknown cells, terrain layer, cell size), path files,
and the robot's footprint (``--robot-radius`` and Nav2's inflation layer, for ``solve`` and ``show``)."""

from __future__ import annotations

import argparse
import math
from typing import TYPE_CHECKING

from mazeplan.errors import MazeplanError

if TYPE_CHECKING:  # imported where used: registering the options must not import numpy (mazeplan --help)
    from mazeplan.formats.frame import MapFrame
    from mazeplan.maze import Maze


def point(text: str) -> tuple[float, float]:
    """Parse ``X,Y`` (metres)."""
    try:
        x, y = (float(v) for v in text.split(","))
        if not (math.isfinite(x) and math.isfinite(y)):
            raise ValueError
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected X,Y in metres, got {text!r}") from None
    return (x, y)


def color(text: str) -> tuple[str, str]:
    """Parse ``NAME=COLOR``."""
    name, sep, value = text.partition("=")
    if not (sep and name and value):
        raise argparse.ArgumentTypeError(f"expected NAME=COLOR (e.g. oil=#ff33cc), got {text!r}")
    return name, value


def add_map_options(p: argparse.ArgumentParser, path_out: bool = True) -> None:
    """The option group for ROS maps and (``path_out``) path output."""
    g = p.add_argument_group("ROS maps (.yaml) and path output" if path_out else "ROS maps (.yaml)")
    add_xy_options(g)
    g.add_argument("--cell-size", type=float, metavar="M", help="plan on cells of M metres, a whole multiple of "
                   "the map's resolution (merged cells keep walls and terrain)")
    g.add_argument("--unknown", metavar="TERRAIN", help="terrain of unknown cells (default: wall)")
    g.add_argument("--terrain-layer", metavar="IMAGE", help="image the map's size whose colours mark terrain")
    g.add_argument("--terrain-color", type=color, action="append", default=[], metavar="NAME=COLOR",
                   help="colour of terrain NAME in the layer (repeatable; built-in: speed_bump=#ff8c00, "
                   "oil=#ff33cc)")
    if path_out:
        g.add_argument("--path-out", metavar="FILE", help="write the path: .csv (cells and metres) or .json / "
                       ".yaml (nav_msgs/Path poses in the map frame)")


def add_footprint_options(p: argparse.ArgumentParser) -> None:
    """The robot's footprint: ``--robot-radius`` and the inflation cost (Nav2's ``costmap_2d`` rules)."""
    g = p.add_argument_group("robot footprint (Nav2's costmap rules; metres on a ROS map, cells elsewhere)")
    g.add_argument("--robot-radius", type=float, metavar="R", help="plan for a round robot of radius R: cells "
                   "whose centre is within R of an obstacle (or unknown-as-wall) cell become impassable")
    g.add_argument("--inflation-radius", type=float, metavar="R", help="add Nav2's inflation cost out to R "
                   "(Nav2's default 0.55 m), so that plans keep away from obstacles where they can")
    g.add_argument("--cost-scaling", type=float, default=10.0, metavar="S", help="Nav2's cost_scaling_factor: "
                   "cost 252 exp(-S (d - radius)) at distance d (default 10.0, per metre on a ROS map)")
    g.add_argument("--cost-weight", type=float, default=2.0, metavar="K", help="entering a cell of cost c earns "
                   "-K c / 252 (default 2.0, Smac Planner 2D's weight)")


def inflate_for(args: argparse.Namespace, maze: Maze, frame: MapFrame | None) -> Maze:
    """The maze for the robot the footprint options describe (``frame``: a ROS map's, radii in metres)."""
    if args.robot_radius is None:
        flags = [f for f, v in (("--inflation-radius", args.inflation_radius), ("--cost-scaling", args.cost_scaling
                 != 10.0), ("--cost-weight", args.cost_weight != 2.0)) if v]
        if flags:
            raise MazeplanError(f"{flags[0]} needs --robot-radius R (0 for a point robot)")
        return maze
    return maze.inflated(args.robot_radius, inflation_radius=args.inflation_radius, cost_scaling=args.cost_scaling,
                         cost_weight=args.cost_weight, frame=frame)


def footprint_line(args: argparse.Namespace, maze: Maze, ros: bool) -> str | None:
    """A summary line of the footprint (None without ``--robot-radius``).

    Example:
        >>> from mazeplan import parse_text
        >>> args = argparse.Namespace(robot_radius=1.0, inflation_radius=None, cost_weight=2.0)
        >>> footprint_line(args, parse_text("S.....\\n......\\n...#..\\n.....G").inflated(1.0), ros=False)
        'robot radius 1 cells: 4 cells inscribed (impassable), 0 with an inflation cost'
    """
    if args.robot_radius is None:
        return None
    from mazeplan.inflation import COST_PREFIX, INSCRIBED

    unit = "m" if ros else "cells"
    counts = maze.counts()
    costly = sum(n for name, n in counts.items() if name.startswith(COST_PREFIX))
    tail = "" if args.inflation_radius is None else (f" out to {args.inflation_radius:g} {unit} (cost weight "
                                                      f"{args.cost_weight:g})")
    return (f"robot radius {args.robot_radius:g} {unit}: {counts.get(INSCRIBED, 0)} cells inscribed (impassable), "
            f"{costly} with an inflation cost{tail}")


def add_xy_options(g: argparse._ArgumentGroup) -> None:
    """``--start-xy`` and ``--goal-xy``: a ROS map's endpoints in metres."""
    g.add_argument("--start-xy", type=point, metavar="X,Y", help="start in map metres (a ROS map)")
    g.add_argument("--goal-xy", type=point, metavar="X,Y", help="goal in map metres (a ROS map)")


def load_endpoints(path: str, args: argparse.Namespace) -> Maze:
    """The maze of ``path`` with the start and goal the options give (cells, a scenario line, or metres on
    a ROS map), for the commands that take no other map option (``tune``)."""
    from mazeplan.cli.options import scen_index_of
    from mazeplan.formats import load_maze
    from mazeplan.formats.ros import SUFFIXES, read_ros_map

    if str(path).endswith(SUFFIXES):
        return read_ros_map(path).maze(args.start, args.goal, args.start_xy, args.goal_xy)
    xy = [f"--{k.replace('_', '-')}" for k in ("start_xy", "goal_xy") if getattr(args, k) is not None]
    if xy:
        raise MazeplanError(f"{xy[0]} needs a ROS map (.yaml); {path} is not one")
    return load_maze(path, start=args.start, goal=args.goal, scen=args.scen, scen_index=scen_index_of(args))


def load_for_solve(args: argparse.Namespace, planned: bool = True) -> tuple[Maze, MapFrame]:
    """The maze the options name and its metric frame (1 m cells for files that are not ROS maps); a text
    maze that is to be ``planned`` is refused before it is read if its size alone cannot fit
    (:func:`~mazeplan.limits.check_plan_shape`)."""
    from mazeplan.cli.options import connectivity_of, scen_index_of
    from mazeplan.formats import load_maze
    from mazeplan.formats.frame import MapFrame
    from mazeplan.formats.ros import SUFFIXES, read_ros_map

    if str(args.maze).endswith(SUFFIXES):
        ros = read_ros_map(args.maze, unknown=args.unknown, terrain_image=args.terrain_layer,
                           colors=dict(args.terrain_color), cell_size=args.cell_size)
        return ros.maze(args.start, args.goal, args.start_xy, args.goal_xy), ros.frame
    used = [f"--{k.replace('_', '-')}" for k in ("start_xy", "goal_xy", "cell_size", "unknown", "terrain_layer")
            if getattr(args, k) is not None] + (["--terrain-color"] if args.terrain_color else [])
    if used:
        raise MazeplanError(f"{used[0]} needs a ROS map (.yaml); {args.maze} is not one")
    from mazeplan.limits import check_plan_shape

    connectivity = connectivity_of(args)[0]
    maze = load_maze(args.maze, start=args.start, goal=args.goal, scen=args.scen, scen_index=scen_index_of(args),
                     fits=(lambda shape: check_plan_shape(args.maze, shape, connectivity)) if planned else None)
    return maze, MapFrame.of_maze(maze.shape)


def write_path_out(args: argparse.Namespace, cells: list[tuple[int, int]], frame: MapFrame) -> None:
    """Write ``--path-out`` if given."""
    if args.path_out:
        from mazeplan.formats.paths import write_path

        write_path(args.path_out, cells, frame)
