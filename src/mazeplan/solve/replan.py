"""Replanning: the optimal policy of a solved maze after some cells' terrain changed, without solving again.

Only states whose values can change are touched. After the changed rows are rebuilt, the region of
states upstream of them in the policy graph (those whose policy leads into a changed row), and the
cells without a proper policy that may now reach it (a pocket opened), may change. First the states
of the region whose value provably holds are taken out of it, from its edge inwards: those with an
action, into states outside the region or taken out before, that keeps their value (an equally good
detour: on a grid most of them, as LPA* expands only the states whose distance changes), never a state
without a proper policy or one just changed (a kept value would keep its stale flag: an opened pocket
whose far cell still does best resting against a wall at gamma < 1 can reach the goal now). The rest is
re-solved, with every other value held fixed, by exact policy iteration (:meth:`PolicyIteration.fast`)
on that region alone, starting from the previous policy. The states next to the region (and the
changed ones kept) whose greedy action changes then widen
it: the states upstream of them are re-solved the same way, until no action changes. The result is
a fresh solve's (the same policy up to ties, the values within the solver's tolerance): the region
is solved exactly, and every state outside it kept an action that its unchanged Q-values still make
greedy. At gamma < 1 only :attr:`Solution.unreachable <mazeplan.solve.Solution.unreachable>` needs the
whole maze; it is kept for the regions re-solved, and recomputed over the grid when a change may cut
a route (see :meth:`Replanner.replan`).
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from mazeplan._kernels import expecting, pick
from mazeplan.errors import MazeplanError
from mazeplan.maze import Cell
from mazeplan.mdp.compact import CompactMDP
from mazeplan.mdp.grid import GridMDP
from mazeplan.solve._engine.gridstore import GridStore
from mazeplan.solve._engine.reachability import analyse
from mazeplan.solve.policy_iteration import PolicyIteration
from mazeplan.solve.solution import Solution

#: A replan whose region to re-solve holds more than this share of the passable cells solves the maze afresh
#: (a region solve costs more per state than a fresh solve: it is cut out and its values held around it).
FRESH_SHARE = 0.5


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

    def __init__(self, mdp: GridMDP, solution: Solution, theta: float = 1e-6) -> None:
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
        seeds = st.apply(codes)
        solved = regions = 0
        region = self._upstream(seeds)
        touched = [region]
        # First round only: a widened region is re-solved whole (taking states out again could loop).
        region, near = self._certify(region, seeds)
        if region.size > FRESH_SHARE * max(int(np.count_nonzero(st.passable)), 1):
            self._solve_afresh()  # most of the maze: a fresh solve is cheaper than regions
            self._current, self._seconds, self._regions = None, time.perf_counter() - t0, 1
            self.version += 1
            n = int(np.count_nonzero(st.passable))
            return ReplanReport(len(codes), n, n, 1, self._seconds)
        while region.size or near.size:
            if region.size:
                self._solve_region(region)
                regions += 1
                solved += region.size
            found = pick("local", st.inside.size).touching(st.succ, st.prob, st.width, st.n_actions, st.shape[1],
                                                           st.inside, region, st.mark)
            near = np.union1d(near, found) if near.size else found
            region = self._upstream(self._improve(near))
            touched += [near, region]
            near = near[:0]
        if st.gamma < 1.0 and codes and self._may_cut(before, np.fromiter(codes.values(), dtype=before.dtype)):
            self._recompute_improper()
        self._current, self._seconds, self._regions = None, time.perf_counter() - t0, regions
        self.version += 1
        return ReplanReport(len(codes), self._count(touched), solved, regions, self._seconds)

    def _solve_afresh(self) -> None:
        """Solve the current maze from scratch and take its values, policy and flags (the rows are current)."""
        st = self.store
        cells = np.flatnonzero(st.passable)
        st.save(np.arange(st.passable.size))
        mdp = GridMDP(st.maze(), st.rewards, st.dynamics, st.gamma)
        sol = self.solver.solve(mdp)
        st.values[cells, 0] = sol.values
        st.policy[cells, 0] = np.maximum(sol.policy, 0)
        st.improper[cells] = sol.unreachable if sol.unreachable.size else False
        st.improper &= ~st.terminal
        st.update_inside()

    def _upstream(self, seeds: np.ndarray) -> np.ndarray:
        st = self.store
        if seeds.size == 0:
            return seeds
        return pick("local", st.inside.size).upstream(st.succ, st.prob, st.width, st.n_actions, st.shape[1],
                                                      st.policy[:, 0], st.inside, st.improper, seeds, st.mark)

    def _certify(self, region: np.ndarray, seeds: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Take the states whose values provably stay out of ``region`` (see ``local.certify``), each given
        an action that keeps its value. Returns the rest of the region, to re-solve, and the ``seeds`` (changed
        states) taken out, whose changed rows may offer a better action.  # [n], [m] int64"""
        st, pi = self.store, self.solver
        st.save(region)
        st.mark[region] = True
        kept = pick("local", st.inside.size).certify(st.succ, st.prob, st.reward[:, :, 0], st.gamma, st.width,
                                                     st.n_actions, st.shape[1], st.values, st.policy, region, st.mark,
                                                     st.improper, pi.tie_tol, 0.5 * pi.theta)
        rest = region[st.mark[region]]
        st.mark[region] = False
        st.mark[seeds] = True
        changed_kept = np.sort(kept[st.mark[kept]])
        st.mark[seeds] = False
        return rest, changed_kept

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

    def _solve_region(self, region: np.ndarray) -> None:
        """Re-solve ``region`` with the values around it fixed, from the stored policy."""
        st = self.store
        st.save(region)
        sub = st.region_mdp(region)
        if not _leaves(sub) and st.gamma == 1.0:  # nothing in it reaches the goal or the values around it
            st.improper[region] = True
            st.values[region] = -np.inf
            st.update_inside(region)
            return
        # the stored policy where it is known; where a cell had no proper policy (walled in, just opened) its
        # action is stale, so the solver's goal-directed start takes over there (-1)
        start = np.concatenate([np.where(st.improper[region], -1, st.policy[region, 0]), np.full(2, -1)])
        # a region of a grid counts as the whole grid's work: a large grid's regions run compiled, not on the twins
        with expecting(-(-st.passable.size // max(1, region.size))):
            sol = self.solver.solve(sub, initial_policy=start)
        st.values[region, 0] = sol.values[:region.size]
        st.policy[region, 0] = np.maximum(sol.policy[:region.size], 0)
        st.improper[region] = sol.unreachable[:region.size] if _leaves(sub) else True
        st.update_inside(region)

    def _improve(self, states: np.ndarray) -> np.ndarray:
        """Greedy improvement of ``states`` (the solver's tie rule); returns those whose action changed."""
        st = self.store
        if states.size == 0:
            return states
        st.save(states)
        before = st.policy[states, 0].copy()
        pi = self.solver
        bellman = pick("bellman", st.inside.size)
        bellman.improve(st.indptr, st.succ, st.prob, st.reward, np.array([st.gamma]), st.values, st.policy, states,
                        pi.tie_tol, 0.5 * pi.theta, np.ones(1, dtype=bool), np.zeros(1, dtype=np.int64), np.zeros(1))
        return states[st.policy[states, 0] != before]

    def _may_cut(self, before: np.ndarray, after: np.ndarray) -> bool:
        """Whether changing terrain codes ``before`` to ``after`` may cut a route (a cell closed, a slip changed)."""
        st = self.store
        slip = st.dynamics.slip_by_code(st.legend)
        passable = np.array([t.passable for t in st.legend.terrains])
        return bool(np.any(passable[before] & ~passable[after]) or np.any(slip[before] != slip[after]))

    def _recompute_improper(self) -> None:
        st = self.store
        st.save(np.arange(st.passable.size))
        whole = CompactMDP(st.indptr, st.succ, st.prob, st.reward[:, :, 0], st.terminal, st.gamma)
        st.improper = st.passable & ~st.terminal & ~analyse(whole).proper
        st.update_inside()


def _leaves(sub: CompactMDP) -> bool:
    """Whether any outcome of the region's MDP reaches its terminal state."""
    n = sub.n_states - 2
    return bool(np.any(sub.succ[:sub.indptr[n * sub.n_actions]] == n))


def replan_solution(mdp: GridMDP, solution: Solution, changes: Mapping[Cell, str],
                    theta: float = 1e-6) -> tuple[GridMDP, Solution, ReplanReport]:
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
