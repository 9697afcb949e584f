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

from mazeplan.distances import bfs_distances
from mazeplan.errors import MazeplanError
from mazeplan.maze import Maze
from mazeplan.tune.scenario import Scenario
from mazeplan.tune.space import DesignSpace

#: Names of :func:`maze_features`, in order. None grows with the maze's size (shares, ratios, per-step
#: figures), so a model trained at some sizes reads a maze of another size on the same scale.
FEATURE_NAMES: tuple[str, ...] = (
    "wall_fraction", "bump_fraction", "oil_fraction", "shortest_per_side", "shortest_ratio",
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


def maze_features(maze: Maze, from_start: np.ndarray | None = None) -> np.ndarray:
    """The maze's feature vector q, in :data:`FEATURE_NAMES` order.  # [Q]

    ``from_start`` [H, W] is :func:`~mazeplan.distances.bfs_distances` from the start where the caller holds it
    already (a study's :attr:`Scenario.from_start <mazeplan.tune.scenario.Scenario.from_start>`); the other four
    searches (from the goal, and the three detours) are the features' own.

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
    ds = bfs_distances(maze, maze.start) if from_start is None else from_start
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


def design_terms(t: np.ndarray, pairs: int | None = None) -> np.ndarray:
    """[t, t**2, t_a t_b for a < b < ``pairs``] of each row (``pairs``: how many leading columns
    form pairwise products; default all).  # [N, 2T + P(P-1)/2]"""
    p = t.shape[1] if pairs is None else pairs
    a, b = np.triu_indices(p, 1)
    return np.hstack([t, t**2, t[:, a] * t[:, b]])


def joint_features(q: np.ndarray, t: np.ndarray, kind: str = "joint", pairs: int | None = None) -> np.ndarray:
    """Phi(q, t) for one maze's features ``q`` [Q] and design encodings ``t`` [N, T].  # [N, F]

    ``kind="joint"`` is the map described in the module docstring; ``kind="relative"`` is meant
    for ``t`` = [knob encodings, :func:`context_features`] and keeps ``t``, ``t**2``, the products
    of the first ``pairs`` columns (the knobs) and ``t (x) q``; ``kind="concat"`` is the plain
    ``[q, t]`` that provably ranks every maze the same.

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
        return np.hstack([design_terms(t, pairs), (t[:, :, None] * q[None, None, :]).reshape(n, -1)])
    if kind != "joint":
        raise MazeplanError(f"feature map must be 'joint', 'relative' or 'concat', got {kind!r}")
    cross = (t[:, :, None] * q[None, None, :]).reshape(n, -1)
    cross2 = ((t**2)[:, :, None] * q[None, None, :]).reshape(n, -1)
    return np.hstack([design_terms(t), cross, cross2])


def fold_weights(coef: np.ndarray, q: np.ndarray, n_design: int, n_t: int) -> np.ndarray:
    """The weights over :func:`design_terms` that score one maze as the ``relative`` map does:
    ``design_terms(t) @ fold_weights(w, q) == joint_features(q, t, "relative") @ w``, since the
    ``t (x) q`` block only adds ``t @ (W q)`` (``W`` [T, Q]) and ``t`` is the first block of the
    design terms. So scoring every candidate of a maze is one matrix-vector product.  # [n_design]

    Example:
        >>> t, q, w = np.random.default_rng(0).random((5, 3)), np.ones(2), np.arange(15.0)
        >>> bool(np.allclose(design_terms(t) @ fold_weights(w, q, 9, 3), joint_features(q, t, "relative") @ w))
        True
    """
    folded = np.array(coef[:n_design], dtype=np.float64)
    folded[:n_t] += coef[n_design:].reshape(n_t, q.size) @ q
    return folded


#: Names of :func:`context_features`, in order: each design point relative to the scenario's true world.
CONTEXT_NAMES: tuple[str, ...] = (
    "bump_cost_log_ratio", "bump_cost_log_ratio_abs", "oil_cost_log_ratio", "oil_cost_log_ratio_abs",
    "wall_cost_log_ratio", "wall_cost_log_ratio_abs", "oil_slip_diff", "oil_slip_diff_abs",
    "log_horizon_per_shortest", "log_horizon_per_deadline", "goal_signal_log10", "log_goal_per_path_cost",
)


def _cost_log_ratio(step_p: np.ndarray, extra_p: np.ndarray, step_t: float, extra_t: float) -> np.ndarray:
    """log of (planner cost of a move with ``extra`` / its step cost) over the same for the true world."""
    sp, st = np.maximum(-step_p, 1e-6), max(-step_t, 1e-6)
    cp = np.maximum((sp - extra_p) / sp, 1e-3)
    ct = max((st - extra_t) / st, 1e-3)
    return np.log(cp / ct)


def context_features(space: DesignSpace, values: np.ndarray, scenario: Scenario) -> np.ndarray:
    """Each design point (knob-value rows of ``space``, see :meth:`DesignSpace.values`) relative to
    the scenario's true world, in :data:`CONTEXT_NAMES` order.  # [N, R]

    The tuner knows the world it is judged in (reference rewards, true slip, horizon), so how far
    the planner's costs and assumed slip are from the true ones, and how the planner's horizon
    ``1 / (1 - gamma)`` compares with the shortest path and with the true deadline, are fair
    features of a design point. They make "the best designs resemble the true world" learnable
    across mazes (the ``q`` interactions then say how much each part matters where).

    Example:
        >>> from mazeplan import parse_text
        >>> from mazeplan.tune.space import Knob
        >>> sc = Scenario.default(parse_text("S.b.\\n....\\n...G"))
        >>> space = DesignSpace([Knob("penalty.speed_bump", (-5.0,)), Knob("wall_bump", (-2.0,)),
        ...                      Knob("gamma", (0.99,))])
        >>> r = context_features(space, space.grid_values(), sc)[0]
        >>> float(r[CONTEXT_NAMES.index("bump_cost_log_ratio_abs")]), float(r[CONTEXT_NAMES.index("oil_slip_diff")])
        (0.0, -0.3)
    """
    ref = scenario.reference
    true_slip = dict(scenario.true_dynamics.slip)
    d = max(1, scenario.shortest)
    step = space.knob_column(values, "step", -1.0)
    cols: list[np.ndarray] = []
    for name in ("speed_bump", "oil"):
        f = _cost_log_ratio(step, space.knob_column(values, f"penalty.{name}", 0.0), ref.step,
                            float(ref.penalty.get(name, 0.0)))
        cols += [f, np.abs(f)]
    f = _cost_log_ratio(step, space.knob_column(values, "wall_bump", -1.0), ref.step, ref.wall_bump)
    cols += [f, np.abs(f)]
    slip = space.knob_column(values, "slip.oil", 0.0) - float(true_slip.get("oil", 0.0))
    cols += [slip, np.abs(slip)]
    g = space.knob_column(values, "gamma", 0.95)
    horizon = np.minimum(1e6, 1.0 / np.maximum(1.0 - g, 1e-6))
    signal = np.where(g < 1.0, np.maximum(-30.0, d * np.log10(np.minimum(g, 1.0))), 0.0)
    goal = space.knob_column(values, "goal", 200.0)
    path_cost = np.maximum(-step, 1e-6) * d
    cols += [np.log(horizon / d), np.log(horizon / scenario.horizon), signal,
             np.copysign(np.log1p(np.abs(goal) / path_cost), goal)]
    return np.stack(cols, axis=1)
