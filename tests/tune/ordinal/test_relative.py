"""The scenario-relative ranking model, regret levels, and the ordinal strategy built on them."""

import numpy as np
import pytest

from mazeplan import MazeplanError
from mazeplan.rewards import RewardPolicy
from mazeplan.tune.engines import InlineEngine, LocalEngine
from mazeplan.tune.ordinal.features import CONTEXT_NAMES, context_features
from mazeplan.tune.ordinal.model import TunerModel
from mazeplan.tune.ordinal.ranking import ranking_pairs, regret_levels
from mazeplan.tune.outcome import Outcome
from mazeplan.tune.scenario import Scenario
from mazeplan.tune.space import DesignSpace, Knob
from mazeplan.tune.strategies import make_strategy
from mazeplan.tune.strategies.base import Strategy
from mazeplan.tune.study import create_study


def out(sp, cost):
    return Outcome(sp, -cost, cost, {}, 1, sp > 0, 1, 10, 0.0)


def test_context_features_are_zero_at_the_true_world(maze):
    sc = Scenario.default(maze)
    ref = sc.reference
    space = DesignSpace([Knob("penalty.speed_bump", (ref.penalty["speed_bump"], -50.0)),
                         Knob("penalty.oil", (ref.penalty["oil"], -5.0)), Knob("wall_bump", (ref.wall_bump,)),
                         Knob("goal", (5.0,)), Knob("gamma", (0.999, 0.5)),
                         Knob("slip.oil", (sc.true_dynamics.slip["oil"], 0.0))])
    values = space.grid_values()
    rows = context_features(space, values, sc)
    mirror = dict(zip(CONTEXT_NAMES, rows[0]))
    for name in ("bump_cost_log_ratio_abs", "oil_cost_log_ratio_abs", "wall_cost_log_ratio_abs", "oil_slip_diff_abs"):
        assert mirror[name] == pytest.approx(0.0, abs=1e-12)
    far = dict(zip(CONTEXT_NAMES, rows[-1]))  # bump -50, oil -5, gamma 0.5, no assumed slip
    assert far["bump_cost_log_ratio"] > 0 and far["oil_slip_diff"] == pytest.approx(-0.3)
    assert far["log_horizon_per_deadline"] == pytest.approx(np.log(2.0 / sc.horizon))
    assert far["log_horizon_per_shortest"] < 0 < mirror["log_horizon_per_shortest"]


def test_regret_levels_only_compare_what_matters():
    outs = [out(1.0, 40.0), out(1.0, 40.0), out(1.0, 40.3), out(1.0, 90.0), out(1.0, 95.0), out(0.0, 5.0),
            out(0.0, 50.0), out(0.5, 41.0)]
    y = regret_levels(outs)
    assert y[0] == y[1] > y[2] > y[3] == y[4] > y[7] > y[5] == y[6] == 0
    pairs = {tuple(p) for p in ranking_pairs(y, np.zeros(len(y), int))}
    assert (3, 4) not in pairs and (4, 3) not in pairs and (5, 6) not in pairs and (0, 2) in pairs
    assert regret_levels([out(0.0, 1.0)]).tolist() == [0]


def test_relative_model_round_trips_and_needs_the_scenario(tmp_path, relative_model, maze):
    assert relative_model.kind == "relative" and relative_model.info["levels"] == "regret"
    path = tmp_path / "m.json"
    relative_model.save(path)
    back = TunerModel.load(path)
    points = list(relative_model.space.points())
    assert np.allclose(back.scores(maze, points), relative_model.scores(maze, points))
    with pytest.raises(MazeplanError, match="needs the scenario"):
        back.encode(points)
    other_world = Scenario(maze, reference=RewardPolicy(step=-1.0, wall_bump=-2.0, penalty={"speed_bump": -40.0}))
    assert not np.allclose(back.scores(maze, points, other_world), back.scores(maze, points))


def test_ordinal_first_pick_is_the_models_top_and_engines_agree(relative_model, maze):
    space = relative_model.space
    scores = relative_model.scores(maze, list(space.points()))
    runs = []
    for engine in (InlineEngine(), LocalEngine(workers=2)):
        try:
            strat = make_strategy("ordinal", model=relative_model, explore=0.5, portfolio=False)
            study = create_study(Scenario.default(maze), space, strat, seed=4, engine=engine, batch=3)
            runs.append(study.run(budget=10))
        finally:
            engine.close()
    first = [t.point for t in runs[0].trials]
    assert first == [t.point for t in runs[1].trials]
    assert space.index_of(first[0]) == int(np.argmax(scores))
    assert len({space.key(p) for p in first}) == len(first)


def test_ordinal_proposes_the_zero_shot_portfolio_first(relative_model, maze):
    space = relative_model.space
    assert len(relative_model.portfolio) == 8 and relative_model.members.shape == (2, relative_model.n_design)
    strat = make_strategy("ordinal", model=relative_model)
    strat.start(space, Scenario.default(maze), 0)
    assert strat.ask_batch(8) == relative_model.portfolio


def test_ordinal_searches_the_best_points_neighbourhood_after_the_portfolio(relative_model, maze):
    """After the portfolio, the next ``trust`` model picks differ from the best point told so far in one knob."""
    space = relative_model.space
    strat = make_strategy("ordinal", model=relative_model, trust=3, explore=0.0)
    strat.start(space, Scenario.default(maze), 0)
    portfolio = strat.ask_batch(8)
    costs = [5.0, 3.0, 9.0, 4.0, 8.0, 7.0, 6.0, 5.5]
    for p, c in zip(portfolio, costs):
        strat.tell(p, out(1.0, c))
    best = np.array([space.knobs[k].levels.index(portfolio[1][kn.name]) for k, kn in enumerate(space.knobs)])
    picks = strat.ask_batch(5)
    differ = [sum(space.knobs[k].levels.index(p[kn.name]) != best[k] for k, kn in enumerate(space.knobs))
              for p in picks]
    assert differ[:3] == [1, 1, 1] and all(d > 0 for d in differ)


def test_study_gives_the_strategy_its_scenario(maze, small_space):
    seen = {}

    class Probe(Strategy):
        def start(self, space, scenario, seed):
            super().start(space, scenario, seed)
            seen["horizon"] = self.scenario.horizon

        def ask(self):
            return None

    create_study(Scenario(maze, horizon=33), small_space, Probe()).run(budget=1)
    assert seen["horizon"] == 33


def test_fast_encodings_match_the_reference_ones():
    from mazeplan.tune.space import default_space

    space = default_space()
    points = [space.point_at(i) for i in range(0, space.size, 7)]
    assert np.allclose(space.encode_many(points), np.array([space.encode(p) for p in points]), rtol=0, atol=1e-12)
    assert np.array_equal(space.grid_values()[::7], space.values(points))
