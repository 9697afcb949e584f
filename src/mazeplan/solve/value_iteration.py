"""Value iteration and modified policy iteration."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mazeplan.errors import MazeplanError
from mazeplan.solve._engine import columns as cl
from mazeplan.solve._engine import structured
from mazeplan.solve._engine.prepare import Prepared, warn_not_converged
from mazeplan.solve.protocol import DynamicProgramming
from mazeplan.solve.solution import Solution


@dataclass(frozen=True, kw_only=True)
class ValueIteration(DynamicProgramming):
    """Gauss-Seidel value iteration, sweeps alternating forward and backward.

    Stops when the largest change of a sweep is below ``theta``; for gamma < 1 the values are
    then within ``theta * gamma / (1 - gamma)`` of optimal. The policy is greedy with respect
    to the final values (same tie rule as :class:`~mazeplan.solve.policy_iteration.PolicyIteration`,
    starting from ``initial_policy`` when given). In ``order="goal"`` (the default) each
    strongly connected block is swept to ``theta`` downstream first, nearest the goal first, with
    self-loops solved exactly; ``order="index"`` sweeps the states in index order. In both, states that
    reach no terminal state (gamma < 1, walled-off pockets) are solved apart by exact policy iteration.

    Example:
        >>> from mazeplan import GridMDP, parse_text
        >>> ValueIteration().solve(GridMDP(parse_text("S..G"), gamma=1.0)).values.round(6).tolist()
        [197.0, 198.0, 199.0, 0.0]
    """

    theta: float = 1e-8
    max_iter: int = 1_000_000

    @property
    def name(self) -> str:
        """Short label for tables."""
        return "vi" + ("-index" if self.order == "index" else "")

    def run(self, prep: Prepared, cols: cl.Columns, t0: float, seed_values: bool = True) -> list[Solution]:
        """Solve the prepared columns (``seed_values``: start from the start policy's values in ``"goal"`` order)."""
        cl.solve_closed(prep, cols, self.tie_tol, 10_000)
        live = np.ones(cols.k, dtype=bool)
        if prep.goal_order and not prep.deterministic:
            return self._policy_ordered(prep, cols, t0, seed_values)
        spent = cl.seed_values(prep, cols, self.theta, self.max_iter) if seed_values and prep.goal_order else 0
        ok, history, backups, sweeps = cl.sweep(prep, cols, True, self.theta, self.max_iter, live)
        backups += spent
        cl.improve(prep, cols, prep.active, self.tie_tol, live)
        backups += prep.active.size
        residuals = [history[:sweeps[k], k].tolist() for k in range(cols.k)]
        if not ok.all():
            warn_not_converged("value iteration", int(self.max_iter), float(history[-1].max()))
        return cl.solutions(prep, cols, sweeps, backups, residuals, ok, t0, self.name)

    def _policy_ordered(self, prep: Prepared, cols: cl.Columns, t0: float, seed_values: bool) -> list[Solution]:
        """Stochastic dynamics in ``"goal"`` order: passes over the blocks of the current greedy
        policy's graph in topological order, each block swept to ``theta`` (greedy backups, self-loops
        solved), then the greedy policy of the new values; until a pass whose first sweep of every
        block changes no value by ``theta``. From the start policy's exact values (a lower bound that
        backups only raise), on expected-cost mazes the blocks are small and a pass carries the values
        from the goal to the far end. Where the policy graph has a block of more than
        :data:`~mazeplan.solve._engine.structured.DENSE_MAX` states (cells that loiter), its order brings
        nothing and every pass would sweep that block to ``theta`` again: the rest is plain value
        iteration over the MDP's blocks. ``iterations`` counts passes and plain sweeps,
        ``residuals`` their first sweeps."""
        m = prep.mdp
        inside = np.zeros(m.n_states, dtype=bool)
        inside[prep.active] = True
        passes = np.zeros(cols.k, dtype=np.int64)
        backups = np.zeros(cols.k, dtype=np.int64)
        ok = np.zeros(cols.k, dtype=bool)
        residuals: list[list[float]] = [[] for _ in range(cols.k)]
        for k in range(cols.k):
            only = np.zeros(cols.k, dtype=bool)
            only[k] = True
            if seed_values:
                cl.evaluate_exact(prep, cols, prep.active, only)
            for _ in range(int(self.max_iter)):
                order, block_ptr = structured.policy_blocks(m.indptr, m.succ, cols.policy, k, inside, prep.active,
                                                            m.n_actions)
                # a large, nearly closed block (loitering): sweep the MDP's blocks to tol instead
                large = np.diff(block_ptr).max(initial=0) > structured.DENSE_MAX
                blocks = None if large else (order, block_ptr)
                met, history, done, sweeps = cl.sweep(prep, cols, True, self.theta, self.max_iter, only, blocks)
                cl.improve(prep, cols, prep.active, self.tie_tol, only)
                passes[k] += 1 if blocks is not None else sweeps[k]
                backups[k] += done[k] + prep.active.size
                residuals[k].extend(history[:1 if blocks is not None else sweeps[k], k].tolist())
                if met[k] and (blocks is None or history[0, k] < self.theta):
                    ok[k] = True
                    break
        if not ok.all():
            warn_not_converged("value iteration", int(self.max_iter), residuals[int(np.argmin(ok))][-1])
        return cl.solutions(prep, cols, passes, backups, residuals, ok, t0, self.name)


@dataclass(frozen=True, kw_only=True)
class ModifiedPolicyIteration(DynamicProgramming):
    """Modified policy iteration: greedy improvement, then ``sweeps_per_eval`` evaluation sweeps.

    Stops when the Bellman residual ``max_s |max_a Q(s, a) - V(s)|`` falls below ``theta`` (so the tie
    margin of the improvement is capped at ``theta / 2``: a kept, nearly tied action would hold the
    residual above ``theta``). ``order`` as for :class:`ValueIteration`.

    Example:
        >>> from mazeplan import GridMDP, parse_text
        >>> ModifiedPolicyIteration().solve(GridMDP(parse_text("S..G"), gamma=1.0)).values.round(6).tolist()
        [197.0, 198.0, 199.0, 0.0]
    """

    theta: float = 1e-8
    sweeps_per_eval: int = 20
    max_iter: int = 100_000

    def __post_init__(self) -> None:
        super().__post_init__()
        if not (isinstance(self.sweeps_per_eval, int) and self.sweeps_per_eval >= 1):
            raise MazeplanError(f"sweeps_per_eval must be a positive integer, got {self.sweeps_per_eval!r}")

    @property
    def name(self) -> str:
        """Short label for tables."""
        return "mpi" + ("-index" if self.order == "index" else "")

    def run(self, prep: Prepared, cols: cl.Columns, t0: float, seed_values: bool = True) -> list[Solution]:
        """Solve the prepared columns (``seed_values``: start from the start policy's values in ``"goal"`` order)."""
        k = cols.k
        cl.solve_closed(prep, cols, self.tie_tol, 10_000)
        live = np.ones(k, dtype=bool)
        spent = cl.seed_values(prep, cols, self.theta, self.max_iter) if seed_values and prep.goal_order else 0
        converged = np.zeros(k, dtype=bool)
        iterations = np.zeros(k, dtype=np.int64)
        backups = np.zeros(k, dtype=np.int64)
        residuals: list[list[float]] = [[] for _ in range(k)]
        backups += spent
        for _ in range(int(self.max_iter)):
            _, residual = cl.improve(prep, cols, prep.active, self.tie_tol, live, tie_cap=0.5 * self.theta)
            for j in np.flatnonzero(live):
                residuals[j].append(float(residual[j]))
            iterations[live] += 1
            backups[live] += prep.active.size
            done = live & (residual < self.theta)
            converged |= done
            live &= ~done
            if not live.any():
                break
            _, _, swept, _ = cl.sweep(prep, cols, False, 0.0, self.sweeps_per_eval, live)
            backups += swept
        if not converged.all():
            warn_not_converged("modified policy iteration", int(self.max_iter),
                               residuals[int(np.argmin(converged))][-1])
        return cl.solutions(prep, cols, iterations, backups, residuals, converged, t0, self.name)
