"""The paper's mazes (multi-lane, multi-modal) and the Moving AI kinds (perfect mazes, rooms).

See :mod:`mazeplan.generate` for what every generator guarantees."""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import numpy as np

from mazeplan.errors import MazeplanError
from mazeplan.limits import check_grid_memory
from mazeplan.maze import Cell, Maze
from mazeplan.terrain import Legend

_LEGEND = Legend.default()
_FREE, _WALL, _BUMP, _OIL = (_LEGEND.code(n) for n in ("free", "wall", "speed_bump", "oil"))
_REAL = (int, float, np.integer, np.floating)


def _int(name: str, value: object, minimum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < minimum:
        raise MazeplanError(f"{name} must be an integer >= {minimum}, got {value!r}")
    return int(value)


#: Peak bytes per grid cell of each generator, measured with tracemalloc at 200-800 cells a side
#: (multi_modal with the wall repair, its worst case) and rounded up by about 20 %; the tests check
#: that the estimate stays above the measured peak.
BYTES_PER_CELL = {"multi_lane": 8, "multi_modal": 330, "perfect": 46, "rooms": 20}


def _size(kind: str, rows: object, cols: object, min_rows: int, min_cols: int, why: str = "",
          fits: bool = True) -> tuple[int, int]:
    """Validated rows and cols, after the memory check: the generator's one size limit (at least ``min_rows``
    x ``min_cols`` and ``fits``), stated once in the message with ``why``."""
    r, c = _int("rows", rows, -(2**62)), _int("cols", cols, -(2**62))
    if r < min_rows or c < min_cols or not fits:
        raise MazeplanError(f"{kind}: needs rows >= {min_rows} and cols >= {min_cols}{why}, got {r} x {c}")
    check_grid_memory(kind, r, c, BYTES_PER_CELL[kind])
    return r, c


def _fractions(**fractions: float) -> None:
    for name, value in fractions.items():
        if isinstance(value, bool) or not isinstance(value, _REAL) or not 0.0 <= value < 1.0:
            raise MazeplanError(f"{name} must be a number in [0, 1), got {value!r}")
    if len(fractions) > 1 and sum(fractions.values()) >= 1.0:
        raise MazeplanError(f"{' + '.join(fractions)} must be < 1, got {sum(fractions.values()):g}")


def _sprinkle(grid: np.ndarray, rng: np.random.Generator, code: int, count: int, keep: Iterable[Cell],
              piece: int = 1, straight: bool = False) -> None:
    """Turn ``count`` free cells (never those in ``keep``) into ``code``, in pieces of 1..``piece`` cells.

    A piece grows from a random free cell: a blob of random free 4-neighbours or, if ``straight``,
    a horizontal or vertical segment. Stops early when free cells run out. Relies on the border
    being wall (a free cell's neighbours are inside the grid).
    """
    open_ = grid == _FREE
    for cell in keep:
        open_[cell] = False
    candidates = np.flatnonzero(open_)
    count = min(int(count), candidates.size)
    if piece == 1:
        grid.flat[rng.choice(candidates, size=count, replace=False)] = code
        return
    width, placed = grid.shape[1], 0
    for flat in rng.permutation(candidates):
        if placed >= count:
            break
        if not open_.flat[flat]:
            continue
        size = min(int(rng.integers(1, piece + 1)), count - placed)
        cells = [divmod(int(flat), width)]
        if straight:
            (r, c), (dr, dc) = cells[0], ((0, 1), (1, 0))[int(rng.integers(2))]
            while len(cells) < size and open_[r + dr * len(cells), c + dc * len(cells)]:
                cells.append((r + dr * len(cells), c + dc * len(cells)))
        while not straight and len(cells) < size:
            frontier = [(r + dr, c + dc) for r, c in cells for dr, dc in ((-1, 0), (1, 0), (0, -1), (0, 1))
                        if open_[r + dr, c + dc] and (r + dr, c + dc) not in cells]
            if not frontier:
                break
            cells.append(frontier[int(rng.integers(len(frontier)))])
        for cell in cells:
            grid[cell] = code
            open_[cell] = False
        placed += len(cells)


def _add_terrain(grid: np.ndarray, rng: np.random.Generator, keep: Sequence[Cell], base: int,
                 bump_fraction: float, oil_fraction: float) -> None:
    """Single speed bumps and small oil spills on ``round(fraction * base)`` free cells each."""
    _sprinkle(grid, rng, _BUMP, round(bump_fraction * base), keep)
    _sprinkle(grid, rng, _OIL, round(oil_fraction * base), keep, piece=3)


def _open_path(grid: np.ndarray, start: Cell, goal: Cell) -> None:
    """Make ``goal`` reachable from ``start`` by opening the fewest inner walls (nothing if it is)."""
    import scipy.ndimage as ndi  # here, not at the top: importing scipy takes longer than most mazes

    labels, _ = ndi.label(grid != _WALL)
    if labels[start] == labels[goal]:
        return
    import scipy.sparse as sp
    from scipy.sparse.csgraph import dijkstra

    h, w = grid.shape
    index = np.arange(h * w).reshape(h, w)
    inner = np.zeros((h, w), dtype=bool)
    inner[1:-1, 1:-1] = True
    cost = np.where(grid == _WALL, 1.0, 1e-6).ravel()  # entering a wall costs 1: fewest walls, then shortest
    tails, heads = [], []
    for a, b in ((index[:, :-1], index[:, 1:]), (index[:-1, :], index[1:, :])):
        ok = inner.flat[a] & inner.flat[b]
        tails += [a[ok], b[ok]]
        heads += [b[ok], a[ok]]
    u, v = np.concatenate(tails), np.concatenate(heads)
    graph = sp.csr_matrix((cost[v], (u, v)), shape=(h * w, h * w))
    _, pred = dijkstra(graph, indices=int(index[start]), return_predecessors=True)
    node = int(index[goal])
    while node != index[start]:
        if grid.flat[node] == _WALL:
            grid.flat[node] = _FREE
        node = int(pred[node])


def _finish(grid: np.ndarray, start: Cell, goal: Cell, kind: str, seed: int) -> Maze:
    _open_path(grid, start, goal)
    return Maze(grid, start, goal, name=f"{kind}-{grid.shape[0]}x{grid.shape[1]}-s{seed}")


def _rng(seed: object) -> tuple[int, np.random.Generator]:
    s = _int("seed", seed, 0)
    return s, np.random.default_rng(s)


def multi_lane(rows: int = 11, cols: int = 21, lanes: int = 3, seed: int = 0, bumps: Sequence[int] | None = None,
               lane_width: int = 1) -> Maze:
    """The paper's Figure 2: parallel lanes, the closer ones shorter but with more speed bumps.

    Lanes run left to right, ``lane_width`` rows each, separated by walls (the spare rows thicken
    the separators evenly, any remainder goes to the bottom wall) and joined by a vertical corridor,
    ``lane_width`` wide, at each end. Start and goal are the left and right ends of lane 0 (the top
    lane), so going through lane i costs ``2 * i * pitch`` extra steps (``pitch``: rows from one lane
    to the next). A speed bump fills a whole column of a lane, never in the corridors.

    Args:
        rows: Grid rows, at least ``2 + lanes * lane_width + lanes - 1``.
        cols: Grid columns, at least ``2 * lane_width + 3`` (and room for the bumps).
        lanes: Number of lanes, at least 2.
        seed: Seed for the bump positions.
        bumps: Speed bumps per lane, lane 0 first. Default: ``ceil(3 * pitch / 4)`` fewer per lane
            from lane 0 down to none on the farthest lane (capped at the lane length), so that at
            the default size the paper's low-penalty rewards take lane 0 and the high-penalty ones a
            farther lane.
        lane_width: Rows per lane and columns per corridor.

    Example:
        >>> m = multi_lane(seed=1)
        >>> m.name, m.start, m.goal, m.counts()["speed_bump"]
        ('multi_lane-11x21-s1', (1, 1), (1, 19), 9)
    """
    lanes, width = _int("lanes", lanes, 2), _int("lane_width", lane_width, 1)
    rows, cols = _size("multi_lane", rows, cols, 2 + lanes * width + lanes - 1, 2 * width + 3,
                       f" (for {lanes} lanes of lane_width {width}: the lanes, the walls between them and round "
                       "them, and a lane cell between two corridors)")
    seed, rng = _rng(seed)
    length = cols - 2 - 2 * width  # lane columns between the two corridors
    pitch = width + (rows - 2 - lanes * width) // (lanes - 1)
    if bumps is None:
        counts = [min(length, -(-3 * pitch // 4) * (lanes - 1 - i)) for i in range(lanes)]
    else:
        counts = [_int("bumps", k, 0) for k in bumps]
        if len(counts) != lanes or max(counts) > length:
            raise MazeplanError(f"multi_lane: bumps must give one count in 0..{length} (the lane length) "
                                f"for each of the {lanes} lanes, got {list(bumps)!r}")
    grid = np.full((rows, cols), _WALL, dtype=np.int8)
    for i, k in enumerate(counts):
        top = 1 + i * pitch
        grid[top:top + width, 1:cols - 1] = _FREE
        grid[top:top + width, 1 + width + rng.choice(length, size=k, replace=False)] = _BUMP
    bottom = 1 + (lanes - 1) * pitch + width
    grid[1:bottom, 1:1 + width] = _FREE
    grid[1:bottom, cols - 1 - width:cols - 1] = _FREE
    return _finish(grid, (1, 1), (1, cols - 2), "multi_lane", seed)


def multi_modal(rows: int = 20, cols: int = 20, seed: int = 0, wall_fraction: float = 0.2,
                bump_fraction: float = 0.06, oil_fraction: float = 0.06) -> Maze:
    """The paper's Figure 3: short wall segments, speed bumps and oil spills mixed.

    Fractions are of the inner (non-border) cells. Walls come as horizontal or vertical segments of
    1-4 cells; if they cut the goal off, the fewest walls on a shortest path are opened again (so
    the wall fraction can come out a little low). Speed bumps are single cells, oil spills blobs
    of 1-3 cells. Start is the top-left inner cell, goal the bottom-right one.

    Args:
        rows: Grid rows, at least 4.
        cols: Grid columns, at least 4.
        seed: Seed for the layout.
        wall_fraction: Share of inner cells to wall in, in [0, 1).
        bump_fraction: Share of inner cells with a speed bump, in [0, 1).
        oil_fraction: Share of inner cells with oil, in [0, 1); the three sum to less than 1.

    Example:
        >>> m = multi_modal(seed=3)
        >>> m.name, m.start, m.goal, m.counts()["speed_bump"], m.counts()["oil"]
        ('multi_modal-20x20-s3', (1, 1), (18, 18), 19, 19)
    """
    rows, cols = _size("multi_modal", rows, cols, 4, 4, " (a start and a goal inside the wall border)")
    _fractions(wall_fraction=wall_fraction, bump_fraction=bump_fraction, oil_fraction=oil_fraction)
    seed, rng = _rng(seed)
    grid = np.full((rows, cols), _WALL, dtype=np.int8)
    grid[1:-1, 1:-1] = _FREE
    start, goal = (1, 1), (rows - 2, cols - 2)
    inner = (rows - 2) * (cols - 2)
    _sprinkle(grid, rng, _WALL, round(wall_fraction * inner), (start, goal), piece=4, straight=True)
    _open_path(grid, start, goal)
    _add_terrain(grid, rng, (start, goal), inner, bump_fraction, oil_fraction)
    return _finish(grid, start, goal, "multi_modal", seed)


def _lattice(kind: str, rows: object, cols: object, cell: int, what: str) -> tuple[int, int, int, int]:
    """Rows and cols (the generator's one size limit) and how many ``cell`` x ``cell`` blocks at pitch
    ``cell + 1`` fit inside a 1-cell wall frame: at least one, and two of 1 cell (a start and a goal)."""
    r, c = _int("rows", rows, -(2**62)), _int("cols", cols, -(2**62))
    n_r, n_c = (r - 1) // (cell + 1), (c - 1) // (cell + 1)
    two = f" and, with {what} 1, one of them >= {2 * cell + 3} (two blocks: a start and a goal)" if cell == 1 else ""
    r, c = _size(kind, r, c, cell + 2, cell + 2, f" ({what} {cell} + 2){two}", n_r * n_c * cell * cell >= 2)
    return r, c, n_r, n_c


def _spanning_tree(n_r: int, n_c: int, rng: np.random.Generator) -> np.ndarray:
    """A random spanning tree of the n_r x n_c lattice (iterative randomised depth-first search).

    Returns its edges as (a, b) block numbers, a < b, block = row * n_c + col.  # [n_r * n_c - 1, 2]
    """
    draws = rng.random(n_r * n_c)
    visited = bytearray(n_r * n_c)
    visited[0] = 1
    stack: list[int] = [0]
    edges: list[tuple[int, int]] = []
    while stack:
        cur = stack[-1]
        r, c = divmod(cur, n_c)
        nbrs = [b for b, ok in ((cur - n_c, r > 0), (cur + n_c, r < n_r - 1), (cur - 1, c > 0), (cur + 1, c < n_c - 1))
                if ok and not visited[b]]
        if not nbrs:
            stack.pop()
            continue
        nxt = nbrs[int(draws[len(edges)] * len(nbrs))]
        visited[nxt] = 1
        edges.append((min(cur, nxt), max(cur, nxt)))
        stack.append(nxt)
    return np.array(edges, dtype=np.int64).reshape(-1, 2)


def _carve(rows: int, cols: int, cell: int, n_r: int, n_c: int, edges: np.ndarray, offsets: np.ndarray) -> np.ndarray:
    """Wall grid with the blocks free and, for each edge, the shared wall opened at ``offsets``.

    ``offsets`` is [1, cell] (the whole side: corridors) or [E, 1] (one door cell per edge).
    """
    grid = np.full((rows, cols), _WALL, dtype=np.int8)
    pitch = cell + 1
    r_in, c_in = (np.arange(n * pitch + 1) % pitch > 0 for n in (n_r, n_c))
    grid[np.ix_(np.flatnonzero(r_in), np.flatnonzero(c_in))] = _FREE
    row0, col0 = (1 + pitch * x[:, None] for x in np.divmod(edges[:, 0], n_c))
    across = (edges[:, 1] - edges[:, 0] != n_c)[:, None]  # neighbours in the same row
    grid[np.where(across, row0 + offsets, row0 + cell), np.where(across, col0 + cell, col0 + offsets)] = _FREE
    return grid


def perfect(rows: int = 21, cols: int = 21, corridor_width: int = 1, seed: int = 0, bump_fraction: float = 0.0,
            oil_fraction: float = 0.0) -> Maze:
    """A perfect maze (one path between any two cells), like the Moving AI ``maze512-W`` maps.

    Corridors are ``corridor_width`` cells wide, walls 1 cell thick, on a lattice of pitch
    ``corridor_width + 1`` inside a wall frame (rows and columns beyond the lattice are wall);
    the corridors follow a random spanning tree grown by randomised depth-first search. Start is
    the top-left free cell, goal the bottom-right one. Speed bumps and oil spills go on free cells.

    Args:
        rows: Grid rows, at least ``corridor_width + 2``.
        cols: Grid columns, at least ``corridor_width + 2``.
        corridor_width: Corridor width in cells, at least 1.
        seed: Seed for the layout.
        bump_fraction: Share of free cells with a speed bump, in [0, 1).
        oil_fraction: Share of free cells with oil, in [0, 1); the two sum to less than 1.

    Example:
        >>> m = perfect(rows=9, cols=9)
        >>> m.name, m.start, m.goal, int(m.passable.sum())  # 16 cells and the 15 openings between them
        ('perfect-9x9-s0', (1, 1), (7, 7), 31)
    """
    width = _int("corridor_width", corridor_width, 1)
    rows, cols, n_r, n_c = _lattice("perfect", rows, cols, width, "corridor_width")
    _fractions(bump_fraction=bump_fraction, oil_fraction=oil_fraction)
    seed, rng = _rng(seed)
    grid = _carve(rows, cols, width, n_r, n_c, _spanning_tree(n_r, n_c, rng), np.arange(width)[None, :])
    start, goal = (1, 1), (n_r * (width + 1) - 1, n_c * (width + 1) - 1)
    _add_terrain(grid, rng, (start, goal), int((grid == _FREE).sum()), bump_fraction, oil_fraction)
    return _finish(grid, start, goal, "perfect", seed)


def rooms(rows: int = 33, cols: int = 33, room_size: int = 7, seed: int = 0, bump_fraction: float = 0.0,
          oil_fraction: float = 0.0, extra_doors: float = 0.25) -> Maze:
    """A grid of square rooms with 1-cell walls and 1-cell doors, like the Moving AI ``room`` maps.

    Rooms are ``room_size`` cells square at pitch ``room_size + 1`` inside a wall frame (rows and
    columns beyond the last whole room are wall). Neighbouring rooms get a door, at a random place
    along their shared wall, if they are joined in a random spanning tree, else with probability
    ``extra_doors``. Start is the top-left cell of the top-left room, goal the bottom-right cell of
    the bottom-right room. The default 33 x 33 holds 4 x 4 rooms of 7.

    Args:
        rows: Grid rows, at least ``room_size + 2``.
        cols: Grid columns, at least ``room_size + 2``.
        room_size: Room side in cells, at least 1.
        seed: Seed for the layout.
        bump_fraction: Share of free cells with a speed bump, in [0, 1).
        oil_fraction: Share of free cells with oil, in [0, 1); the two sum to less than 1.
        extra_doors: Chance of a door between neighbours not joined by the tree, in [0, 1].

    Example:
        >>> m = rooms(seed=2, extra_doors=0.0)
        >>> m.name, m.start, m.goal, int(m.passable.sum())  # 16 rooms of 49 cells and 15 doors
        ('rooms-33x33-s2', (1, 1), (31, 31), 799)
    """
    size = _int("room_size", room_size, 1)
    rows, cols, n_r, n_c = _lattice("rooms", rows, cols, size, "room_size")
    _fractions(bump_fraction=bump_fraction, oil_fraction=oil_fraction)
    if isinstance(extra_doors, bool) or not isinstance(extra_doors, _REAL) or not 0.0 <= extra_doors <= 1.0:
        raise MazeplanError(f"extra_doors must be a probability in [0, 1], got {extra_doors!r}")
    seed, rng = _rng(seed)
    blocks = np.arange(n_r * n_c).reshape(n_r, n_c)
    every = np.concatenate([np.stack([blocks[:, :-1].ravel(), blocks[:, 1:].ravel()], axis=1),
                            np.stack([blocks[:-1, :].ravel(), blocks[1:, :].ravel()], axis=1)])
    tree = _spanning_tree(n_r, n_c, rng)
    others = every[~np.isin(every @ [n_r * n_c, 1], tree @ [n_r * n_c, 1])]
    doors = np.concatenate([tree, others[rng.random(len(others)) < extra_doors]])
    grid = _carve(rows, cols, size, n_r, n_c, doors, rng.integers(0, size, size=(len(doors), 1)))
    start, goal = (1, 1), (n_r * (size + 1) - 1, n_c * (size + 1) - 1)
    _add_terrain(grid, rng, (start, goal), int((grid == _FREE).sum()), bump_fraction, oil_fraction)
    return _finish(grid, start, goal, "rooms", seed)


def painted(passable: np.ndarray, seed: int = 0, bump_fraction: float = 0.0, oil_fraction: float = 0.0,
            kind: str = "painted") -> Maze:
    """A map's passable cells (a crop of a Moving AI map, say) with speed bumps and oil painted on.

    Only the largest 4-connected passable region is kept (the rest, and the border, become wall),
    so every free cell can reach the goal. Start is the region's cell nearest the top-left corner,
    goal the one nearest the bottom-right corner (ties: the first in row-major order). Bumps and
    oil are sprinkled as in :func:`rooms`.

    Args:
        passable: Which cells can be driven on.  # [H, W] bool
        seed: Seed for the terrain.
        bump_fraction: Share of free cells with a speed bump, in [0, 1).
        oil_fraction: Share of free cells with oil, in [0, 1); the two sum to less than 1.
        kind: The first part of the maze's name (``kind-HxW-sSEED``).

    Example:
        >>> m = painted(np.ones((6, 7), bool), seed=1, bump_fraction=0.1)
        >>> m.name, m.start, m.goal, m.counts()["speed_bump"]
        ('painted-6x7-s1', (1, 1), (4, 5), 2)
    """
    import scipy.ndimage as ndi

    free = np.asarray(passable, dtype=bool)
    if free.ndim != 2 or min(free.shape) < 3:
        raise MazeplanError(f"painted: passable must be a 2-D grid of at least 3 x 3 cells, got shape {free.shape}")
    rows, cols = free.shape
    _fractions(bump_fraction=bump_fraction, oil_fraction=oil_fraction)
    seed, rng = _rng(seed)
    inner = free.copy()
    inner[[0, -1], :] = inner[:, [0, -1]] = False
    labels, n = ndi.label(inner)
    if n == 0:
        raise MazeplanError(f"painted: no passable cell inside the border of the {rows} x {cols} grid")
    region = labels == 1 + int(np.argmax(np.bincount(labels.ravel())[1:]))
    cells = np.argwhere(region)
    start = tuple(int(x) for x in cells[np.argmin(cells.sum(axis=1))])
    goal = tuple(int(x) for x in cells[np.argmax(cells.sum(axis=1))])
    if start == goal:
        raise MazeplanError(f"painted: the largest passable region of the {rows} x {cols} grid is one cell")
    grid = np.where(region, _FREE, _WALL).astype(np.int8)
    _add_terrain(grid, rng, (start, goal), int(region.sum()), bump_fraction, oil_fraction)  # type: ignore[arg-type]
    return Maze(grid, start, goal, name=f"{kind}-{rows}x{cols}-s{seed}")  # type: ignore[arg-type]
