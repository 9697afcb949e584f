"""Tune the planner's reward design on a new map: ask/tell search of a small design space, stored
in SQLite so that a killed run resumes where it stopped.

Run: python examples/tune_new_map.py
"""

import tempfile
from pathlib import Path

from mazeplan import parse_text
from mazeplan.tune import DesignSpace, Knob, create_study
from mazeplan.tune.scenario import Scenario
from mazeplan.tune.strategies import make_strategy

MAZE = parse_text("S...#....\n.##.#.b#.\n.o..b..o.\n.#b##.#..\n...o...bG\n", name="new_map")


def main() -> None:
    space = DesignSpace([Knob("penalty.speed_bump", (0.0, -2.0, -8.0)), Knob("penalty.oil", (0.0, -4.0, -16.0)),
                         Knob("gamma", (0.5, 0.9, 0.99)), Knob("slip.oil", (0.0, 0.3))])
    scenario = Scenario.default(MAZE)  # the true world: the maze's own slip and penalties
    with tempfile.TemporaryDirectory() as folder:
        store = str(Path(folder) / "study.db")
        study = create_study(scenario, space, make_strategy("tpe"), seed=0, store=store, batch=4)
        first = study.run(budget=12)
        study.close()
        again = create_study(scenario, space, make_strategy("tpe"), seed=0, store=store, batch=4)  # e.g. after a crash
        result = again.run(budget=24)
        again.close()
    print(f"{space.size} design points; evaluated {first.evaluations}, then resumed {result.resumed} "
          f"stored trials and went on to {result.evaluations}")
    for rank, trial in enumerate(result.top(3), start=1):
        o = trial.outcome
        print(f"#{rank}: {trial.point} -> P(goal) {o.success_probability:.3f}, "
              f"expected true cost {o.expected_true_cost:.2f}")


if __name__ == "__main__":
    main()
