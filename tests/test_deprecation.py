"""Renamed public names keep their old spellings for one release, each with a DeprecationWarning."""

from __future__ import annotations

import numpy as np
import pytest

from mazeplan import GridMDP, ModifiedPolicyIteration, TabularMDP, ValueIteration, parse_text

P = np.array([[[0.0, 1.0], [0.0, 1.0]]])
R = np.array([[-1.0], [0.0]])


def test_discount_is_gamma():
    with pytest.deprecated_call(match="'discount' is now 'gamma'"):
        mdp = TabularMDP(P, R, discount=0.9)
    assert mdp.gamma == 0.9
    with pytest.deprecated_call():
        assert mdp.discount == 0.9
    with pytest.deprecated_call():
        assert mdp.compact().discount == 0.9
    with pytest.deprecated_call():
        assert TabularMDP.from_pymdptoolbox(P, R[:, 0], discount=0.5).gamma == 0.5
    with pytest.raises(TypeError, match="give 'gamma' only"):
        TabularMDP(P, R, gamma=0.9, discount=0.9)


@pytest.mark.parametrize("solver", [ValueIteration, ModifiedPolicyIteration])
def test_tol_is_theta(solver):
    with pytest.deprecated_call(match="'tol' is now 'theta'"):
        s = solver(tol=1e-5)
    assert s.theta == 1e-5
    with pytest.deprecated_call():
        assert s.tol == 1e-5
    assert s.solve(GridMDP(parse_text("S.G"), gamma=0.9)).converged


def test_rollout_path_is_grid_path():
    import mazeplan.rollout as rollout

    with pytest.deprecated_call(match="GridPath"):
        assert rollout.Path is rollout.GridPath


def test_new_names_do_not_warn(recwarn):
    TabularMDP(P, R, 0.9).compact()
    ValueIteration(theta=1e-6)
    assert not [w for w in recwarn if issubclass(w.category, DeprecationWarning)]
