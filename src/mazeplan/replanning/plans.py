"""Replanning a :class:`~mazeplan.planning.Plan` when some cells' terrain changes (a robot finds an obstacle)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace

from mazeplan.errors import MazeplanError
from mazeplan.maze import Cell
from mazeplan.planning import Plan
from mazeplan.rollout import path_of_cells, traced_path
from mazeplan.solve.replan import Replanner, ReplanReport


def replan(plan: Plan, changes: Mapping[Cell, str]) -> tuple[Plan, ReplanReport]:
    """The plan of the maze with ``changes`` (cell -> terrain name, e.g. ``{(3, 4): "wall"}``), re-solved from
    ``plan`` and touching only the states whose values can change (:class:`~mazeplan.solve.Replanner`);
    the same policy as a fresh :func:`~mazeplan.planning.plan` up to ties, values within its tolerance.

    The returned plan keeps the replanner, so a sequence of replans pays for setting it up once
    (``plan`` itself is left as it was; replanning it again starts over from it). The start and goal
    cannot change; a clear error if the goal becomes unreachable from the start (``plan`` and its replanner are
    then left as they were).

    Example:
        >>> from mazeplan import parse_text, plan
        >>> before = plan(parse_text("S...\\n....\\n...G"), gamma=1.0)
        >>> after, report = replan(before, {(0, 1): "wall", (1, 1): "wall"})
        >>> after.path.steps, before.path.steps, report.changed
        (5, 5, 2)
    """
    replanner = replanner_of(plan)
    report = replanner.replan(changes)
    if not replanner.reaches_goal(plan.mdp.maze.start):
        replanner.undo()
        maze = plan.mdp.maze
        raise MazeplanError(f"maze {maze.name!r}: after the change the goal {maze.goal} cannot be reached from the "
                            f"start {maze.start}")
    return followed(plan, replanner), report


def replanner_of(plan: Plan) -> Replanner:
    """The replanner that follows ``plan``: the one it keeps if it is still at ``plan``'s maze, else a new one.

    Example:
        >>> from mazeplan import parse_text, plan
        >>> replanner_of(plan(parse_text("S.G"), gamma=1.0)).value_at((0, 0))
        198.0
    """
    kept = plan.replanner
    if isinstance(kept, Replanner) and kept.solution is plan.solution:
        return kept
    return Replanner(plan.mdp, plan.solution, theta=getattr(plan.solver, "theta", 1e-6))


def followed(plan: Plan, replanner: Replanner) -> Plan:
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
    return replace(plan, mdp=mdp, solution=solution, path=path, replanner=replanner)
