"""Quickstart: load a maze, plan with policy iteration, look at the path and its reward.

Run: python examples/quickstart.py
"""

from mazeplan import Dynamics, PolicyIteration, RewardPolicy, format_text, parse_text
from mazeplan.planning import plan
from mazeplan.rollout import policy_outcome

MAZE = """\
##########
#S..o..#.#
#.##.b.#.#
#..o...b.#
#.#..###.#
#.b..o...#
#...#..bG#
##########
"""


def main() -> None:
    maze = parse_text(MAZE, name="quickstart")
    # The paper's high-penalty reward design; oil is slippery (20% of moves go sideways).
    result = plan(maze, RewardPolicy.high_penalty(), Dynamics(slip={"oil": 0.2}), gamma=0.95,
                  solver=PolicyIteration(theta=1e-6))
    print(format_text(maze, result.path.cells), end="")
    print(f"reached goal: {result.path.reached} in {result.path.steps} steps, terrain entered: "
          f"{result.path.terrain_hits or 'none'}")
    print(f"value at start: {result.value_at_start:.2f}, accumulated reward: {result.accumulated_reward():.1f}")
    print(f"policy iteration: {result.solution.iterations} improvements, converged: {result.solution.converged}")
    outcome = policy_outcome(result.mdp, result.solution.policy, horizon=200)
    print(f"with slip: P(goal within 200 steps) = {outcome.success_probability:.3f}, "
          f"expected steps = {outcome.expected_steps:.1f}")


if __name__ == "__main__":
    main()
