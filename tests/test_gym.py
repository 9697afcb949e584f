"""The gymnasium environment: the checker, registration, rendering, and agreement with the planner."""

from __future__ import annotations

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import mazeplan.gym
from mazeplan import (
    Dynamics,
    GridMDP,
    MazeplanError,
    PolicyIteration,
    RewardPolicy,
    evaluate_policy,
    parse_text,
    save_maze,
)
from mazeplan.generate import GENERATORS
from mazeplan.gym import BUILTIN_MAZES, ENV_IDS, MazeEnv, builtin_maze
from mazeplan.rollout import greedy_path, path_reward

SLIPPERY = Dynamics(slip={"free": 0.1, "oil": 0.3, "speed_bump": 0.05})


@pytest.mark.parametrize("observation", ["state", "cell"])
@pytest.mark.parametrize("dynamics", [{}, {"slip": {"free": 0.1, "oil": 0.3}},
                                      {"connectivity": 8, "slip": {"oil": 0.5}, "slip_model": "uniform"}],
                         ids=["4", "slip", "8"])
def test_check_env_passes(observation: str, dynamics: dict) -> None:  # type: ignore[type-arg]
    env = gymnasium.make("mazeplan/Maze-v0", maze="multi_modal", dynamics=dynamics, observation=observation,
                         render_mode="rgb_array")
    check_env(env.unwrapped, skip_render_check=False)  # also renders in every other mode, through the spec


def test_remaking_from_a_spec_holding_model_objects() -> None:
    env = gymnasium.make("mazeplan/Maze-v0", rewards=RewardPolicy.high_penalty(), dynamics=SLIPPERY)
    assert env.unwrapped.mdp.dynamics == SLIPPERY
    assert gymnasium.make(env.spec).unwrapped.mdp.dynamics == SLIPPERY  # check_env remakes envs like this
    check_env(env.unwrapped, skip_render_check=True)


def test_models_as_mappings_equal_the_objects() -> None:
    env = MazeEnv("tiny", rewards={"goal": 50.0, "penalty": {"oil": -3.0}}, dynamics={"slip": {"free": 0.1}})
    assert env.mdp.rewards == RewardPolicy(goal=50.0, penalty={"oil": -3.0})
    assert env.mdp.dynamics == Dynamics(slip={"free": 0.1})
    with pytest.raises(MazeplanError, match="bad Dynamics fields"):
        MazeEnv("tiny", dynamics={"wobble": 1})
    with pytest.raises(MazeplanError, match="expected a RewardPolicy"):
        MazeEnv("tiny", rewards=[1, 2])


def test_registered_ids_make_the_built_in_mazes() -> None:
    for env_id, name in ENV_IDS.items():
        env = gymnasium.make(env_id)
        assert env.unwrapped.maze == builtin_maze(name or "exercise")
        env.close()
    env = gymnasium.make("mazeplan/Maze-v0", maze="lanes", observation="cell")
    obs, info = env.reset(seed=1)
    assert obs.tolist() == [1, 1] and info["cell"] == (1, 1)
    assert set(BUILTIN_MAZES) <= {name for name in ENV_IDS.values() if name}


def test_module_path_id_registers_on_demand() -> None:
    env = gymnasium.make("mazeplan.gym:mazeplan/Tiny-v0")
    assert env.unwrapped.maze.shape == (3, 3)
    mazeplan.gym.register_envs()  # again: a no-op, no warning


def test_maze_option_takes_a_maze_or_a_file(tmp_path) -> None:  # type: ignore[no-untyped-def]
    maze = parse_text("S.o.\n.#..\n...G\n", name="mine")
    assert gymnasium.make("mazeplan/Maze-v0", maze=maze).unwrapped.maze == maze
    path = tmp_path / "mine.json"
    save_maze(maze, path)
    assert gymnasium.make("mazeplan/Maze-v0", maze=str(path)).unwrapped.maze == maze


