"""Maze features q and the joint feature map Phi(q, t) of the ranking model.

A plain concatenation ``[q, t]`` cannot rank mazes differently: inside one maze's pairs the
``q`` part cancels in ``Phi(q, t_j) - Phi(q, t_k)``, so every maze gets the same ranking. The
joint map (:func:`joint_features`) therefore holds the design terms ``t``, ``t**2`` and the
pairwise knob products ``t_a t_b`` (so an optimum can lie inside a range) and the interactions
``t (x) q`` and ``t**2 (x) q`` (so the optimum moves with the maze).
"""

from __future__ import annotations

import math

import numpy as np

from mazeplan.errors import MazeplanError
from mazeplan.maze import Maze
from mazeplan.scenario import bfs_distances

#: Names of :func:`maze_features`, in order.
FEATURE_NAMES: tuple[str, ...] = (
    "log_cells", "wall_fraction", "bump_fraction", "oil_fraction", "shortest_per_side", "shortest_ratio",
    "bumps_on_shortest", "oil_on_shortest", "detour_no_bumps", "detour_no_oil", "detour_clean",
    "log_shortest_routes", "near_shortest_share", "oil_by_walls",
)
_DETOUR_CAP = 3.0


def _min_on_shortest(maze: Maze, mask: np.ndarray, ds: np.ndarray, dg: np.ndarray, d: int) -> tuple[int, float]:
    """(fewest ``mask`` cells on a shortest path, log of the number of shortest paths)."""
    on = (ds >= 0) & (dg >= 0) & (ds + dg == d)
    h, w = on.shape
    layers: list[list[tuple[int, int]]] = [[] for _ in range(d + 1)]
    for r, c in zip(*np.nonzero(on)):
        layers[int(ds[r, c])].append((int(r), int(c)))
    best = np.full(on.shape, np.inf)
    count = np.zeros(on.shape)
    best[maze.start] = 0.0
    count[maze.start] = 1.0
    for k in range(1, d + 1):
        for r, c in layers[k]:
            for pr, pc in ((r - 1, c), (r + 1, c), (r, c - 1), (r, c + 1)):
                if 0 <= pr < h and 0 <= pc < w and on[pr, pc] and ds[pr, pc] == k - 1:
                    best[r, c] = min(best[r, c], best[pr, pc] + float(mask[r, c]))
                    count[r, c] += count[pr, pc]
    return int(best[maze.goal]), math.log1p(float(count[maze.goal]))


def maze_features(maze: Maze) -> np.ndarray:
    """The maze's feature vector q, in :data:`FEATURE_NAMES` order.  # [Q]

    Example:
        >>> from mazeplan import parse_text
        >>> q = maze_features(parse_text("S.b.\\n....\\n...G"))
        >>> float(q[FEATURE_NAMES.index("detour_no_bumps")])
        1.0
    """
    names = maze.legend.names
    grid = maze.terrain
    h, w = grid.shape
    passable = maze.passable
    bump = grid == names.index("speed_bump") if "speed_bump" in names else np.zeros_like(passable)
    oil = grid == names.index("oil") if "oil" in names else np.zeros_like(passable)
    cells = float(h * w)
    ds = bfs_distances(maze, maze.start)
    dg = bfs_distances(maze, maze.goal)
    d = int(ds[maze.goal])
    manhattan = max(1, abs(maze.start[0] - maze.goal[0]) + abs(maze.start[1] - maze.goal[1]))
    bumps_on, log_routes = _min_on_shortest(maze, bump, ds, dg, d)
    oil_on, _ = _min_on_shortest(maze, oil, ds, dg, d)

    def detour(avoid: np.ndarray) -> float:
        allowed = passable & ~avoid
        allowed[maze.start] = allowed[maze.goal] = True
        dd = int(bfs_distances(maze, maze.start, allowed)[maze.goal])
        return _DETOUR_CAP if dd < 0 else min(_DETOUR_CAP, dd / max(d, 1))

    reach = (ds >= 0) & (dg >= 0)
    near = reach & (ds + dg <= d + 4)
    wall = ~passable
    padded = np.pad(wall, 1, constant_values=True)
    by_wall = padded[:-2, 1:-1] | padded[2:, 1:-1] | padded[1:-1, :-2] | padded[1:-1, 2:]
    n_oil = int(oil.sum())
    return np.array([
        math.log(cells),
        float(wall.sum()) / cells,
        float(bump.sum()) / cells,
        float(n_oil) / cells,
        d / float(h + w),
        d / float(manhattan),
        bumps_on / max(d, 1),
        oil_on / max(d, 1),
        detour(bump),
        detour(oil),
        detour(bump | oil),
        log_routes / max(d, 1),
        float(near.sum()) / max(1.0, float(reach.sum())),
        float((oil & by_wall).sum()) / max(1, n_oil),
    ])


def _design_terms(t: np.ndarray) -> np.ndarray:
    """[t, t**2, t_a t_b for a < b] of each row.  # [N, 2K + K(K-1)/2]"""
    k = t.shape[1]
    a, b = np.triu_indices(k, 1)
    return np.hstack([t, t**2, t[:, a] * t[:, b]])


