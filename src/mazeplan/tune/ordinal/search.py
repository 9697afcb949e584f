"""The paper's strategy: rank every candidate with the trained ordinal model, evaluate in order,
with transfer that adapts to the maze in front of it (:mod:`mazeplan.tune.ordinal._transfer`).

On a new maze: every candidate point (all points of a discrete space, else a seeded pool) gets
its design terms once (:mod:`mazeplan.tune.ordinal._candidates`), in the study's scenario (a ``relative``
model sees each point relative to the true world); from then on, scoring every candidate is one
matrix-vector product. The first proposals are the model's zero-shot portfolio (points near-best
on as many training mazes as possible). The next ``trust`` model picks search the best point's
neighbourhood (the candidates differing from it in one knob, best-scored first): where the portfolio
landed close, a local step finds the rest at a small budget. After that, a share of the proposals (a seeded coin per
proposal number) is the next point of a seeded random permutation of the candidates, the others
the best-scored unproposed point, with a bonus (``diversity``) for differing in more knobs from
every point evaluated so far. The score is a ranking-weighted ensemble of the global ranker and
the per-training-maze rankers (RGPE: each weighted by how often it ranks this maze's results
best on bootstrap resamples), blended, once ``refit_after`` results are in, with a small ranking
SVM refitted on this maze's own results, with a weight that grows with their number. The
random share is ``explore`` while the model's picks rank clearly better on this maze than the
random ones and grows to ``explore_unlike`` as that edge vanishes (the fallback: a maze where
the model is wrong is searched nearly at random). A batch (``ask_batch``) is the next q
proposals of that same rule, each model pick counting at once for the diversity bonus of the
batch's later ones (``spread_batch``). The defaults were chosen on the tuner benchmark's
training suite alone (``benchmarks/tuner/dev.py``; ``trust`` by ``benchmarks/tuner/dev_budget.py`` on the first
rule's training mazes: within 1 % at 16 evaluations in 68 % of runs instead of 52 %).
"""

from __future__ import annotations

import numpy as np

from mazeplan.errors import MazeplanError
from mazeplan.tune.ordinal._candidates import Candidates, build_candidates
from mazeplan.tune.ordinal._transfer import ensemble_weights, explore_share
from mazeplan.tune.ordinal.model import TunerModel, default_model
from mazeplan.tune.ordinal.ranking import fit_ranker, ranking_levels
from mazeplan.tune.outcome import Outcome, best_outcome
from mazeplan.tune.scenario import Scenario
from mazeplan.tune.space import DesignSpace, Point
from mazeplan.tune.strategies.base import Strategy


