import json
import os
import signal
import sqlite3
import subprocess
import sys
import textwrap

import pytest

from mazeplan import MazeplanError
from mazeplan.rollout import policy_outcome
from mazeplan.tune.engines import InlineEngine, LocalEngine, RayEngine
from mazeplan.tune.evaluators import PointEvaluator
from mazeplan.tune.scenario import Scenario
from mazeplan.tune.strategies import make_strategy
from mazeplan.tune.study import create_study


def designs(result):
    return [t.point for t in result.trials]


@pytest.mark.parametrize("name, batch", [("random", 2), ("tpe", 2), ("grid", 2), ("random", 8), ("tpe", 8)])
def test_resume_after_kill_loses_nothing(tmp_path, maze, small_space, name, batch):
    # killed at trial 6, inside a batch (its 7th point of 8, or the 1st of the 4th batch of 2): 0-6 are stored
    store = str(tmp_path / "s.db")
    full = create_study(Scenario.default(maze), small_space, make_strategy(name), seed=3, batch=batch).run(budget=14)
    script = textwrap.dedent(f"""
        import os, signal
        from mazeplan import parse_text
        from mazeplan.tune.scenario import Scenario
        from mazeplan.tune.space import DesignSpace
        from mazeplan.tune.strategies import make_strategy
        from mazeplan.tune.study import create_study
        import json
        space = DesignSpace.from_dict(json.loads({json.dumps(small_space.to_dict())!r}))
        def crash(trial):
            if trial.number == 6:
                os.kill(os.getpid(), signal.SIGKILL)
        create_study(Scenario.default(parse_text({maze_text()!r})), space, make_strategy({name!r}), seed=3,
              store={store!r}, batch={batch}).run(budget=14, on_trial=crash)
    """)
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    assert proc.returncode == -signal.SIGKILL, proc.stderr
    with sqlite3.connect(store) as db:
        kept = db.execute("SELECT COUNT(*) FROM trials").fetchone()[0]
    assert kept == 7  # trials 0..6 each committed before the kill; the rest never ran
    resumed = create_study(Scenario.default(maze), small_space, make_strategy(name), seed=3, store=store, batch=batch)
    result = resumed.run(budget=14)
    resumed.close()
    assert result.resumed == 7
    assert designs(result) == designs(full)
    assert [t.outcome.expected_true_cost for t in result.trials] == [t.outcome.expected_true_cost
                                                                     for t in full.trials]


def maze_text():
    from tests.conftest import MAZE_TEXT

    return MAZE_TEXT


def test_same_seed_same_proposals_across_engines(maze, small_space, ray_local):
    runs = {}
    for label, engine in (("inline", InlineEngine()), ("local2", LocalEngine(workers=2)), ("ray", RayEngine())):
        try:
            runs[label] = create_study(Scenario.default(maze), small_space, make_strategy("tpe"), seed=5, engine=engine,
                                batch=3).run(budget=9)
        finally:
            if label != "ray":
                engine.close()
    assert designs(runs["inline"]) == designs(runs["local2"]) == designs(runs["ray"])
    costs = {label: [t.outcome.expected_true_cost for t in r.trials] for label, r in runs.items()}
    assert costs["inline"] == costs["local2"] == costs["ray"]


def test_cache_never_changes_an_outcome(maze, small_space):
    sc = Scenario.default(maze)
    ev = PointEvaluator(sc, small_space)
    world = sc.world()
    for p in list(small_space.points())[:12] * 2:
        a = ev(p)
        (solution, _), = sc.plan([small_space.to_design(p)])
        b = policy_outcome(world, solution.policy, sc.horizon)
        assert (a.success_probability, a.expected_true_return, a.expected_steps) == \
               (b.success_probability, b.expected_return, b.expected_steps)
    # TPE re-proposes points in a small space: served from the study's cache, counted apart
    result = create_study(sc, small_space, make_strategy("tpe"), seed=0, batch=1).run(budget=12)
    fresh = [small_space.key(t.point) for t in result.trials if not t.cache_hit]
    assert result.cache_hits > 0 and result.evaluations == len(fresh) == len(set(fresh)) == 12
    assert {small_space.key(t.point) for t in result.trials if t.cache_hit} <= set(fresh)
    first = {}
    for t in result.trials:
        k = small_space.key(t.point)
        if k in first:
            assert t.cache_hit and t.outcome == first[k]
        first.setdefault(k, t.outcome)


