"""A solved grid MDP kept per cell, so that changing a few cells' terrain rewrites a few rows.

:class:`GridStore` holds the model of every cell of the grid (walls too, as rows that stay put),
each row ``g * A + a`` (``g = r * W + c``) with :attr:`GridStore.width` outcome slots, and the values
and policy of the current solution. A changed cell changes the rows of its 3 x 3 neighbourhood; they
are rebuilt from one :class:`~mazeplan.mdp.grid.GridMDP` of small windows around the changes, so the grid's
rules live in one place. Undo is a journal of what each change overwrote (:meth:`GridStore.save`). The region
solve (:mod:`mazeplan.replanning._region`) reads and writes the arrays in place.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from mazeplan._kernels import pick
from mazeplan.errors import MazeplanError
from mazeplan.maze import Cell, Maze
from mazeplan.mdp.compact import CompactMDP
from mazeplan.mdp.grid import GridMDP
from mazeplan.solve.solution import Solution
from mazeplan.values import is_number

#: Margin of the window rebuilt around changed cells: rows within 1 of a change depend on cells
#: within 2 of it.
MARGIN = 2

#: Rows of the grid whose model is built at a time when a slippery maze's store is set up.
BAND = 64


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
        passable, improper: Cells that can be entered; passable non-goal cells with no proper policy (and,
            between :meth:`apply` and the re-solve, the cells it set, whose flag is not known yet).  # [H * W] bool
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
        self.indptr = np.arange(0, n * a * self.width + 1, self.width, dtype=dtype)
        self.succ = np.empty(n * a * self.width, dtype=dtype)
        self.prob = np.empty(n * a * self.width)
        self.reward = np.zeros((n, a, 1))
        self.terminal = np.zeros(n, dtype=bool)
        self.terminal[self.flat(self.goal)] = True
        self._passable_code = np.array([t.passable for t in self.legend.terrains], dtype=bool)
        self.passable = self._passable_code[self.terrain].ravel()
        cells = np.flatnonzero(self.passable)
        self._clear_rows(np.flatnonzero(~self.passable))
        self._fill(mdp, cells)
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
        self.local = np.full(n, -1, dtype=dtype)  # scratch of the region cut-out (_region.region_mdp)
        self._journal: list[list[np.ndarray]] | None = None  # see journal()

    def journal(self) -> None:
        """Start a new undo journal: :meth:`save` records there, :meth:`rollback` restores it."""
        self._journal = []

    def save(self, cells: np.ndarray, rows: bool = False) -> None:
        """Record the values, policy and flags of ``cells`` (with ``rows``: also their terrain and rows) in the
        undo journal, before they change."""
        if self._journal is None:
            return
        cells = np.array(cells, dtype=np.int64)
        entry = [cells, self.values[cells].copy(), self.policy[cells].copy(), self.improper[cells].copy(),
                 self.inside[cells].copy()]
        if rows:
            slots = (cells[:, None] * (self.n_actions * self.width) + np.arange(self.n_actions * self.width)).ravel()
            entry += [self.terrain.reshape(-1)[cells].copy(), self.passable[cells].copy(), slots,
                      self.succ[slots].copy(), self.prob[slots].copy(), self.reward[cells].copy()]
        self._journal.append(entry)

    def rollback(self) -> None:
        """Restore what the undo journal recorded, newest first, and close it."""
        for entry in reversed(self._journal or []):
            cells = entry[0]
            self.values[cells], self.policy[cells], self.improper[cells], self.inside[cells] = entry[1:5]
            if len(entry) > 5:
                self.terrain.reshape(-1)[cells], self.passable[cells], slots = entry[5:8]
                self.succ[slots], self.prob[slots], self.reward[cells] = entry[8:]
        self._journal = None

    @property
    def shape(self) -> tuple[int, int]:
        """(rows, cols) of the grid."""
        return self.terrain.shape  # type: ignore[return-value]

    def flat(self, cell: Cell) -> int:
        """The store's index of a cell (trusted: see :meth:`index_of` for a user's)."""
        return int(cell[0]) * self.terrain.shape[1] + int(cell[1])

    def index_of(self, cell: object, what: str = "cell") -> int:
        """The store's index of a user's cell: a clear error unless it is (row, col), two whole numbers on the grid
        (``(1.5, 2)`` is refused, not truncated)."""
        h, w = self.shape
        r: Any = None
        c: Any = None
        try:
            r, c = cell  # type: ignore[misc]
            ok = is_number(r) and is_number(c) and r == int(r) and c == int(c)
        except (TypeError, ValueError, OverflowError):
            ok = False
        if not ok:
            raise MazeplanError(f"{what} must be (row, col), two whole numbers; got {cell!r}")
        if not (0 <= r < h and 0 <= c < w):
            raise MazeplanError(f"{what} {(int(r), int(c))} is outside the {h} x {w} grid")
        return int(r) * w + int(c)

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
        if not isinstance(changes, Mapping):
            raise MazeplanError("changes must be a mapping of cell -> terrain name, e.g. {(3, 4): 'wall'}; got a "
                                f"{type(changes).__name__}")
        w = self.shape[1]
        out: dict[int, int] = {}
        for cell, name in changes.items():
            g = self.index_of(cell, "changed cell")
            r, c = divmod(g, w)
            if (r, c) in (self.start, self.goal):
                raise MazeplanError(f"changed cell {(r, c)} is the {'start' if (r, c) == self.start else 'goal'}; "
                                    "replanning keeps the start and the goal")
            if not isinstance(name, str):
                raise MazeplanError(f"changed cell {(r, c)}: a terrain name must be a string, got {name!r}")
            code = self.legend.code(name)
            if code != self.terrain[r, c]:
                out[r * w + c] = code
        return out

    def apply(self, codes: Mapping[int, int]) -> tuple[np.ndarray, np.ndarray]:
        """Set the terrain of the cells of ``codes`` (index -> code) and rebuild the rows they change.

        Returns the passable non-goal cells whose rows were rebuilt, ascending, in two parts: the seeds, whose
        value may change (the row of their stored action changed, or they changed, or they have no proper
        policy), and the rest, whose stored action's row is the same as before, so that their value holds
        while the values downstream do; only another action, whose row changed, may now do better there
        (LPA*'s rule: a state whose one-step look-ahead is unchanged is not expanded).  # [n], [m] int64"""
        empty = np.zeros(0, dtype=np.int64)
        if not codes:
            return empty, empty
        h, w = self.shape
        index = np.fromiter(codes.keys(), dtype=np.int64)
        around = np.unique(_around(index, h, w))  # the rows rebuilt are those of the cells within 1
        self.save(around, rows=True)
        before = self._policy_rows(around)
        self.terrain.reshape(-1)[index] = np.fromiter(codes.values(), dtype=self.terrain.dtype)
        self.passable[index] = self._passable_code[self.terrain.reshape(-1)[index]]
        walled = index[~self.passable[index]]
        if walled.size:  # a wall's rows stay put and earn nothing; it has no value
            self._clear_rows(walled)
            self.reward[walled] = 0.0
            self.values[walled] = 0.0
            self.policy[walled] = 0
            self.improper[walled] = False
        self._rebuild(_clusters(np.column_stack([index // w, index % w])))
        opened = index[self.passable[index]]
        self.values[opened] = -np.inf if self.gamma == 1.0 else 0.0  # unknown until solved
        self.improper[opened] = True  # (at any gamma) so that the first region re-solves them, never certifies them
        self.update_inside(index)
        live = self.passable[around] & ~self.terminal[around]
        same = live & ~self.improper[around]
        after = self._policy_rows(around)
        same &= np.all(before[0] == after[0], axis=1) & np.all(before[1] == after[1], axis=1) & (before[2] == after[2])
        return around[live & ~same], around[same]

    def _policy_rows(self, cells: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The outcome slots (successors, probabilities) and reward of the row of each cell's stored action.
        # [n, width], [n, width], [n]"""
        rows = cells * self.n_actions + self.policy[cells, 0]
        slots = rows[:, None] * self.width + np.arange(self.width)
        return self.succ[slots], self.prob[slots], self.reward.reshape(-1)[rows]

    def _rebuild(self, groups: list[np.ndarray]) -> None:
        """Rewrite the rows of the passable cells within 1 of each group's cells ([k, 2] each) from one GridMDP
        of all their windows, stacked with a wall between them (a move never crosses it, and a blocked move is
        the same at a wall as at the border). The goal is the maze's where a
        window holds it (the groups whose windows hold it are merged into one first: otherwise the goal of all
        but one would be a plain cell, its reward lost), else a stand-in cell walled off in the last row, which no
        move enters."""
        h, w = self.shape
        if self._passable_code.all():  # no terrain to wall the windows off with: rebuild every row
            everything = np.flatnonzero(self.passable)
            whole = GridMDP(self.maze(), self.rewards, self.dynamics, self.gamma).compact()
            self._write_rows(whole, everything, np.arange(everything.size))
            return
        boxes = [self._box(cells) for cells in groups]
        holding = [k for k, box in enumerate(boxes) if self._holds_goal(box)]
        if len(holding) > 1:  # one window holds the goal (the windows' GridMDP has one): the groups merge
            merged = np.concatenate([groups[k] for k in holding])
            groups = [g for k, g in enumerate(groups) if k not in holding] + [merged]
            boxes = [b for k, b in enumerate(boxes) if k not in holding] + [self._box(merged)]
        masks = []
        for cells, (r0, r1, c0, c1) in zip(groups, boxes):
            mask = np.zeros((r1 - r0, c1 - c0), dtype=bool)
            for dr in (-1, 0, 1):
                for dc in (-1, 0, 1):
                    rr, cc = cells[:, 0] + dr, cells[:, 1] + dc
                    ok = (rr >= r0) & (rr < r1) & (cc >= c0) & (cc < c1)
                    mask[rr[ok] - r0, cc[ok] - c0] = True
            masks.append(mask)
        self._write_windows(boxes, masks)

    def _write_windows(self, boxes: list[tuple[int, int, int, int]], masks: list[np.ndarray]) -> None:
        """Rewrite the rows of the passable cells where ``masks`` (one per window, its shape) are set, from one
        GridMDP of the windows stacked (see :meth:`_rebuild`; at most one window holds the goal)."""
        w = self.shape[1]
        offsets = np.cumsum([0] + [r1 - r0 + 1 for r0, r1, _, _ in boxes])
        wall = int(np.flatnonzero(~self._passable_code)[0])
        width = max(c1 - c0 for _, _, c0, c1 in boxes) + 2
        grid = np.full((int(offsets[-1]) + 1, width), wall, dtype=self.terrain.dtype)
        near = np.zeros(grid.shape, dtype=bool)
        origin = np.full(grid.shape, -1, dtype=np.int64)  # store index of each stacked cell
        goal = (grid.shape[0] - 1, 0)
        grid[goal] = int(np.flatnonzero(self._passable_code)[0])
        for mask, (r0, r1, c0, c1), top in zip(masks, boxes, offsets):
            grid[top:top + r1 - r0, :c1 - c0] = self.terrain[r0:r1, c0:c1]
            origin[top:top + r1 - r0, :c1 - c0] = np.arange(r0, r1)[:, None] * w + np.arange(c0, c1)
            near[top:top + r1 - r0, :c1 - c0] = mask
            if self._holds_goal((r0, r1, c0, c1)):
                goal = (int(top + self.goal[0] - r0), int(self.goal[1] - c0))
        sub = GridMDP(Maze(grid, goal, goal, self.legend, "windows"), self.rewards, self.dynamics, self.gamma)
        cells_of = origin[sub.cells[:, 0], sub.cells[:, 1]]
        wanted = np.flatnonzero(near[sub.cells[:, 0], sub.cells[:, 1]])
        self._write_rows(sub.compact(), cells_of, wanted)

    def _fill(self, mdp: GridMDP, cells: np.ndarray) -> None:
        """Write the rows of every passable cell (``cells``, those of ``mdp``'s states): a deterministic maze's
        from ``mdp``'s own model in one go (its moves are the plan's, kept from tracing its path), a slippery
        one's :data:`BAND` rows of the grid at a time (each band's window widened by the margin), as the
        temporaries of its outcome lists would be as large as the store itself."""
        h, w = self.shape
        if self.width == 1 or self._passable_code.all():
            self._write_rows(mdp.compact(), cells, np.arange(cells.size))
            return
        for r0 in range(0, h, BAND):
            r1 = min(h, r0 + BAND)
            box = (max(r0 - MARGIN, 0), min(r1 + MARGIN, h), 0, w)
            mask = np.zeros((box[1] - box[0], w), dtype=bool)
            mask[r0 - box[0]:r1 - box[0]] = True
            self._write_windows([box], [mask])

    def _box(self, cells: np.ndarray) -> tuple[int, int, int, int]:
        """The window (r0, r1, c0, c1, half open) of a group of cells [k, 2]: their box widened by the margin."""
        h, w = self.shape
        r0, c0 = np.maximum(cells.min(axis=0) - MARGIN, 0)
        r1, c1 = np.minimum(cells.max(axis=0) + MARGIN + 1, (h, w))
        return int(r0), int(r1), int(c0), int(c1)

    def _holds_goal(self, box: tuple[int, int, int, int]) -> bool:
        r0, r1, c0, c1 = box
        return r0 <= self.goal[0] < r1 and c0 <= self.goal[1] < c1

    def _clear_rows(self, cells: np.ndarray) -> None:
        pick("local", self.passable.size).clear_rows(cells.astype(np.int64), self.n_actions, self.width, self.succ,
                                                     self.prob)

    def _write_rows(self, m: CompactMDP, cells_of: np.ndarray, states: np.ndarray) -> None:
        """Copy the rows of ``m``'s ``states`` to the store (``cells_of``: store index of each of ``m``'s states)."""
        cells_of = cells_of.astype(np.int64, copy=False)
        states = states.astype(np.int64, copy=False)
        pick("local", self.passable.size).write_rows(m.indptr, m.succ, m.prob, cells_of, states, self.n_actions,
                                                     self.width, self.succ, self.prob)
        self.reward[cells_of[states], :, 0] = m.reward[states]

    def greedy(self, start: Cell) -> tuple[list[Cell], list[int], str]:
        """The intended moves of the stored policy from ``start`` (the rule of :func:`~mazeplan.rollout.greedy_path`:
        no action or a blocked move is a dead end, a cell visited twice a loop): its cells, actions and why it
        stops. O(the path): the moves are found on the grid, not built for the whole maze."""
        h, w = self.shape
        moves = self.dynamics.moves
        r, c = start
        cells, actions, seen = [(r, c)], list[int](), {(r, c)}
        limit = int(np.count_nonzero(self.passable))
        while len(actions) < limit:
            g = r * w + c
            if self.terminal[g]:
                return cells, actions, "goal"
            a = -1 if self.improper[g] and self.gamma == 1.0 else int(self.policy[g, 0])
            dr, dc = moves[a] if a >= 0 else (0, 0)
            rr, cc = r + dr, c + dc
            if a < 0 or not self._open(rr, cc) or (dr and dc and not (self._open(rr, c) and self._open(r, cc))):
                return cells, actions, "dead_end"
            r, c = rr, cc
            cells.append((r, c))
            actions.append(a)
            if self.terminal[r * w + c]:
                return cells, actions, "goal"
            if (r, c) in seen:
                return cells, actions, "loop"
            seen.add((r, c))
        return cells, actions, "max_steps"

    def _open(self, r: int, c: int) -> bool:
        h, w = self.shape
        return 0 <= r < h and 0 <= c < w and bool(self.passable[r * w + c])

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


def _around(cells: np.ndarray, h: int, w: int) -> np.ndarray:
    """The cells (store indices) within 1 of ``cells`` on an h x w grid, with repeats.  # [m] int64"""
    r, c = cells // w, cells % w
    d = np.arange(-1, 2)
    rr = np.broadcast_to(r[:, None, None] + d[:, None], (cells.size, 3, 3)).ravel()
    cc = np.broadcast_to(c[:, None, None] + d[None, :], (cells.size, 3, 3)).ravel()
    ok = (rr >= 0) & (rr < h) & (cc >= 0) & (cc < w)
    return rr[ok] * w + cc[ok]
