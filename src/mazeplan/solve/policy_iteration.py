"""Policy iteration: the paper's Algorithms 1-3."""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from mazeplan.errors import MazeplanError
from mazeplan.solve import _kernels
from mazeplan.solve.evaluation import solve_linear
from mazeplan.solve.problem import Prepared, check_positive, prepare, warn_not_converged
from mazeplan.solve.solution import Solution
from mazeplan.mdp.compact import CompactMDP


def evaluate_deterministic(prep: Prepared, policy: np.ndarray, values: np.ndarray, evaluation: str,
                           theta: float, max_sweeps: int) -> int:
    """Evaluate ``policy`` into ``values`` in place; returns the sweeps spent."""
    mdp = prep.mdp
    if evaluation == "exact":
        chain = CompactMDP(*_policy_rows(mdp, policy), mdp.terminal, mdp.discount)
        values[prep.active] = solve_linear(chain, prep.active)[prep.active]
        return 0
    sweeps, _ = _kernels.evaluate_in_place(mdp.indptr, mdp.succ, mdp.prob, mdp.reward, mdp.discount, policy,
                                           values, prep.active, theta, max_sweeps, True)
    return int(sweeps)


def _policy_rows(mdp: CompactMDP, policy: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    p = mdp.policy_matrix(policy)
    reward = np.where(policy >= 0, mdp.reward[np.arange(mdp.n_states), np.maximum(policy, 0)], 0.0)
    return p.indptr.astype(np.int64), p.indices.astype(np.int64), p.data, reward[:, None]


@dataclass(frozen=True)
class PolicyIteration:
    """Policy iteration: evaluate the policy, improve it greedily, stop when it is stable.

    Starts from a goal-directed policy (see :mod:`mazeplan.solve.reachability`) unless
    ``initial_policy`` is given to ``solve``. Improvement keeps the current action unless
    another is better by more than ``tie_tol`` (relative to max(1, |Q|)); a replaced action
    becomes the lowest-index action within that tolerance of the best.

    Attributes:
        evaluation: ``"iterative"`` (the paper's Gauss-Seidel sweeps to ``theta``, alternating
            forward and backward) or ``"exact"`` (a sparse linear solve).
        theta: Evaluation threshold on the largest change in a sweep.
        max_iter: Limit on improvement steps; hitting it warns and sets ``converged=False``.
        max_sweeps: Limit on sweeps of one evaluation.
        tie_tol: Improvement tolerance.

    Example:
        >>> from mazeplan import GridMDP, parse_text
        >>> sol = PolicyIteration().solve(GridMDP(parse_text("S..G"), gamma=1.0))
        >>> sol.values.round(6).tolist(), sol.converged
        ([197.0, 198.0, 199.0, 0.0], True)
    """

    evaluation: str = "iterative"
    theta: float = 1e-6
    max_iter: int = 10_000
    max_sweeps: int = 1_000_000
    tie_tol: float = 1e-9

    def __post_init__(self) -> None:
        if self.evaluation not in ("iterative", "exact"):
            raise MazeplanError(f"evaluation must be 'iterative' or 'exact', got {self.evaluation!r}")
        check_positive("theta", self.theta)
        check_positive("max_iter", self.max_iter)

    def solve(self, mdp: Any, initial_policy: np.ndarray | None = None,
              initial_values: np.ndarray | None = None) -> Solution:
        """Solve ``mdp`` (GridMDP, TabularMDP or CompactMDP)."""
        t0 = time.perf_counter()
        prep = prepare(mdp)
        m = prep.mdp
        policy = prep.reach.policy.copy() if initial_policy is None else np.asarray(initial_policy, np.int64).copy()
        if policy.shape != (m.n_states,):
            raise MazeplanError(f"initial policy must have shape [S] = ({m.n_states},), got {policy.shape}")
        if m.discount == 1.0 and initial_policy is not None:
            policy[prep.active] = np.where(policy[prep.active] < 0, prep.reach.policy[prep.active], policy[prep.active])
        values = prep.initial_values()
        if initial_values is not None:
            values[prep.active] = np.asarray(initial_values, dtype=np.float64)[prep.active]
        residuals: list[float] = []
        sweeps = 0
        converged = False
        for _ in range(int(self.max_iter)):
            sweeps += evaluate_deterministic(prep, policy, values, self.evaluation, self.theta, self.max_sweeps)
            changed, residual = _kernels.improve(m.indptr, m.succ, m.prob, m.reward, m.discount, values, policy,
                                                 prep.active, self.tie_tol)
            sweeps += 1
            residuals.append(float(residual))
            if changed == 0:
                converged = True
                break
        if not converged:
            warn_not_converged("policy iteration", int(self.max_iter), residuals[-1])
        return Solution(values, prep.finish_policy(policy), len(residuals), sweeps, np.array(residuals), converged,
                        time.perf_counter() - t0, prep.unreachable, f"pi-{self.evaluation}")
