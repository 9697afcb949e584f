"""Custom terrain: declare mud and ice, weigh them with a reward policy, and compare two designs.

Run: python examples/custom_terrain.py
"""

from mazeplan import Dynamics, RewardPolicy, format_text, parse_text
from mazeplan.planning import plan

# Header lines declare terrain: name, symbol, passable, default penalty (reward on entering), slip.
MAZE = """\
%terrain mud m passable=true penalty=-4 slip=0
%terrain ice i passable=true penalty=0 slip=0.3
S.mmmm.G
.######.
.iiiiii.
.######.
........
"""


def main() -> None:
    maze = parse_text(MAZE, name="custom")
    print("terrain:", ", ".join(f"{t.name} {t.symbol!r}" for t in maze.legend.terrains))
    dynamics = Dynamics()  # each terrain's own slip: ice 0.3
    for rewards in (RewardPolicy(name="defaults"),  # mud costs its default -4: the short muddy lane wins
                    RewardPolicy(penalty={"mud": -20.0}, name="hates mud"),  # the slippery ice lane instead
                    RewardPolicy(penalty={"mud": -20.0, "ice": -10.0}, name="hates mud and ice")):  # the long way
        result = plan(maze, rewards, dynamics, gamma=0.95)
        print(f"\n{rewards.name}: {result.path.steps} steps, entered {result.path.terrain_hits or 'nothing special'}, "
              f"reward {result.accumulated_reward():.1f}")
        print(format_text(maze, result.path.cells), end="")


if __name__ == "__main__":
    main()
