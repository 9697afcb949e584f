"""GridMDP: a maze under a reward policy and dynamics, as an implicit MDP.

States are the passable cells in row-major order; actions are the moves of the dynamics.
Nothing here is S x S: each (state, action) has at most A outcomes.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from mazeplan.dynamics import Dynamics
from mazeplan.errors import MazeplanError
from mazeplan.maze import Cell, Maze
from mazeplan.mdp.compact import CompactMDP, check_gamma
from mazeplan.rewards import RewardPolicy
from mazeplan.values import is_number


@dataclass(frozen=True, eq=False)
class GridMoves:
    """Where each move lands, independent of rewards.

    Attributes:
        target: State reached by moving in direction b from state s (s itself if blocked).  # [S, A] int64
        blocked: Whether that move hits a wall, the border or a corner.  # [S, A] bool
    """

    target: np.ndarray  # [S, A]
    blocked: np.ndarray  # [S, A]


@dataclass(frozen=True, eq=False)
class GridMDP:
    """A maze as an MDP.

    A move into a wall or off the map stays in place and earns ``step * length + wall_bump``.
    Entering a cell earns ``step * length`` plus the penalty of its terrain; entering the goal
    also earns ``goal``. The goal is terminal (value 0). On a cell with slip p the intended move
    happens with probability 1 - p, else it is deflected (see :class:`Dynamics`).

    Example:
        >>> from mazeplan.formats.text import parse_text
        >>> mdp = GridMDP(parse_text("S.G"), gamma=1.0)
        >>> mdp.n_states, mdp.n_actions
        (3, 4)
    """

    maze: Maze
    rewards: RewardPolicy = field(default_factory=RewardPolicy)
    dynamics: Dynamics = field(default_factory=Dynamics)
    gamma: float = 0.95

    def __post_init__(self) -> None:
        object.__setattr__(self, "gamma", check_gamma(self.gamma))
        self.rewards.entry_rewards(self.maze.legend)
        self.dynamics.slip_by_code(self.maze.legend)

    @property
    def n_actions(self) -> int:
        """Number of actions A (4 or 8)."""
        return self.dynamics.connectivity

    @cached_property
    def state_index(self) -> np.ndarray:
        """State of each cell, -1 for impassable cells.  # [H, W] int32 (int64 past 2**31 cells)"""
        passable = self.maze.passable
        dtype = np.int32 if passable.size < 2**31 - 1 else np.int64
        index = np.full(passable.shape, -1, dtype=dtype)
        index[passable] = np.arange(int(np.count_nonzero(passable)), dtype=dtype)
        return index

    @cached_property
    def cells(self) -> np.ndarray:
        """(row, col) of each state.  # [S, 2] int64"""
        return np.argwhere(self.maze.passable).astype(np.int64)

    @cached_property
    def n_states(self) -> int:
        """Number of states S (passable cells)."""
        return int(np.count_nonzero(self.maze.passable))

    def state_of(self, cell: Cell) -> int:
        """State index of a passable cell (row, col), or a clear error for any other value."""
        h, w = self.state_index.shape
        try:
            r, c = cell
            inside = is_number(r) and is_number(c) and r == int(r) and c == int(c) and 0 <= r < h and 0 <= c < w
        except (TypeError, ValueError):
            inside = False
        if not inside:
            raise MazeplanError(f"cell {cell!r} is not a (row, col) inside the {h} x {w} maze")
        s = int(self.state_index[int(r), int(c)])
        if s < 0:
            raise MazeplanError(f"cell {(int(r), int(c))} is not passable")
        return s

    def cell_of(self, state: int) -> Cell:
        """(row, col) of a state."""
        r, c = self.cells[state]
        return (int(r), int(c))

    @property
    def start_state(self) -> int:
        """State of the maze's start."""
        return self.state_of(self.maze.start)

    @property
    def goal_state(self) -> int:
        """State of the maze's goal."""
        return self.state_of(self.maze.goal)

    def to_grid(self, per_state: np.ndarray, fill: float = np.nan) -> np.ndarray:
        """Scatter a per-state array onto the grid, ``fill`` on impassable cells.  # [H, W]"""
        grid = np.full(self.maze.shape, fill, dtype=np.result_type(per_state, type(fill)))
        grid[self.maze.passable] = per_state
        return grid

    @cached_property
    def moves(self) -> GridMoves:
        """Landing state of every move from every state (built per direction on the grid, no [S, 2] temporaries)."""
        index = self.state_index
        passable = self.maze.passable
        h, w = passable.shape
        padded = np.full((h + 2, w + 2), -1, dtype=index.dtype)
        padded[1:-1, 1:-1] = index

        def shifted(dr: int, dc: int) -> np.ndarray:
            return padded[1 + dr:1 + dr + h, 1 + dc:1 + dc + w][passable]  # [S]

        own = np.arange(self.n_states, dtype=index.dtype)
        target = np.empty((self.n_states, self.n_actions), dtype=index.dtype)
        blocked = np.empty((self.n_states, self.n_actions), dtype=bool)
        for b, (dr, dc) in enumerate(self.dynamics.moves):
            t = shifted(dr, dc)
            ok = t >= 0
            if dr and dc:  # no corner cutting: both straight neighbours must be open
                ok &= (shifted(dr, 0) >= 0) & (shifted(0, dc) >= 0)
            target[:, b] = np.where(ok, t, own)
            blocked[:, b] = ~ok
        return GridMoves(target, blocked)

    @cached_property
    def state_slip(self) -> np.ndarray:
        """Slip probability of each state.  # [S] float64"""
        slip_code = self.dynamics.slip_by_code(self.maze.legend)
        return slip_code[self.maze.terrain[self.maze.passable]]

    @cached_property
    def landing_terrain(self) -> np.ndarray:
        """Terrain code of the cell each move enters, -1 for a blocked move.  # [S, A] int16"""
        moves = self.moves
        codes = self.maze.terrain[self.maze.passable].astype(np.int16)[moves.target]
        codes[moves.blocked] = -1
        return codes

    def move_rewards(self, rewards: RewardPolicy | None = None) -> np.ndarray:
        """Reward of actually moving in direction b from state s (not the expectation over slip).  # [S, A]"""
        policy = self.rewards if rewards is None else rewards
        entry = np.asarray(policy.entry_rewards(self.maze.legend), dtype=np.float64)
        table = np.append(entry, policy.wall_bump)  # code -1, a bump, indexes the end
        r = policy.step * self.dynamics.lengths[None, :] + np.take(table, self.landing_terrain)
        r.flat[self._into_goal] += policy.goal
        return r

    @cached_property
    def _into_goal(self) -> np.ndarray:
        """Flat [S, A] positions of the moves that enter the goal.  # [n] int64"""
        return np.flatnonzero((self.moves.target == self.goal_state) & ~self.moves.blocked)

    @cached_property
    def outcome_probs(self) -> np.ndarray:
        """Probability that action a moves in direction b from state s.  # [S, A, A]

        Dense and S * A * A floats: for small mazes and rollouts. The solvers use :meth:`compact`,
        which never builds it.
        """
        slip = self.state_slip
        eye = np.eye(self.n_actions)
        table = self.dynamics.outcome_table()
        return (1.0 - slip)[:, None, None] * eye[None] + slip[:, None, None] * table[None]

    @cached_property
    def is_stochastic(self) -> bool:
        """Whether any move can go astray."""
        return bool(np.any(self.state_slip > 0))

    def expected_rewards(self, rewards: RewardPolicy | None = None) -> np.ndarray:
        """Expected reward of action a in state s (0 in the terminal goal).  # [S, A]"""
        move = self.move_rewards(rewards)
        if self.is_stochastic:
            slip = self.state_slip
            table = self.dynamics.outcome_table()
            r = (1.0 - slip)[:, None] * move
            for a in range(self.n_actions):
                r[:, a] += slip * (move @ table[a])
        else:
            r = move
        r[self.goal_state] = 0.0
        return r

    def compact(self, rewards: RewardPolicy | None = None, gamma: float | None = None) -> CompactMDP:
        """The compact form for the solvers (optionally under another reward policy or gamma).

        Built per direction from the move targets: a deterministic cell has one outcome per
        action, a slippery one the intended move plus its deflections. Successors and row starts
        are int32 (int64 past 2**31).
        """
        kept = set(self.__dict__)
        s_count, a_count = self.n_states, self.n_actions
        terminal = np.zeros(s_count, dtype=bool)
        terminal[self.goal_state] = True
        target = self.moves.target
        succ_dtype = np.int32 if s_count < 2**31 - 1 else np.int64
        if self.is_stochastic:
            indptr, succ_flat, prob_flat = _slip_outcomes(target, self.state_slip, self.dynamics.outcome_table(),
                                                          succ_dtype)
        else:
            indptr = np.arange(s_count * a_count + 1, dtype=np.int64)
            succ_flat = target.astype(succ_dtype).ravel()
            prob_flat = np.ones(s_count * a_count)
        if indptr[-1] < 2**31 - 1:  # int32 row starts: 200 MB less at 4096 x 4096
            indptr = indptr.astype(np.int32)
        compact = CompactMDP(indptr, succ_flat, prob_flat, self.expected_rewards(rewards), terminal,
                             self.gamma if gamma is None else check_gamma(gamma))
        for name in ("moves", "landing_terrain", "state_slip", "_into_goal"):
            if name not in kept:  # the move tables built for it go with it (450 MB at 4096 x 4096)
                self.__dict__.pop(name, None)
        return compact

    def to_tabular(self):  # type: ignore[no-untyped-def]
        """This MDP as a :class:`~mazeplan.mdp.tabular.TabularMDP` (sparse transitions)."""
        from mazeplan.mdp.tabular import TabularMDP

        return TabularMDP.from_compact(self.compact())


