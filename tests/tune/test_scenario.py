"""Scenario: the true world, the partial order on outcomes, the within-eps target."""

import pickle

import numpy as np
import pytest

from mazeplan import MazeplanError, PolicyIteration, RewardPolicy, ValueIteration, parse_text
from mazeplan.distances import shortest_steps
from mazeplan.tune.outcome import Outcome, best_outcome, compare, sort_key, within
from mazeplan.tune.scenario import FAST, PAPER, Design, Scenario, scenario_from_dict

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
    assert sc.shortest == 5 and "from_start" in vars(sc)  # searched once, then kept
    back = pickle.loads(pickle.dumps(sc))
    assert back.to_dict() == sc.to_dict() and back.horizon == 30 and back.maze == MAZE
    assert "from_start" not in vars(back) and np.array_equal(back.from_start, sc.from_start)  # not sent to workers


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


@pytest.mark.parametrize("data, message", [
    ({"true_dynamics": {"connectivity": 4.0}}, "true_dynamics: connectivity must be 4 or 8, got 4.0"),
    ({"true_dynamics": {"slip": [0.3]}}, "true_dynamics: slip must map terrain names to numbers"),
    ({"reference": {"penalty": [1, 2]}}, "reference: penalty must map terrain names to numbers"),
    ({"true_dynamics": {"deterministic_all": "false"}}, "deterministic_all must be true or false, got 'false'"),
    ({"true_dynamics": {"slip_model": 1}}, "slip_model must be"),
    ({"reference": {"step": "1"}}, "reward step must be a finite number, got '1'"),
    ({"reference": {"goal": True}}, "reward goal must be a finite number, got True"),
    ({"reference": 3}, "reference must be a JSON object"),
    ({"horizon": "12"}, "horizon must be a whole number"),
    ({"horizon": 1.5}, "horizon must be a whole number"),
])
def test_scenario_types_are_strict_and_name_the_field(data, message):
    """Issue 20 section 4 and issue 18 item 5: one line naming the field, never a TypeError from a worker."""
    with pytest.raises(MazeplanError, match="^sc.json: .*" + message.replace("(", r"\(").replace(")", r"\)")
                       .replace("[", r"\[")):
        scenario_from_dict(data, MAZE, "sc.json")


def test_a_partial_scenario_merges_over_the_documented_default():
    """Issue 18 item 5: a file with one field changes that field only (maps merge key by key)."""
    from mazeplan.tune.scenario import DEFAULT_REFERENCE, DEFAULT_TRUE_DYNAMICS

    sc = scenario_from_dict({"true_dynamics": {"slip_model": "uniform"}, "reference": {"penalty": {"oil": -1.0}}},
                            MAZE)
    default = Scenario.default(MAZE)
    assert sc.true_dynamics.slip_model == "uniform"
    assert dict(sc.true_dynamics.slip) == dict(DEFAULT_TRUE_DYNAMICS.slip)
    assert sc.true_dynamics.deterministic_all == DEFAULT_TRUE_DYNAMICS.deterministic_all
    assert dict(sc.reference.penalty) == {**DEFAULT_REFERENCE.penalty, "oil": -1.0}
    assert (sc.reference.step, sc.reference.wall_bump) == (DEFAULT_REFERENCE.step, DEFAULT_REFERENCE.wall_bump)
    assert sc.horizon == default.horizon
    assert scenario_from_dict({}, MAZE).to_dict() == default.to_dict()
    assert scenario_from_dict({"horizon": None}, MAZE).horizon == default.horizon


class CountingSolver:
    """A Solver of the user's own (not mazeplan's DynamicProgramming): value iteration, counting its solves."""

    name = "counting-vi"

    def __init__(self):
        self.solves = 0

    def solve(self, mdp, initial_policy=None, initial_values=None):
        self.solves += 1
        return ValueIteration(theta=1e-10).solve(mdp, initial_policy, initial_values)


@pytest.mark.parametrize("planner", [ValueIteration(theta=1e-10), CountingSolver(), "paper", "fast"])
def test_the_tuner_plans_with_any_solver(planner):
    """Whatever solves the planner's MDP, the careful design's trip costs what the maze says (5: the bump-free
    route), the bump-happy one no less; a solver of the user's own solves one point at a time."""
    sc = Scenario(MAZE, planner=planner)
    cheap, careful = sc.evaluate_many([Design(RewardPolicy(penalty={"speed_bump": 0.0}), gamma=0.99),
                                       Design(RewardPolicy(penalty={"speed_bump": -10.0}), gamma=0.99)])
    assert careful.success_probability == 1.0 and careful.expected_true_cost == 5.0
    assert cheap.expected_true_cost >= careful.expected_true_cost and careful.converged
    if isinstance(planner, CountingSolver):
        assert planner.solves == 2


def test_planner_words_name_solvers_and_the_study_keeps_the_word():
    assert Scenario(MAZE).planner is FAST and Scenario(MAZE, planner="paper").planner is PAPER
    assert PolicyIteration(evaluation="exact", order="goal", max_iter=1000) == FAST
    assert [Scenario(MAZE, planner=p).planner_name for p in ("fast", "paper", FAST)] == ["fast", "paper", "fast"]
    vi = ValueIteration(theta=1e-9)
    sc = Scenario(MAZE, planner=vi)
    assert sc.planner_name == repr(vi) != Scenario(MAZE, planner=ValueIteration(theta=1e-8)).planner_name
    back = pickle.loads(pickle.dumps(sc))
    assert back.planner == vi and back.planner_name == sc.planner_name
    with pytest.raises(MazeplanError, match="planner must be one of fast, paper or a Solver, got 'quick'"):
        Scenario(MAZE, planner="quick")
    with pytest.raises(MazeplanError, match="planner must be a Solver .* got int"):
        Scenario(MAZE, planner=3)  # type: ignore[arg-type]