def joint_features(q: np.ndarray, t: np.ndarray, kind: str = "joint") -> np.ndarray:
    """Phi(q, t) for one maze's features ``q`` [Q] and design encodings ``t`` [N, K].  # [N, F]

    ``kind="joint"`` is the map described in the module docstring; ``kind="relative"`` is meant
    for ``t`` = [knob encodings, :func:`context_features`] and keeps ``t``, ``t**2``, ``t_a t_b``
    and ``t (x) q``; ``kind="concat"`` is the plain ``[q, t]`` that provably ranks every maze the same.

    Example:
        >>> joint_features(np.ones(2), np.zeros((3, 2))).shape
        (3, 13)
    """
    t = np.atleast_2d(np.asarray(t, dtype=np.float64))
    q = np.asarray(q, dtype=np.float64)
    n = t.shape[0]
    if kind == "concat":
        return np.hstack([np.broadcast_to(q, (n, q.size)), t])
    if kind == "relative":
        return np.hstack([_design_terms(t), (t[:, :, None] * q[None, None, :]).reshape(n, -1)])
    if kind != "joint":
        raise MazeplanError(f"feature map must be 'joint', 'relative' or 'concat', got {kind!r}")
    cross = (t[:, :, None] * q[None, None, :]).reshape(n, -1)
    cross2 = ((t**2)[:, :, None] * q[None, None, :]).reshape(n, -1)
    return np.hstack([_design_terms(t), cross, cross2])


#: Names of :func:`context_features`, in order: each design point relative to the scenario's true world.
CONTEXT_NAMES: tuple[str, ...] = (
    "bump_cost_log_ratio", "bump_cost_log_ratio_abs", "oil_cost_log_ratio", "oil_cost_log_ratio_abs",
    "wall_cost_log_ratio", "wall_cost_log_ratio_abs", "bump_slip_diff", "bump_slip_diff_abs",
    "oil_slip_diff", "oil_slip_diff_abs", "log_horizon_per_shortest", "short_horizon",
    "goal_signal_log10", "theta_per_signal_log10", "log_goal_per_path_cost",
)
_CONTEXT_TERRAINS = ("speed_bump", "oil")


def _cost_log_ratio(step_p: float, extra_p: float, step_t: float, extra_t: float) -> float:
    """log of (planner cost of a move with ``extra`` / its step cost) over the same for the true world."""
    sp, st = max(-step_p, 1e-6), max(-step_t, 1e-6)
    cp = max((sp - extra_p) / sp, 1e-3)
    ct = max((st - extra_t) / st, 1e-3)
    return math.log(cp / ct)


def context_features(designs: list, scenario: object) -> np.ndarray:  # type: ignore[type-arg]
    """Each design relative to the scenario's true world, in :data:`CONTEXT_NAMES` order.  # [N, R]

    ``designs`` are :class:`~mazeplan.scenario.Design` objects and ``scenario`` a
    :class:`~mazeplan.scenario.Scenario`: the tuner knows the world it is judged in (reference
    rewards, true slip, horizon), so how far the planner's costs and assumed slips are from the
    true ones, and how the planner's horizon ``1 / (1 - gamma)`` compares with the shortest path,
    are fair features of a design point. They make "the best designs resemble the true world"
    learnable across mazes (the ``q`` interactions then say how much each part matters where).

    Example:
        >>> from mazeplan import parse_text
        >>> from mazeplan.rewards import RewardPolicy
        >>> from mazeplan.scenario import Design, Scenario
        >>> sc = Scenario.default(parse_text("S.b.\\n....\\n...G"))
        >>> d = Design(RewardPolicy(penalty={"speed_bump": -5.0}, wall_bump=-2.0), gamma=0.99)
        >>> r = context_features([d], sc)[0]
        >>> float(r[CONTEXT_NAMES.index("bump_cost_log_ratio_abs")]), float(r[CONTEXT_NAMES.index("oil_slip_diff")])
        (0.0, -0.3)
    """
    from mazeplan.scenario import Scenario, shortest_steps

    assert isinstance(scenario, Scenario)
    ref = scenario.reference
    true_slip = dict(scenario.true_dynamics.slip)
    d = max(1, shortest_steps(scenario.maze))
    rows = []
    for des in designs:
        rw = des.rewards
        out: list[float] = []
        for name in _CONTEXT_TERRAINS:
            f = _cost_log_ratio(rw.step, float(rw.penalty.get(name, 0.0)), ref.step, float(ref.penalty.get(name, 0.0)))
            out += [f, abs(f)]
        f = _cost_log_ratio(rw.step, rw.wall_bump, ref.step, ref.wall_bump)
        out += [f, abs(f)]
        slip = dict(des.dynamics.slip)
        for name in _CONTEXT_TERRAINS:
            s = float(slip.get(name, 0.0)) - float(true_slip.get(name, 0.0))
            out += [s, abs(s)]
        g = float(des.gamma)
        horizon = 1e6 if g >= 1.0 else min(1e6, 1.0 / (1.0 - g))
        lh = math.log(horizon / d)
        signal = max(-30.0, d * math.log10(g)) if g < 1.0 else 0.0
        path_cost = max(-rw.step, 1e-6) * d
        out += [lh, min(lh, 0.0), signal, math.log10(des.theta) - signal,
                math.copysign(math.log1p(abs(rw.goal) / path_cost), rw.goal)]
        rows.append(out)
    return np.asarray(rows, dtype=np.float64).reshape(len(designs), len(CONTEXT_NAMES))
