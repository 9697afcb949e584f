"""Figure 9's one rule: the plotted reference reward, the table's best and the agreement rows agree,
and a policy that never arrives in time cannot outscore one that arrives."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from matplotlib.figure import Figure

from mazeplan import parse_text
from mazeplan.dynamics import Dynamics
from mazeplan.experiments.agreement import agreement
from mazeplan.experiments.gamma_study import goal_reward, panel, reference_reward
from mazeplan.experiments.report import Section
from mazeplan.plot.radar import plot_radar, radar_data
from mazeplan.rewards import RewardPolicy
from mazeplan.tune.outcome import Outcome
from mazeplan.tune.scenario import Design, Scenario

# The direct route crosses one speed bump: 4 moves, true cost 4 + 12 = 16. The bump-free detour takes
# 8 moves, more than the 6-move deadline: it never arrives, and pays 6 (one a move) until the deadline.
MAZE = "S.b.G\n.###.\n....."
BUMP, DEADLINE = 12.0, 6
REFERENCE = RewardPolicy(step=-1.0, goal=0.0, wall_bump=-2.0, penalty={"speed_bump": -BUMP, "oil": 0.0})


def _scenario(goal: float = 0.0) -> Scenario:
    return Scenario(parse_text(MAZE), Dynamics(connectivity=4, slip={}, deterministic_all=True),
                    replace(REFERENCE, goal=goal),
                    horizon=DEADLINE)


def _designs() -> list[Design]:
    """Planner reward policies: bump penalties 1, 3 (take the bump), 100, 300 (take the detour)."""
    return [Design(RewardPolicy(step=-1.0, goal=50.0, penalty={"speed_bump": -b}), gamma=0.99)
            for b in (1.0, 3.0, 100.0, 300.0)]


def test_goal_reward_is_the_most_a_trip_can_cost_before_the_deadline():
    # 6 moves, each at most 1 (the move) + 12 (entering a bump; a wall bump costs only 2 more)
    assert goal_reward(_scenario()) == DEADLINE * (1 + BUMP)


def test_reference_reward_is_the_true_worlds_return_with_that_goal_reward():
    sc = _scenario()
    goal = goal_reward(sc)
    plain, with_goal = sc.evaluate_many(_designs()), _scenario(goal).evaluate_many(_designs())
    by_hand = [goal - (4 + BUMP)] * 2 + [-float(DEADLINE)] * 2  # arrives: G - 16; detour: pays 6, no goal
    assert [reference_reward(o, goal) for o in plain] == by_hand
    np.testing.assert_allclose([o.expected_true_return for o in with_goal], by_hand)


def test_a_policy_that_never_arrives_cannot_score_above_one_that_arrives():
    sc = _scenario()
    goal = goal_reward(sc)
    outs = sc.evaluate_many(_designs())
    arrive = [o for o in outs if o.success_probability == 1.0]
    never = [o for o in outs if o.success_probability == 0.0]
    assert arrive and never
    # the plain expected true return (the old plotted value) puts the failure first: it pays only until the deadline
    assert max(o.expected_true_return for o in never) > max(o.expected_true_return for o in arrive)
    assert min(reference_reward(o, goal) for o in arrive) > max(reference_reward(o, goal) for o in never)
    # and in the extreme: the dearest possible arrival against the cheapest possible failure
    dearest = Outcome(1.0, -goal, goal, {}, DEADLINE, True, 1, 1, 0.0)
    cheapest = Outcome(0.0, -float(DEADLINE), DEADLINE, {}, DEADLINE, False, 1, 1, 0.0)
    assert reference_reward(dearest, goal) > reference_reward(cheapest, goal)


def test_the_plotted_largest_value_is_the_tables_best_and_the_outcome_orders_ties_aside():
    sc = _scenario()
    goal = goal_reward(sc)
    gammas = (0.9, 0.99)
    # R0, R1 fail (the detour), R2, R3 arrive: under the old value the figure's largest was R0
    cells = [[sc.evaluate(Design(d.rewards, g)) for d in reversed(_designs())] for g in gammas]
    labels = ["R0", "R1", "R2", "R3"]
    d = panel(labels, gammas, cells, goal)
    ax = Figure().add_subplot(projection="polar")
    plot_radar(radar_data(labels, d["reward"]), ax=ax, legend=False,
               failed={k: [p <= 1e-3 for p in ps] for k, ps in d["success"].items()})
    for line, key in zip(ax.lines, d["reward"]):
        r = np.asarray(line.get_ydata())[:-1]
        top = {labels[i] for i in np.flatnonzero(r == r.max())}  # ties aside: R2 and R3 take the same path
        assert top == {"R2", "R3"}
        assert d["best"][key] in top and d["outcome_order_best"][key] in top
    # the failures are drawn on the inner ring, below every arriving policy
    marks = ax.lines[-1]
    assert marks.get_marker() == "X" and set(np.asarray(marks.get_ydata())) == {ax.get_ylim()[0]}
    # and the agreement section reads the same winners
    data = {f"m{i}": {"policies": [{}] * 4, **d} for i in range(8)}
    rows = {r[0]: r for r in agreement([Section("gamma_study", "g", data=data)]).data["rows"]}
    row = next(r for k, r in rows.items() if "differs from maze to maze" in k)
    assert "the most frequent R2 on 8 of 8" in row[3]
