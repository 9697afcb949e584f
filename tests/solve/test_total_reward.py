"""The total-reward criterion at gamma = 1 (Puterman ch. 7; Bertsekas' stochastic shortest paths).

Positive models (the gambler's problem, FrozenLake) and negative ones are solved to the textbook values,
with or without their terminal states marked; only a cycle that gains, or one whose total has no limit,
is refused, named in the MDP's own terms. The references are computed here, apart from mazeplan: the
book's numbers, gymnasium's FrozenLake transition table and a plain numpy value iteration.
"""

from __future__ import annotations

import numpy as np
import pytest

from mazeplan import (
    Dynamics,
    GridMDP,
    ModifiedPolicyIteration,
    PolicyIteration,
    RewardPolicy,
    TabularMDP,
    ValueIteration,
    parse_text,
)
from mazeplan.errors import IllPosedError

SOLVERS = [ValueIteration(theta=1e-12), ValueIteration(theta=1e-12, order="index"), PolicyIteration(evaluation="exact"),
           PolicyIteration.fast(), PolicyIteration(theta=1e-12), ModifiedPolicyIteration(theta=1e-12)]
IDS = [s.name for s in SOLVERS]


def gambler_arrays(ph: float = 0.4) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Sutton & Barto Example 4.3 as (P [A, S, S], R [A, S, S], terminal [S]): capital 0..100, stakes
    0..min(s, 100 - s) (a larger stake stays put, as a stake of 0 does), +1 on reaching 100."""
    n, stakes = 101, 51
    P, R = np.zeros((stakes, n, n)), np.zeros((stakes, n, n))
    for s in range(n):
        for a in range(stakes):
            if s in (0, 100) or a > min(s, 100 - s):
                P[a, s, s] = 1.0
                continue
            P[a, s, s + a] += ph
            P[a, s, s - a] += 1 - ph
            R[a, s, 100] = 1.0 if s + a == 100 else 0.0
    terminal = np.zeros(n, dtype=bool)
    terminal[[0, 100]] = True
    return P, R, terminal


def frozen_lake_arrays(map_name: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """gymnasium's slippery FrozenLake as (P, R, terminal), from the environment's own table ``env.P``."""
    gym = pytest.importorskip("gymnasium")
    env = gym.make("FrozenLake-v1", map_name=map_name, is_slippery=True).unwrapped
    n_states, n_actions = env.observation_space.n, env.action_space.n
    P, R = np.zeros((n_actions, n_states, n_states)), np.zeros((n_actions, n_states, n_states))
    terminal = np.zeros(n_states, dtype=bool)
    for s in range(n_states):
        for a in range(n_actions):
            for p, t, r, done in env.P[s][a]:
                P[a, s, t] += p
                R[a, s, t] = r
                terminal[t] |= done
    return P, R, terminal


def plain_value_iteration(P: np.ndarray, R: np.ndarray, sweeps: int = 100_000) -> np.ndarray:
    """Optimal total reward from 0 up (the least fixed point, the optimal value of a positive model)."""
    expected = np.einsum("ast,ast->sa", P, R)
    v = np.zeros(P.shape[1])
    for _ in range(sweeps):
        w = (expected + np.einsum("ast,t->sa", P, v)).max(axis=1)
        if np.abs(w - v).max() < 1e-14:
            return w
        v = w
    raise AssertionError("the reference did not converge")


def policy_total(P: np.ndarray, R: np.ndarray, policy: np.ndarray, sweeps: int = 100_000) -> np.ndarray:
    """What following ``policy`` earns, by iterating its equation from 0 (staying forever earns 0)."""
    states = np.arange(P.shape[1])
    act = np.maximum(policy, 0)
    p = P[act, states]
    r = np.einsum("st,st->s", p, R[act, states])
    v = np.zeros(P.shape[1])
    for _ in range(sweeps):
        w = r + p @ v
        if np.abs(w - v).max() < 1e-14:
            return w
        v = w
    raise AssertionError("the policy's total did not converge")


@pytest.mark.parametrize("marked", [True, False], ids=["terminals-marked", "terminals-unmarked"])
@pytest.mark.parametrize("solver", SOLVERS, ids=IDS)
def test_gamblers_problem_matches_the_book(solver, marked):
    P, R, terminal = gambler_arrays()
    mdp = TabularMDP(P, R, 1.0, terminal=terminal if marked else None)
    sol = solver.solve(mdp)
    assert sol.converged
    np.testing.assert_allclose(sol.values[[25, 50, 75]], [0.16, 0.4, 0.64], atol=1e-9)  # Figure 4.3
    np.testing.assert_allclose(sol.values, plain_value_iteration(P, R), atol=1e-9)
    np.testing.assert_allclose(policy_total(P, R, sol.policy), sol.values, atol=1e-9)  # the policy earns them
    assert not sol.unreachable.any()


@pytest.mark.parametrize("marked", [True, False], ids=["terminals-marked", "terminals-unmarked"])
@pytest.mark.parametrize("map_name", ["4x4", "8x8"])
@pytest.mark.parametrize("solver", SOLVERS, ids=IDS)
def test_frozen_lake_matches_gymnasiums_table(solver, map_name, marked):
    P, R, terminal = frozen_lake_arrays(map_name)
    sol = solver.solve(TabularMDP(P, R, 1.0, terminal=terminal if marked else None))
    reference = plain_value_iteration(P, R)
    tol = 1e-8
    np.testing.assert_allclose(sol.values, reference, atol=tol)
    np.testing.assert_allclose(policy_total(P, R, sol.policy), reference, atol=tol)
    if map_name == "4x4":
        assert sol.values[0] == pytest.approx(14 / 17, abs=tol)


def test_from_pymdptoolbox_takes_terminal_states():
    P, R, terminal = gambler_arrays()
    mdp = TabularMDP.from_pymdptoolbox(list(P), list(R), 1.0, terminal=terminal)
    assert mdp.compact().terminal.tolist() == terminal.tolist()
    assert PolicyIteration(evaluation="exact").solve(mdp).values[50] == pytest.approx(0.4, abs=1e-12)


@pytest.mark.parametrize("text", ["S.o.\n.#.G", "S..\n.o.\n..G"])
@pytest.mark.parametrize("slip", [0.0, 0.3])
def test_grid_to_tabular_round_trips_at_gamma_1(text, slip):
    grid = GridMDP(parse_text(text), RewardPolicy(), Dynamics(slip={"free": slip, "oil": slip}), gamma=1.0)
    direct = PolicyIteration(evaluation="exact").solve(grid)
    tabular = PolicyIteration(evaluation="exact").solve(grid.to_tabular())
    np.testing.assert_allclose(tabular.values, direct.values, atol=1e-9)
    assert tabular.policy.tolist() == direct.policy.tolist()


def two_state(stay: float, there: float, back: float) -> TabularMDP:
    """States 0 and 1, terminal 2: action 0 at state 0 stays (``stay``); action 1 goes 0 -> 1 (``there``)
    and 1 -> 0 (``back``); action 2 ends at 2 with -1."""
    P = np.zeros((3, 3, 3))
    P[0, 0, 0] = P[0, 1, 1] = P[1, 0, 1] = P[1, 1, 0] = 1.0
    P[2, :2, 2] = 1.0
    P[:, 2, 2] = 1.0
    R = np.array([[stay, there, -1.0], [-5.0, back, -1.0], [0.0, 0.0, 0.0]])
    return TabularMDP(P, R, 1.0, terminal=np.array([False, False, True]))


def test_a_zero_reward_stay_is_a_place_to_rest():
    sol = PolicyIteration(evaluation="exact").solve(two_state(0.0, -1.0, -1.0))
    assert sol.values[:2].tolist() == [0.0, -1.0] and sol.policy[0] == 0  # staying forever earns 0


@pytest.mark.parametrize(("rewards", "message"), [
    ((1.0, -1.0, -1.0), r"action 0 at state 0, which stays there, earns 1 and can repeat forever"),
    ((0.0, 2.0, -1.0), r"state 0 \(action 1\) -> state 1 \(action 1\) -> state 0 earn 1 a round"),
    ((0.0, 1.0, -1.0), r"earn 0 a round with rewards of both signs and can repeat forever, so the total is undefined"),
])
def test_what_is_refused_is_named_by_states_and_actions(rewards, message):
    with pytest.raises(IllPosedError, match=message) as err:
        ValueIteration().solve(two_state(*rewards))
    assert "wall" not in str(err.value) and "\n" not in str(err.value)


def test_a_maze_cycle_is_named_by_cells():
    mdp = GridMDP(parse_text("S.o.\n...G"), RewardPolicy(step=-1.0, penalty={"oil": 2.5}), Dynamics.deterministic(),
                  gamma=1.0)
    with pytest.raises(IllPosedError, match=r"the moves \(0, 1\) -> \(0, 2\) -> \(0, 1\) earn 0.5 a round"):
        PolicyIteration().solve(mdp)


@pytest.mark.parametrize("method", ["exact", "iterative"])
def test_policy_evaluation_settles_a_zero_reward_closed_class(method):
    """States 0, 1, 2 wander among themselves for 0 (action 0) or end at 3 for +1 (action 1). A policy
    that wanders in a closed class earns 0 there (its linear system is singular); the rest is the
    transient system, solved here with scipy's dense solver."""
    from scipy.linalg import solve

    from mazeplan import evaluate_policy

    P = np.zeros((2, 4, 4))
    P[0, 0, [1, 2]] = P[0, 1, [0, 2]] = P[0, 2, [0, 1]] = 0.5
    P[1, :3, 3] = P[:, 3, 3] = 1.0
    R = np.zeros((4, 2))
    R[:3, 1] = 1.0
    mdp = TabularMDP(P, R, 1.0, terminal=np.array([False, False, False, True]))
    np.testing.assert_array_equal(evaluate_policy(mdp, np.zeros(4, dtype=int), method=method), 0.0)
    policy = np.array([0, 0, 1, 0])
    transient = P[policy, np.arange(4)][:3, :3]
    reference = solve(np.eye(3) - transient, R[np.arange(3), policy[:3]])
    np.testing.assert_allclose(evaluate_policy(mdp, policy, method=method)[:3], reference, atol=1e-6)
    sol = PolicyIteration(evaluation="exact").solve(mdp, initial_policy=np.zeros(4, dtype=int))
    np.testing.assert_allclose(sol.values, [1.0, 1.0, 1.0, 0.0], atol=1e-12)


@pytest.mark.parametrize("solver", SOLVERS, ids=IDS)
def test_the_start_value_guard_accepts_the_textbook_answers(solver):
    """The guard on start values, run on the textbook cases: their own answers are a valid warm start."""
    for P, R, _ in (gambler_arrays(), frozen_lake_arrays("4x4")):
        mdp = TabularMDP(P, R, 1.0)
        reference = plain_value_iteration(P, R)
        sol = solver.solve(mdp, initial_values=reference)
        np.testing.assert_allclose(sol.values, reference, atol=1e-9)
