"""Cells the discount hides the goal from, against expected move counts from SuperLU."""

from __future__ import annotations

import contextlib

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from mazeplan import Dynamics, GridMDP, PolicyIteration, RewardPolicy, parse_text
from mazeplan.solve.hidden import SLACK, hidden_goal

# a free room, then a corridor of oil to the goal: slips bump into its walls
MAZE = parse_text("...oooooooooooooooooooG\nS..####################\n...####################")
SLIPPERY = Dynamics(slip={"oil": 0.5}, deterministic_all=True)


def _expected_moves(mdp: GridMDP, policy: np.ndarray) -> np.ndarray:
    """Expected moves to the goal under ``policy`` (inf where it may never get there), by SuperLU."""
    c = mdp.compact()
    live = np.flatnonzero(~c.terminal)
    p = c.policy_matrix(np.where(c.terminal, -1, policy)).tocsr()[live][:, live]
    system = (sp.identity(live.size, format="csc") - p).tocsc()
    out = np.zeros(c.n_states)
    with np.errstate(all="ignore"):
        try:
            out[live] = spla.splu(system).solve(np.ones(live.size))
        except RuntimeError:  # singular: some state never gets there
            out[live] = np.inf
    return out


def test_loitering_cells_are_found() -> None:
    """A +100 goal at gamma 0.9 is worth less than the bumps of the corridor: far cells stay in the room."""
    mdp = GridMDP(MAZE, RewardPolicy(step=0.0, goal=100.0, wall_bump=-1.0, penalty={"oil": 0.0}), SLIPPERY, 0.9)
    sol = PolicyIteration(evaluation="exact").solve(mdp)
    hidden = hidden_goal(mdp, sol)
    assert hidden.count > 0 and hidden.suggested_gamma is not None
    assert 1 / (1 - hidden.suggested_gamma) >= hidden.steps.max()
    start = mdp.start_state
    assert start in hidden.states  # the start cell circles in the room
    assert sol.policy[start] >= 0
    assert hidden.cause == "discount" and "hides the goal from" in hidden.summary()
    assert f"--gamma {hidden.suggested_gamma:g}" in hidden.summary() and hidden.suggested_gamma > 0.9


def test_a_goal_worth_less_than_the_bumps_at_any_gamma_is_not_blamed_on_the_discount() -> None:
    """A +1 goal behind 20 oil cells that slip into walls half the time: about 20 bumps of -1 expected on the
    way (1 per cell, geometric), so circling for free in the room beats arriving at every gamma < 1; the old
    message suggested --gamma 0.99."""
    mdp = GridMDP(MAZE, RewardPolicy(step=0.0, goal=1.0, wall_bump=-1.0, penalty={"oil": 0.0}), SLIPPERY, 0.9)
    hidden = hidden_goal(mdp, PolicyIteration(evaluation="exact").solve(mdp))
    assert hidden.count > 0 and hidden.cause == "costs" and hidden.suggested_gamma is None
    assert "--gamma" not in hidden.summary() and "discount" not in hidden.summary()


def test_expected_cost_hides_nothing() -> None:
    """Step costs alone (no bonus to fade): every cell heads for the goal, at gamma 0.9 and 1."""
    for gamma in (0.9, 1.0):
        mdp = GridMDP(MAZE, RewardPolicy(step=-1.0, goal=0.0, wall_bump=0.0, penalty={"oil": 0.0}), SLIPPERY, gamma)
        sol = PolicyIteration(evaluation="exact").solve(mdp)
        moves = _expected_moves(mdp, np.where(sol.policy < 0, 0, sol.policy))
        hidden = hidden_goal(mdp, sol)
        assert hidden.count == 0 and hidden.summary() == ""
        assert np.isfinite(moves).all()


