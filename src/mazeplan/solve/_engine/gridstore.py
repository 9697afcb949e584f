"""A solved grid MDP kept per cell, so that changing a few cells' terrain rewrites a few rows.

:class:`GridStore` holds the model of every cell of the grid (walls too, as rows that stay put),
each row ``g * A + a`` (``g = r * W + c``) with :attr:`GridStore.width` outcome slots, and the values
and policy of the current solution. A changed cell changes the rows of its 3 x 3 neighbourhood; they
are rebuilt from a :class:`~mazeplan.mdp.grid.GridMDP` of a small window around it, so the grid's
rules live in one place. :meth:`GridStore.region_mdp` cuts out the problem on a set of cells with the
values around it held fixed, for a solver to re-solve.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from mazeplan.errors import MazeplanError
from mazeplan.maze import Cell, Maze
from mazeplan.mdp.compact import CompactMDP
from mazeplan.mdp.grid import GridMDP
from mazeplan.solve.solution import Solution

#: Margin of the window rebuilt around changed cells: rows within 1 of a change depend on cells
#: within 2 of it.
MARGIN = 2


class GridStore:
    """The model, values and policy of a solved :class:`GridMDP`, per cell (mutable).

    Args:
        mdp: The grid MDP that was solved.
        solution: Its (converged) solution.

    Attributes:
        succ, prob: Outcome slots of each row, ``width`` per row.  # [H * W * A * width]
        reward: Expected reward of each row.  # [H * W, A, 1]
        values: Values (0 on walls and the goal, -inf where improper at gamma = 1).  # [H * W, 1]
        policy: Actions (0 where none is meaningful).  # [H * W, 1] int64
        passable, improper: Cells that can be entered; passable non-goal cells with no proper policy.  # [H * W] bool
        inside: See :meth:`update_inside`.  # [H * W] bool
    """

    def __init__(self, mdp: GridMDP, solution: Solution) -> None:
        self.rewards, self.dynamics, self.gamma = mdp.rewards, mdp.dynamics, mdp.gamma
        self.terrain = np.array(mdp.maze.terrain, copy=True)
        self.start, self.goal, self.legend, self.name = mdp.maze.start, mdp.maze.goal, mdp.maze.legend, mdp.maze.name
        h, w = self.terrain.shape
        n, a = h * w, mdp.n_actions
        self.n_actions = a
        slips = self.dynamics.slip_by_code(self.legend)
        table = self.dynamics.outcome_table()
        self.width = 1 + int((table > 0).sum(axis=1).max()) if np.any(slips > 0) else 1
        dtype = np.int32 if n * a * self.width < 2**31 - 1 else np.int64
        self.indptr = np.arange(0, n * a * self.width + 1, self.width, dtype=np.int64)
        self.succ = np.repeat(np.arange(n, dtype=dtype), a * self.width)
        self.prob = np.zeros(n * a * self.width)
        self.reward = np.zeros((n, a, 1))
        self.terminal = np.zeros(n, dtype=bool)
        self.terminal[self.flat(self.goal)] = True
        self._passable_code = np.array([t.passable for t in self.legend.terrains], dtype=bool)
        self.passable = self._passable_code[self.terrain].ravel()
        cells = np.flatnonzero(self.passable)
        self._write_rows(mdp.compact(), cells, np.arange(cells.size), None)
        self.values = np.zeros((n, 1))
        self.values[cells, 0] = solution.values
        self.policy = np.zeros((n, 1), dtype=np.int64)
        self.policy[cells, 0] = np.maximum(solution.policy, 0)
        self.improper = np.zeros(n, dtype=bool)
        self.improper[cells] = solution.unreachable if solution.unreachable.size else False
        self.improper &= ~self.terminal
        self.inside = np.zeros(n, dtype=bool)
        self.update_inside()
        self.mark = np.zeros(n, dtype=bool)  # scratch of the searches
        self.local = np.full(n, -1, dtype=np.int64)  # scratch of region_mdp

    @property
    def shape(self) -> tuple[int, int]:
        """(rows, cols) of the grid."""
        return self.terrain.shape  # type: ignore[return-value]

    def flat(self, cell: Cell) -> int:
        """The store's index of a cell."""
        return int(cell[0]) * self.terrain.shape[1] + int(cell[1])

    def update_inside(self, cells: np.ndarray | None = None) -> None:
        """Recompute :attr:`inside` (on ``cells``, default everywhere): the cells whose values are finite
        and may be improved: passable, not the goal, proper at gamma = 1."""
        at = slice(None) if cells is None else cells
        live = self.passable[at] & ~self.terminal[at]
        self.inside[at] = live & ~self.improper[at] if self.gamma == 1.0 else live

    def maze(self) -> Maze:
        """The current maze."""
        return Maze(self.terrain, self.start, self.goal, self.legend, self.name)

    def codes_of(self, changes: Mapping[Cell, str]) -> dict[int, int]:
        """``changes`` (cell -> terrain name) as store index -> terrain code, only the cells that
        change; a clear error for a cell off the grid, the start or goal, or an unknown terrain."""
        h, w = self.shape
        out: dict[int, int] = {}
        for cell, name in changes.items():
            try:
                r, c = (int(x) for x in cell)
            except (TypeError, ValueError):
                raise MazeplanError(f"a changed cell must be (row, col), got {cell!r}") from None
            if not (0 <= r < h and 0 <= c < w):
                raise MazeplanError(f"changed cell {(r, c)} is outside the {h} x {w} grid")
            if (r, c) in (self.start, self.goal):
                raise MazeplanError(f"changed cell {(r, c)} is the {'start' if (r, c) == self.start else 'goal'}; "
                                    "replanning keeps the start and the goal")
            code = self.legend.code(str(name))
            if code != self.terrain[r, c]:
                out[r * w + c] = code
        return out

    def apply(self, codes: Mapping[int, int]) -> np.ndarray:
        """Set the terrain of the cells of ``codes`` (index -> code) and rebuild the rows they change.
        Returns the passable non-goal cells whose rows were rebuilt, ascending.  # [n] int64"""
        if not codes:
            return np.zeros(0, dtype=np.int64)
        h, w = self.shape
        index = np.fromiter(codes.keys(), dtype=np.int64)
        self.terrain.reshape(-1)[index] = np.fromiter(codes.values(), dtype=self.terrain.dtype)
        self.passable[index] = self._passable_code[self.terrain.reshape(-1)[index]]
        walled = index[~self.passable[index]]
        if walled.size:  # a wall's rows stay put and earn nothing; it has no value
            self._clear_rows(walled)
            self.reward[walled] = 0.0
            self.values[walled] = 0.0
            self.policy[walled] = 0
            self.improper[walled] = False
        rebuilt = [self._rebuild(group) for group in _clusters(np.column_stack([index // w, index % w]))]
        cells = np.unique(np.concatenate(rebuilt))
        opened = index[self.passable[index]]
        self.values[opened] = -np.inf if self.gamma == 1.0 else 0.0  # unknown until solved
        self.improper[opened] = self.gamma == 1.0
        self.update_inside(index)
        return cells[self.passable[cells] & ~self.terminal[cells]]

    def _rebuild(self, cells: np.ndarray) -> np.ndarray:
        """Rewrite the rows of the passable cells within 1 of ``cells`` [k, 2] from a window's GridMDP;
        returns their store indices."""
        h, w = self.shape
        r0, c0 = np.maximum(cells.min(axis=0) - MARGIN, 0)
        r1, c1 = np.minimum(cells.max(axis=0) + MARGIN + 1, (h, w))
        window = self.terrain[r0:r1, c0:c1]
        near = np.zeros(window.shape, dtype=bool)
        for dr in (-1, 0, 1):
            for dc in (-1, 0, 1):
                rr, cc = cells[:, 0] - r0 + dr, cells[:, 1] - c0 + dc
                ok = (rr >= 0) & (rr < window.shape[0]) & (cc >= 0) & (cc < window.shape[1])
                near[rr[ok], cc[ok]] = True
        open_ = self._passable_code[window]
        goal = (self.goal[0] - r0, self.goal[1] - c0)
        fake = None
        if not (0 <= goal[0] < window.shape[0] and 0 <= goal[1] < window.shape[1]):
            spare = np.argwhere(open_ & ~near)
            if spare.size == 0:  # no cell to hold the window's goal: rebuild every row
                everything = np.flatnonzero(self.passable)
                self._write_rows(GridMDP(self.maze(), self.rewards, self.dynamics, self.gamma).compact(), everything,
                                 np.arange(everything.size), None)
                return everything
            goal = fake = (int(spare[0, 0]), int(spare[0, 1]))
        sub = GridMDP(Maze(window, goal, goal, self.legend, "window"), self.rewards, self.dynamics, self.gamma)
        wanted = (near & open_)[sub.maze.passable]
        cells_of = (sub.cells[:, 0] + r0) * w + sub.cells[:, 1] + c0
        self._write_rows(sub.compact(), cells_of, np.flatnonzero(wanted), None if fake is None else sub.state_of(fake))
        return cells_of[wanted]

    def _clear_rows(self, cells: np.ndarray) -> None:
        a, w = self.n_actions, self.width
        slots = (cells[:, None] * (a * w) + np.arange(a * w)).ravel()
        self.succ[slots] = np.repeat(cells, a * w)
        self.prob[slots] = 0.0

    def _write_rows(self, m: CompactMDP, cells_of: np.ndarray, states: np.ndarray, fake_goal: int | None) -> None:
        """Copy the rows of ``m``'s ``states`` to the store (``cells_of``: store index of each of ``m``'s
        states); moves into ``fake_goal``, a window's stand-in goal, lose the goal bonus again."""
        a, w = self.n_actions, self.width
        cells = cells_of[states]
        self._clear_rows(cells)
        rows = (states[:, None] * a + np.arange(a)).ravel()
        starts = m.indptr[rows].astype(np.int64)
        counts = (m.indptr[rows + 1] - m.indptr[rows]).astype(np.int64)
        first = np.cumsum(counts) - counts
        step = np.arange(int(counts.sum())) - np.repeat(first, counts)
        src = np.repeat(starts, counts) + step
        dest = np.repeat((cells[:, None] * a + np.arange(a)).ravel() * w, counts) + step
        self.succ[dest] = cells_of[m.succ[src]]
        self.prob[dest] = m.prob[src]
        reward = m.reward[states].copy()
        if fake_goal is not None and self.rewards.goal:
            into = np.zeros(rows.size)
            np.add.at(into, np.repeat(np.arange(rows.size), counts), np.where(m.succ[src] == fake_goal, m.prob[src], 0))
            reward -= self.rewards.goal * into.reshape(-1, a)
        self.reward[cells, :, 0] = reward

    def region_mdp(self, region: np.ndarray) -> CompactMDP:
        """The MDP on the cells of ``region`` (ascending) with every value outside it held fixed: state
        i is ``region[i]``; an outcome leaving the region goes to state n (terminal), its value folded
        into the reward, or, into a cell with no proper policy, to state n + 1 (a trap that stays put,
        worth 0: its value is folded in; at gamma = 1, where that cell's value is -inf, it loses 1 a step)."""
        n, a, w = region.size, self.n_actions, self.width
        local = self.local
        local[region] = np.arange(n)
        slots = ((region[:, None] * a + np.arange(a)).ravel()[:, None] * w + np.arange(w)).ravel()
        succ, prob = self.succ[slots].astype(np.int64), self.prob[slots]
        keep = prob > 0
        row = np.repeat(np.arange(n * a), w)[keep]
        succ, prob = succ[keep], prob[keep]
        target = local[succ]
        local[region] = -1
        out = target < 0
        trap = out & self.improper[succ]
        value = np.where(out & ~trap, self.values[succ, 0], 0.0)
        if self.gamma < 1.0:
            value = np.where(trap, self.values[succ, 0], value)
        reward = self.reward[region, :, 0].reshape(-1) + self.gamma * np.bincount(row, prob * value, minlength=n * a)
        target = np.where(trap, n + 1, np.where(out, n, target))
        indptr = np.zeros(n * a + 2 * a + 1, dtype=np.int64)
        np.cumsum(np.bincount(row, minlength=n * a), out=indptr[1:n * a + 1])
        indptr[n * a + 1:] = indptr[n * a] + np.arange(1, 2 * a + 1)
        terminal = np.zeros(n + 2, dtype=bool)
        terminal[n] = True
        trap_reward = np.full(a, -1.0 if self.gamma == 1.0 else 0.0)  # at gamma 1 the trap state is improper
        targets = np.concatenate([target, np.repeat([n, n + 1], a)])
        return CompactMDP(indptr, targets, np.concatenate([prob, np.ones(2 * a)]),
                          np.concatenate([reward, np.zeros(a), trap_reward]).reshape(-1, a), terminal, self.gamma)

    def solution(self, seconds: float, rounds: int) -> tuple[GridMDP, Solution]:
        """The current maze's GridMDP and the stored solution in its state order."""
        mdp = GridMDP(self.maze(), self.rewards, self.dynamics, self.gamma)
        cells = np.flatnonzero(self.passable)
        policy = self.policy[cells, 0].copy()
        unreachable = self.improper[cells].copy()
        policy[self.terminal[cells]] = -1
        if self.gamma == 1.0:
            policy[unreachable] = -1
        return mdp, Solution(self.values[cells, 0].copy(), policy, rounds, 0, np.zeros(0), True, seconds, unreachable,
                             "replan")


def _clusters(cells: np.ndarray) -> list[np.ndarray]:
    """``cells`` [k, 2] split into groups rebuilt in one window each: a cell joins the group whose box,
    widened by the window's margins, holds it (cells a window apart share one window)."""
    groups: list[list[int]] = []
    boxes: list[list[int]] = []
    reach = 2 * MARGIN + 1
    for i in np.lexsort((cells[:, 1], cells[:, 0])):
        r, c = int(cells[i, 0]), int(cells[i, 1])
        for g, box in zip(groups, boxes):
            if box[0] - reach <= r <= box[1] + reach and box[2] - reach <= c <= box[3] + reach:
                g.append(int(i))
                box[:] = [min(box[0], r), max(box[1], r), min(box[2], c), max(box[3], c)]
                break
        else:
            groups.append([int(i)])
            boxes.append([r, r, c, c])
    return [cells[g] for g in groups]
