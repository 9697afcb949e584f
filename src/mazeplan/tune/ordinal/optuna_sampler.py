"""The ordinal ranker as an Optuna sampler, so a study in Optuna's own storage and dashboard can use it.

Example:
    >>> import optuna
    >>> from mazeplan import parse_text
    >>> from mazeplan.tune.scenario import Scenario
    >>> from mazeplan.tune.space import DesignSpace, Knob
    >>> maze = parse_text("S.b.\\n.o..\\n...G")
    >>> space = DesignSpace([Knob("penalty.speed_bump", (0.0, -5.0)), Knob("penalty.oil", (0.0, -5.0)),
    ...                      Knob("gamma", (0.9, 0.99))])
    >>> optuna.logging.set_verbosity(optuna.logging.WARNING)
    >>> study = optuna.create_study(sampler=OrdinalSampler(maze, space, model=None, seed=0))
    >>> study.optimize(design_objective(Scenario.default(maze), space), n_trials=3)
    >>> len(study.trials), sorted(study.best_params) == sorted(space.names)
    (3, True)
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import optuna
from optuna.distributions import BaseDistribution, CategoricalDistribution
from optuna.trial import FrozenTrial, TrialState

from mazeplan.errors import MazeplanError
from mazeplan.maze import Maze
from mazeplan.tune.ordinal.search import OrdinalSearch
from mazeplan.tune.outcome import Outcome
from mazeplan.tune.scenario import Scenario
from mazeplan.tune.space import DesignSpace, default_space
from mazeplan.tune.store.storage import OUTCOME_ATTR
from mazeplan.tune.strategies.simple import RandomSearch


def design_objective(scenario: Scenario, space: DesignSpace | None = None) -> Callable[[optuna.Trial], float]:
    """An Optuna objective (minimise) that plans a design point and judges it in ``scenario``'s true world.

    It suggests every knob of ``space`` as a categorical, stores the whole :class:`Outcome` in the
    trial's user attributes (so :class:`OrdinalSampler` sees the partial ranking, not only a number),
    and returns :meth:`Outcome.loss`.
    """
    space = space or default_space()

    def objective(trial: optuna.Trial) -> float:
        point = {k.name: trial.suggest_categorical(k.name, list(k.levels)) for k in space.knobs}
        outcome = scenario.evaluate(space.to_design(point))
        trial.set_user_attr(OUTCOME_ATTR, outcome.to_dict())
        return outcome.loss()

    return objective


def _outcome_of(trial: FrozenTrial, direction: optuna.study.StudyDirection) -> Outcome:
    """The trial's stored outcome, or one built from its value (success assumed, value as true cost)."""
    if OUTCOME_ATTR in trial.user_attrs:
        return Outcome.from_dict(trial.user_attrs[OUTCOME_ATTR])
    value = float(trial.value if trial.value is not None else float("inf"))
    cost = value if direction == optuna.study.StudyDirection.MINIMIZE else -value
    return Outcome(1.0, -cost, 0.0, {}, 0, True, 0, 0, 0.0)


class OrdinalSampler(optuna.samplers.BaseSampler):
    """Propose design points in the order of mazeplan's trained ordinal ranker, refitted on the study.

    The search space is ``space`` (categorical knobs with the space's levels); parameters outside
    it are sampled at random. Completed trials are told to the ranker in trial order, with the
    outcome :func:`design_objective` stored, or else a success with the trial's value as cost, so
    the same study gives the same proposals after a restart or from Optuna's storage.

    Args:
        maze: The maze being tuned (its features drive the model).
        space: The design space (default: :func:`~mazeplan.tune.space.default_space`, which the
            shipped model was trained on).
        scenario: The true world (default: :meth:`Scenario.default`), for scenario-relative features.
        model: A trained model (default: the shipped one); ``None`` with a custom space uses the
            shipped model only when its knobs match, else falls back to seeded random order.
        seed: Seed of the ranker's exploration.
    """

    def __init__(self, maze: Maze, space: DesignSpace | None = None, scenario: Scenario | None = None,
                 model: Any = "default", seed: int = 0):
        self.maze, self.space = maze, space or default_space()
        self.scenario = scenario or Scenario.default(maze)
        self.seed = int(seed)
        self._model = model
        self._random = optuna.samplers.RandomSampler(seed=self.seed)
        self._search: OrdinalSearch | RandomSearch | None = None
        self._told: list[int] = []
        self._proposed: set[int] = set()  # trial numbers this instance proposed a point for

    def _strategy(self) -> OrdinalSearch | RandomSearch:
        from mazeplan.tune.ordinal.model import default_model

        model = default_model() if self._model == "default" or self._model is None else self._model
        if set(model.space.names) != set(self.space.names):
            if self._model not in (None, "default"):
                raise MazeplanError(f"the model was trained on knobs {list(model.space.names)}, "
                                    f"the space has {list(self.space.names)}")
            return RandomSearch()
        return OrdinalSearch(model=model)

    def infer_relative_search_space(self, study: optuna.Study, trial: FrozenTrial) -> dict[str, BaseDistribution]:
        return {k.name: CategoricalDistribution(list(k.levels)) for k in self.space.knobs}

    def sample_relative(self, study: optuna.Study, trial: FrozenTrial,
                        search_space: dict[str, BaseDistribution]) -> dict[str, Any]:
        done = [t for t in study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,)) if t.number < trial.number]
        if self._search is None or self._told != [t.number for t in done[:len(self._told)]]:
            self._search, self._told, self._proposed = self._strategy(), [], set()
            self._search.start(self.space, self.scenario, self.seed)
        for t in done[len(self._told):]:
            if t.number not in self._proposed:
                self._search.ask()  # replay: the ranker proposed this trial's point before it was told
            self._search.tell(self.space.check_point(t.params), _outcome_of(t, study.direction))
            self._told.append(t.number)
        self._proposed.add(trial.number)
        point = self._search.ask()
        if point is None:
            return {}
        return {name: point[name] for name in search_space if name in point}

    def sample_independent(self, study: optuna.Study, trial: FrozenTrial, param_name: str,
                           param_distribution: BaseDistribution) -> Any:
        return self._random.sample_independent(study, trial, param_name, param_distribution)
