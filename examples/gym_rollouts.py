"""The gymnasium environment: plan on the env's own GridMDP, then run the policy as an agent would.

Run: python examples/gym_rollouts.py
"""

import gymnasium
import numpy as np

import mazeplan.gym  # noqa: F401  (registers mazeplan/Maze-v0)
from mazeplan import PolicyIteration


def main() -> None:
    env = gymnasium.make("mazeplan/Maze-v0", maze="exercise", dynamics={"slip": {"free": 0.05, "oil": 0.3}},
                         render_mode="rgb_array")
    mdp = env.unwrapped.mdp  # the same dynamics and rewards the episodes use
    policy = PolicyIteration().solve(mdp).policy
    returns = []
    obs, _ = env.reset(seed=0)
    for episode in range(200):
        if episode:
            obs, _ = env.reset()
        total, discount, done = 0.0, 1.0, False
        while not done:
            obs, reward, terminated, truncated, _ = env.step(int(policy[obs]))
            total += discount * float(reward)
            discount *= mdp.gamma
            done = terminated or truncated
        returns.append(total)
    value = PolicyIteration().solve(mdp).values[mdp.start_state]
    print(f"planned value at the start {value:.2f}; mean discounted return of 200 episodes "
          f"{np.mean(returns):.2f} +- {np.std(returns) / np.sqrt(len(returns)):.2f}")
    print("frame:", env.render().shape)


if __name__ == "__main__":
    main()
