"""Replanning a :class:`~mazeplan.planning.Plan` when some cells' terrain changes (a robot finds an obstacle)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

from mazeplan.errors import MazeplanError
from mazeplan.maze import Cell
from mazeplan.planning import Plan
from mazeplan.replanning._replanner import THETA, Replanner, ReplanReport
from mazeplan.rollout import path_of_cells, traced_path
from mazeplan.solve.dynamic_programming import DynamicProgramming


@dataclass(frozen=True, eq=False)
class ReplannedPlan(Plan):
    """The :class:`~mazeplan.planning.Plan` of a changed maze that :func:`replan` returns, keeping the
    ``replanner`` that follows it, so that a sequence of replans pays for setting it up once."""

    replanner: Replanner = field(kw_only=True, repr=False)


def replan(plan: Plan, changes: Mapping[Cell, str], theta: float | None = None) -> tuple[ReplannedPlan, ReplanReport]:
    """The plan of the maze with ``changes`` (cell -> terrain name, e.g. ``{(3, 4): "wall"}``), re-solved from
    ``plan`` and touching only the states whose values can change (:class:`~mazeplan.replanning.Replanner`);
    the same policy as a fresh :func:`~mazeplan.planning.plan` up to ties, values within its tolerance.

    The returned plan keeps the replanner, so a sequence of replans pays for setting it up once
    (``plan`` itself is left as it was; replanning it again starts over from it). The start and goal
    cannot change; a clear error if the goal becomes unreachable from the start (``plan`` and its replanner are
    then left as they were). ``theta``: the tolerance of the region solves when a replanner is set up (see
    :func:`replanner_of`).

    Example:
        >>> from mazeplan import parse_text, plan
        >>> before = plan(parse_text("S...\\n....\\n...G"), gamma=1.0)
        >>> after, report = replan(before, {(0, 1): "wall", (1, 1): "wall"})
        >>> after.path.steps, before.path.steps, report.changed
        (5, 5, 2)
    """
    replanner = replanner_of(plan, theta)
    report = replanner.replan(changes)
    if not replanner.reaches_goal(plan.mdp.maze.start):
        replanner.undo()
        maze = plan.mdp.maze
        raise MazeplanError(f"maze {maze.name!r}: after the change the goal {maze.goal} cannot be reached from the "
                            f"start {maze.start}")
    return followed(plan, replanner), report


def replanner_of(plan: Plan, theta: float | None = None) -> Replanner:
    """The replanner that follows ``plan``: the one a :class:`ReplannedPlan` keeps if it is still at ``plan``'s
    maze, else a new one, whose region solves stop at ``theta``: by default the tolerance of the solver that made
    the plan (``theta`` of mazeplan's solvers,
    :class:`~mazeplan.solve.dynamic_programming.DynamicProgramming`), else 1e-6.

    Example:
        >>> from mazeplan import PolicyIteration, parse_text, plan
        >>> replanner_of(plan(parse_text("S.G"), gamma=1.0)).value_at((0, 0))
        198.0
        >>> replanner_of(plan(parse_text("S.G"), solver=PolicyIteration(theta=0.01))).solver.theta
        0.01
    """
    if isinstance(plan, ReplannedPlan) and plan.replanner.solution is plan.solution:
        return plan.replanner
    if theta is None:
        theta = plan.solver.theta if isinstance(plan.solver, DynamicProgramming) else THETA
    return Replanner(plan.mdp, plan.solution, theta=theta)


def followed(plan: Plan, replanner: Replanner) -> ReplannedPlan:
    """``plan`` moved on to ``replanner``'s current maze (its solution, its path traced again), keeping the
    replanner; the goal may be cut off from the start there (the path then stops short).

    Example:
        >>> from mazeplan import parse_text, plan
        >>> before = plan(parse_text("S..\\n...\\n..G"), gamma=1.0)
        >>> r = replanner_of(before)
        >>> _ = r.replan({(0, 1): "wall", (1, 0): "wall"})
        >>> followed(before, r).path.reached, r.reaches_goal((0, 0))
        (False, False)
    """
    mdp, solution = replanner.mdp, replanner.solution
    cells, actions, reason = replanner.store.greedy(mdp.maze.start)  # O(the path), as greedy_path would go
    path = path_of_cells(mdp.maze, mdp.dynamics, cells, actions, reason)
    if not path.reached:  # the intended moves do not arrive: the most likely trajectory, if one does (O(S))
        path = traced_path(mdp, solution.policy)
    return ReplannedPlan(mdp, solution, path, plan.solver, replanner=replanner)