def test_generated_mazes_by_name() -> None:
    for name, make in GENERATORS.items():
        assert MazeEnv(name, maze_seed=3).maze == make(seed=3)


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"maze": "nowhere"}, "unknown maze 'nowhere'; built-in: "),
    ({"maze": 3}, "maze must be a Maze"),
    ({"observation": "pixels"}, "observation must be 'state' or 'cell'"),
    ({"render_mode": "human"}, "render_mode must be one of"),
    ({"max_steps": 0}, "max_steps must be a positive whole number, got 0"),
    ({"gamma": 0.0}, r"gamma must be in \(0, 1\]"),
    ({"maze": parse_text("G.S").with_endpoints(goal=(0, 2))}, "start and goal are the same cell"),
])
def test_bad_options_are_refused(kwargs, message: str) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(MazeplanError, match=message):
        MazeEnv(**kwargs)


def test_bad_actions_and_steps_after_the_end_are_refused() -> None:
    env = MazeEnv("corridor", dynamics=Dynamics.deterministic())
    with pytest.raises(MazeplanError, match="call reset"):
        env.step(0)
    env.reset(seed=0)
    for bad in (4, -1, 1.5, "up"):
        with pytest.raises(MazeplanError, match=r"action must be an integer in 0\.\.3"):
            env.step(bad)
    for _ in range(7):
        *_, terminated, truncated, _ = env.step(1)
    assert terminated and not truncated
    with pytest.raises(MazeplanError, match="episode is over"):
        env.step(1)


def test_truncation_after_max_steps() -> None:
    env = MazeEnv("corridor", max_steps=3)
    env.reset(seed=0)
    results = [env.step(3) for _ in range(3)]  # bump into the left border
    assert [r[3] for r in results] == [False, False, True] and not any(r[2] for r in results)
    assert [r[1] for r in results] == [-2.0] * 3  # step -1 plus wall bump -1, as in the GridMDP


def test_a_deterministic_episode_earns_the_planned_path_reward() -> None:
    env = MazeEnv("exercise", rewards=RewardPolicy.high_penalty(), dynamics=Dynamics.deterministic(), gamma=0.9)
    sol = PolicyIteration().solve(env.mdp)
    path = greedy_path(env.mdp, sol.policy)
    obs, _ = env.reset(seed=0)
    total, discounted, discount, done = 0.0, 0.0, 1.0, False
    while not done:
        obs, reward, terminated, truncated, _ = env.step(int(sol.policy[obs]))
        total += float(reward)
        discounted += discount * float(reward)
        discount *= env.mdp.gamma
        done = terminated or truncated
    assert terminated
    plain, disc = path_reward(env.mdp, path)
    assert total == pytest.approx(plain) and discounted == pytest.approx(disc)
    assert discounted == pytest.approx(sol.values[env.mdp.start_state])


@pytest.mark.parametrize(("name", "dynamics"), [
    ("multi_modal", SLIPPERY),
    ("lanes", Dynamics(connectivity=8, slip={"free": 0.2, "speed_bump": 0.2}, slip_model="uniform")),
])
def test_planned_value_equals_the_mean_return_of_episodes(name: str, dynamics: Dynamics) -> None:
    """With slip, the value of the planned policy at the start is the expected discounted return of an episode;
    the mean of n episodes is within a few standard errors of it."""
    env = MazeEnv(name, rewards=RewardPolicy.high_penalty(), dynamics=dynamics, gamma=0.95, max_steps=400)
    sol = PolicyIteration(evaluation="exact").solve(env.mdp)
    exact = float(evaluate_policy(env.mdp, sol.policy, method="exact")[env.mdp.start_state])
    assert exact == pytest.approx(float(sol.values[env.mdp.start_state]), abs=1e-6)
    n = 3000
    returns = np.empty(n)
    obs, _ = env.reset(seed=12345)
    for i in range(n):
        if i:
            obs, _ = env.reset()
        g, discount, done = 0.0, 1.0, False
        while not done:
            obs, reward, terminated, truncated, _ = env.step(int(sol.policy[obs]))
            g += discount * float(reward)
            discount *= env.mdp.gamma
            done = terminated or truncated
        returns[i] = g
    sem = returns.std(ddof=1) / np.sqrt(n)
    assert sem > 0  # the slip really happens
    assert abs(returns.mean() - exact) < 4 * sem + 0.95**400 * 300, (returns.mean(), exact, sem)


