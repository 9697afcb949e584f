"""The solvers' loops (internal): what policy iteration, value iteration and modified policy iteration do on
the prepared columns of :mod:`~mazeplan.solve._engine.columns`.

A public solver (:mod:`mazeplan.solve.policy_iteration`, :mod:`mazeplan.solve.value_iteration`) is a frozen
config; its private ``_loop()`` hands the engine one of these records of its settings, and the engine runs it
(:func:`~mazeplan.solve._engine.columns.solve_one`, :func:`~mazeplan.solve.batch.solve_batch`) without calling
back into the public solver. Each ``run`` returns one :class:`~mazeplan.solve.solution.Solution` per column.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mazeplan._kernels import pick
from mazeplan.solve._engine import columns as cl
from mazeplan.solve._engine import resting, structured
from mazeplan.solve._engine.factored import FactoredPolicies
from mazeplan.solve._engine.prepare import Prepared, warn_not_converged
from mazeplan.solve.solution import Solution

#: Policy iteration re-evaluates only upstream of the changed actions when fewer than 1 / FEW of
#: the states changed (measured on 512 x 512 slippery mazes: upstream sets are 20-200 times the
#: changed sets, and finding them costs about as much per state as evaluating).
FEW = 256


@dataclass(frozen=True, kw_only=True)
class PolicyIterationLoop:
    """The settings of a :class:`~mazeplan.solve.PolicyIteration` (which documents them) and its loop."""

    name: str
    order: str
    evaluation: str
    theta: float
    max_iter: int
    max_sweeps: int
    tie_tol: float

    def run(self, prep: Prepared, cols: cl.Columns, t0: float, seed_values: bool = True) -> list[Solution]:
        """Solve the prepared columns (``seed_values`` is unused: policy iteration starts from its policy)."""
        k = cols.k
        cl.solve_closed(prep, cols, self.tie_tol, int(self.max_iter))
        converged = np.zeros(k, dtype=bool)
        iterations = np.zeros(k, dtype=np.int64)
        backups = np.zeros(k, dtype=np.int64)
        residuals: list[list[float]] = [[] for _ in range(k)]
        if self.evaluation == "exact":
            for col in range(k):
                iterations[col], backups[col], converged[col] = self._exact_column(prep, cols, col, residuals[col])
        else:
            self._iterative_columns(prep, cols, iterations, backups, residuals, converged)
        if not converged.all():
            warn_not_converged("policy iteration", int(self.max_iter), residuals[int(np.argmin(converged))][-1])
        return cl.solutions(prep, cols, iterations, backups, residuals, converged, t0, self.name)

    def _iterative_columns(self, prep: Prepared, cols: cl.Columns, iterations: np.ndarray, backups: np.ndarray,
                           residuals: list[list[float]], converged: np.ndarray) -> None:
        """The paper's loop on every column: Gauss-Seidel evaluation to theta, then improvement."""
        live = np.ones(cols.k, dtype=bool)
        for _ in range(int(self.max_iter)):
            _, _, done, _ = cl.sweep(prep, cols, False, self.theta, self.max_sweeps, live)
            backups += done
            changed, residual = cl.improve(prep, cols, prep.active, self.tie_tol, live)
            for j in np.flatnonzero(live):
                residuals[j].append(float(residual[j]))
            iterations[live] += 1
            backups[live] += prep.active.size
            stable = live & (changed == 0)
            converged |= stable
            live &= ~stable
            if not live.any():
                break

    def _exact_column(self, prep: Prepared, cols: cl.Columns, k: int, residuals: list[float]) -> tuple[int, int, bool]:
        """Exact PI on column ``k``. While many actions change (stochastic dynamics), each
        evaluation is followed by two greedy Gauss-Seidel sweeps in memory order, forward and
        backward, before the improvement: better values travel across the maze in one step
        instead of a few states per step (measured on 512 x 512: 29 improvements become 7 with slip
        on oil at gamma 1, 15 become 8 with slip everywhere, 19 become 12 where cells loiter, a
        sweep costing about half an improvement; sweeping in the policy graph's topological order
        instead saves fewer steps and costs 4 times as much, a cache miss per state); the next
        evaluation makes the values exact again. Once few actions change, and the states upstream
        of them are not most of the maze, greedy backups spread upstream from the changed states
        first (:func:`~mazeplan._kernels.upstream.propagate`: 4096 x 4096 with oil at gamma 0.99
        takes 5 improvements instead of 1,324), then only the states upstream of the changed actions
        are re-evaluated and only the states with an outcome among them re-improved (the others keep
        their values and Q-values). A large block
        of the policy graph (cells that loiter) is solved with a factorization kept across steps
        (:mod:`mazeplan.solve._engine.factored`). The tie margin is capped at ``theta / 2``, so a stable
        policy has a Bellman residual below ``theta``. Returns (iterations, backups, converged)."""
        m = prep.mdp
        inside = np.zeros(m.n_states, dtype=bool)
        inside[prep.active] = True
        mark = np.zeros(m.n_states, dtype=bool)
        queued = np.zeros(m.n_states, dtype=bool)
        tie_cap = 0.5 * self.theta
        only = np.zeros(cols.k, dtype=bool)
        only[k] = True
        dirty = recheck = everything = prep.active
        whole = (everything, np.array([0, everything.size], dtype=np.int64))
        factored = None if prep.deterministic else FactoredPolicies(m.indptr, m.succ, m.prob, everything,
                                                                    m.n_actions)
        backups = 0
        upstream = pick("upstream", m.n_states)
        # deterministic PI takes one or two improvements anyway; where a policy can rest at 0, a greedy policy of
        # swept (or propagated) values may tie on resting short of its values, so improve only from exact values
        greedy = not prep.deterministic and not resting.may_rest(m, cols.reward[:, :, k], float(cols.gamma[k]))
        sweeping = greedy
        try:
            for it in range(1, int(self.max_iter) + 1):
                cl.evaluate_exact(prep, cols, dirty, only, factored)
                recheck = everything if dirty is everything else upstream.touching(*prep.incoming, inside, dirty,
                                                                                   m.n_actions, mark)
                before = cols.policy[recheck, k].copy()
                _, residual = cl.improve(prep, cols, recheck, self.tie_tol, only, tie_cap=tie_cap)
                backups += recheck.size
                changed = recheck[cols.policy[recheck, k] != before]
                many = changed.size * FEW > everything.size
                if sweeping and many:  # sweep from the improved policy's start, then improve again
                    backups += int(cl.sweep(prep, cols, True, 0.0, 2, only, whole)[2][k])
                    cl.improve(prep, cols, everything, self.tie_tol, only, tie_cap=tie_cap)
                    backups += everything.size
                    residuals.append(float(residual[k]))
                    continue
                sweeping = False
                residuals.append(float(residual[k]))
                if changed.size == 0:
                    return it, backups, True
                if many:  # a search upstream costs about as much as evaluating everything
                    dirty = everything
                    continue
                if greedy:  # let the better routes cross the maze before evaluating
                    changed = upstream.propagate(m.indptr, m.succ, m.prob, cols.reward, cols.gamma, cols.values,
                                                 cols.policy, k, *prep.incoming, inside, changed, self.tie_tol,
                                                 tie_cap, 0.1 * min(self.tie_tol, tie_cap), everything.size,
                                                 queued, mark)
                dirty = upstream.upstream(*prep.incoming, cols.policy, k, inside, changed, m.n_actions, mark)
            return int(self.max_iter), backups, False
        finally:
            if factored is not None:
                factored.close()


@dataclass(frozen=True, kw_only=True)
class ValueIterationLoop:
    """The settings of a :class:`~mazeplan.solve.ValueIteration` (which documents them) and its loop."""

    name: str
    order: str
    theta: float
    max_iter: int
    tie_tol: float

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
class ModifiedPolicyIterationLoop:
    """The settings of a :class:`~mazeplan.solve.ModifiedPolicyIteration` (which documents them) and its loop."""

    name: str
    order: str
    theta: float
    sweeps_per_eval: int
    max_iter: int
    tie_tol: float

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