def _slip_outcomes(target: np.ndarray, slip: np.ndarray, table: np.ndarray,
                   succ_dtype: type) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """CSR outcome lists of every (s, a): the intended move (1 - slip), then each deflection b
    with ``table[a, b] > 0`` (slip * table[a, b]), only where slip > 0. Memory O(nnz)."""
    s_count, a_count = target.shape
    slippery = slip > 0
    sure = slip >= 1.0
    deflect = [np.flatnonzero(table[a] > 0) for a in range(a_count)]
    counts = np.empty((s_count, a_count), dtype=np.int64)
    for a in range(a_count):
        counts[:, a] = np.where(slippery, len(deflect[a]), 0) + np.where(sure, 0, 1)
    indptr = np.zeros(s_count * a_count + 1, dtype=np.int64)
    np.cumsum(counts.ravel(), out=indptr[1:])
    nnz = int(indptr[-1])
    succ: np.ndarray = np.empty(nnz, dtype=succ_dtype)
    prob = np.empty(nnz, dtype=np.float64)
    starts = indptr[:-1].reshape(s_count, a_count)
    slip_states = np.flatnonzero(slippery)
    for a in range(a_count):
        pos = starts[:, a].copy()
        keep = ~sure
        succ[pos[keep]] = target[keep, a]
        prob[pos[keep]] = 1.0 - slip[keep]
        pos[keep] += 1
        for b in deflect[a]:
            at = pos[slip_states]
            succ[at] = target[slip_states, b]
            prob[at] = slip[slip_states] * table[a, b]
            pos[slip_states] += 1
    return indptr, succ, prob
