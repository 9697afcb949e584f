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
from mazeplan.mdp.compact import CompactMDP, check_discount
from mazeplan.rewards import RewardPolicy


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
        object.__setattr__(self, "gamma", check_discount(self.gamma))
        self.rewards.entry_rewards(self.maze.legend)
        self.dynamics.slip_by_code(self.maze.legend)

    @property
    def n_actions(self) -> int:
        """Number of actions A (4 or 8)."""
        return self.dynamics.connectivity

    @cached_property
    def state_index(self) -> np.ndarray:
        """State of each cell, -1 for impassable cells.  # [H, W] int64"""
        passable = self.maze.passable
        index = np.full(passable.shape, -1, dtype=np.int64)
        index[passable] = np.arange(int(passable.sum()))
        return index

    @cached_property
    def cells(self) -> np.ndarray:
        """(row, col) of each state.  # [S, 2] int64"""
        return np.argwhere(self.maze.passable).astype(np.int64)

    @property
    def n_states(self) -> int:
        """Number of states S (passable cells)."""
        return int(self.cells.shape[0])

    def state_of(self, cell: Cell) -> int:
        """State index of a passable cell."""
        s = int(self.state_index[cell])
        if s < 0:
            raise MazeplanError(f"cell {tuple(cell)} is not passable")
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
        """Landing state of every move from every state."""
        passable = self.maze.passable
        h, w = passable.shape
        rows, cols = self.cells[:, 0], self.cells[:, 1]
        own = np.arange(self.n_states)

        def open_at(r: np.ndarray, c: np.ndarray) -> np.ndarray:
            inside = (r >= 0) & (r < h) & (c >= 0) & (c < w)
            ok = np.zeros(r.shape, dtype=bool)
            ok[inside] = passable[r[inside], c[inside]]
            return ok

        target = np.empty((self.n_states, self.n_actions), dtype=np.int64)
        blocked = np.empty((self.n_states, self.n_actions), dtype=bool)
        for b, (dr, dc) in enumerate(self.dynamics.moves):
            ok = open_at(rows + dr, cols + dc)
            if dr and dc:  # no corner cutting: both straight neighbours must be open
                ok &= open_at(rows + dr, cols) & open_at(rows, cols + dc)
            target[:, b] = own
            target[ok, b] = self.state_index[rows[ok] + dr, cols[ok] + dc]
            blocked[:, b] = ~ok
        return GridMoves(target, blocked)

    def move_rewards(self, rewards: RewardPolicy | None = None) -> np.ndarray:
        """Reward of actually moving in direction b from state s (not the expectation over slip).  # [S, A]"""
        policy = self.rewards if rewards is None else rewards
        entry = np.asarray(policy.entry_rewards(self.maze.legend))
        cell_terrain = self.maze.terrain[self.cells[:, 0], self.cells[:, 1]]
        moves = self.moves
        r = policy.step * self.dynamics.lengths[None, :] + entry[cell_terrain[moves.target]]
        r = np.where(moves.blocked, policy.step * self.dynamics.lengths[None, :] + policy.wall_bump, r)
        r = r + np.where((moves.target == self.goal_state) & ~moves.blocked, policy.goal, 0.0)
        return r

    @cached_property
    def outcome_probs(self) -> np.ndarray:
        """Probability that action a moves in direction b from state s.  # [S, A, A]"""
        slip_code = self.dynamics.slip_by_code(self.maze.legend)
        slip = slip_code[self.maze.terrain[self.cells[:, 0], self.cells[:, 1]]]
        eye = np.eye(self.n_actions)
        table = self.dynamics.outcome_table()
        return (1.0 - slip)[:, None, None] * eye[None] + slip[:, None, None] * table[None]

    @cached_property
    def is_stochastic(self) -> bool:
        """Whether any move can go astray."""
        return bool(np.any(self.dynamics.slip_by_code(self.maze.legend)[self.maze.terrain[self.maze.passable]] > 0))

    def expected_rewards(self, rewards: RewardPolicy | None = None) -> np.ndarray:
        """Expected reward of action a in state s (0 in the terminal goal).  # [S, A]"""
        r = np.einsum("sab,sb->sa", self.outcome_probs, self.move_rewards(rewards))
        r[self.goal_state] = 0.0
        return r

    def compact(self, rewards: RewardPolicy | None = None, gamma: float | None = None) -> CompactMDP:
        """The compact form for the solvers (optionally under another reward policy or gamma)."""
        s_count, a_count = self.n_states, self.n_actions
        terminal = np.zeros(s_count, dtype=bool)
        terminal[self.goal_state] = True
        if self.is_stochastic:
            probs = self.outcome_probs  # [S, A, B]
            succ = np.broadcast_to(self.moves.target[:, None, :], probs.shape)
            keep = probs > 0
            counts = keep.sum(axis=2).ravel()
            indptr = np.r_[0, np.cumsum(counts)].astype(np.int64)
            succ_flat = succ[keep].astype(np.int64)
            prob_flat = probs[keep].astype(np.float64)
        else:
            indptr = np.arange(s_count * a_count + 1, dtype=np.int64)
            succ_flat = self.moves.target.ravel().copy()
            prob_flat = np.ones(s_count * a_count)
        return CompactMDP(indptr, succ_flat, prob_flat, self.expected_rewards(rewards), terminal,
                          self.gamma if gamma is None else check_discount(gamma))

    def to_tabular(self):  # type: ignore[no-untyped-def]
        """This MDP as a :class:`~mazeplan.mdp.tabular.TabularMDP` (sparse transitions)."""
        from mazeplan.mdp.tabular import TabularMDP

        return TabularMDP.from_compact(self.compact())
