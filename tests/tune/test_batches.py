"""Studies in batches of q points: what a batch changes and what it must not."""

from __future__ import annotations

import pytest

from mazeplan.tune.evaluators import PointEvaluator
from mazeplan.tune.scenario import Scenario
from mazeplan.tune.strategies import make_strategy
from mazeplan.tune.strategies.base import Strategy
from mazeplan.tune.study import create_study


def trials(result):
    return [(t.point, t.outcome.to_dict() | {"seconds": 0.0}, t.cache_hit) for t in result.trials]


@pytest.mark.parametrize("name", ["random", "grid", "qmc"])
def test_a_strategy_blind_to_outcomes_gives_the_same_trials_at_q8_and_q1(maze, small_space, name):
    sc = Scenario.default(maze)
    q8, q1 = (create_study(sc, small_space, make_strategy(name), seed=2, batch=q).run(budget=20) for q in (8, 1))
    assert q8.evaluations == q1.evaluations == 20
    assert trials(q8) == trials(q1)


@pytest.mark.parametrize("name", ["ordinal", "tpe"])
def test_an_adaptive_strategy_at_q8_finds_what_it_finds_at_q1(maze, small_space, relative_model, name):
    # run to the end of the space: the same points evaluated, each with the same outcome, the same best
    sc = Scenario.default(maze)
    options = {"model": relative_model} if name == "ordinal" else {}
    runs = {q: create_study(sc, small_space, make_strategy(name, **options), seed=3, batch=q)
            .run(budget=small_space.size) for q in (8, 1)}
    got = {q: {small_space.key(t.point): t.outcome.to_dict() | {"seconds": 0.0} for t in r.trials}
           for q, r in runs.items()}
    if name == "ordinal":  # it proposes every point once
        assert len(got[8]) == len(got[1]) == small_space.size
        assert [t.cache_hit for r in runs.values() for t in r.trials].count(True) == 0
    shared = got[8].keys() & got[1].keys()
    assert shared and all(got[8][k] == got[1][k] for k in shared)
    assert runs[8].best().outcome.to_dict() | {"seconds": 0.0} == runs[1].best().outcome.to_dict() | {"seconds": 0.0}
    again = create_study(sc, small_space, make_strategy(name, **options), seed=3, batch=8).run(budget=small_space.size)
    assert trials(again) == trials(runs[8])  # a batched run is as reproducible as an unbatched one


class Twice(Strategy):
    """Proposes each grid point twice in a row, so a batch holds duplicates."""

    name = "twice"

    def start(self, space, scenario, seed):
        super().start(space, scenario, seed)
        self._i = 0

    def ask(self):
        i, self._i = self._i // 2, self._i + 1
        return self.space.point_at(i) if i < self.space.size else None


class Counting(PointEvaluator):
    batches: list[int] = []

    def evaluate_many(self, points):
        Counting.batches.append(len(points))
        return super().evaluate_many(points)


def test_a_batch_with_duplicates_solves_each_point_once_and_serves_the_rest_from_the_cache(maze, small_space):
    sc = Scenario.default(maze)
    Counting.batches = []
    result = create_study(sc, small_space, Twice(), batch=8, evaluator=Counting(sc, small_space)).run(budget=12)
    assert result.evaluations == 12 and result.cache_hits == 11  # the 12th evaluation ends it before its twin
    assert Counting.batches == [4, 4, 4]  # 8 proposals, 4 distinct points, one batched solve
    for a, b in zip(result.trials[::2], result.trials[1::2]):
        assert a.point == b.point and b.cache_hit and not a.cache_hit and a.outcome == b.outcome


def test_an_ordinal_batch_spreads_its_model_picks(maze):
    from mazeplan.tune.ordinal.search import OrdinalSearch
    from mazeplan.tune.space import default_space

    space = default_space()

    def batch(spread):
        s = OrdinalSearch(explore=0.0, diversity=100.0, spread_batch=spread, portfolio=False)  # the bonus decides
        s.start(space, Scenario.default(maze), 0)
        return [space.values([p])[0] for p in s.ask_batch(8)]

    def closest(points):
        return min(int((a != b).sum()) for i, a in enumerate(points) for b in points[:i])

    assert closest(batch(True)) >= 3  # each pick differs in 3 knobs or more from the earlier ones
    assert closest(batch(False)) < 3  # without it, the batch is the top 8 of one scoring: near-copies
