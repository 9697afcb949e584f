# ruff: noqa: N803, N806  (P and R are the names pymdptoolbox uses)
"""TabularMDP.from_pymdptoolbox / to_arrays against the real pymdptoolbox and mdptoolbox-hiive solvers,
on the toolboxes' own example problems."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import scipy.sparse as sp

from mazeplan import (
    Dynamics,
    GridMDP,
    MazeplanError,
    ModifiedPolicyIteration,
    PolicyIteration,
    RewardPolicy,
    TabularMDP,
    ValueIteration,
    parse_text,
)

pymdp = pytest.importorskip("mdptoolbox.mdp")
pyexample = pytest.importorskip("mdptoolbox.example")
hiive_mdp = pytest.importorskip("hiive.mdptoolbox.mdp")
hiive_example = pytest.importorskip("hiive.mdptoolbox.example")


def _problems(example):  # type: ignore[no-untyped-def]
    np.random.seed(7)  # the toolboxes' example generators use numpy's global state; only the inputs depend on it
    yield "forest", *example.forest()
    yield "forest-S10-r4", *example.forest(S=10, r1=4, r2=2, p=0.2)
    yield "rand-dense", *example.rand(12, 3)
    yield "rand-sparse", *example.rand(15, 4, is_sparse=True)
    yield "rand-mask", *example.rand(8, 2, mask=np.ones((2, 8, 8)))


PROBLEMS = [("pymdptoolbox", *p) for p in _problems(pyexample)] + [("hiive", *p) for p in _problems(hiive_example)]
IDS = [f"{lib}-{name}" for lib, name, *_ in PROBLEMS]


def _reference_values(lib: str, P, R, gamma: float) -> tuple[np.ndarray, np.ndarray]:  # type: ignore[no-untyped-def]
    module = pymdp if lib == "pymdptoolbox" else hiive_mdp
    with warnings.catch_warnings():  # the toolboxes' own input checks trip scipy's efficiency warnings
        warnings.simplefilter("ignore", sp.SparseEfficiencyWarning)
        solver = module.PolicyIteration(P, R, gamma, eval_type=0)  # eval_type 0: exact linear solve
        solver.run()
    return np.asarray(solver.V, dtype=float), np.asarray(solver.policy)


@pytest.mark.parametrize(("lib", "name", "P", "R"), PROBLEMS, ids=IDS)
@pytest.mark.parametrize("gamma", [0.5, 0.9, 0.96])
def test_values_agree_with_the_toolboxes(lib: str, name: str, P, R, gamma: float) -> None:  # type: ignore[no-untyped-def]
    ref_values, ref_policy = _reference_values(lib, P, R, gamma)
    mdp = TabularMDP.from_pymdptoolbox(P, R, gamma)
    scale = max(1.0, float(np.abs(ref_values).max()))
    for solver in (PolicyIteration(evaluation="exact"), PolicyIteration(theta=1e-10),
                   ValueIteration(theta=1e-12), ModifiedPolicyIteration(theta=1e-12)):
        sol = solver.solve(mdp)
        assert sol.converged
        np.testing.assert_allclose(sol.values, ref_values, rtol=0, atol=1e-6 * scale, err_msg=repr(solver))
    # The policies agree wherever the toolbox's choice is strictly better than the runner-up.
    sol = PolicyIteration(evaluation="exact").solve(mdp)
    q = _q_values(mdp, sol.values)
    top2 = np.sort(q, axis=1)[:, -2:] if q.shape[1] > 1 else np.c_[q, q - 1]
    clear = (top2[:, 1] - top2[:, 0]) > 1e-6 * scale
    np.testing.assert_array_equal(sol.policy[clear], ref_policy[clear])


def _q_values(mdp: TabularMDP, values: np.ndarray) -> np.ndarray:
    P, R, gamma = mdp.to_arrays()
    return R + gamma * np.einsum("ast,t->sa", P, values)


@pytest.mark.parametrize(("lib", "name", "P", "R"), PROBLEMS, ids=IDS)
def test_round_trip_through_arrays(lib: str, name: str, P, R) -> None:  # type: ignore[no-untyped-def]
    mdp = TabularMDP.from_pymdptoolbox(P, R, 0.9)
    P2, R2, gamma = mdp.to_arrays()
    assert gamma == 0.9 and P2.shape == (mdp.n_actions, mdp.n_states, mdp.n_states)
    again = TabularMDP.from_pymdptoolbox(P2, R2, gamma)
    np.testing.assert_allclose(PolicyIteration(evaluation="exact").solve(again).values,
                               PolicyIteration(evaluation="exact").solve(mdp).values, atol=1e-9)
    Ps, Rs, _ = mdp.to_arrays(sparse=True)
    assert all(sp.issparse(m) for m in Ps)
    np.testing.assert_allclose(np.stack([m.toarray() for m in Ps]), P2)
    np.testing.assert_array_equal(Rs, R2)


def test_a_grid_mdp_solved_by_pymdptoolbox_matches_mazeplan() -> None:
    maze = parse_text("S.o.#\n.#b..\n.o..G\n")
    grid = GridMDP(maze, RewardPolicy.high_penalty(), Dynamics(slip={"free": 0.1, "oil": 0.3}), gamma=0.9)
    P, R, gamma = grid.to_tabular().to_arrays()
    ref = pymdp.PolicyIteration(P, R, gamma, eval_type=0)
    ref.run()
    ours = PolicyIteration(evaluation="exact").solve(grid)
    np.testing.assert_allclose(ours.values, np.asarray(ref.V), atol=1e-8)
    live = ours.policy >= 0
    np.testing.assert_array_equal(ours.policy[live], np.asarray(ref.policy)[live])


def test_terminal_states_become_absorbing_with_zero_reward() -> None:
    P = np.array([[[0.0, 1.0], [0.0, 1.0]]])
    mdp = TabularMDP(P, np.array([[-1.0], [5.0]]), 0.9, terminal=np.array([False, True]))
    P2, R2, _ = mdp.to_arrays()
    assert P2[0, 1].tolist() == [0.0, 1.0] and R2[1, 0] == 0.0
    ref = pymdp.PolicyIteration(P2, R2, 0.9, eval_type=0)
    ref.run()
    np.testing.assert_allclose(ref.V, PolicyIteration().solve(mdp).values, atol=1e-6)


@pytest.mark.parametrize(("P", "R", "message"), [
    (np.ones((2, 3)), np.zeros((3, 2)), r"shape \[A, S, S\]"),
    ([np.ones((1, 3))], np.zeros((3, 2)), "S x S"),
    ([np.eye(2), "xy"], np.zeros((2, 2)), "numbers"),
    (np.full((1, 2, 2), 0.5), "ab", "rewards"),
    ("not arrays", np.zeros((3, 2)), "P must be"),
    (np.full((1, 2, 2), 0.5), np.zeros((3, 1)), "rewards must have shape"),
    (np.full((1, 2, 2), 0.7), np.zeros((2, 1)), "sums to"),
    (np.full((1, 2, 2), 0.5), np.array([[np.nan], [0.0]]), "finite"),
])
def test_bad_arrays_get_a_clear_error(P, R, message: str) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(MazeplanError, match=message):
        TabularMDP.from_pymdptoolbox(P, R, 0.9)


@pytest.mark.parametrize("gamma", [0.0, -0.5, 1.5, float("nan"), float("inf")])
def test_discount_outside_the_unit_interval_is_refused(gamma: float) -> None:
    P, R = pyexample.forest()
    with pytest.raises(MazeplanError, match=r"gamma must be in \(0, 1\]"):
        TabularMDP.from_pymdptoolbox(P, R, gamma)
