"""Random chains of change batches for the replanning property test (a seed per chain; the count of batches
checked is what matters, ``MAZEPLAN_REPLAN_BATCHES``).

:func:`mixed_chain` draws a maze (walls, speed bumps, oil), 4- or 8-connected moves, slip (none, or on free cells and
oil, sideways or uniform), gamma 1 or 0.95, and a wall bump of 0 or -1; then batches of four kinds: scattered
cells, clusters (two or three groups of neighbouring cells, near the goal so that several windows hold it), the
goal walled in (its neighbours and one more cell) and reopened in the next batch as speed bumps or oil, and a
pocket (a ring of walls around a cell) closed and reopened. :func:`goal_walled_in_chain` is issue 27's
case: a maze of up to 31 x 25 cells with slip on free cells and oil, wall bump 0, gamma 1, a few scattered
batches, then the goal's four neighbours and one more cell walled and reopened as speed bumps or oil.
"""

from __future__ import annotations

import numpy as np

from mazeplan import Dynamics, GridMDP, Maze, RewardPolicy

Changes = dict[tuple[int, int], str]
PASSABLE = ("free", "speed_bump", "oil")
ALL = ("free", "wall", "speed_bump", "oil")


def chain(seed: int) -> tuple[GridMDP, list[Changes]]:
    """Chain ``seed``: every third one :func:`goal_walled_in_chain`, the others :func:`mixed_chain`."""
    return goal_walled_in_chain(seed) if seed % 3 == 2 else mixed_chain(seed)


def goal_walled_in_chain(seed: int) -> tuple[GridMDP, list[Changes]]:
    """The goal walled in and reopened after a few replans, with slip at gamma 1 (issue 27)."""
    rng = np.random.default_rng(seed)
    h, w = int(rng.integers(8, 32)), int(rng.integers(8, 26))
    terrain = rng.choice(4, size=(h, w), p=[0.6, 0.2, 0.1, 0.1]).astype(np.int8)
    start, goal = (0, 0), (int(rng.integers(1, h - 1)), int(rng.integers(1, w - 1)))
    terrain[start] = terrain[goal] = 0
    model = str(rng.choice(["uniform", "sideways"]))
    dynamics = Dynamics(connectivity=int(rng.choice([4, 8])), slip={"oil": 0.5, "free": 0.1}, slip_model=model,
                        deterministic_all=True)
    rewards = RewardPolicy(step=-1, goal=200, wall_bump=0, penalty={"speed_bump": -2, "oil": -5})
    batches = [{(int(rng.integers(h)), int(rng.integers(w))): str(rng.choice(["free", "wall", "oil", "speed_bump"]))
                for _ in range(3)}
               for _ in range(int(rng.integers(0, 4)))]
    ring = [(goal[0] + dr, goal[1] + dc) for dr, dc in ((1, 0), (-1, 0), (0, 1), (0, -1))]
    ring.append((int(rng.integers(h)), int(rng.integers(w))))
    batches.append(dict.fromkeys(ring, "wall"))
    batches.append({c: str(rng.choice(["oil", "speed_bump"])) for c in ring})
    kept = [{c: name for c, name in b.items() if c not in (start, goal)} for b in batches]
    return GridMDP(Maze(terrain, start, goal), rewards, dynamics, 1.0), [b for b in kept if b]


def mixed_chain(seed: int) -> tuple[GridMDP, list[Changes]]:
    """Clusters, scattered cells, the goal walled in and reopened, pockets, on any model."""
    rng = np.random.default_rng(seed)
    h, w = (int(x) for x in rng.integers(4, 17, size=2))
    terrain = rng.choice(4, size=(h, w), p=[0.6, 0.18, 0.12, 0.1]).astype(np.int8)
    start = (int(rng.integers(h)), int(rng.integers(w)))
    goal = start
    while goal == start:
        goal = (int(rng.integers(h)), int(rng.integers(w)))
    terrain[start] = terrain[goal] = 0
    connectivity = int(rng.choice([4, 8]))
    slip = rng.integers(3)
    if slip == 0:
        dynamics = Dynamics.deterministic(connectivity)
    else:
        dynamics = Dynamics(connectivity=connectivity, slip={"free": 0.1, "oil": 0.5},
                            slip_model="uniform" if slip == 1 else "sideways", deterministic_all=True)
    rewards = RewardPolicy(step=-1.0, goal=float(rng.choice([0.0, 200.0])), wall_bump=float(rng.choice([0.0, -1.0])),
                           penalty={"speed_bump": -2.0, "oil": -5.0})
    mdp = GridMDP(Maze(terrain, start, goal), rewards, dynamics, float(rng.choice([1.0, 0.95])))
    batches: list[Changes] = []
    while len(batches) < 5:
        kind = rng.integers(4)
        if kind == 0:
            batches.append(_cells(rng, mdp, [_cell(rng, h, w) for _ in range(int(rng.integers(1, 7)))]))
        elif kind == 1:
            centres = [_near(rng, goal, h, w, 4) for _ in range(int(rng.integers(2, 4)))]
            batches.append(_cells(rng, mdp, [_near(rng, c, h, w, 1) for c in centres for _ in range(2)]))
        elif kind == 2:
            ring = _ring(goal, h, w) + [_cell(rng, h, w)]
            batches.append({c: "wall" for c in ring if c not in (start, goal)})
            batches.append({c: str(rng.choice(PASSABLE[1:])) for c in ring if c not in (start, goal)})
        else:
            centre = _cell(rng, h, w)
            ring = _ring(centre, h, w)
            batches.append({c: "wall" for c in ring if c not in (start, goal)})
            batches.append({c: str(rng.choice(PASSABLE)) for c in ring if c not in (start, goal)})
    return mdp, [b for b in batches if b]


def _cell(rng: np.random.Generator, h: int, w: int) -> tuple[int, int]:
    return int(rng.integers(h)), int(rng.integers(w))


def _near(rng: np.random.Generator, cell: tuple[int, int], h: int, w: int, d: int) -> tuple[int, int]:
    r, c = (int(x) for x in np.asarray(cell) + rng.integers(-d, d + 1, size=2))
    return min(max(r, 0), h - 1), min(max(c, 0), w - 1)


def _ring(cell: tuple[int, int], h: int, w: int) -> list[tuple[int, int]]:
    r, c = cell
    return [(r + dr, c + dc) for dr in (-1, 0, 1) for dc in (-1, 0, 1)
            if (dr or dc) and 0 <= r + dr < h and 0 <= c + dc < w]


def _cells(rng: np.random.Generator, mdp: GridMDP, cells: list[tuple[int, int]]) -> Changes:
    keep = (mdp.maze.start, mdp.maze.goal)
    return {c: str(rng.choice(ALL)) for c in cells if c not in keep}
