"""Spread a tuning study over a Ray cluster: every design point is a Ray task.

Run: python examples/ray_cluster.py            (starts a local Ray on this machine)
     RAY_ADDRESS=ray://head:10001 python examples/ray_cluster.py   (an existing cluster)

The same seed gives the same proposals on Ray as in one process, which the script checks.
"""

import os

from mazeplan import multi_modal
from mazeplan.tune import create_study, default_space
from mazeplan.tune.engines import InlineEngine, RayEngine
from mazeplan.tune.scenario import Scenario
from mazeplan.tune.strategies import make_strategy


def main() -> None:
    scenario = Scenario.default(multi_modal(rows=14, cols=14, seed=4))
    space = default_space()
    address = os.environ.get("RAY_ADDRESS")
    with RayEngine(address=address, num_cpus=None if address else 2) as ray_engine:
        on_ray = create_study(scenario, space, make_strategy("random"), seed=1, engine=ray_engine, batch=8).run(budget=16)
        workers = ray_engine.workers
    inline = create_study(scenario, space, make_strategy("random"), seed=1, engine=InlineEngine(), batch=8).run(budget=16)
    same = [t.point for t in on_ray.trials] == [t.point for t in inline.trials]
    best = on_ray.best()
    print(f"Ray with {workers} CPUs: {on_ray.evaluations} evaluations, same proposals as one process: {same}")
    print(f"best: {best.point} -> expected true cost {best.outcome.expected_true_cost:.2f}")


if __name__ == "__main__":
    main()
