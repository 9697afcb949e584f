"""The paper's mazes and state values: Figures 2-5, each with a table over several maze seeds."""

from __future__ import annotations

import numpy as np

from mazeplan.dynamics import Dynamics
from mazeplan.experiments.config import PaperConfig
from mazeplan.experiments.numbers import Spread, jsonable
from mazeplan.experiments.report import Section, Table
from mazeplan.generate import multi_lane, multi_modal
from mazeplan.maze import Maze
from mazeplan.planning import Plan, plan
from mazeplan.plot import heatmap_data, plot_path, plot_value_heatmap
from mazeplan.rewards import RewardPolicy
from mazeplan.rollout import GridPath
from mazeplan.solve import PolicyIteration

#: The paper's policy iteration (Algorithms 1-3: in-place evaluation sweeps to theta, greedy
#: improvement). theta = 0.01 is our choice (the paper gives none; the course exercise uses it).
PAPER_SOLVER = PolicyIteration(evaluation="iterative", theta=0.01)
#: The discount of Figures 4-8 (our choice; the paper gives none). At 0.95 the discounted goal
#: reward outweighs the bumps and both penalty levels take the same lane; the table shows both.
PAPER_GAMMA = 0.99
PRESETS = ("low_penalty", "high_penalty")
KINDS = {"simple": "multi-lane", "complex": "multi-modal"}


