"""The summary of a solved plan (:mod:`mazeplan.plan_summary`) against numbers worked out here: shortest-path
lengths by a breadth-first search written below, discounted sums in closed form."""

from __future__ import annotations

import json
from collections import deque

import pytest

from mazeplan import Dynamics, RewardPolicy, parse_text, plan
from mazeplan.plan_summary import PlanSummary, replay, summarize

OPEN = "S...\n....\n...G"


def shortest(rows: list[str], walls: set[tuple[int, int]]) -> int | None:
    """Moves from S to G on a 4-connected grid, ``walls`` added (None if cut off)."""
    cells = {(r, c): ch for r, line in enumerate(rows) for c, ch in enumerate(line)}
    start = next(k for k, v in cells.items() if v == "S")
    goal = next(k for k, v in cells.items() if v == "G")
    seen, todo = {start: 0}, deque([start])
    while todo:
        r, c = todo.popleft()
        for nxt in ((r + 1, c), (r - 1, c), (r, c + 1), (r, c - 1)):
            if nxt in cells and nxt not in walls and cells[nxt] != "#" and nxt not in seen:
                seen[nxt] = seen[(r, c)] + 1
                todo.append(nxt)
    return seen.get(goal)


@pytest.mark.parametrize("gamma", [1.0, 0.9])
def test_a_deterministic_corridor_in_closed_form(gamma):
    """n moves of -1, the last also earning the goal's +200: value sum_k -gamma^k + gamma^(n-1) * 200."""
    n = 4
    s = summarize(plan(parse_text("S" + "." * (n - 1) + "G"), dynamics=Dynamics.deterministic(), gamma=gamma),
                  source="corridor.txt", gamma=gamma)
    expect = -sum(gamma ** k for k in range(n)) + gamma ** (n - 1) * 200
    d = s.to_dict()
    assert d["value_at_start"] == pytest.approx(expect)
    assert d["discounted_reward"] == pytest.approx(expect)
    assert d["accumulated_reward"] == pytest.approx(200 - n)
    assert (d["path_steps"], d["path_length"], d["reached_goal"], d["path_kind"]) == (n, n, True, "intended")
    assert (d["success_probability"], d["expected_steps"]) == (1.0, n)
    assert d["path"] == [[0, c] for c in range(n + 1)]
    assert d["hidden_goal"] == {"cells": 0, "cause": "", "suggested_gamma": None, "reward_loop": None}
    assert s.exit_code == 0 and s.failure() is None
    assert json.loads(s.to_json()) == d


def test_the_text_says_what_the_plain_form_holds():
    s = summarize(plan(parse_text(OPEN), dynamics=Dynamics.deterministic(), gamma=1.0), source="open.txt",
                  gamma=1.0, solver_words="policy iteration", connectivity_why="the default")
    lines = s.lines()
    assert lines[0] == "<string>: 3 x 4, start (0, 0), goal (2, 3), 4-connected (the default)"
    assert lines[1].startswith("policy iteration, gamma 1: converged after ")
    d = shortest(OPEN.splitlines(), set())
    assert f"value at start {200 - d}" in lines
    assert f"accumulated reward {200 - d} (discounted {200 - d})" == lines[-1]


def test_a_replay_reports_each_batch_and_goes_on_past_a_cut_off_goal():
    rows = OPEN.splitlines()
    batches = [{(0, 1): "wall", (1, 1): "wall"}, {(1, 3): "wall", (2, 2): "wall"}, {(2, 2): "free"}]
    first = plan(parse_text(OPEN), dynamics=Dynamics.deterministic(), gamma=1.0)
    last, done = replay(first, batches)
    walls: set[tuple[int, int]] = set()
    for batch, r in zip(batches, done):
        walls = (walls | {c for c, t in batch.items() if t == "wall"}) - {c for c, t in batch.items() if t == "free"}
        d = shortest(rows, walls)
        assert r.changed == len(batch) and r.reached == (d is not None)
        assert (r.value_at_start, r.path_steps) == ((None, None) if d is None else (200 - d, d))
    assert [r.reached for r in done] == [True, False, True]
    assert last.path.steps == shortest(rows, walls)
    s = summarize(first, batches, source="open.txt", gamma=1.0, changes="c.txt")
    assert [r["reached"] for r in s.to_dict()["replans"]] == [True, False, True]
    assert s.to_dict()["changes"] == "c.txt" and s.exit_code == 0


def test_a_goal_cut_off_by_the_last_batch_is_exit_code_1_naming_the_changes():
    s = summarize(plan(parse_text(OPEN), gamma=1.0), [{(1, 3): "wall", (2, 2): "wall"}], source="open.txt",
                  gamma=1.0, changes="-")
    assert s.exit_code == 1 and not s.to_dict()["reached_goal"]
    assert s.failure() == ("after the last batch of standard input the goal (2, 3) cannot be reached from the start "
                           "(0, 0)")


def test_rewards_that_give_no_reason_to_move_are_a_failure_saying_so():
    zero = RewardPolicy(step=0, goal=0, wall_bump=0)
    s = summarize(plan(parse_text("S.G"), zero, Dynamics.deterministic(), gamma=1.0), source="m.txt", gamma=1.0)
    assert s.exit_code == 1 and "no reason to move" in s.failure()


def test_a_summary_is_frozen():
    s = summarize(plan(parse_text("S.G"), gamma=1.0), source="m.txt", gamma=1.0)
    assert isinstance(s, PlanSummary)
    with pytest.raises(AttributeError):
        s.source = "other"  # type: ignore[misc]
