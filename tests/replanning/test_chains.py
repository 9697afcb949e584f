"""Replanning through chains of random change batches, each batch against a fresh solve of the changed maze.

``MAZEPLAN_REPLAN_BATCHES`` sets how many batches the property test checks, half with replans that touch most of
the maze solving afresh and half with every region re-solved (default 80, a few seconds; the issue's bar is
2,000: ``MAZEPLAN_REPLAN_BATCHES=2000 pytest tests/replanning/test_chains.py``).
"""

from __future__ import annotations

import os

import numpy as np
import pytest

from mazeplan import GridMDP, Maze, MazeplanError, PolicyIteration, parse_text, plan
from mazeplan.replanning import Replanner, replan
from mazeplan.rollout import greedy_path

from .chains import Changes, chain, goal_walled_in_chain, mixed_chain
from .test_replanner import check_same_as_fresh

BATCHES = int(os.environ.get("MAZEPLAN_REPLAN_BATCHES", "80"))


def _changed(replanner: Replanner, changes: Changes) -> GridMDP:
    maze = replanner.store.maze()
    terrain = np.array(maze.terrain)
    for cell, name in changes.items():
        terrain[cell] = maze.legend.code(name)
    mdp = replanner.mdp
    return GridMDP(Maze(terrain, maze.start, maze.goal, maze.legend), mdp.rewards, mdp.dynamics, mdp.gamma)


def _fresh(mdp: GridMDP) -> bool:
    try:
        PolicyIteration.fast().solve(mdp)
    except MazeplanError:  # ill posed at gamma = 1 (a loop that earns), nothing to compare with
        return False
    return True


def replay(mdp: GridMDP, batches: list[Changes]) -> int:
    """Replan ``batches`` in turn (those whose maze a fresh solve accepts), each checked against a fresh solve
    (every third also undone first: the store exactly as before); returns how many were checked."""
    if not _fresh(mdp):
        return 0
    replanner = Replanner(mdp, PolicyIteration.fast().solve(mdp))
    checked = 0
    for changes in batches:
        new = _changed(replanner, changes)
        if not _fresh(new):
            continue
        if checked % 3 == 0:  # every third batch is replanned, undone (exactly), and replanned again
            _check_undo(replanner, changes)
        replanner.replan(changes)
        sol = replanner.solution
        check_same_as_fresh(new, sol.values, sol.policy, sol.unreachable)
        cells, actions, reason = replanner.store.greedy(new.maze.start)
        intended = greedy_path(new, sol.policy)
        assert (cells, actions, reason) == (intended.cells, intended.actions, intended.reason)
        checked += 1
    return checked


STORED = ("terrain", "passable", "succ", "prob", "reward", "values", "policy", "improper", "inside")


def _check_undo(replanner: Replanner, changes: Changes) -> None:
    st = replanner.store
    before = {name: getattr(st, name).copy() for name in STORED}
    version = replanner.version
    replanner.replan(changes)
    replanner.undo()
    assert replanner.version == version
    for name in STORED:
        np.testing.assert_array_equal(getattr(st, name), before[name], err_msg=name)
    assert not st.mark.any() and (st.local == -1).all()


@pytest.fixture(params=["as set", "never"])
def fresh_share(request: pytest.FixtureRequest, monkeypatch: pytest.MonkeyPatch) -> str:
    """Replans that touch most of the maze solve afresh (as set), or never do (every region re-solved)."""
    if request.param == "never":
        monkeypatch.setattr("mazeplan.replanning._replanner.FRESH_SHARE", np.inf)
    return str(request.param)


def test_random_chains_match_fresh_solves(fresh_share: str) -> None:
    checked, seed = 0, 0 if fresh_share == "never" else 10**6
    while checked < BATCHES // 2:
        checked += replay(*chain(seed))
        seed += 1


@pytest.mark.parametrize("seed", [70, 140, 205])
def test_two_windows_holding_the_goal(seed: int, fresh_share: str) -> None:
    """Found by the chains: a batch whose clusters' windows both held the goal lost the goal reward in one."""
    assert replay(*mixed_chain(seed))


def test_two_clusters_near_the_goal_then_one_more_change() -> None:
    """Issue 27's reproducer: a fresh solve of the final maze gives 189 in 11 steps (the clusters' windows both
    hold the goal at (8, 8); before the fix 187 in 13 steps, and every later replan kept the wrong rows)."""
    maze = parse_text("\n".join("".join("S" if (r, c) == (11, 0) else "G" if (r, c) == (8, 8) else "."
                                        for c in range(12)) for r in range(12)))
    p, _ = replan(plan(maze, gamma=1.0), {(3, 3): "wall", (6, 4): "wall", (6, 10): "wall", (9, 8): "speed_bump"})
    p, _ = replan(p, {(0, 11): "wall"})
    manhattan = abs(11 - 8) + abs(0 - 8)  # no change stands on a shortest path of every kind: no detour needed
    assert (p.value_at_start, p.path.steps) == (200.0 - manhattan, manhattan)


def test_the_goal_walled_in_and_reopened_with_slip_at_gamma_one(fresh_share: str) -> None:
    """Found by the chains: after the goal was walled in, every cell's stored action was stale; the region
    re-solved on reopening started from it, a proper policy that leaves its cycles only by rare slips (values
    about -1e17), and the block solve gave NaN."""
    assert replay(*goal_walled_in_chain(292)) == 2