def test_hidden_cells_take_far_more_moves_than_needed() -> None:
    """Independent check of the definition: the expected moves under the policy (SuperLU, or never)
    exceed SLACK times the fewest moves exactly on the hidden cells."""
    mdp = GridMDP(MAZE, RewardPolicy(step=-0.01, goal=1.0, wall_bump=-1.0, penalty={"oil": 0.0}), SLIPPERY, 0.9)
    sol = PolicyIteration(evaluation="exact").solve(mdp)
    hidden = hidden_goal(mdp, sol)
    c = mdp.compact()
    pm = c.policy_matrix(np.where(c.terminal, -1, np.where(sol.policy < 0, 0, sol.policy))).tocsr()
    # states that may reach the goal under the policy, by powers of the policy matrix
    reach = c.terminal.astype(float)
    for _ in range(c.n_states):
        reach = np.maximum(reach, (pm @ reach > 0).astype(float))
    moves = np.full(c.n_states, np.inf)
    sure = np.flatnonzero(reach > 0)
    if sure.size:
        inner = pm[sure][:, sure]
        mass = np.asarray(inner.sum(axis=1)).ravel()
        ok = np.isclose(mass, 1.0) | c.terminal[sure]
        live = sure[ok & ~c.terminal[sure]]
        sub = pm[live][:, live]
        with contextlib.suppress(RuntimeError):  # singular: some state never gets there
            moves[live] = spla.splu((sp.identity(live.size, format="csc") - sub).tocsc()).solve(np.ones(live.size))
    expect = np.flatnonzero(~c.terminal & (moves > SLACK * _fewest_moves(mdp)))
    np.testing.assert_array_equal(hidden.states, expect)


def _fewest_moves(mdp: GridMDP) -> np.ndarray:
    """Fewest moves from each state to the goal along possible outcomes (scipy.sparse.csgraph)."""
    from scipy.sparse.csgraph import shortest_path

    c = mdp.compact()
    rows = c.outcome_rows() // c.n_actions
    graph = sp.csr_matrix((np.ones(rows.size), (rows, c.succ)), shape=(c.n_states, c.n_states))
    goal = np.flatnonzero(c.terminal)
    return shortest_path(graph.T.tocsr(), unweighted=True, indices=goal, directed=True).min(axis=0)


def test_heatmap_overlay_marks_the_hidden_cells() -> None:
    from mazeplan.planning import plan
    from mazeplan.plot.heatmap import heatmap_data, hidden_goal_grid, plot_value_heatmap

    p = plan(MAZE, RewardPolicy(step=0.0, goal=1.0, wall_bump=-1.0, penalty={"oil": 0.0}), SLIPPERY, 0.9)
    grid = hidden_goal_grid(p)
    assert grid.shape == MAZE.shape
    rows, cols = np.nonzero(grid)
    states = np.sort([p.mdp.state_of((int(r), int(c))) for r, c in zip(rows, cols)])
    np.testing.assert_array_equal(states, hidden_goal(p.mdp, p.solution).states)
    ax = plot_value_heatmap(heatmap_data(p), hidden=grid)
    assert "goal hidden by discount" in [t.get_text() for t in ax.get_legend().get_texts()]


def test_saved_plan_figure_hatches_the_hidden_cells(tmp_path, monkeypatch) -> None:  # type: ignore[no-untyped-def]
    """``mazeplan solve --plot`` (save_plan_figure) draws the overlay."""
    from mazeplan.planning import plan
    from mazeplan.plot import output
    from mazeplan.plot.heatmap import hidden_goal_grid

    drawn = []

    def spy(*args, **kwargs):  # type: ignore[no-untyped-def]
        ax = plot(*args, **kwargs)
        drawn.append([t.get_text() for t in ax.get_legend().get_texts()])
        return ax

    plot = output.plot_value_heatmap
    monkeypatch.setattr(output, "plot_value_heatmap", spy)
    p = plan(MAZE, RewardPolicy(step=0.0, goal=1.0, wall_bump=-1.0, penalty={"oil": 0.0}), SLIPPERY, 0.9)
    assert hidden_goal_grid(p).any()
    assert output.save_plan_figure(p, tmp_path / "plan.png").stat().st_size > 0
    assert "goal hidden by discount" in drawn[0]


# Issue 20 item 3c: the cause that holds is named, and only a gamma above the current one is suggested.

