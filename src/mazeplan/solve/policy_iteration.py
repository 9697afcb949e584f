"""Policy iteration: the paper's Algorithms 1-3, and its fast variants."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mazeplan._kernels import pick
from mazeplan.errors import MazeplanError
from mazeplan.solve._engine import columns as cl
from mazeplan.solve._engine import resting
from mazeplan.solve._engine.factored import FactoredPolicies
from mazeplan.solve._engine.prepare import Prepared, warn_not_converged
from mazeplan.solve.protocol import DynamicProgramming
from mazeplan.solve.solution import Solution

#: Policy iteration re-evaluates only upstream of the changed actions when fewer than 1 / FEW of
#: the states changed (measured on 512 x 512 slippery mazes: upstream sets are 20-200 times the
#: changed sets, and finding them costs about as much per state as evaluating).
FEW = 256


@dataclass(frozen=True, kw_only=True)
class PolicyIteration(DynamicProgramming):
    """Policy iteration: evaluate the policy, improve it greedily, stop when it is stable.

    Starts from a goal-directed policy (see :mod:`mazeplan.solve._engine.reachability`) unless
    ``initial_policy`` is given to ``solve``. Improvement keeps the current action unless
    another is better by more than ``tie_tol`` (relative to ``max(1, |Q|)``); a replaced action
    becomes the lowest-index action within that tolerance of the best.

    The defaults are the paper's algorithm (Algorithms 1-3): Gauss-Seidel evaluation sweeps over
    the states in index order until the largest change is below ``theta``. The fast paths are
    options: ``order="goal"`` (blocks downstream first, self-loops solved exactly) and
    ``evaluation="exact"``: the policy graph's strongly connected blocks evaluated exactly in
    topological order from the goal (:mod:`mazeplan.solve._engine.structured`), after the first step only
    upstream of the changed actions, with the tie margin capped at ``theta / 2`` so that the
    stable policy's Bellman residual is below ``theta``. :meth:`fast` is that choice.
    In every variant, states that reach no terminal state (gamma < 1: walled-off pockets) are solved apart first
    by exact policy iteration (their values do not depend on the rest), so that sweeps and improvement steps count
    the reachable part. (So ``PolicyIteration()`` sweeps in ``"index"`` order, the paper's, where
    :class:`~mazeplan.solve.ValueIteration` and :class:`~mazeplan.solve.ModifiedPolicyIteration`, which are not the
    paper's, default to the faster ``"goal"``.)

    Attributes:
        evaluation: ``"iterative"`` (Gauss-Seidel sweeps to ``theta``, alternating forward and
            backward) or ``"exact"``.
        theta: Evaluation threshold on the largest change in a sweep.
        max_iter: Limit on improvement steps; hitting it warns and sets ``converged=False``.
        max_sweeps: Limit on sweeps of one evaluation.
        tie_tol: Improvement tolerance.
        order: Sweep order, ``"index"`` (the paper) or ``"goal"`` (see :data:`~mazeplan.solve._engine.prepare.ORDERS`).

    Example:
        >>> from mazeplan import GridMDP, parse_text
        >>> sol = PolicyIteration().solve(GridMDP(parse_text("S..G"), gamma=1.0))
        >>> sol.values.round(6).tolist(), sol.converged
        ([197.0, 198.0, 199.0, 0.0], True)
        >>> PolicyIteration(evaluation="exact", order="goal").solve(GridMDP(parse_text("S..G"), gamma=1.0)).iterations
        1
    """

    evaluation: str = "iterative"
    theta: float = 1e-6
    max_iter: int = 10_000
    max_sweeps: int = 1_000_000
    tie_tol: float = 1e-9
    order: str = "index"

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.evaluation not in ("iterative", "exact"):
            raise MazeplanError(f"evaluation must be 'iterative' or 'exact', got {self.evaluation!r}")

    @classmethod
    def fast(cls, theta: float = 1e-6, max_iter: int = 10_000) -> PolicyIteration:
        """The fastest exact method, what :func:`~mazeplan.planning.plan` and ``mazeplan solve`` use
        unless told otherwise: exact evaluation by the policy's own blocks, in goal order. The paper's
        algorithm is one flag away: ``PolicyIteration(evaluation="iterative")``
        (``mazeplan solve --evaluation iterative``).

        Example:
            >>> PolicyIteration.fast().name
            'pi-exact-goal'
        """
        return cls(evaluation="exact", theta=theta, max_iter=max_iter, order="goal")

    @property
    def name(self) -> str:
        """Short label for tables: ``pi-iterative``, ``pi-exact``, with ``-goal`` in goal order."""
        return f"pi-{self.evaluation}" + ("-goal" if self.order == "goal" else "")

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
