"""The paper's maze experiments: Figures 2-8 and the policy table."""

from __future__ import annotations

from mazeplan.dynamics import Dynamics
from mazeplan.experiments.config import PaperConfig
from mazeplan.experiments.report import Section, Table
from mazeplan.generate import multi_lane, multi_modal
from mazeplan.maze import Maze
from mazeplan.planning import Plan, plan
from mazeplan.plot import heatmap_data, plot_path, plot_value_heatmap
from mazeplan.rewards import RewardPolicy
from mazeplan.solve import PolicyIteration

#: The paper's policy iteration: iterative evaluation, in-place sweeps, theta = 0.01.
PAPER_SOLVER = PolicyIteration(evaluation="iterative", theta=0.01)
#: The figures' discount. At the course default 0.95 the discounted goal reward outweighs the bumps
#: and both presets take the same lane of the multi-lane maze; the table shows both.
PAPER_GAMMA = 0.99
TABLE_GAMMAS = (0.95, 0.99)
PRESETS = ("low_penalty", "high_penalty")


def paper_mazes(config: PaperConfig) -> dict[str, Maze]:
    """The simple (multi-lane, Figure 2) and complex (multi-modal, Figure 3) mazes."""
    (sr, sc), (cr, cc) = config.simple_shape, config.complex_shape
    return {"simple": multi_lane(rows=sr, cols=sc, seed=config.seed),
            "complex": multi_modal(rows=cr, cols=cc, seed=config.seed)}


def solve_presets(maze: Maze, gamma: float = PAPER_GAMMA) -> dict[str, Plan]:
    """The maze solved with the low- and high-penalty policies as the paper does."""
    return {p: plan(maze, RewardPolicy.preset(p), Dynamics.deterministic(), gamma, PAPER_SOLVER) for p in PRESETS}


def maze_kinds(config: PaperConfig) -> Section:
    """Figures 2 and 3: the two maze kinds."""
    mazes = paper_mazes(config)
    s = Section("maze_kinds", "The maze kinds (Figures 2 and 3)",
                "The multi-lane maze: a closer lane with more speed bumps against farther lanes with fewer. "
                "The multi-modal maze: walls, speed bumps and oil spills mixed. The line is the shortest path when "
                "obstacles cost nothing.")
    blind = RewardPolicy(goal=0.0, penalty={"speed_bump": 0.0, "oil": 0.0}, name="shortest")
    for key, caption in (("simple", "Figure 2: multi-lane maze with speed bumps"),
                         ("complex", "Figure 3: multi-modal maze with walls, speed bumps and oil")):
        shortest = plan(mazes[key], blind, Dynamics.deterministic(), 1.0, PolicyIteration(evaluation="exact")).path
        ax = plot_path(mazes[key], [shortest], labels=["shortest path, obstacles ignored"], title=caption)
        s.figures.append((f"fig{2 if key == 'simple' else 3}_{key}_maze", ax.figure, caption))  # type: ignore[arg-type]
        s.data[key] = {"name": mazes[key].name, "shape": list(mazes[key].shape), "counts": mazes[key].counts()}
    return s


def value_heatmaps(config: PaperConfig) -> Section:
    """Figures 4 and 5: state values with policy arrows (high-penalty policy)."""
    s = Section("value_heatmaps", "State values (Figures 4 and 5)",
                f"State-value heatmaps under the high-penalty policy, gamma = {PAPER_GAMMA}, with the greedy "
                "policy's arrows and the path from start to goal.")
    for n, (key, maze) in zip((4, 5), paper_mazes(config).items()):
        p = solve_presets(maze)["high_penalty"]
        caption = f"Figure {n}: state values of the {key} maze"
        ax = plot_value_heatmap(heatmap_data(p), path=p.path, title=caption)
        s.figures.append((f"fig{n}_{key}_values", ax.figure, caption))  # type: ignore[arg-type]
        s.data[key] = {"value_at_start": p.value_at_start, "iterations": p.solution.iterations}
    return s


def policy_comparison(config: PaperConfig) -> Section:
    """Figures 6-8 and the table of what the paper measures per policy."""
    s = Section("policies", "Low- against high-penalty policy (Figures 6, 7 and 8)",
                "Each maze solved with the paper's two reward policies (policy iteration, iterative evaluation, "
                f"theta = {PAPER_SOLVER.theta}; figures at gamma = {PAPER_GAMMA}). The final reward is accumulated "
                "along the path under each plan's own reward policy; 'reference reward' judges both paths by the "
                "high-penalty policy so that they are comparable. At the course's gamma = 0.95 the discounted goal "
                "reward outweighs the speed bumps and both policies take the same lane of the multi-lane maze; at "
                "0.99 the high-penalty policy takes the detour.")
    table = Table(["maze", "gamma", "policy", "final reward", "reference reward", "steps", "time (s)",
                   "obstacles hit", "PI iterations"], [], "What the paper measures for each policy")
    figure_no = {"simple": (6, 7), "complex": (8, 8)}
    for key, maze in paper_mazes(config).items():
        for gamma in TABLE_GAMMAS:
            for preset, p in solve_presets(maze, gamma).items():
                row = [key, gamma, preset, p.accumulated_reward(), p.accumulated_reward(RewardPolicy.high_penalty()),
                       p.path.steps, p.solution.seconds, p.path.terrain_hits, p.solution.iterations]
                table.rows.append(row)
                s.data[f"{key}/{gamma}/{preset}"] = dict(zip(table.columns, row))
        plans = solve_presets(maze)
        if key == "simple":
            for n, preset in zip(figure_no[key], PRESETS):
                caption = f"Figure {n}: {preset.replace('_', '-')} policy on the simple maze"
                ax = plot_value_heatmap(heatmap_data(plans[preset]), path=plans[preset].path, title=caption)
                s.figures.append((f"fig{n}_simple_{preset}", ax.figure, caption))  # type: ignore[arg-type]
        else:
            caption = "Figure 8: both policies on the complex maze"
            ax = plot_path(maze, [plans[p].path for p in PRESETS], labels=[p.replace("_", " ") for p in PRESETS],
                           title=caption)
            s.figures.append(("fig8_complex_policies", ax.figure, caption))  # type: ignore[arg-type]
    s.tables.append(table)
    return s
