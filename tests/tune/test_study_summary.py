"""The tuner's report object: its plain form and its lines carry the run's counts and the study's best trial."""

from __future__ import annotations

import json

import pytest

from mazeplan import parse_text
from mazeplan.tune import Scenario, create_study, default_space, make_strategy
from mazeplan.tune.study_summary import StudySummary, stored_studies


def test_summary_reports_the_run_and_the_best_trial() -> None:
    maze = parse_text("S....\n.###.\n....G")
    study = create_study(Scenario.default(maze), default_space(), make_strategy("random"), seed=3)
    first = StudySummary.of(study, study.run(5, progress=False), 1.23456, maze="m.txt", strategy="random", seed=3,
                            batch=8, planner="fast", engine="local", store=None)
    assert (first.evaluations, first.cache_hits, first.resumed_trials, first.study_trials) == (5, 0, 0, 5)
    # the best design arrives surely by the shortest route: 2 moves down and 4 across, around the wall
    assert first.best_outcome.path_steps == 6 and first.best_outcome.success_probability == 1.0
    plain = json.loads(first.to_json())
    assert list(plain) == ["maze", "strategy", "seed", "batch", "planner", "engine", "evaluations", "cache_hits",
                           "resumed_trials", "seconds", "store", "study_trials", "best"]
    assert plain["seconds"] == 1.2346 and plain["best"]["design"] == first.best_design
    assert first.lines()[0] == "m.txt: 5 evaluations, 0 cache hits, 1.23 s"
    assert first.lines()[1].startswith("  best of the study's 5 trials: ")


def test_a_stored_study_reads_back_with_its_best_points(tmp_path) -> None:
    store = str(tmp_path / "s.db")
    study = create_study(Scenario.default(parse_text("S..\n..G")), default_space(), make_strategy("random"), seed=1,
                         store=store)
    study.run(6, progress=False)
    study.close()
    (stored,) = stored_studies(store, top=3)
    plain = stored.to_dict()
    assert plain["trials"] == 6 and plain["strategy"] == "random" and plain["seed"] == 1
    assert [t["rank"] for t in plain["top"]] == ["R0", "R1", "R2"]
    assert len({json.dumps(t["design"], sort_keys=True) for t in plain["top"]}) == 3  # distinct points
    best = stored.top[0].outcome  # the shortest route from (0, 0) to (1, 2) is 3 moves
    assert best.success_probability == 1.0 and best.path_steps == 3
    lines = stored.lines()
    assert lines[0].endswith("6 trials (6 evaluations, 0 cache hits)") and lines[2].split()[0] == "rank"


def test_an_empty_storage_is_refused_by_name(tmp_path) -> None:
    from mazeplan.errors import MazeplanError
    from mazeplan.tune.store import StudyStorage

    store = str(tmp_path / "empty.db")
    StudyStorage(store).close()
    with pytest.raises(MazeplanError, match="holds no studies"):
        stored_studies(store)
