"""One call from a maze to a solved, traced plan."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

from mazeplan.dynamics import Dynamics
from mazeplan.errors import MazeplanError
from mazeplan.jupyter import NotebookPNG
from mazeplan.limits import check_memory
from mazeplan.maze import Maze
from mazeplan.mdp.grid import GridMDP
from mazeplan.rewards import RewardPolicy
from mazeplan.rollout import Arrival, GridPath, arrival, path_reward, traced_path
from mazeplan.solve import PolicyIteration, Solution, Solver


@dataclass(frozen=True, eq=False)
class Plan(NotebookPNG):
    """A solved maze: the MDP, the solver's result and the path from the start
    (:func:`~mazeplan.rollout.traced_path`: the intended moves, or the most likely trajectory where
    slips carry the policy to the goal and its intended moves do not). :func:`~mazeplan.replanning.replan`
    gives the plan of a changed maze."""

    mdp: GridMDP
    solution: Solution
    path: GridPath
    solver: Solver | None = field(default=None)

    @property
    def value_at_start(self) -> float:
        """Value of the start state."""
        return float(self.solution.values[self.mdp.start_state])

    @cached_property
    def arrival(self) -> Arrival:
        """Success probability and expected moves of the policy from the start, exactly (the planner's own model;
        worked out once: an exact evaluation over the maze)."""
        return arrival(self.mdp, self.solution.policy)

    def accumulated_reward(self, rewards: RewardPolicy | None = None, discounted: bool = False) -> float:
        """Reward along the path under ``rewards`` (default: the planner's own)."""
        plain, disc = path_reward(self.mdp, self.path, rewards)
        return disc if discounted else plain


def plan(maze: Maze, rewards: RewardPolicy | None = None, dynamics: Dynamics | None = None, gamma: float = 0.95,
         solver: Solver | None = None) -> Plan:
    """Build the grid MDP, solve it, and trace the path; a clear error if the goal is unreachable.

    The solver defaults to :meth:`PolicyIteration.fast() <mazeplan.solve.PolicyIteration.fast>`
    (exact evaluation by blocks); the paper's algorithm is ``solver=PolicyIteration()``.

    Example:
        >>> from mazeplan import parse_text
        >>> p = plan(parse_text("S.b.\\n....\\n...G"), gamma=0.99)
        >>> p.path.reached, p.path.steps
        (True, 5)
    """
    check_memory(maze.check_apart(), dynamics or Dynamics())  # refuse before allocating the model
    mdp = GridMDP(maze, rewards or RewardPolicy(), dynamics or Dynamics(), gamma)
    chosen = solver or PolicyIteration.fast()
    solution = chosen.solve(mdp)
    if solution.unreachable[mdp.start_state]:
        raise MazeplanError(f"maze {maze.name!r}: the goal {maze.goal} cannot be reached from the start {maze.start}")
    return Plan(mdp, solution, traced_path(mdp, solution.policy), chosen)
