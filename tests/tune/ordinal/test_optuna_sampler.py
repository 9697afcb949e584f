"""OrdinalSampler: the ordinal ranker inside an Optuna study, in Optuna's own storage."""

from __future__ import annotations

import optuna
import pytest

from mazeplan.generate import multi_modal
from mazeplan.tune.ordinal.optuna_sampler import OUTCOME_ATTR, OrdinalSampler, design_objective
from mazeplan.tune.ordinal.search import OrdinalSearch
from mazeplan.tune.scenario import Scenario
from mazeplan.tune.space import default_space

optuna.logging.set_verbosity(optuna.logging.WARNING)


@pytest.fixture(scope="module")
def scenario():
    return Scenario.default(multi_modal(rows=12, cols=12, seed=5))


def run(scenario, n, storage=None, name="s", load=False):
    sampler = OrdinalSampler(scenario.maze, scenario=scenario, seed=3)
    if load:
        study = optuna.load_study(study_name=name, storage=storage, sampler=sampler)
    else:
        study = optuna.create_study(study_name=name, storage=storage, sampler=sampler)
    study.optimize(design_objective(scenario), n_trials=n)
    return study


def test_first_proposal_is_the_rankers_top_pick(scenario):
    study = run(scenario, 1)
    search = OrdinalSearch()
    search.start(default_space(), scenario, 3)
    assert study.trials[0].params == search.ask()
    assert OUTCOME_ATTR in study.trials[0].user_attrs


def test_resume_from_optuna_storage_gives_the_same_proposals(scenario, tmp_path):
    storage = f"sqlite:///{tmp_path / 'optuna.db'}"
    run(scenario, 4, storage)
    resumed = run(scenario, 3, storage, load=True)
    straight = run(scenario, 7)
    assert [t.params for t in resumed.trials] == [t.params for t in straight.trials]
    assert [t.value for t in resumed.trials] == pytest.approx([t.value for t in straight.trials])


def test_value_only_objectives_work(scenario):
    space = default_space()

    def objective(trial):
        point = {k.name: trial.suggest_categorical(k.name, list(k.levels)) for k in space.knobs}
        return scenario.evaluate(space.to_design(point)).expected_true_cost

    study = optuna.create_study(sampler=OrdinalSampler(scenario.maze, scenario=scenario, seed=0))
    study.optimize(objective, n_trials=4)
    assert len({tuple(sorted(t.params.items())) for t in study.trials}) == 4
