"""The solver loops, run on K value columns at once (K = 1 for a single solve).

A column is one reward array and discount on the shared transitions of a :class:`Prepared`
MDP. Each column stops by its own rule and is never touched after, so column k of a batch
gets the same numbers as a solve of that column alone.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from functools import partial
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np

from mazeplan._kernels import pick
from mazeplan.errors import MazeplanError
from mazeplan.mdp.protocol import MDPLike, state_label
from mazeplan.solve._engine import resting, structured, threads
from mazeplan.solve._engine.prepare import Prepared, prepare
from mazeplan.solve.solution import Solution
from mazeplan.values import as_array

if TYPE_CHECKING:
    from mazeplan.solve._engine.factored import FactoredPolicies

#: Rows kept of the per-sweep residual history (later sweeps fold into the last row).
HISTORY = 100_000

#: Improvements of at least this many states are split over the threads (below it, starting a
#: thread costs more than it saves: an improvement costs about 70 ns per state).
SPLIT_MIN = 20_000


@dataclass(eq=False)
class Columns:
    """The mutable state of K solves on one prepared MDP.

    Attributes:
        reward: Expected rewards of each column.  # [S, A, K] float64
        gamma: Discount of each column.  # [K] float64
        values: Values, updated in place.  # [S, K] float64
        policy: Actions, updated in place.  # [S, K] int64
    """

    reward: np.ndarray  # [S, A, K]
    gamma: np.ndarray  # [K]
    values: np.ndarray  # [S, K]
    policy: np.ndarray  # [S, K]

    @property
    def k(self) -> int:
        """Number of columns K."""
        return int(self.gamma.shape[0])


def make_columns(prep: Prepared, reward: np.ndarray, gamma: np.ndarray, initial_policy: np.ndarray | None,
                 initial_values: np.ndarray | None) -> Columns:
    """Columns with the goal-directed start policy (or ``initial_policy`` [S, K], made proper where it
    is not at gamma = 1) and zero start values (or ``initial_values`` [S, K] on the active states)."""
    n_cols = int(gamma.shape[0])
    values = prep.initial_values(n_cols)
    policy = np.repeat(prep.reach.policy[:, None], n_cols, axis=1)
    if initial_policy is not None:
        for k in range(n_cols):
            policy[:, k] = proper_start(prep, initial_policy[:, k])
    if initial_values is not None:
        values[prep.active] = initial_values[prep.active]
        if prep.closed.size:
            values[prep.closed] = initial_values[prep.closed]
    return Columns(reward, gamma, values, policy)


def check_values(prep: Prepared, values: np.ndarray, points: np.ndarray | None = None,
                 label: Callable[[int], object] | None = None) -> None:
    """A clear error unless start ``values`` [S, K] are numbers, finite on the states the solvers update
    (elsewhere they are not used: a solution's -inf on unreachable states may come back as a warm start).
    ``points``: each column's design point in a batch, and ``label`` the state's name (a maze's cell), for
    the message."""
    used = np.zeros(values.shape[0], dtype=bool)
    used[prep.active] = True
    used[prep.closed] = True
    bad = np.isnan(values) | (used[:, None] & ~np.isfinite(values))
    if bad.any():
        s, k = (int(i) for i in np.argwhere(bad)[0])
        what = "initial_values" if points is None else f"initial_values[{int(points[k])}]"
        where = f"cell {label(s)}" if label is not None else f"state {s}"
        raise MazeplanError(f"{what} must be finite numbers: {where} has {values[s, k]} "
                            f"({int(bad.sum())} such entries)")


def proper_start(prep: Prepared, policy: np.ndarray) -> np.ndarray:
    """``policy`` where it is valid and (gamma = 1) reaches a terminal state surely; the goal-directed
    policy elsewhere. The mix is proper: the kept part is closed, the rest descends to it or the goal.
    A state whose action may lead to a state with no proper policy (which never reaches a terminal state,
    its value -inf) is not kept either, however likely its other outcomes reach one."""
    m = prep.mdp
    out = np.asarray(policy, dtype=np.int64).copy()
    bad = (out < 0) | (out >= m.n_actions)
    out[bad] = prep.reach.policy[bad]
    if m.gamma < 1.0:
        return out
    live = prep.reach.proper & ~m.terminal
    pm = m.policy_matrix(np.where(live, out, -1)).tocsr()
    # states that can reach a terminal state under the policy, then those that can reach one that cannot
    # (or one with no proper policy at all)
    reach = _backward_closure(pm, m.terminal)
    doomed = _backward_closure(pm, ~m.terminal & ~(live & reach))
    fix = live & doomed
    out[fix] = prep.reach.policy[fix]
    return out


def _backward_closure(p: Any, seed: np.ndarray) -> np.ndarray:
    import scipy.sparse as sp
    from scipy.sparse.csgraph import breadth_first_order

    n = p.shape[0]
    if not seed.any():
        return seed.copy()
    graph = sp.vstack([p.T.tocsr(), sp.csr_matrix((np.ones(int(seed.sum())), (np.zeros(int(seed.sum()), int),
                                                                                np.flatnonzero(seed))),
                                                  shape=(1, n))]).tocsr()
    graph = sp.hstack([graph, sp.csr_matrix((n + 1, 1))]).tocsr()
    found = breadth_first_order(graph, n, directed=True, return_predecessors=False)
    out = np.zeros(n + 1, dtype=bool)
    out[found] = True
    return out[:n]


def sweep(prep: Prepared, cols: Columns, greedy: bool, tol: float, max_sweeps: int, live: np.ndarray,
          blocks: tuple[np.ndarray, np.ndarray] | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Sweeps over the active states, block by block (``blocks``: (order, block_ptr), default
    ``prep.blocks``); returns (met tol [K], residual history [n, K], backups [K], sweeps [K])."""
    m = prep.mdp
    history = np.zeros((min(int(max_sweeps), HISTORY) + 1, cols.k))
    backups = np.zeros(cols.k, dtype=np.int64)
    sweeps = np.zeros(cols.k, dtype=np.int64)
    order, block_ptr = prep.blocks if blocks is None else blocks
    bellman = pick("bellman", m.n_states)
    ok = bellman.sweep_blocks(m.indptr, m.succ, m.prob, cols.reward, cols.gamma, cols.values, cols.policy, greedy,
                               order, block_ptr, float(tol), int(max_sweeps), prep.goal_order, live, history,
                               backups, sweeps)
    return ok, history[:max(int(sweeps.max(initial=0)), 1)], backups, sweeps


def improve(prep: Prepared, cols: Columns, states: np.ndarray, tie_tol: float, live: np.ndarray,
            tie_cap: float = np.inf) -> tuple[np.ndarray, np.ndarray]:
    """Greedy improvement on ``states`` (tie margin: ``tie_tol`` relative, at most ``tie_cap``);
    returns (changed [K], residual [K]). The states are split over the threads when there are at
    least :data:`SPLIT_MIN` of them (the same result)."""
    m = prep.mdp
    parts = 1 if states.size < SPLIT_MIN else threads.count()
    outs = [(np.zeros(cols.k, dtype=np.int64), np.zeros(cols.k)) for _ in range(parts)]

    bellman = pick("bellman", m.n_states)

    def part(i: int, lo: int, hi: int) -> None:
        bellman.improve(m.indptr, m.succ, m.prob, cols.reward, cols.gamma, cols.values, cols.policy, states[lo:hi],
                         float(tie_tol), float(tie_cap), live, outs[i][0], outs[i][1])

    threads.run([partial(part, i, lo, hi) for i, (lo, hi) in enumerate(threads.pieces(states.size, parts))])
    return np.sum([c for c, _ in outs], axis=0), np.max([r for _, r in outs], axis=0)


def evaluate_exact(prep: Prepared, cols: Columns, states: np.ndarray, live: np.ndarray,
                   factored: FactoredPolicies | None = None) -> None:
    """Exact values of each live column's policy on ``states`` (others held fixed), in place:
    one pass over the policy graph on deterministic dynamics, else block by block in the policy
    graph's topological order (:mod:`mazeplan.solve._engine.structured`; ``factored``: successive
    policies of one column, see :func:`~mazeplan.solve._engine.structured.evaluate`)."""
    m = prep.mdp
    if states.size == 0:
        return
    if prep.deterministic:
        bellman = pick("bellman", m.n_states)
        bellman.evaluate_chain(m.indptr, m.succ, cols.reward, cols.gamma, cols.policy, cols.values, states, live)
        return
    structured.evaluate(m.indptr, m.succ, m.prob, cols.reward, cols.gamma, cols.values, cols.policy, states, live,
                        factored)


def seed_values(prep: Prepared, cols: Columns, tol: float, max_sweeps: int) -> int:
    """Values of the current policies on the active states (``"goal"`` order, no start values given):
    a lower bound that sweeps raise monotonically, where zeros above the true values would come
    down only one step per sweep. Exact on deterministic dynamics, else sweeps to ``tol``.
    Returns the state backups spent."""
    live = np.ones(cols.k, dtype=bool)
    if prep.deterministic:
        evaluate_exact(prep, cols, prep.active, live)
        return int(prep.active.size)
    _, _, backups, _ = sweep(prep, cols, False, tol, max_sweeps, live)
    return int(backups.max(initial=0))


def solve_closed(prep: Prepared, cols: Columns, tie_tol: float, max_iter: int) -> int:
    """Optimal values on the closed set (gamma < 1: states that reach no terminal state) by exact policy iteration;
    sweeps would only converge there geometrically, at rate gamma. Returns the iterations."""
    if prep.closed.size == 0:
        return 0
    live = np.ones(cols.k, dtype=bool)
    for it in range(1, max_iter + 1):
        evaluate_exact(prep, cols, prep.closed, live)
        changed, _ = improve(prep, cols, prep.closed, tie_tol, live)
        live &= changed > 0
        if not live.any():
            return it
    return max_iter


class Loop(Protocol):
    """What the engine runs: a solver's settings with its sweep order and ``run`` on prepared columns (the
    records of :mod:`~mazeplan.solve._engine.loops`, which a public solver's ``_loop()`` gives)."""

    @property
    def order(self) -> str:
        """Sweep order, one of :data:`~mazeplan.solve._engine.prepare.ORDERS`."""
        ...

    def run(self, prep: Prepared, cols: Columns, t0: float, seed_values: bool = True) -> list[Solution]:
        """Solve the columns (``t0``: when the solve started; ``seed_values``: no start values were given)."""
        ...


def solutions(prep: Prepared, cols: Columns, iterations: np.ndarray, backups: np.ndarray,
              residuals: list[list[float]], converged: np.ndarray, t0: float, algorithm: str) -> list[Solution]:
    """One :class:`Solution` per column (``seconds`` is the wall time of the whole run). Where a column can
    rest on zero-reward rows (gamma = 1), its policy is made to attain its values (:mod:`.resting`)."""
    for k in range(cols.k):
        if resting.may_rest(prep.mdp, cols.reward[:, :, k], float(cols.gamma[k])):
            last = residuals[k][-1] if residuals[k] else 0.0
            resting.settle(prep.mdp, cols.reward[:, :, k], cols.values[:, k], cols.policy[:, k],
                           2.0 * last if np.isfinite(last) else 0.0)
    seconds = time.perf_counter() - t0
    n = max(prep.active.size + prep.closed.size, 1)
    return [Solution(cols.values[:, k].copy(), prep.finish_policy(cols.policy[:, k]), int(iterations[k]),
                     int(round(backups[k] / n)), np.asarray(residuals[k], dtype=np.float64), bool(converged[k]),
                     seconds, prep.unreachable, algorithm) for k in range(cols.k)]


def solve_one(loop: Loop, mdp: MDPLike, initial_policy: np.ndarray | None,
              initial_values: np.ndarray | None) -> Solution:
    """One MDP through a :class:`Loop`'s ``run``: prepare it, one reward
    column, the warm start (start values given: no seed values)."""
    t0 = time.perf_counter()
    prep = prepare(mdp, loop.order)
    start = as_column(initial_values, prep.mdp.n_states, "initial values", np.float64)
    if start is not None:
        check_values(prep, start, label=state_label(mdp))
    cols = make_columns(prep, prep.mdp.reward[:, :, None], np.array([prep.mdp.gamma]),
                        as_column(initial_policy, prep.mdp.n_states, "initial policy", np.int64), start)
    return loop.run(prep, cols, t0, seed_values=initial_values is None)[0]


def as_column(x: np.ndarray | None, n_states: int, what: str, dtype: type) -> np.ndarray | None:
    """``x`` [S] as a [S, 1] array, or a clear error."""
    if x is None:
        return None
    arr = as_array(what, x, dtype)
    if arr.shape != (n_states,):
        raise MazeplanError(f"{what} must have shape [S] = ({n_states},), got {arr.shape}")
    return arr[:, None].copy()
