"""What every solver does first: get the compact MDP, find the states to update and their order."""

from __future__ import annotations

import functools
import threading
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, TypeVar, cast

import numpy as np

from mazeplan._kernels import pick
from mazeplan.errors import MazeplanError
from mazeplan.mdp.compact import CompactMDP
from mazeplan.mdp.protocol import MDPLike, state_label
from mazeplan.solve._engine.bounded_values import check_well_posed
from mazeplan.solve._engine.reachability import Reach, analyse, incoming
from mazeplan.solve.solution import ConvergenceWarning

T = TypeVar("T")

#: Sweep orders: ``"index"`` sweeps the states in index order (the paper's Algorithm 1);
#: ``"goal"`` solves strongly connected blocks downstream first (each in memory order), starts
#: from the goal-directed policy's values and solves self-loops exactly. In both, the closed set that cannot reach
#: a terminal state (gamma < 1: walled-off pockets) is solved apart by exact policy iteration: its values do not
#: depend on the rest, and sweeps would settle it only at rate gamma.
ORDERS = ("index", "goal")


def as_compact(mdp: MDPLike) -> CompactMDP:
    """The compact form of an :class:`~mazeplan.mdp.protocol.MDPLike` (GridMDP, TabularMDP, CompactMDP)."""
    if not isinstance(mdp, MDPLike):
        raise MazeplanError(f"expected a GridMDP, TabularMDP or CompactMDP (an MDPLike), got {type(mdp).__name__}")
    compact = mdp.compact()
    if not isinstance(compact, CompactMDP):
        raise MazeplanError(f"{type(mdp).__name__}.compact() must return a CompactMDP, got {type(compact).__name__}")
    return compact


def _once(method: Callable[[Any], T]) -> Any:
    """A property computed on first use, once, even when tiles of a batch ask for it at the same time
    from several threads (:func:`functools.cached_property` has no lock since Python 3.12)."""
    lock = threading.Lock()

    @functools.wraps(method)
    def get(self: Any) -> T:
        key = "_" + method.__name__
        if key not in self.__dict__:
            with lock:
                if key not in self.__dict__:
                    self.__dict__[key] = method(self)
        return cast(T, self.__dict__[key])

    return property(get)


@dataclass(frozen=True, eq=False)
class Prepared:
    """A compact MDP with its reachability analysis and the states a sweep updates.

    Attributes:
        mdp: The compact MDP.
        reach: Reachability analysis (proper states, goal-directed policy, distance order).
        active: States updated by sweeps: non-terminal, and proper when gamma = 1; at gamma < 1, not
            those of ``closed``.  # [n] int64
        unreachable: States that cannot surely reach a terminal state.  # [S] bool
        goal_order: Sweeping in ``"goal"`` order: backups solve their self-loop exactly, in blocks.
        closed: States that reach no terminal state at all, solved apart (gamma < 1 only; else
            empty).  # [m] int64
        deterministic: Every (state, action) has one outcome.
    """

    mdp: CompactMDP
    reach: Reach
    active: np.ndarray  # [n]
    unreachable: np.ndarray  # [S]
    goal_order: bool
    closed: np.ndarray  # [m]
    deterministic: bool

    @_once
    def blocks(self) -> tuple[np.ndarray, np.ndarray]:
        """(order, block_ptr): ``active`` in sweep order, grouped into blocks; block b is
        ``order[block_ptr[b]:block_ptr[b + 1]]``. In ``"goal"`` order the blocks are the strongly
        connected components, downstream first, each in memory order (sweeping in distance order
        costs a cache miss per state and, measured on random mazes, saves few sweeps); else one
        block. Found on first use: exact evaluation on deterministic dynamics never sweeps.  # [n], [B + 1]"""
        if not self.goal_order:
            return self.active, np.array([0, self.active.size], dtype=np.int64)
        m = self.mdp
        mask = np.zeros(m.n_states, dtype=bool)
        mask[self.active] = True
        row_ok = np.ones(m.n_states * m.n_actions, dtype=bool)
        comp = pick("blocks", m.n_states).strong_components(m.indptr, m.succ, row_ok, mask, self.active, m.n_actions)
        order, block_ptr = pick("graph", m.n_states).group_by_component(comp, self.active)
        return order, block_ptr

    @_once
    def incoming(self) -> tuple[np.ndarray, np.ndarray]:
        """:func:`incoming` of the MDP, built on first use.  # [S + 1], [nnz]"""
        return incoming(self.mdp)

    def initial_values(self, n_cols: int = 1) -> np.ndarray:
        """0 everywhere, -inf on unreachable states when gamma = 1.  # [S, K]"""
        values = np.zeros((self.mdp.n_states, n_cols))
        if self.mdp.gamma == 1.0:
            values[self.unreachable] = -np.inf
        return values

    def finish_policy(self, policy: np.ndarray) -> np.ndarray:
        """-1 where no action is meaningful (terminal states; unreachable ones when gamma = 1)."""
        out = policy.astype(np.int64, copy=True)
        out[self.mdp.terminal] = -1
        if self.mdp.gamma == 1.0:
            out[self.unreachable] = -1
        return out


def prepare(mdp: MDPLike, order: str = "index", row_reward: np.ndarray | None = None) -> Prepared:
    """Analyse an MDP before solving it (``order``: one of :data:`ORDERS`)."""
    check_order(order)
    compact = as_compact(mdp)
    check_well_posed(compact, state_label(mdp))  # before anything sums rewards
    reach = analyse(compact, row_reward)
    unreachable = ~reach.proper
    live = ~compact.terminal
    deterministic = compact.succ.shape[0] == compact.n_states * compact.n_actions
    if compact.gamma == 1.0:
        if not reach.proper.any():
            raise MazeplanError("with gamma = 1 some terminal state must be reachable; none is")
        mask = reach.proper & live
    else:
        mask = reach.reaches & live
    active = np.flatnonzero(mask).astype(np.int64)
    closed = np.zeros(0, dtype=np.int64)
    if compact.gamma < 1.0:
        closed = np.flatnonzero(~reach.reaches & live).astype(np.int64)
    return Prepared(compact, reach, active, unreachable, order == "goal", closed, deterministic)


def check_positive(name: str, value: float) -> None:
    """A clear error unless value > 0 and finite."""
    if not (isinstance(value, (int, float)) and np.isfinite(value) and value > 0):
        raise MazeplanError(f"{name} must be a positive number, got {value!r}")


def check_order(order: str) -> None:
    """A clear error unless ``order`` is one of :data:`ORDERS`."""
    if order not in ORDERS:
        raise MazeplanError(f"order must be one of {', '.join(map(repr, ORDERS))}, got {order!r}")


def warn_not_converged(algorithm: str, limit: int, residual: float) -> None:
    """Say loudly that a solver hit its limit."""
    warnings.warn(f"{algorithm} stopped after {limit} iterations without converging "
                  f"(last residual {residual:.3g}); raise max_iter or check the MDP", ConvergenceWarning, stacklevel=3)