class OrdinalSearch(Strategy):
    """Model-ranked search with per-maze refitting and exploration.

    Args:
        model: A trained ``relative`` :class:`TunerModel` (default: the shipped one).
        explore: Share of random proposals while the model's picks rank clearly better on this
            maze than the random ones.
        explore_unlike: Share once they rank no better (the fallback).
        refit: Whether to refit on this maze's own results.
        pool: Candidates drawn from a space with continuous knobs.
        local_c: C of the per-maze refit.
        refit_after: Results needed before the first per-maze refit.
        diversity: Bonus (in standardised score units) per knob, up to 3, by which a candidate
            differs from the closest evaluated point: model picks then spread out instead of
            proposing near-copies of a point that already missed.
        spread_batch: Whether a point proposed in a batch counts at once for the diversity bonus
            of the batch's later model picks (as if evaluated), so one batch does not hold
            near-copies of one point.
        portfolio: Whether to propose the model's zero-shot portfolio first.
        ensemble: Whether to weight the per-training-maze rankers by their ranking of this maze
            (else the global ranker alone).
        trust: Model picks right after the portfolio that are drawn from the best point's
            neighbourhood (the candidates differing from it in at most ``radius`` knobs), best-scored
            first: a local search where the portfolio landed close.
        radius: The neighbourhood's size, in knobs.
    """

    name = "ordinal"

    def __init__(self, model: TunerModel | None = None, explore: float = 0.2, explore_unlike: float = 0.8,
                 refit: bool = True, pool: int = 4096, local_c: float = 10.0, refit_after: int = 8,
                 diversity: float = 0.5, spread_batch: bool = True, portfolio: bool = True, ensemble: bool = True,
                 trust: int = 8, radius: int = 1):
        for what, v in (("explore", explore), ("explore_unlike", explore_unlike)):
            if not 0.0 <= v <= 1.0:
                raise MazeplanError(f"{what} must be in [0, 1], got {v}")
        if refit_after < 2:
            raise MazeplanError(f"refit_after must be at least 2, got {refit_after}")
        self.model = model
        self.explore, self.explore_unlike = explore, explore_unlike
        self.refit, self.pool, self.local_c = refit, pool, local_c
        self.refit_after, self.diversity = refit_after, diversity
        self.spread_batch, self.portfolio, self.ensemble = spread_batch, portfolio, ensemble
        self.trust, self.radius = trust, radius

    def start(self, space: DesignSpace, scenario: Scenario, seed: int) -> None:
        super().start(space, scenario, seed)
        model = self.model or default_model()
        if set(model.space.names) != set(space.names):
            raise MazeplanError(f"the model was trained on knobs {list(model.space.names)}, "
                                f"the space has {list(space.names)}")
        self.candidates: Candidates = build_candidates(space, model, self.scenario, self.pool, seed)
        rankers = [model.design_weights(scenario.maze, scenario.from_start), *(model.members if self.ensemble else [])]
        self._rankers = np.array([w / (self.candidates.spread(w)[1] or 1.0) for w in rankers])  # standardised
        self._w_global = self._rankers[0]
        self._weights = self._w_global  # the blend of global and per-maze scores, as one weight vector
        self._first = [i for i in (self.candidates.index(p) for p in model.portfolio) if i is not None] \
            if self.portfolio else []
        n = self.candidates.size
        self._bonus = np.full(n, self.diversity * min(3, len(space.knobs)), dtype=np.float32)
        self._near = np.full(n, len(space.knobs), dtype=np.int64)  # knobs differing from the closest evaluated point
        self._open = np.ones(n, dtype=bool)
        self._random_order = np.random.default_rng([seed, 13]).permutation(n)
        self._random_next = 0
        self._seen: list[int] = []
        self._outcomes: list[Outcome] = []
        self._fitted_at = 0
        self._asked = 0
        self._share = self.explore
        self._picked: dict[int, str] = {}  # candidate -> how it was proposed (portfolio, local, model, random)
        self._trusted = 0
        self._ensemble = np.zeros(len(self._rankers))

    def ask(self) -> Point | None:
        batch = self.ask_batch(1)
        return batch[0] if batch else None

    def ask_batch(self, n: int) -> list[Point]:
        """The next ``n`` proposals: every candidate scored by one product (after a refit, if one is due)."""
        self._update()
        ranked = np.where(self._open, self.candidates.scores(self._weights) + self._bonus, -np.inf)
        local = self._neighbourhood()
        near = self._near.copy()
        out: list[Point] = []
        while len(out) < n and self._open.any():
            while self._first and not self._open[self._first[0]]:
                self._first.pop(0)
            if self._first:
                i, how = self._first.pop(0), "portfolio"
            else:
                coin = np.random.default_rng([self.seed, self._asked, 11])
                explore = self._asked > 0 and coin.random() < self._share
                self._asked += 1
                if explore:
                    while not self._open[self._random_order[self._random_next]]:
                        self._random_next += 1
                    i, how = int(self._random_order[self._random_next]), "random"
                elif local is not None and self._trusted < self.trust and np.isfinite(ranked[local]).any():
                    i, how = int(local[np.argmax(ranked[local])]), "local"
                    self._trusted += 1
                else:
                    i, how = int(np.argmax(ranked)), "model"
            self._picked[i] = how
            self._open[i] = False
            ranked[i] = -np.inf
            if self.spread_batch and self.diversity and len(out) + 1 < n:
                self._spread(ranked, near, i)
            out.append(self.candidates.point(i))
        return out

    def _neighbourhood(self) -> np.ndarray | None:
        """The candidates within :attr:`radius` knobs of the best point evaluated so far (None before any)."""
        if not self.trust or not self._outcomes or self._trusted >= self.trust:
            return None
        best = best_outcome(self._outcomes)
        centre = self._seen[next(k for k, o in enumerate(self._outcomes) if o is best)]
        levels = self.candidates.levels
        return np.flatnonzero((levels != levels[centre][None, :]).sum(axis=1) <= self.radius)

    def _spread(self, ranked: np.ndarray, near: np.ndarray, i: int) -> None:
        """Count proposal ``i`` as evaluated for the diversity bonus of the rest of its batch."""
        levels = self.candidates.levels
        differ = (levels != levels[i][None, :]).sum(axis=1)
        closer = np.flatnonzero((differ < near) & np.isfinite(ranked))
        ranked[closer] -= self.diversity * (np.minimum(near[closer], 3) - np.minimum(differ[closer], 3))
        near[closer] = differ[closer]

    def tell(self, point: Point, outcome: Outcome) -> None:
        i = self.candidates.index(point)
        if i is None:
            return
        self._open[i] = False
        if self.diversity:
            levels = self.candidates.levels
            differ = (levels != levels[i][None, :]).sum(axis=1)
            closer = np.flatnonzero(differ < self._near)
            self._near[closer] = differ[closer]
            self._bonus[closer] = self.diversity * np.minimum(differ[closer], 3)
        self._seen.append(i)
        self._outcomes.append(outcome)

    def _update(self) -> None:
        """When due: weight the rankers by this maze's results, refit on them, set the random share;
        the blend folded into one weight vector."""
        n = len(self._seen)
        if n < 2 or n == self._fitted_at:
            return
        if n > 64 and n < self._fitted_at * 1.1:  # past 64 results, refit every 10 % more
            return
        self._fitted_at = n
        y = ranking_levels(self._outcomes)
        if np.unique(y).size < 2:
            return
        rows = np.array(self._seen)
        terms = self.candidates.terms[rows].astype(np.float64)
        self._ensemble = ensemble_weights(terms @ self._rankers.T, y, np.random.default_rng([self.seed, n, 17]))
        w = self._ensemble @ self._rankers
        w_transfer = w / (self.candidates.spread(w)[1] or 1.0)
        self._weights = w_transfer
        if self.refit and n >= self.refit_after:
            glob = terms @ w_transfer
            coef = fit_ranker(np.hstack([glob[:, None], terms]), y, C=self.local_c, max_pairs_per_group=2000,
                              seed=self.seed)  # numpy: no scikit-learn import in a study
            w_local = coef[0] * w_transfer + coef[1:]  # its score as one product with D
            w_local = w_local / (self.candidates.spread(w_local)[1] or 1.0)
            weight = n / (n + 2.0 * self.refit_after)
            self._weights = (1.0 - weight) * w_transfer + weight * w_local
        lower = (y[None, :] < y[:, None]).sum(axis=1)
        ties = (y[None, :] == y[:, None]).sum(axis=1) - 1
        rank = (lower + 0.5 * ties) / (n - 1)  # each result's rank among the results, on [0, 1]
        how = [self._picked.get(i, "model").replace("local", "model") for i in self._seen]
        self._share = explore_share([r for r, h in zip(rank, how) if h == "model"],
                                    [r for r, h in zip(rank, how) if h == "random"], self.explore,
                                    self.explore_unlike)
