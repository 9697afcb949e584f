"""Value iteration and modified policy iteration."""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from mazeplan.errors import MazeplanError
from mazeplan.solve import _kernels
from mazeplan.solve.problem import check_positive, prepare, warn_not_converged
from mazeplan.solve.solution import Solution


@dataclass(frozen=True)
class ValueIteration:
    """Gauss-Seidel value iteration, sweeps alternating forward and backward.

    Stops when the largest change of a sweep is below ``tol``; for gamma < 1 the values are
    then within ``tol * gamma / (1 - gamma)`` of optimal. The policy is greedy with respect
    to the final values (same tie rule as :class:`PolicyIteration`).

    Example:
        >>> from mazeplan import GridMDP, parse_text
        >>> ValueIteration().solve(GridMDP(parse_text("S..G"), gamma=1.0)).values.round(6).tolist()
        [197.0, 198.0, 199.0, 0.0]
    """

    tol: float = 1e-8
    max_iter: int = 1_000_000
    tie_tol: float = 1e-9

    def __post_init__(self) -> None:
        check_positive("tol", self.tol)
        check_positive("max_iter", self.max_iter)

    def solve(self, mdp: Any, initial_values: np.ndarray | None = None) -> Solution:
        """Solve ``mdp`` (GridMDP, TabularMDP or CompactMDP)."""
        t0 = time.perf_counter()
        prep = prepare(mdp)
        m = prep.mdp
        values = prep.initial_values()
        if initial_values is not None:
            values[prep.active] = np.asarray(initial_values, dtype=np.float64)[prep.active]
        residuals: list[float] = []
        converged = False
        for i in range(int(self.max_iter)):
            delta = _kernels.bellman_in_place(m.indptr, m.succ, m.prob, m.reward, m.discount, values, prep.active,
                                              i % 2 == 1)
            residuals.append(float(delta))
            if delta < self.tol:
                converged = True
                break
        if not converged:
            warn_not_converged("value iteration", int(self.max_iter), residuals[-1])
        policy = prep.reach.policy.copy()
        _kernels.improve(m.indptr, m.succ, m.prob, m.reward, m.discount, values, policy, prep.active, self.tie_tol)
        return Solution(values, prep.finish_policy(policy), len(residuals), len(residuals) + 1, np.array(residuals),
                        converged, time.perf_counter() - t0, prep.unreachable, "vi")


@dataclass(frozen=True)
class ModifiedPolicyIteration:
    """Modified policy iteration: greedy improvement, then ``sweeps_per_eval`` evaluation sweeps.

    Stops when the Bellman residual max_s |max_a Q(s, a) - V(s)| falls below ``tol``.

    Example:
        >>> from mazeplan import GridMDP, parse_text
        >>> ModifiedPolicyIteration().solve(GridMDP(parse_text("S..G"), gamma=1.0)).values.round(6).tolist()
        [197.0, 198.0, 199.0, 0.0]
    """

    tol: float = 1e-8
    sweeps_per_eval: int = 20
    max_iter: int = 100_000
    tie_tol: float = 1e-9

    def __post_init__(self) -> None:
        check_positive("tol", self.tol)
        check_positive("max_iter", self.max_iter)
        if not (isinstance(self.sweeps_per_eval, int) and self.sweeps_per_eval >= 1):
            raise MazeplanError(f"sweeps_per_eval must be a positive integer, got {self.sweeps_per_eval!r}")

    def solve(self, mdp: Any, initial_policy: np.ndarray | None = None,
              initial_values: np.ndarray | None = None) -> Solution:
        """Solve ``mdp`` (GridMDP, TabularMDP or CompactMDP)."""
        t0 = time.perf_counter()
        prep = prepare(mdp)
        m = prep.mdp
        policy = prep.reach.policy.copy() if initial_policy is None else np.asarray(initial_policy, np.int64).copy()
        values = prep.initial_values()
        if initial_values is not None:
            values[prep.active] = np.asarray(initial_values, dtype=np.float64)[prep.active]
        residuals: list[float] = []
        sweeps = 0
        converged = False
        for _ in range(int(self.max_iter)):
            _, residual = _kernels.improve(m.indptr, m.succ, m.prob, m.reward, m.discount, values, policy,
                                           prep.active, self.tie_tol)
            sweeps += 1
            residuals.append(float(residual))
            if residual < self.tol:
                converged = True
                break
            done, _ = _kernels.evaluate_in_place(m.indptr, m.succ, m.prob, m.reward, m.discount, policy, values,
                                                 prep.active, 0.0, self.sweeps_per_eval, True)
            sweeps += int(done)
        if not converged:
            warn_not_converged("modified policy iteration", int(self.max_iter), residuals[-1])
        return Solution(values, prep.finish_policy(policy), len(residuals), sweeps, np.array(residuals), converged,
                        time.perf_counter() - t0, prep.unreachable, "mpi")
