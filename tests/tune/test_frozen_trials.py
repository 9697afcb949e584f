"""A storage's trials read back as the study's own (:func:`mazeplan.tune.study.frozen_trials`)."""

from __future__ import annotations

from mazeplan import parse_text
from mazeplan.tune.scenario import Scenario
from mazeplan.tune.store.storage import StudyStorage
from mazeplan.tune.strategies import make_strategy
from mazeplan.tune.study import create_study, frozen_trials


def test_the_stored_trials_are_the_told_ones(tmp_path, small_space):
    store = str(tmp_path / "s.db")
    with create_study(Scenario.default(parse_text("S.b.\n.o..\n...G")), small_space, make_strategy("random"),
                      seed=2, store=store, batch=3) as study:
        told = study.run(budget=6).trials
    with StudyStorage(store, read_only=True) as storage:
        [(sid, _)] = storage.studies()
        read = frozen_trials(storage, sid)
    key = [(t.number, t.point, t.outcome.to_dict(), t.cache_hit) for t in told]
    assert [(t.number, t.point, t.outcome.to_dict(), t.cache_hit) for t in read] == sorted(key, key=lambda k: k[0])
    assert len(read) == 6
