"""Walled-off pockets (states that reach no terminal state) are settled apart: their values in closed form, the
rest as if the pocket were walled in, and the sweep counts those of the reachable part (issue 19, item 1)."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from mazeplan import (
    Dynamics,
    GridMDP,
    ModifiedPolicyIteration,
    PolicyIteration,
    RewardPolicy,
    ValueIteration,
    parse_text,
)

#: A 2 x 2 pocket in the top right corner, shut off by walls.
POCKET = "S...o#..\n.o...#..\n...oG###"
WALLED = "S...o###\n.o...###\n...oG###"
CELLS = [(0, 6), (0, 7), (1, 6), (1, 7)]
REWARDS = RewardPolicy(step=-1.0, goal=50.0, wall_bump=-3.0, penalty={"oil": -4.0})

SOLVERS = [PolicyIteration(theta=1e-10), ValueIteration(theta=1e-10, order="index"),
           ModifiedPolicyIteration(theta=1e-10, order="index"), PolicyIteration(theta=1e-10, order="goal"),
           ValueIteration(theta=1e-10), ModifiedPolicyIteration(theta=1e-10), PolicyIteration.fast(theta=1e-10)]


def _mdp(text: str, gamma: float, slip: float) -> GridMDP:
    return GridMDP(parse_text(text), REWARDS, Dynamics(slip={"oil": slip}), gamma)


def _spsolve_values(mdp: GridMDP, policy: np.ndarray) -> np.ndarray:
    """(I - gamma P_pi) v = r_pi on the non-terminal states, by SciPy's sparse direct solver."""
    tab = mdp.to_tabular()
    p_mats, r, gamma = tab.to_arrays(sparse=True)
    live = np.flatnonzero(~mdp.compact().terminal)
    rows = sp.vstack([p_mats[int(policy[s])].getrow(int(s)) for s in live]).tocsc()[:, live]
    system = sp.identity(live.size, format="csc") - gamma * rows
    out = np.zeros(mdp.n_states)
    out[live] = spla.spsolve(system, r[live, policy[live]])
    return out


@pytest.mark.parametrize("solver", SOLVERS, ids=lambda s: s.name)
@pytest.mark.parametrize("slip", [0.0, 0.3])
def test_pocket_values_match_closed_form_and_spsolve(solver, slip):
    gamma = 0.999
    mdp = _mdp(POCKET, gamma, slip)
    sol = solver.solve(mdp)
    assert sol.converged
    pocket = [mdp.state_of(c) for c in CELLS]
    # moving between pocket cells (-1) beats bumping (-3): the pocket earns -1 per step forever
    np.testing.assert_allclose(sol.values[pocket], -1.0 / (1.0 - gamma), rtol=1e-12)
    np.testing.assert_allclose(sol.values, _spsolve_values(mdp, sol.policy), atol=1e-6)
    walled = _mdp(WALLED, gamma, slip)
    rest = [mdp.state_of(walled.cell_of(s)) for s in range(walled.n_states)]
    np.testing.assert_allclose(sol.values[rest], solver.solve(walled).values, atol=1e-7)


@pytest.mark.parametrize("solver", SOLVERS[:3], ids=lambda s: s.name)
def test_pocket_adds_no_sweeps(solver):
    """Before, the pocket settled only at rate gamma: the paper's PI took thousands of sweeps at gamma 0.999."""
    with_pocket = solver.solve(_mdp(POCKET, 0.999, 0.3))
    walled_in = solver.solve(_mdp(WALLED, 0.999, 0.3))
    assert with_pocket.sweeps <= walled_in.sweeps
    assert with_pocket.iterations <= walled_in.iterations + 1
