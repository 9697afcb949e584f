"""Seeded maze generators: multi-lane, multi-modal, perfect mazes, rooms, braided trade-off mazes, and
terrain painted on a given map.

Every generator takes keyword arguments and a ``seed``, and draws only from
``numpy.random.default_rng(seed)``: the same arguments give the same
:class:`~mazeplan.maze.Maze`. Every maze uses the default legend (free, wall, speed_bump, oil),
has walls all round its border, and is solvable: the goal is reachable from the start with
4-connected moves. That is checked with a flood fill and, where a generator's random walls cut
the goal off, repaired deterministically by opening the fewest walls on a shortest such path.
"""

from __future__ import annotations

from collections.abc import Callable

from mazeplan.generate.mazes import BYTES_PER_CELL, multi_lane, multi_modal, painted, perfect, rooms
from mazeplan.generate.tradeoff import braided
from mazeplan.maze import Maze

#: The generators by the name the command line uses.
GENERATORS: dict[str, Callable[..., Maze]] = {
    "multi-lane": multi_lane,
    "multi-modal": multi_modal,
    "perfect": perfect,
    "rooms": rooms,
}

__all__ = ["BYTES_PER_CELL", "GENERATORS", "braided", "multi_lane", "multi_modal", "painted", "perfect", "rooms"]