def test_the_environment_uses_the_grid_mdp_arrays() -> None:
    env = MazeEnv("multi_modal", dynamics=SLIPPERY)
    grid = GridMDP(env.maze, RewardPolicy(), SLIPPERY, 0.95)
    np.testing.assert_array_equal(env.mdp.moves.target, grid.moves.target)
    np.testing.assert_array_equal(env.mdp.move_rewards(), grid.move_rewards())
    # Empirical direction frequencies from one (state, action) match outcome_probs.
    s, a = env.mdp.state_of((1, 4)), 2  # on oil, moving down
    counts = np.zeros(env.mdp.n_actions)
    env.reset(seed=5)
    for _ in range(4000):
        env.reset(options={"start": (1, 4)})
        *_, info = env.step(a)
        counts[info["direction"]] += 1
    np.testing.assert_allclose(counts / counts.sum(), grid.outcome_probs[s, a], atol=0.03)


def test_rgb_array_and_ansi_rendering() -> None:
    env = MazeEnv("lanes", render_mode="rgb_array", cell_pixels=8)
    env.reset(seed=0)
    image = env.render()
    assert image.shape == (7 * 8, 13 * 8, 3) and image.dtype == np.uint8
    agent = image[8:16, 8:16].reshape(-1, 3)
    assert (agent == mazeplan.gym._AGENT).all(axis=1).any()
    env.step(1)
    assert not np.array_equal(env.render(), image)
    text = MazeEnv("tiny", render_mode="ansi")
    text.reset(seed=0)
    assert text.render().splitlines()[0] == "S.o"


@pytest.mark.parametrize("start, message", [((99, 99), "inside the 2 x 4 maze"), ((-1, -1), "inside the 2 x 4 maze"),
                                            ("ab", "inside"), ((0, 2), "not passable")])
def test_reset_start_outside_the_maze_is_a_clear_error(start, message):
    """Issue 20 section 4: (99, 99) was an IndexError, (-1, -1) 'not passable' (numpy's negative index)."""
    from mazeplan import MazeplanError, parse_text
    from mazeplan.gym import MazeEnv

    env = MazeEnv(parse_text("S.#.\n...G"))
    with pytest.raises(MazeplanError, match=r"options\['start'\]: .*" + message):
        env.reset(options={"start": start})


@pytest.mark.parametrize("dynamics", [{"slip": [0.3]}, {"connectivity": 4.0}, {"deterministic_all": "no"}])
def test_dynamics_fields_of_the_wrong_type_are_refused(dynamics):
    from mazeplan import MazeplanError, parse_text
    from mazeplan.gym import MazeEnv

    with pytest.raises(MazeplanError, match="^Dynamics: "):
        MazeEnv(parse_text("S.G"), dynamics=dynamics)


@pytest.mark.parametrize("observation", ["state", "cell"])
def test_a_change_mid_episode_replans_as_a_fresh_solve(observation: str) -> None:
    """Walls dropped on the planned path mid-episode: the replanner's values are a fresh solve's of the new maze,
    the agent stays on its cell, and the episode goes on in the changed world."""
    env = MazeEnv("exercise", dynamics=SLIPPERY, gamma=0.95, observation=observation)
    obs, info = env.reset(seed=3)
    path = greedy_path(env.mdp, env.replanner.solution.policy).cells
    for _ in range(2):
        obs, *_, info = env.step(env.replanner.action_at(info["cell"]))
    ahead = [c for c in path[4:] if c != env.maze.goal and c != info["cell"]][:2]
    report = env.change(dict.fromkeys(ahead, "wall"))
    assert report.changed == 2 and all(env.maze.terrain_name(c) == "wall" for c in ahead)
    fresh = PolicyIteration.fast().solve(GridMDP(env.maze, env.mdp.rewards, env.mdp.dynamics, 0.95))
    np.testing.assert_allclose(env.replanner.solution.values, fresh.values, atol=1e-6)
    assert env.unwrapped.state == env.mdp.state_of(info["cell"])
    assert env.observation_space.contains(env._observe())
    *_, info = env.step(env.replanner.action_at(info["cell"]))
    assert info["cell"] not in ahead
    with pytest.raises(MazeplanError, match=r"cannot make the agent's cell .* 'wall': it is not passable"):
        env.change({info["cell"]: "wall"})


def test_a_change_that_is_not_a_mapping_is_one_clear_error() -> None:
    env = MazeEnv("corridor", gamma=1.0, observation="cell")
    env.reset(seed=0)
    with pytest.raises(MazeplanError, match="changes must be a mapping of cell -> terrain name"):
        env.change([((0, 3), "oil")])  # type: ignore[arg-type]