def _die_once(job):
    flag, x = job
    if not os.path.exists(flag):
        open(flag, "w").close()
        os._exit(1)
    return x * 2


def test_dead_worker_is_retried(tmp_path):
    flag = str(tmp_path / "died")
    with LocalEngine(workers=2) as engine:
        assert engine.map(_die_once, [(flag, i) for i in range(4)]) == [0, 2, 4, 6]
        assert engine.restarts >= 1


def test_grid_without_budget_evaluates_everything(maze, small_space):
    result = create_study(Scenario.default(maze), small_space, make_strategy("grid")).run()
    assert result.evaluations == small_space.size
    assert result.best().outcome.success_probability > 0.99


@pytest.mark.parametrize("call, message", [
    (lambda sc, sp, tmp: create_study(sc, sp, make_strategy("random")).run(budget=0), "budget"),
    (lambda sc, sp, tmp: create_study(sc, sp, make_strategy("random"), batch=0), "batch"),
    (lambda sc, sp, tmp: create_study(sc, sp, make_strategy("random"), store=str(tmp / "no" / "s.db")),
     "does not exist"),
    (lambda sc, sp, tmp: create_study(sc, sp, make_strategy("anneal")), "unknown strategy"),
    (lambda sc, sp, tmp: (tmp / "x.db").write_text("hello" * 100) and create_study(sc, sp, make_strategy("random"),
                                                                          store=str(tmp / "x.db")), "not a mazeplan"),
])
def test_bad_study_inputs_error_clearly(tmp_path, maze, small_space, call, message):
    with pytest.raises(MazeplanError, match=message):
        call(Scenario.default(maze), small_space, tmp_path)


class OneByOne:
    """Evaluates one point per call (no ``evaluate_many``): the study then plans each point alone."""

    def __init__(self, inner):
        self.inner = inner

    def __call__(self, point):
        return self.inner(point)


@pytest.mark.parametrize("planner", ["fast", "paper"])
def test_batched_study_equals_unbatched(maze, small_space, planner):
    sc = Scenario(maze, planner=planner)
    ev = PointEvaluator(sc, small_space)
    runs = [create_study(sc, small_space, make_strategy("random"), seed=4, batch=8, evaluator=e).run(budget=20)
            for e in (ev, OneByOne(ev))]
    assert designs(runs[0]) == designs(runs[1])
    fields = [[(o.success_probability, o.expected_true_return, o.expected_steps, o.path_steps, o.terrain_hits,
                o.iterations, o.sweeps)
               for o in (t.outcome for t in r.trials)] for r in runs]
    assert fields[0] == fields[1]
    points = designs(runs[0])
    batch = ev.evaluate_many(points)
    assert [o.expected_true_return for o in batch] == [ev(p).expected_true_return for p in points]


def test_ask_and_tell_by_hand_is_what_run_does(maze, small_space):
    sc = Scenario.default(maze)
    ran = create_study(sc, small_space, make_strategy("random"), seed=1, batch=4).run(budget=12)
    study = create_study(sc, small_space, make_strategy("random"), seed=1, batch=4)
    for _ in range(3):
        trials = study.ask()
        assert len(trials) == 4
        for t, o in zip(trials, study.evaluate([t.point for t in trials])):
            study.tell(t, o)
    assert designs(study.result) == designs(ran) and study.result.evaluations == 12
    assert [t.number for t in study.result.trials] == list(range(12))


def test_trials_keep_the_number_they_were_asked_with_whatever_order_they_are_told_in(maze, small_space, tmp_path):
    sc = Scenario.default(maze)
    store = str(tmp_path / "s.db")
    with create_study(sc, small_space, make_strategy("grid"), store=store, batch=4) as study:
        trials = study.ask()
        outcomes = study.evaluate([t.point for t in trials])
        for t, o in reversed(list(zip(trials, outcomes))):
            done = study.tell(t, o)
            assert (done.number, done.point, done.outcome) == (t.number, t.point, o)
    with create_study(sc, small_space, make_strategy("grid"), store=store, batch=4) as again:
        assert again.result.resumed == 4
        replayed = again.ask()
        assert [again.known(t)[0] for t in replayed] == outcomes  # the store answers by number, not by order