def test_a_gamma_suggested_is_above_the_current_one_and_works() -> None:
    """A bump of -1000 between the start's lane and the goal at gamma 0.95: circling costs 1 / (1 - gamma) =
    20, crossing 1000, so the cells beside the bump circle; once the horizon passes 1000 moves they cross
    (1 / (1 - 0.9999) = 10,000). Old message: 'try --gamma 0.9' (below 0.95)."""
    maze = parse_text("########\n#S.b..G#\n########")  # one lane: the bump cannot be walked round
    rewards = RewardPolicy(step=-1.0, goal=200.0, wall_bump=-2.0, penalty={"speed_bump": -1000.0})
    mdp = GridMDP(maze, rewards, Dynamics(), 0.95)
    hidden = hidden_goal(mdp, PolicyIteration(evaluation="exact").solve(mdp))
    assert hidden.cause == "discount" and hidden.suggested_gamma is not None and hidden.suggested_gamma > 0.95
    assert 1 / (1 - hidden.suggested_gamma) > 1000 - 200  # crossing must cost less than circling forever
    again = GridMDP(mdp.maze, rewards, Dynamics(), hidden.suggested_gamma)
    assert hidden_goal(again, PolicyIteration(evaluation="exact").solve(again)).count == 0


def test_a_reward_loop_is_blamed_not_the_discount() -> None:
    """Gold paying +50 a move: circling on it pays more than the goal at any gamma; no gamma suggested."""
    maze = parse_text("%terrain gold g penalty=50\n#######\n#S.g..#\n#.###.#\n#....G#\n#######")
    mdp = GridMDP(maze, RewardPolicy(step=-1.0, goal=200.0, wall_bump=-2.0), Dynamics(), 0.95)
    hidden = hidden_goal(mdp, PolicyIteration(evaluation="exact").solve(mdp))
    assert hidden.cause == "reward" and hidden.suggested_gamma is None
    assert hidden.earning is not None and hidden.earning[1] == 49.0  # step -1 plus the gold's +50
    text = hidden.summary(mdp.cell_of)
    assert "discount" not in text and "--gamma" not in text and "+49 a move" in text


def test_costs_no_gamma_outweighs_are_named() -> None:
    """A goal worth 0 behind a -1e9 bump, circling free (step 0): no discount makes crossing pay."""
    maze = parse_text("########\n#S.b..G#\n########")
    rewards = RewardPolicy(step=0.0, goal=0.0, wall_bump=0.0, penalty={"speed_bump": -1e9})
    mdp = GridMDP(maze, rewards, Dynamics(), 0.9)
    hidden = hidden_goal(mdp, PolicyIteration(evaluation="exact").solve(mdp))
    assert hidden.cause == "costs" and hidden.suggested_gamma is None and hidden.count > 0
    assert "--gamma" not in hidden.summary()


def test_the_suggested_discount_is_above_the_current_one() -> None:
    """Issue 20: a -1000 bump in the only lane at gamma 0.95: circling costs about 20, the bump 1000; the
    goal is 4 moves away, whose horizon alone would say gamma 0.9, which hides it even more."""
    mdp = GridMDP(parse_text("S.b.G"), RewardPolicy(penalty={"speed_bump": -1000.0}), Dynamics.deterministic(), 0.95)
    hidden = hidden_goal(mdp, PolicyIteration(evaluation="exact").solve(mdp))
    assert hidden.count > 0 and hidden.reward_loop is None
    assert hidden.suggested_gamma is not None and hidden.suggested_gamma > 0.95
    assert f"--gamma {hidden.suggested_gamma:g}" in hidden.summary()


def test_a_reward_loop_is_named_as_the_cause_not_the_discount() -> None:
    """Entering oil pays 50: the policy goes back and forth across it at any discount."""
    mdp = GridMDP(parse_text("S.o......G"), RewardPolicy(penalty={"oil": 50.0}), Dynamics.deterministic(), 0.95)
    hidden = hidden_goal(mdp, PolicyIteration(evaluation="exact").solve(mdp))
    assert hidden.count > 0 and hidden.suggested_gamma is None
    assert hidden.reward_loop == "the moves (0, 1) -> (0, 2) -> (0, 1) earn 48 a round"  # 50 - 1, then -1
    assert "discounting" not in hidden.summary() and "--gamma" not in hidden.summary()
    assert hidden.cause == "reward" and hidden.reward_loop in hidden.summary()
