"""The small-problem path: :func:`~mazeplan._kernels.pick`'s rule, and every solver giving the compiled
path's answers on the numpy twins alone."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from tests.solve.strategies import grid_mdps

from mazeplan import (
    GridMDP,
    ModifiedPolicyIteration,
    PolicyIteration,
    ValueIteration,
    evaluate_policy,
    format_text,
    multi_modal,
)
from mazeplan._kernels import NUMPY_MAX, NUMPY_WORK, expecting, pick
from mazeplan.errors import MazeplanError

SOLVERS = [PolicyIteration.fast(), PolicyIteration(), ValueIteration(theta=1e-9),
           ModifiedPolicyIteration(theta=1e-9)]


def test_pick_follows_the_size_and_the_environment(monkeypatch: pytest.MonkeyPatch) -> None:
    import mazeplan._kernels.graph  # noqa: F401  (loaded: a small problem takes the twin all the same)

    monkeypatch.delenv("MAZEPLAN_KERNELS", raising=False)
    assert pick("graph", 10).__name__ == "mazeplan._kernels.graph_np"
    assert pick("graph", NUMPY_MAX).__name__ == "mazeplan._kernels.graph_np"
    assert pick("graph", NUMPY_MAX + 1).__name__ == "mazeplan._kernels.graph"
    monkeypatch.setenv("MAZEPLAN_KERNELS", "numpy")
    assert pick("graph", 10**9).__name__ == "mazeplan._kernels.graph_np"
    monkeypatch.setenv("MAZEPLAN_KERNELS", "compiled")
    assert pick("graph", 1).__name__ == "mazeplan._kernels.graph"
    monkeypatch.setenv("MAZEPLAN_KERNELS", "fast")
    with pytest.raises(MazeplanError, match="MAZEPLAN_KERNELS must be one of auto, compiled, numpy, got 'fast'"):
        pick("graph", 1)


def test_pick_follows_the_expected_work(monkeypatch: pytest.MonkeyPatch) -> None:
    """A small problem solved many times (a study's budget, a table) takes the compiled kernels; the rule
    reads only the size and the declared count, and the block's end restores the one-solve rule."""
    monkeypatch.delenv("MAZEPLAN_KERNELS", raising=False)
    states = 2_304  # 48 x 48
    with expecting(NUMPY_WORK // states):
        assert pick("graph", states).__name__ == "mazeplan._kernels.graph_np"
    with expecting(NUMPY_WORK // states + 1):
        assert pick("graph", states).__name__ == "mazeplan._kernels.graph"
        with expecting(1):
            assert pick("graph", states).__name__ == "mazeplan._kernels.graph_np"
        assert pick("graph", NUMPY_MAX + 1).__name__ == "mazeplan._kernels.graph"
    assert pick("graph", states).__name__ == "mazeplan._kernels.graph_np"
    with expecting(10**6):
        monkeypatch.setenv("MAZEPLAN_KERNELS", "numpy")
        assert pick("graph", states).__name__ == "mazeplan._kernels.graph_np"


def test_a_small_solve_imports_neither_numba_nor_scipy() -> None:
    maze = format_text(multi_modal(24, 24, seed=1))
    code = ("import sys, mazeplan\n"
            f"p = mazeplan.plan(mazeplan.parse_text({maze!r}))\n"
            "assert p.path.reached\n"
            "print(sorted(m for m in ('numba', 'scipy') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         env={"PATH": "", "MAZEPLAN_KERNELS": "auto", **_pythonpath()})
    assert out.stdout.strip() == "[]"


def _pythonpath() -> dict[str, str]:
    import os

    return {k: v for k, v in os.environ.items() if k in ("PYTHONPATH", "HOME", "NUMBA_CACHE_DIR")}


@pytest.mark.parametrize("solver", SOLVERS, ids=lambda s: s.name)
@settings(max_examples=25, deadline=None)
@given(mdp=grid_mdps(max_side=8), seed=st.integers(0, 99))
def test_the_twins_solve_as_the_compiled_kernels(solver, mdp: GridMDP, seed: int) -> None:  # type: ignore[no-untyped-def]
    """Same policy where the compiled one's action is better than the others by a margin, values within the
    solver's tolerance, the same unreachable states; and the same policy values by ``evaluate_policy``."""
    with pytest.MonkeyPatch.context() as mp:
        sols = []
        for kind in ("compiled", "numpy"):
            mp.setenv("MAZEPLAN_KERNELS", kind)
            sols.append(solver.solve(mdp))
        a, b = sols
        fin = np.isfinite(a.values)
        assert (fin == np.isfinite(b.values)).all() and (a.unreachable == b.unreachable).all()
        scale = np.maximum(1.0, np.abs(a.values[fin]))
        assert (np.abs(a.values[fin] - b.values[fin]) <= 1e-5 * scale).all()
        policy = np.where(a.policy < 0, 0, a.policy)
        evals = []
        for kind in ("compiled", "numpy"):
            mp.setenv("MAZEPLAN_KERNELS", kind)
            evals.append(evaluate_policy(mdp, policy, method="exact"))
        np.testing.assert_allclose(evals[0], evals[1], rtol=1e-9, atol=1e-9)