def lane_layout(rows: int, cols: int, seed: int) -> tuple[int, list[int]]:
    """What a seed varies in the multi-lane maze (our choice): the number of lanes, 2-4 (as many as fit),
    and the speed bumps per lane, lane 0 (the closest) a share 0.25-0.6 of the lane length, each farther
    lane fewer in proportion, each count times a factor 0.7-1.3; the bumps' columns vary too.

    Example:
        >>> lanes, bumps = lane_layout(11, 21, seed=3)
        >>> 2 <= lanes <= 4 and len(bumps) == lanes and bumps[-1] == 0
        True
    """
    rng = np.random.default_rng([seed, 2])
    lanes = int(rng.integers(2, min(4, (rows - 1) // 2) + 1))
    length = cols - 4
    top = rng.uniform(0.25, 0.6) * length
    return lanes, [min(length, round(top * (lanes - 1 - i) / (lanes - 1) * rng.uniform(0.7, 1.3)))
                   for i in range(lanes)]


def paper_mazes(config: PaperConfig, seed: int | None = None) -> dict[str, Maze]:
    """The simple (multi-lane, Figure 2; lanes and bumps from :func:`lane_layout`) and complex (multi-modal,
    Figure 3) mazes of ``seed`` (default the config's)."""
    (sr, sc), (cr, cc) = config.simple_shape, config.complex_shape
    s = config.seed if seed is None else seed
    lanes, bumps = lane_layout(sr, sc, s)
    return {"simple": multi_lane(rows=sr, cols=sc, lanes=lanes, bumps=bumps, seed=s),
            "complex": multi_modal(rows=cr, cols=cc, seed=s)}


def seeds(config: PaperConfig) -> list[int]:
    """The maze seeds of the robustness tables, the figures' first."""
    return [config.seed + k for k in range(config.seeds)]


def solve_presets(maze: Maze, gamma: float = PAPER_GAMMA) -> dict[str, Plan]:
    """The maze solved with the low- and high-penalty rewards by the paper's policy iteration."""
    return {p: plan(maze, RewardPolicy.preset(p), Dynamics.deterministic(), gamma, PAPER_SOLVER) for p in PRESETS}


def obstacles(path: GridPath) -> int:
    """Speed bumps and oil cells entered along ``path``."""
    return sum(path.terrain_hits.values())


def _route(maze: Maze, penalty: float) -> GridPath:
    """Shortest path when each obstacle costs ``penalty`` extra steps (0: ignored; large: fewest obstacles)."""
    rewards = RewardPolicy(goal=0.0, penalty={"speed_bump": penalty, "oil": penalty}, name="route")
    return plan(maze, rewards, Dynamics.deterministic(), 1.0, PolicyIteration(evaluation="exact")).path


def maze_kinds(config: PaperConfig) -> Section:
    """Figures 2 and 3: the two maze kinds, and their routes over several seeds."""
    s = Section("maze_kinds", "The maze kinds (Figures 2 and 3)",
                "The multi-lane maze (Figure 2): a closer lane with more speed bumps against farther lanes with "
                "fewer. The multi-modal maze (Figure 3): walls, speed bumps and oil spills mixed. Both are our "
                "generators (the paper shows its mazes only as pictures, without sizes); the line is the shortest "
                f"path when obstacles cost nothing. The table gives the same routes on {config.seeds} maze seeds "
                f"({config.seed}-{config.seed + config.seeds - 1}; the figures show seed {config.seed}); a seed varies "
                "the multi-lane maze's number of lanes (2-4), its bumps per lane and where they sit, and every cell "
                "of the multi-modal maze.")
    table = Table(["maze", "size", "lanes", "walls", "speed bumps", "oil", "shortest path: steps", "its obstacles",
                   "fewest-obstacle path: steps", "its obstacles", "seeds with a trade-off"], [],
                  f"The routes over {config.seeds} seeds: median [min-max]")
    per_seed: dict[str, list[dict[str, float]]] = {k: [] for k in KINDS}
    for seed in seeds(config):
        for key, maze in paper_mazes(config, seed).items():
            short, clean = _route(maze, 0.0), _route(maze, -1000.0)
            counts = maze.counts()
            lanes = lane_layout(*config.simple_shape, seed)[0] if key == "simple" else 0
            per_seed[key].append({"lanes": lanes, "walls": counts.get("wall", 0),
                                  "speed bumps": counts.get("speed_bump", 0), "oil": counts.get("oil", 0),
                                  "short steps": short.steps, "short obstacles": obstacles(short),
                                  "clean steps": clean.steps, "clean obstacles": obstacles(clean)})
            if seed == config.seed:
                caption = (f"Figure {2 if key == 'simple' else 3}: {KINDS[key]} maze "
                           + ("with speed bumps" if key == "simple" else "with walls, speed bumps and oil"))
                ax = plot_path(maze, [short], labels=["shortest path, obstacles ignored"], title=caption)
                s.figures.append((f"fig{2 if key == 'simple' else 3}_{key}_maze", ax.figure, caption))  # type: ignore[arg-type]
    shapes = {"simple": config.simple_shape, "complex": config.complex_shape}
    for key, rows in per_seed.items():
        col = {k: Spread.of([r[k] for r in rows]) for k in rows[0]}
        trade = sum(r["clean steps"] > r["short steps"] and r["clean obstacles"] < r["short obstacles"] for r in rows)
        table.rows.append([KINDS[key], f"{shapes[key][0]} x {shapes[key][1]}",
                           col["lanes"] if key == "simple" else "- (no lanes)", col["walls"], col["speed bumps"],
                           col["oil"], col["short steps"], col["short obstacles"], col["clean steps"],
                           col["clean obstacles"], f"{trade} of {len(rows)}"])
        s.data[key] = {"per_seed": rows, "tradeoff_seeds": trade, "seeds": len(rows), **jsonable(col)}
    s.tables.append(table)
    return s


def value_heatmaps(config: PaperConfig) -> Section:
    """Figures 4 and 5: state values and the greedy policy (high-penalty rewards), and over seeds."""
    s = Section("value_heatmaps", "State values (Figures 4 and 5)",
                f"State-value diagrams under the high-penalty rewards at gamma = {PAPER_GAMMA}: the colour is the "
                "value of each cell, the arrow the greedy policy's move. The colour scale spans the cells that can "
                "reach the goal; cells walled off from it (they have no path to the goal, only the discounted cost "
                "of bumping into walls) are grey. The paths themselves are Figures 6-8. The table gives the value at "
                f"the start and the policy-iteration cost on {config.seeds} maze seeds.")
    table = Table(["maze", "value at start", "PI improvement steps", "evaluation sweeps", "cells walled off"], [],
                  f"State values over {config.seeds} seeds: median [min-max]")
    per_seed: dict[str, list[dict[str, float]]] = {k: [] for k in KINDS}
    for seed in seeds(config):
        for n, (key, maze) in zip((4, 5), paper_mazes(config, seed).items()):
            p = solve_presets(maze)["high_penalty"]
            per_seed[key].append({"value at start": p.value_at_start, "iterations": p.solution.iterations,
                                  "sweeps": p.solution.sweeps, "walled off": int(np.sum(p.solution.unreachable))})
            if seed == config.seed:
                caption = f"Figure {n}: state values and policy of the {KINDS[key]} maze (high penalty)"
                ax = plot_value_heatmap(heatmap_data(p), title=caption)
                s.figures.append((f"fig{n}_{key}_values", ax.figure, caption))  # type: ignore[arg-type]
    for key, rows in per_seed.items():
        col = {k: Spread.of([r[k] for r in rows]) for k in rows[0]}
        table.rows.append([KINDS[key], col["value at start"], col["iterations"], col["sweeps"], col["walled off"]])
        s.data[key] = {"per_seed": rows, **jsonable(col)}
    s.tables.append(table)
    return s
