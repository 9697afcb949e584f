"""The well-posedness check against an independent one: Floyd-Warshall over the moves' rewards.

At gamma = 1 a deterministic maze is ill posed exactly when some cycle of moves (not through the
goal) earns more than 0, or earns 0 with a move that does not (its running total never settles);
a cycle of moves that each earn 0 is a place to rest, worth 0 (the total-reward criterion).
Floyd-Warshall with max-plus finds the best walk between any two cells.
"""

from __future__ import annotations

import os

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mazeplan import Dynamics, GridMDP, Maze, PolicyIteration, RewardPolicy, TabularMDP, parse_text
from mazeplan.solve.wellposed import IllPosedError, check_well_posed


def best_walks(mdp: GridMDP) -> np.ndarray:
    """The largest reward of a walk of one or more moves from each cell to each, avoiding the goal
    (Floyd-Warshall, max-plus).  # [S, S]"""
    s = mdp.n_states
    d = np.full((s, s), -np.inf)
    reward, target = mdp.move_rewards(), mdp.moves.target
    for x in range(s):
        if x == mdp.goal_state:
            continue
        for a in range(mdp.n_actions):
            y = int(target[x, a])
            if y != mdp.goal_state:
                d[x, y] = max(d[x, y], reward[x, a])
    for k in range(s):
        d = np.maximum(d, d[:, k:k + 1] + d[k:k + 1, :])
    return d


def best_closed_walk(mdp: GridMDP) -> float:
    """The largest reward of a closed walk of moves that avoids the goal."""
    return float(np.diag(best_walks(mdp)).max())


def ill_posed(mdp: GridMDP) -> bool:
    """A closed walk earns more than 0, or a move that does not earn 0 closes a walk that earns 0."""
    d = best_walks(mdp)
    back = np.maximum(d, np.where(np.eye(d.shape[0], dtype=bool), 0.0, -np.inf))  # or no move at all
    reward, target = mdp.move_rewards(), mdp.moves.target
    for x in range(mdp.n_states):
        for a in range(mdp.n_actions):
            y = int(target[x, a])
            if x != mdp.goal_state and y != mdp.goal_state and reward[x, a] != 0 and reward[x, a] + back[y, x] >= 0:
                return True
    return float(np.diag(d).max()) > 0


@st.composite
def grid_problems(draw):  # type: ignore[no-untyped-def]
    rows, cols = draw(st.integers(2, 5)), draw(st.integers(2, 5))
    cells = draw(st.lists(st.sampled_from(".#o"), min_size=rows * cols, max_size=rows * cols))
    grid = np.array(cells).reshape(rows, cols)
    grid[0, 0], grid[-1, -1] = "S", "G"
    text = "\n".join("".join(r) for r in grid)
    rewards = RewardPolicy(step=draw(st.sampled_from([-1.0, -0.5, 0.0])),
                           wall_bump=draw(st.sampled_from([-1.0, 0.0, 0.5, 1.0])),
                           penalty={"oil": draw(st.sampled_from([-1.0, 0.0, 0.5, 0.9, 1.0, 1.5, 2.0, 3.0]))})
    return parse_text(text), rewards, draw(st.sampled_from([4, 8]))


@settings(max_examples=int(os.environ.get("MAZEPLAN_FUZZ_EXAMPLES", "150")), deadline=None, database=None)
@given(grid_problems())
def test_agrees_with_floyd_warshall_on_deterministic_grids(problem):
    maze, rewards, connectivity = problem
    mdp = GridMDP(maze, rewards, Dynamics.deterministic(connectivity), gamma=1.0)
    ill = ill_posed(mdp)
    try:
        check_well_posed(mdp.compact(), mdp.cell_of)
        refused = False
    except IllPosedError:
        refused = True
    assert refused or not ill  # never accepts an ill-posed problem
    if connectivity == 4:
        assert refused == ill  # and on 4-connected grids refuses only those


def test_message_names_the_cycle_and_its_reward():
    mdp = GridMDP(parse_text("S.o.\n...G"), RewardPolicy(step=-1.0, penalty={"oil": 2.5}), Dynamics.deterministic(),
                  gamma=1.0)
    with pytest.raises(IllPosedError, match=r"the moves \(0, 1\) -> \(0, 2\) -> \(0, 1\) earn 0.5 a round") as err:
        PolicyIteration().solve(mdp)
    assert "\n" not in str(err.value)


def test_slippery_closed_class_is_refused_and_a_negative_one_accepted():
    maze = parse_text("S.o.\n...G")
    for oil, ill in ((1.0, False), (4.0, True)):
        mdp = GridMDP(maze, RewardPolicy(penalty={"oil": oil}), Dynamics(slip={"free": 0.3, "oil": 0.3}), gamma=1.0)
        if ill:
            with pytest.raises(IllPosedError):
                check_well_posed(mdp.compact(), mdp.cell_of)
        else:
            check_well_posed(mdp.compact(), mdp.cell_of)


def test_tabular_states_are_named_by_number():
    # state 0 can stay (reward R[0, 0]) or go to the terminal state 1
    P = np.array([[[1.0, 0.0], [0.0, 1.0]], [[0.0, 1.0], [0.0, 1.0]]])
    R = np.array([[0.5, -1.0], [0.0, 0.0]])
    mdp = TabularMDP(P, R, 1.0, terminal=np.array([False, True]))
    with pytest.raises(IllPosedError, match="action 0 at state 0, which stays there, earns 0.5"):
        PolicyIteration().solve(mdp)
    check_well_posed(TabularMDP(P, R - 0.5, 1.0, terminal=np.array([False, True])).compact())  # stays for 0
    check_well_posed(TabularMDP(P, R - 1.0, 1.0, terminal=np.array([False, True])).compact())


@pytest.mark.parametrize(("step", "gamma", "message"), [
    (-1e308, 1.0, "can sum past the largest float"),
    (-1e300, 0.95, "about 20 steps at gamma 0.95"),
])
def test_rewards_that_can_overflow_are_refused(step, gamma, message):
    mdp = GridMDP(Maze(np.zeros((2, 3), dtype=np.int8), (0, 0), (1, 2)), RewardPolicy(step=step), gamma=gamma)
    with pytest.raises(IllPosedError, match=message):
        check_well_posed(mdp.compact())


def test_a_move_into_a_wall_does_not_pair_with_the_move_that_entered():
    """Found by the test above: entering oil earns +0.5, bumping there -0.5, so the pair bound is 0,
    but no cycle earns 0 (a bump cannot follow the entering move twice): well posed."""
    maze = parse_text("S.\noG")
    mdp = GridMDP(maze, RewardPolicy(step=-1.0, wall_bump=0.5, penalty={"oil": 1.5}), Dynamics.deterministic(),
                  gamma=1.0)
    check_well_posed(mdp.compact(), mdp.cell_of)
    assert best_closed_walk(mdp) < 0
    assert PolicyIteration().solve(mdp).values[mdp.start_state] == pytest.approx(0.5 + 199.0)  # via the oil


def test_solve_batch_checks_every_column():
    from mazeplan.solve import solve_batch

    mdp = GridMDP(parse_text("S..\n..G"), gamma=1.0)
    with pytest.raises(IllPosedError, match="can repeat forever"):
        solve_batch(mdp, [RewardPolicy(), RewardPolicy(step=0.5)], [1.0, 1.0])
    with pytest.raises(IllPosedError, match="about 1e\\+03 steps at gamma 0.999"):
        solve_batch(mdp, [RewardPolicy(), RewardPolicy(step=-1e299)], [0.5, 0.999])
