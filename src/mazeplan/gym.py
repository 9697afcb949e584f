"""A gymnasium environment over any :class:`~mazeplan.maze.Maze`, registered as ``mazeplan/Maze-v0``.

The environment is built from a :class:`~mazeplan.mdp.grid.GridMDP` and samples its moves
from the MDP's own arrays (``moves.target``, ``outcome_probs``, ``move_rewards()``), so the
dynamics and rewards an agent meets are exactly those the planner solves: the value of a
planned policy is the expected discounted return of an episode. ``env.unwrapped.mdp`` is that
GridMDP, ready for any solver.

Importing this module registers the environments; ``gymnasium.make("mazeplan.gym:mazeplan/Maze-v0")``
imports it for you.

Example:
    >>> import gymnasium
    >>> import mazeplan.gym
    >>> env = gymnasium.make("mazeplan/Maze-v0", maze="lanes")
    >>> obs, info = env.reset(seed=0)
    >>> obs, info["cell"]
    (0, (1, 1))
    >>> obs, reward, terminated, truncated, info = env.step(1)  # right
    >>> info["cell"], reward
    ((1, 2), -1.0)
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any, SupportsFloat

import gymnasium
import numpy as np
from gymnasium import spaces

from mazeplan.dynamics import Dynamics
from mazeplan.errors import MazeplanError
from mazeplan.formats.text import parse_text
from mazeplan.generate import GENERATORS
from mazeplan.limits import check_count, check_memory
from mazeplan.maze import Cell, Maze
from mazeplan.mdp.grid import GridMDP
from mazeplan.palette import GOAL_COLOR, START_COLOR, rgb, terrain_colors
from mazeplan.replanning import Replanner, ReplanReport
from mazeplan.rewards import RewardPolicy

#: Built-in mazes by name (mazeplan text format). ``exercise`` is the 20 x 20 maze of the
#: exercise as commonly set: outer and inner walls, oil and speed bumps.
BUILTIN_MAZES: dict[str, str] = {
    "tiny": "S.o\n.#.\n..G\n",
    "corridor": "S......G\n",
    "lanes": (
        "#############\n"
        "#S.b.b.b.b.G#\n"
        "#.#########.#\n"
        "#.....b.....#\n"
        "#.#########.#\n"
        "#...........#\n"
        "#############\n"
    ),
    "multi_modal": (
        "##########\n"
        "#S..o..#.#\n"
        "#.##.b.#.#\n"
        "#..o...b.#\n"
        "#.#..###.#\n"
        "#.b..o...#\n"
        "#...#..bG#\n"
        "##########\n"
    ),
    "exercise": (
        "####################\n"
        "#S.....#...........#\n"
        "#.###..#..bb..###..#\n"
        "#...#..#......#o...#\n"
        "#.o.#.....##..#....#\n"
        "#...####..##..####.#\n"
        "#......b.......o...#\n"
        "###.#######..#######\n"
        "#.....o..#.........#\n"
        "#.##.....#..b..##..#\n"
        "#..#..####.....#...#\n"
        "#..#.....o.....#.o.#\n"
        "#..####...###..#...#\n"
        "#.......b...#......#\n"
        "#.####..###.#.####.#\n"
        "#....#......#....#.#\n"
        "#.o..#..bb..###..#.#\n"
        "#....#...........#.#\n"
        "#...........o....#G#\n"
        "####################\n"
    ),
}

#: The agent's disc when rendering (terrain, start and goal in :mod:`mazeplan.palette`'s colours, as the plots).
_AGENT = (30, 90, 220)


def builtin_maze(name: str, seed: int = 0) -> Maze:
    """A built-in maze (:data:`BUILTIN_MAZES`), or a seeded generated one by generator name.

    Example:
        >>> builtin_maze("exercise").shape
        (20, 20)
    """
    if name in BUILTIN_MAZES:
        return parse_text(BUILTIN_MAZES[name], name=name)
    key = name.replace("_", "-")
    if key in GENERATORS:
        return GENERATORS[key](seed=seed)
    known = sorted(BUILTIN_MAZES) + sorted(GENERATORS)
    raise MazeplanError(f"unknown maze {name!r}; built-in: {', '.join(known)}; or give a Maze or a file path")


def _as_model(kind: type, value: Any) -> Any:
    """A RewardPolicy / Dynamics from itself or from a mapping of its fields (what JSON and gymnasium specs hold)."""
    if value is None or isinstance(value, kind):
        return value if value is not None else kind()
    if isinstance(value, Mapping):
        try:
            return kind(**value)
        except TypeError as err:
            raise MazeplanError(f"bad {kind.__name__} fields {sorted(value)}: {err}") from None
        except MazeplanError as err:
            raise MazeplanError(f"{kind.__name__}: {err}") from None
    raise MazeplanError(f"expected a {kind.__name__} or a mapping of its fields, got {type(value).__name__}")


def _resolve_maze(maze: Maze | str | Path, seed: int) -> Maze:
    if isinstance(maze, Maze):
        return maze
    if isinstance(maze, Path) or (isinstance(maze, str) and Path(maze).suffix and Path(maze).is_file()):
        from mazeplan.formats.loading import load_maze

        return load_maze(maze)
    if isinstance(maze, str):
        return builtin_maze(maze, seed)
    raise MazeplanError(f"maze must be a Maze, a built-in name or a file path, got {type(maze).__name__}")


class MazeEnv(gymnasium.Env[Any, np.int64]):
    """A robot on a maze: each step takes one of the dynamics' moves, which may slip.

    Observations are the state index (``observation="state"``, ``Discrete(S)``, states are the
    passable cells in row-major order as in :class:`~mazeplan.mdp.grid.GridMDP`) or the cell
    (``observation="cell"``, ``MultiDiscrete([H, W])`` holding (row, col)). Actions are the
    moves in :attr:`Dynamics.moves` order (4-connected: up, right, down, left). The reward of a
    step is the GridMDP's reward of the move that actually happened. Entering the goal ends
    the episode (terminated); ``max_steps`` moves end it too (truncated).

    Args:
        maze: A :class:`Maze`, the name of a built-in maze (:data:`BUILTIN_MAZES`, or a
            generator such as ``"multi-modal"`` seeded by ``maze_seed``), or a maze file path.
        rewards: The reward policy (default :class:`RewardPolicy()`), or a mapping of its fields
            (``{"goal": 100, "penalty": {"oil": -5}}``) so that a gymnasium spec stays plain data.
        dynamics: The motion model (default :class:`Dynamics()`: oil slips), or a mapping of its fields.
        gamma: The discount of :attr:`mdp`, for planning (the environment itself does not discount).
        observation: ``"state"`` or ``"cell"``.
        max_steps: Moves before truncation (default 4 x the number of states).
        render_mode: ``"rgb_array"`` (an image, no pygame needed) or ``"ansi"`` (text).
        cell_pixels: Side of a cell in the rendered image.
        maze_seed: Seed of a generated maze.
        robot_radius: Plan and drive a round robot of this radius in cells (:meth:`Maze.inflated
            <mazeplan.maze.Maze.inflated>`: cells within it of an obstacle are impassable); None for a point.
        inflation_radius: With ``robot_radius``, Nav2's inflation cost out to this many cells.
    """

    metadata = {"render_modes": ["rgb_array", "ansi"], "render_fps": 8}

    def __init__(self, maze: Maze | str | Path = "exercise", rewards: RewardPolicy | Mapping[str, Any] | None = None,
                 dynamics: Dynamics | Mapping[str, Any] | None = None, gamma: float = 0.95, observation: str = "state",
                 max_steps: int | None = None, render_mode: str | None = None, cell_pixels: int = 16,
                 maze_seed: int = 0, robot_radius: float | None = None, inflation_radius: float | None = None) -> None:
        the_maze = _resolve_maze(maze, maze_seed).check_apart()
        if robot_radius is not None:
            the_maze = the_maze.inflated(robot_radius, inflation_radius=inflation_radius)
        elif inflation_radius is not None:
            raise MazeplanError("inflation_radius needs robot_radius (0 for a point robot)")
        dyn = _as_model(Dynamics, dynamics)
        check_memory(the_maze, dyn)
        self.mdp = GridMDP(the_maze, _as_model(RewardPolicy, rewards), dyn, gamma)
        if observation not in ("state", "cell"):
            raise MazeplanError(f"observation must be 'state' or 'cell', got {observation!r}")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise MazeplanError(f"render_mode must be one of {self.metadata['render_modes']}, got {render_mode!r}")
        self.observation_kind = observation
        self.render_mode = render_mode
        self.max_steps = check_count("max_steps", 4 * self.mdp.n_states if max_steps is None else max_steps)
        self.cell_pixels = check_count("cell_pixels", cell_pixels)
        self.action_space = spaces.Discrete(self.mdp.n_actions)
        self._replanner: Replanner | None = None
        self._use(self.mdp)
        self._state = self.mdp.start_state
        self._steps = 0
        self._done = True

    def _use(self, mdp: GridMDP) -> None:
        """Make ``mdp`` the world: its observation space and its arrays, once (where each move lands, what it
        earns, how actions deflect)."""
        self.mdp = mdp
        h, w = mdp.maze.shape
        self.observation_space: spaces.Space[Any] = (
            spaces.Discrete(mdp.n_states) if self.observation_kind == "state" else spaces.MultiDiscrete([h, w]))
        self._target = mdp.moves.target  # [S, A]
        self._reward = mdp.move_rewards()  # [S, A]
        self._cumulative = np.cumsum(mdp.outcome_probs, axis=2)  # [S, A, A]
        self._cumulative[:, :, -1] = 1.0
        self._sure = mdp.outcome_probs[:, np.arange(mdp.n_actions), np.arange(mdp.n_actions)] >= 1.0

    @property
    def replanner(self) -> Replanner:
        """The optimal policy of the current maze, kept up to date by :meth:`change` (solved on first use,
        :meth:`Replanner.solving <mazeplan.replanning.Replanner.solving>`): ``env.unwrapped.replanner.
        action_at(info["cell"])`` is the planned move, O(1)."""
        if self._replanner is None:
            self._replanner = Replanner.solving(self.mdp)
        return self._replanner

    def change(self, changes: Mapping[Cell, str]) -> ReplanReport:
        """Change the terrain of some cells (cell -> terrain name, e.g. ``{(3, 4): "wall"}``), during an
        episode too, as a robot finds an obstacle; :attr:`replanner` re-solves from its last solution,
        touching only the states whose values can change. The start, the goal and the agent's cell cannot
        become walls. With ``observation="state"`` the states are renumbered (passable cells in row-major
        order) and :attr:`observation_space` replaced when a cell opens or closes; cells stay as they are.

        Example:
            >>> env = MazeEnv("corridor", gamma=1.0, observation="cell")
            >>> _ = env.reset(seed=0)
            >>> report = env.change({(0, 3): "oil"})
            >>> report.changed, env.maze.terrain_name((0, 3)), env.replanner.action_at((0, 0))
            (1, 'oil', 1)
        """
        cell = self.mdp.cell_of(self._state)
        name = changes.get(cell) if isinstance(changes, Mapping) else None
        if name is not None and not self.mdp.maze.legend[self.mdp.maze.legend.code(str(name))].passable:
            raise MazeplanError(f"cannot make the agent's cell {cell} {name!r}: it is not passable")
        report = self.replanner.replan(changes)
        self._use(self.replanner.mdp)
        self._state = self.mdp.state_of(cell)
        return report

    @property
    def maze(self) -> Maze:
        """The maze."""
        return self.mdp.maze

    @property
    def state(self) -> int:
        """The current state index."""
        return self._state

    def _observe(self) -> Any:
        if self.observation_kind == "state":
            return int(self._state)
        return np.array(self.mdp.cell_of(self._state), dtype=np.int64)

    def _info(self, direction: int | None = None) -> dict[str, Any]:
        cell = self.mdp.cell_of(self._state)
        info: dict[str, Any] = {"cell": cell, "state": int(self._state), "terrain": self.mdp.maze.terrain_name(cell)}
        if direction is not None:
            info["direction"] = direction
        return info

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[Any, dict[str, Any]]:
        """Start an episode at the maze's start, or at ``options["start"]`` (a passable cell)."""
        super().reset(seed=seed)
        start: Cell | None = (options or {}).get("start")
        try:
            self._state = self.mdp.start_state if start is None else self.mdp.state_of(start)
        except MazeplanError as err:
            raise MazeplanError(f"reset: options['start']: {err}") from None
        if self._state == self.mdp.goal_state:
            raise MazeplanError(f"cannot start an episode at the goal {self.mdp.maze.goal}")
        self._steps = 0
        self._done = False
        return self._observe(), self._info()

    def step(self, action: Any) -> tuple[Any, SupportsFloat, bool, bool, dict[str, Any]]:
        """Take ``action``; the move that happens is drawn from the MDP's outcome probabilities."""
        if self._done:
            raise MazeplanError("the episode is over; call reset() first")
        if not self.action_space.contains(action):
            raise MazeplanError(f"action must be an integer in 0..{self.mdp.n_actions - 1}, got {action!r}")
        s, a = self._state, int(action)
        b = a if self._sure[s, a] else int(np.searchsorted(self._cumulative[s, a], self.np_random.random(),
                                                           side="right"))
        reward = float(self._reward[s, b])
        self._state = int(self._target[s, b])
        self._steps += 1
        terminated = self._state == self.mdp.goal_state
        truncated = not terminated and self._steps >= self.max_steps
        self._done = terminated or truncated
        return self._observe(), reward, terminated, truncated, self._info(b)

    def render(self) -> Any:
        """An RGB image [H * px, W * px, 3] uint8 (``rgb_array``) or the maze as text (``ansi``)."""
        if self.render_mode == "ansi":
            from mazeplan.formats.text import format_text

            return format_text(self.mdp.maze, [self.mdp.cell_of(self._state)])
        if self.render_mode == "rgb_array":
            return self._image()
        return None

    def _image(self) -> np.ndarray:
        maze, px = self.mdp.maze, self.cell_pixels
        palette = np.array([rgb(c) for c in terrain_colors(maze.legend)], dtype=np.uint8)
        cells = palette[maze.terrain]  # [H, W, 3]
        for cell, colour in ((maze.start, START_COLOR), (maze.goal, GOAL_COLOR)):
            cells[cell] = rgb(colour)
        image = np.repeat(np.repeat(cells, px, axis=0), px, axis=1)
        if px >= 4:  # grid lines
            image[::px, :, :] = (image[::px, :, :] * 0.85).astype(np.uint8)
            image[:, ::px, :] = (image[:, ::px, :] * 0.85).astype(np.uint8)
        r, c = self.mdp.cell_of(self._state)
        yy, xx = np.mgrid[0:px, 0:px]
        disc = (yy - (px - 1) / 2) ** 2 + (xx - (px - 1) / 2) ** 2 <= (0.35 * px) ** 2 + 0.25
        image[r * px:(r + 1) * px, c * px:(c + 1) * px][disc] = _AGENT
        return image


#: The environment ids this module registers: the general one, and one per built-in maze.
ENV_IDS = {"mazeplan/Maze-v0": None, **{f"mazeplan/{''.join(p.title() for p in name.split('_'))}-v0": name
                                        for name in BUILTIN_MAZES}}


def register_envs() -> None:
    """Register :data:`ENV_IDS` with gymnasium (again is a no-op)."""
    for env_id, name in ENV_IDS.items():
        if env_id not in gymnasium.registry:
            kwargs = {} if name is None else {"maze": name}
            gymnasium.register(env_id, entry_point="mazeplan.gym:MazeEnv", kwargs=kwargs)


register_envs()

__all__ = ["BUILTIN_MAZES", "ENV_IDS", "MazeEnv", "builtin_maze", "register_envs"]
