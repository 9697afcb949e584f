"""Scenario: the true world, the partial order on outcomes, the within-eps target."""

import pickle

import pytest

from mazeplan import MazeplanError, RewardPolicy, parse_text
from mazeplan.distances import shortest_steps
from mazeplan.tune.outcome import Outcome, best_outcome, compare, sort_key, within
from mazeplan.tune.scenario import Design, Scenario, scenario_from_dict

MAZE = parse_text("S.b.\n....\n...G")


def out(sp: float, cost: float, sweeps: int = 10) -> Outcome:
    return Outcome(sp, -cost, cost, {}, int(cost), sp > 0, 3, sweeps, 0.01)


def test_order_success_then_return_then_planning_cost():
    assert compare(out(1.0, 50), out(0.9, 10)) == 1
    assert compare(out(1.0, 50), out(0.9995, 10)) == -1  # within 1e-3: the cheaper wins
    assert compare(out(1.0, 10, sweeps=5), out(1.0, 10, sweeps=9)) == 1
    assert compare(out(1.0, 10), out(1.0, 10)) is None  # a tie is incomparable
    assert compare(out(0.0, 10), out(0.0, 99)) is None  # two failures are incomparable
    assert compare(out(0.5, 99), out(0.0, 1)) == 1


def test_best_and_within():
    outs = [out(1.0, 100), out(1.0, 100.5), out(0.9, 10), out(1.0, 101.5)]
    best = best_outcome(outs)
    assert best is outs[0]
    assert [within(o, best, 0.01) for o in outs] == [True, True, False, False]
    assert [within(o, best, 0.0) for o in outs] == [True, False, False, False]
    assert sorted(outs, key=sort_key)[0] is best


def test_evaluate_detours_around_bump_with_high_penalty():
    sc = Scenario.default(MAZE)
    cheap = sc.evaluate(Design(RewardPolicy(penalty={"speed_bump": 0.0}), gamma=0.99))
    careful = sc.evaluate(Design(RewardPolicy(penalty={"speed_bump": -10.0}), gamma=0.99))
    assert careful.success_probability == 1.0 and careful.expected_true_cost == 5.0
    assert cheap.expected_true_cost >= careful.expected_true_cost
    assert sc.horizon == 4 * shortest_steps(MAZE) + 3 + 4


def test_scenario_pickles_and_round_trips():
    sc = scenario_from_dict({"true_dynamics": {"slip": {"oil": 0.5}, "deterministic_all": True},
                             "reference": {"step": -2.0, "penalty": {"speed_bump": -1.0}}, "horizon": 30}, MAZE)
    back = pickle.loads(pickle.dumps(sc))
    assert back.to_dict() == sc.to_dict() and back.horizon == 30 and back.maze == MAZE


@pytest.mark.parametrize("data, message", [
    ({"horizon": -1}, "horizon"),
    ({"colour": 1}, "unknown scenario keys"),
    ({"reference": {"penalty": {"lava": -1.0}}}, "unknown terrain 'lava'"),
    ({"true_dynamics": {"slip": {"oil": 2.0}}}, "probability"),
    ({"true_dynamics": {"wobble": 1}}, "wobble"),
    ([], "JSON object"),
])
def test_bad_scenarios_error_clearly(data, message):
    with pytest.raises(MazeplanError, match=message):
        scenario_from_dict(data, MAZE, "sc.json")


def test_unreachable_goal_errors():
    with pytest.raises(MazeplanError, match="cannot be reached"):
        Scenario.default(parse_text("S#G"))
