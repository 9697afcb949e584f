"""The replanner: the optimal policy of a solved maze after some cells' terrain changed, without solving again.

Only states whose values can change are touched. After the changed rows are rebuilt, the seeds are the cells whose
stored action's row changed (and the cells that changed, and those without a proper policy); the rest of the
rebuilt cells keep their value while the values downstream do, and are only checked for a better action (as LPA*
expands only a state whose one-step look-ahead changed). The region of states upstream of the seeds in the policy
graph (those whose policy leads into them), and the cells without a proper policy that may now reach it (a pocket
opened), may change; on a deterministic maze that search expands a state only if it cannot keep its value with an
action into a state whose value holds (LPA*'s expansion, :func:`mazeplan.replanning._region.upstream_kept`). First
the states of the region whose value provably holds are taken out of it, from its edge inwards: those with an
action, into states outside the region or taken out before, that keeps their value (an equally good detour: on a
grid most of them, as LPA* expands only the states whose distance changes), never a state without a proper policy
or one just changed (a kept value would keep its stale flag: an opened pocket whose far cell still does best
resting against a wall at gamma < 1 can reach the goal now). The rest is re-solved, with every other value held
fixed, by exact policy iteration (:meth:`PolicyIteration.fast`) on that region alone, starting from the previous
policy. The states next to the region (and the rebuilt ones kept) whose greedy action changes then widen it: the
states upstream of them are re-solved the same way, until no action changes. The result is a fresh solve's (the
same policy up to ties, the values within the solver's tolerance): the region is solved exactly, and every state
outside it kept an action that its unchanged Q-values still make greedy. At gamma < 1 only
:attr:`Solution.unreachable <mazeplan.solve.Solution.unreachable>` needs the whole maze; it is kept for the
regions re-solved, and recomputed over the grid when a change may cut a route (see :meth:`Replanner.replan`). The
steps are :mod:`mazeplan.replanning._region`'s, on the solved grid kept per cell
(:mod:`mazeplan.replanning._store`).
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from mazeplan.errors import MazeplanError
from mazeplan.maze import Cell
from mazeplan.mdp.grid import GridMDP
from mazeplan.replanning import _region
from mazeplan.replanning._store import GridStore
from mazeplan.solve.policy_iteration import PolicyIteration
from mazeplan.solve.solution import Solution

#: A replan whose region to re-solve holds more than this share of the passable cells solves the maze afresh
#: (a region solve costs more per state than a fresh solve: it is cut out and its values held around it).
FRESH_SHARE = 0.5

#: Tolerance of the region solves unless one is given (:meth:`PolicyIteration.fast`'s default).
THETA = 1e-6


@dataclass(frozen=True)
class ReplanReport:
    """What one replan did.

    Attributes:
        changed: Cells whose terrain changed.
        touched: States re-solved (in some region) or re-checked (next to one).
        solved: States re-solved, counted once per region they were in.
        regions: Regions re-solved (1 + the times the region was widened).
        seconds: Wall time of the replan (not counting :attr:`Replanner.solution`, built on first use).
    """

    changed: int
    touched: int
    solved: int
    regions: int
    seconds: float


class Replanner:
    """A solved :class:`~mazeplan.mdp.grid.GridMDP` that follows changes of its terrain.

    Args:
        mdp: The solved grid MDP.
        solution: Its converged solution (from any solver; a policy iteration's is exact).
        theta: Tolerance of the exact policy iteration that re-solves each region.

    Example:
        >>> from mazeplan import GridMDP, PolicyIteration, parse_text
        >>> mdp = GridMDP(parse_text("S...\\n....\\n...G"), gamma=1.0)
        >>> r = Replanner(mdp, PolicyIteration.fast().solve(mdp))
        >>> report = r.replan({(1, 1): "wall", (1, 2): "wall"})
        >>> report.changed, float(r.solution.values[r.mdp.start_state])
        (2, 195.0)
    """

    def __init__(self, mdp: GridMDP, solution: Solution, theta: float = THETA) -> None:
        if not isinstance(mdp, GridMDP):
            raise MazeplanError(f"replanning needs a GridMDP, got {type(mdp).__name__}")
        if solution.values.shape != (mdp.n_states,):
            raise MazeplanError(f"the solution has {solution.values.shape[0]} values; "
                                f"the maze has {mdp.n_states} states")
        if not solution.converged:
            raise MazeplanError("replanning starts from a converged solution; this one is not")
        self.solver = PolicyIteration.fast(theta=theta)
        self.store = GridStore(mdp, solution)
        self._current: tuple[GridMDP, Solution] | None = (mdp, solution)
        self._seconds, self._regions = 0.0, 0
        self.version = 0  # replans done
        self._before: tuple[tuple[GridMDP, Solution] | None, float, int, int] | None = None  # for undo

    @classmethod
    def solving(cls, mdp: GridMDP, theta: float = THETA) -> Replanner:
        """The replanner of ``mdp`` solved afresh (by :meth:`PolicyIteration.fast(theta)
        <mazeplan.solve.PolicyIteration.fast>`).

        Example:
            >>> from mazeplan import GridMDP, parse_text
            >>> Replanner.solving(GridMDP(parse_text("S..G"), gamma=1.0)).value_at((0, 0))
            197.0
        """
        return cls(mdp, PolicyIteration.fast(theta=theta).solve(mdp), theta)

    @property
    def mdp(self) -> GridMDP:
        """The current maze's GridMDP (built on first use after a replan: O(S))."""
        return self._solved()[0]

    @property
    def solution(self) -> Solution:
        """The current solution, in :attr:`mdp`'s state order (built on first use after a replan: O(S);
        its ``seconds`` is the last replan's, ``iterations`` its regions)."""
        return self._solved()[1]

    def _solved(self) -> tuple[GridMDP, Solution]:
        if self._current is None:
            self._current = self.store.solution(self._seconds, self._regions)
        return self._current

    def value_at(self, cell: Cell) -> float:
        """The current value of a cell (O(1): what a robot asks between replans): -inf on a wall (nothing stands
        there, so a robot comparing its neighbours' values never picks one) and, at gamma = 1, where the goal
        cannot be reached; 0 at the goal. A clear error (a :class:`~mazeplan.MazeplanError`, a ``ValueError``)
        naming the cell and the grid's size unless it is (row, col) on the grid."""
        g = self.store.index_of(cell)
        return float(self.store.values[g, 0]) if self.store.passable[g] else -np.inf

    def action_at(self, cell: Cell) -> int:
        """The current policy's action at a passable cell, -1 at the goal and where the goal cannot be reached;
        a clear error (a ``ValueError``) for a wall or a cell off the grid."""
        st = self.store
        g = st.index_of(cell)
        if not st.passable[g]:
            raise MazeplanError(f"cell {divmod(g, st.shape[1])} is not passable: no action there")
        return -1 if st.terminal[g] or (st.improper[g] and st.gamma == 1.0) else int(st.policy[g, 0])

    def reaches_goal(self, cell: Cell) -> bool:
        """Whether the goal can be reached from ``cell`` in the current maze (False on a wall; O(1)).

        Example:
            >>> from mazeplan import GridMDP, PolicyIteration, parse_text
            >>> mdp = GridMDP(parse_text("S.#\\n..G"), gamma=1.0)
            >>> r = Replanner(mdp, PolicyIteration.fast().solve(mdp))
            >>> _ = r.replan({(1, 1): "wall"})
            >>> r.reaches_goal((0, 0)), r.reaches_goal((1, 2))
            (False, True)
        """
        g = self.store.index_of(cell)
        return bool(self.store.passable[g] and not self.store.improper[g])

    def undo(self) -> None:
        """Undo the last :meth:`replan` (once: what a caller does that refuses its result; O(the states it
        touched)). The replanner is then as it was before, its :attr:`solution` the same object."""
        if self._before is None:
            raise MazeplanError("nothing to undo: no replan since the last undo")
        self.store.rollback()
        self._current, self._seconds, self._regions, self.version = self._before
        self._before = None

    def replan(self, changes: Mapping[Cell, str]) -> ReplanReport:
        """Set the terrain of the changed cells (cell -> terrain name of the maze's legend) and re-solve;
        :attr:`mdp` and :attr:`solution` become the new maze's. The start and goal cannot change.

        At gamma < 1, a change that makes a cell impassable or changes its slip may cut a route to
        the goal somewhere no value changes; then :attr:`Solution.unreachable` is recomputed over the
        whole grid (a pass of Dijkstra: values and policy do not need it). Gamma = 1 never needs that.
        """
        t0 = time.perf_counter()
        st = self.store
        codes = st.codes_of(changes)
        self._before = (self._current, self._seconds, self._regions, self.version)
        st.journal()
        before = st.terrain.reshape(-1)[list(codes)].copy() if codes else np.zeros(0, dtype=st.terrain.dtype)
        seeds, held = st.apply(codes)
        solved = regions = 0
        if st.width == 1:  # deterministic rows: expand only the states that cannot keep their values
            region, kept = _region.upstream_kept(st, self.solver, seeds)
        else:
            region, kept = _region.upstream(st, seeds), seeds[:0]
        touched = [region, kept, held]
        # First round only: a widened region is re-solved whole (taking states out again could loop).
        region, near = _region.certify(st, self.solver, region, seeds)
        near = np.union1d(np.union1d(near, kept), held[~np.isin(held, region)])  # rows rebuilt, kept: improved
        if region.size > FRESH_SHARE * max(int(np.count_nonzero(st.passable)), 1):
            _region.solve_afresh(st, self.solver)  # most of the maze: a fresh solve is cheaper than regions
            self._current, self._seconds, self._regions = None, time.perf_counter() - t0, 1
            self.version += 1
            n = int(np.count_nonzero(st.passable))
            return ReplanReport(len(codes), n, n, 1, self._seconds)
        while region.size or near.size:
            if region.size:
                _region.solve_region(st, self.solver, region)
                regions += 1
                solved += region.size
            found = _region.touching(st, region)
            near = np.union1d(near, found) if near.size else found
            region = _region.upstream(st, _region.improve(st, self.solver, near))
            touched += [near, region]
            near = near[:0]
        if st.gamma < 1.0 and codes and _region.may_cut(st, before, np.fromiter(codes.values(), dtype=before.dtype)):
            _region.recompute_improper(st)
        self._current, self._seconds, self._regions = None, time.perf_counter() - t0, regions
        self.version += 1
        return ReplanReport(len(codes), self._count(touched), solved, regions, self._seconds)

    def _count(self, parts: list[np.ndarray]) -> int:
        """How many distinct states ``parts`` hold (O(their size), through the store's scratch mark)."""
        mark = self.store.mark
        n = 0
        for part in parts:
            new = part[~mark[part]]
            mark[new] = True
            n += new.size
        for part in parts:
            mark[part] = False
        return n


def replan_solution(mdp: GridMDP, solution: Solution, changes: Mapping[Cell, str],
                    theta: float = THETA) -> tuple[GridMDP, Solution, ReplanReport]:
    """The new maze's GridMDP and its optimal solution after ``changes`` (cell -> terrain name), re-solved from
    ``solution`` (see :class:`Replanner`, which keeps what it built for the next change).

    Example:
        >>> from mazeplan import GridMDP, PolicyIteration, parse_text
        >>> mdp = GridMDP(parse_text("S.#\\n...\\n..G"), gamma=1.0)
        >>> new, sol, report = replan_solution(mdp, PolicyIteration.fast().solve(mdp), {(0, 2): "free"})
        >>> new.n_states, report.changed
        (9, 1)
    """
    replanner = Replanner(mdp, solution, theta)
    report = replanner.replan(changes)
    return replanner.mdp, replanner.solution, report
