"""Seeded trade-off mazes: braided corridors whose passages are speed-bump bands or oil spills.

A perfect maze (:func:`mazeplan.generate.perfect`) has one route between any two cells; braiding
opens extra walls between neighbouring blocks of its lattice, so there are many routes of
different lengths. Every passage between two blocks spans the corridor, so whoever uses it must
cross what lies in it: a passage may be a *bump band* (speed bumps across the corridor) or an
*oil spill* (oil across the corridor and over the block behind it, where a slip throws the robot
against the walls). Routes then trade length against bumps against the risk of slipping, and the
planner's reward design decides which one it takes. Start is the top-left cell, goal the
bottom-right one; the maze is solvable (checked, and repaired like every generator's).
"""

from __future__ import annotations

import numpy as np

from mazeplan.errors import MazeplanError
from mazeplan.generate.mazes import perfect
from mazeplan.maze import Maze
from mazeplan.terrain import Legend

_LEGEND = Legend.default()
_FREE, _WALL, _BUMP, _OIL = (_LEGEND.code(n) for n in ("free", "wall", "speed_bump", "oil"))


def _share(name: str, value: float) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not 0.0 <= value <= 1.0:
        raise MazeplanError(f"{name} must be a number in [0, 1], got {value!r}")
    return float(value)


def braided(rows: int = 48, cols: int = 48, corridor_width: int = 2, seed: int = 0, loops: float = 0.35,
            bump_bands: float = 0.25, oil_spills: float = 0.15) -> Maze:
    """A braided maze with bump bands and oil spills in its passages (see the module docstring).

    Args:
        rows: Grid rows, at least ``corridor_width + 2``.
        cols: Grid columns, at least ``corridor_width + 2``.
        corridor_width: Corridor width in cells, at least 1.
        seed: Seed for the layout (the same arguments give the same maze).
        loops: Chance that a wall between neighbouring blocks not joined by the perfect maze is
            opened, in [0, 1].
        bump_bands: Chance that a passage is a band of speed bumps, in [0, 1].
        oil_spills: Chance that a passage is an oil spill (with the block it leads into), in [0, 1];
            ``bump_bands + oil_spills`` at most 1.

    Example:
        >>> m = braided(rows=13, cols=13, seed=4)
        >>> m.name, m.start, m.goal, sorted(m.counts())
        ('braided-13x13-s4', (1, 1), (11, 11), ['free', 'oil', 'speed_bump', 'wall'])
    """
    loops, bump_bands, oil_spills = (_share(n, v) for n, v in
                                     (("loops", loops), ("bump_bands", bump_bands), ("oil_spills", oil_spills)))
    if bump_bands + oil_spills > 1.0:
        raise MazeplanError(f"bump_bands + oil_spills must be at most 1, got {bump_bands + oil_spills:g}")
    base = perfect(rows, cols, corridor_width=corridor_width, seed=seed)
    rng = np.random.default_rng([int(seed), 17])
    grid = base.terrain.copy()
    width, pitch = corridor_width, corridor_width + 1
    n_r, n_c = (rows - 1) // pitch, (cols - 1) // pitch
    passages: list[tuple[np.ndarray, np.ndarray, tuple[int, int]]] = []  # (rows, cols, block entered)
    for r in range(n_r):
        for c in range(n_c):
            r0, c0 = 1 + r * pitch, 1 + c * pitch
            for dr, dc in ((0, 1), (1, 0)):
                if r + dr >= n_r or c + dc >= n_c:
                    continue
                if dc:  # the wall column between (r, c) and (r, c + 1)
                    cells = (np.arange(r0, r0 + width), np.full(width, c0 + width))
                else:  # the wall row between (r, c) and (r + 1, c)
                    cells = (np.full(width, r0 + width), np.arange(c0, c0 + width))
                if (grid[cells] == _WALL).all() and rng.random() >= loops:
                    continue
                grid[cells] = _FREE
                passages.append((*cells, (r + dr, c + dc) if rng.random() < 0.5 else (r, c)))
    keep = {base.start, base.goal}
    for pr, pc, (br, bc) in passages:
        draw = rng.random()
        if draw < bump_bands:
            grid[pr, pc] = _BUMP
        elif draw < bump_bands + oil_spills:
            grid[pr, pc] = _OIL
            block = grid[1 + br * pitch:1 + br * pitch + width, 1 + bc * pitch:1 + bc * pitch + width]
            block[block == _FREE] = _OIL
    for cell in keep:
        grid[cell] = _FREE
    maze = Maze(grid, base.start, base.goal, name=f"braided-{rows}x{cols}-s{seed}")
    from mazeplan.distances import shortest_steps

    shortest_steps(maze)  # braiding only opens walls and terrain never blocks: always solvable
    return maze
