"""The paper's strategy: rank every candidate with the trained ordinal model, evaluate in order.

On a new maze: score every candidate point (all points of a discrete space, else a seeded pool)
with the trained model; propose the best-scored point not yet proposed; after each told result,
refit a small ranking SVM on this maze's own partial ranking over [global score, design terms],
whose scores then order the remaining candidates. A share ``explore`` of the proposals (chosen
by a seeded coin per proposal number) is a uniformly random unproposed candidate; when the
global model ranks this maze's results badly (Kendall tau below 0.1 after 8 results) the share
rises to ``explore_unlike``, so that a maze unlike the training ones is searched nearly at random.
"""

from __future__ import annotations

import numpy as np

from mazeplan.errors import MazeplanError
from mazeplan.maze import Maze
from mazeplan.scenario import Outcome
from mazeplan.tune.features import _design_terms
from mazeplan.tune.model import TunerModel, default_model
from mazeplan.tune.ranking import RankSVM, mean_kendall_tau, ranking_levels
from mazeplan.tune.space import DesignSpace, Point
from mazeplan.tune.strategies.base import Strategy


class OrdinalSearch(Strategy):
    """Model-ranked search with per-maze refitting and exploration.

    Args:
        model: A trained :class:`TunerModel` (default: the shipped one).
        explore: Share of random proposals while the model ranks this maze well.
        explore_unlike: Share once it ranks it badly.
        refit: Whether to refit on this maze's own results.
        pool: Candidates drawn from a space with continuous knobs.
        local_c: C of the per-maze refit.
    """

    name = "ordinal"

    def __init__(self, model: TunerModel | None = None, explore: float = 0.1, explore_unlike: float = 0.5,
                 refit: bool = True, pool: int = 4096, local_c: float = 10.0):
        for what, v in (("explore", explore), ("explore_unlike", explore_unlike)):
            if not 0.0 <= v <= 1.0:
                raise MazeplanError(f"{what} must be in [0, 1], got {v}")
        self.model = model
        self.explore, self.explore_unlike = explore, explore_unlike
        self.refit, self.pool, self.local_c = refit, pool, local_c

    def start(self, space: DesignSpace, maze: Maze, seed: int) -> None:
        super().start(space, maze, seed)
        model = self.model or default_model()
        if set(model.space.names) != set(space.names):
            raise MazeplanError(f"the model was trained on knobs {list(model.space.names)}, "
                                f"the space has {list(space.names)}")
        self._model = model
        if space.discrete:
            self._cands = list(space.points())
        else:
            rng = np.random.default_rng([seed, 7])
            self._cands = [space.sample(rng) for _ in range(self.pool)]
        self._index = {space.key(p): i for i, p in enumerate(self._cands)}
        t = model.encode(self._cands)
        glob = model.phi(model.maze_q(maze), t) @ model.coef
        self._global = (glob - glob.mean()) / (glob.std() or 1.0)
        self._local_x = np.hstack([self._global[:, None], _design_terms(t)])
        self._scores = self._global.copy()
        self._open = np.ones(len(self._cands), dtype=bool)
        self._seen: list[int] = []
        self._outcomes: list[Outcome] = []
        self._fitted_at = 0
        self._asked = 0
        self._unlike = False

    def ask(self) -> Point | None:
        if not self._open.any():
            return None
        self._update()
        coin = np.random.default_rng([self.seed, self._asked, 11])
        self._asked += 1
        share = self.explore_unlike if self._unlike else self.explore
        open_idx = np.flatnonzero(self._open)
        if coin.random() < share:
            i = int(open_idx[coin.integers(open_idx.size)])
        else:
            i = int(open_idx[np.argmax(self._scores[open_idx])])
        self._open[i] = False
        return dict(self._cands[i])

    def tell(self, point: Point, outcome: Outcome) -> None:
        i = self._index.get(self.space.key(point))
        if i is None:
            return
        self._open[i] = False
        self._seen.append(i)
        self._outcomes.append(outcome)

    def _update(self) -> None:
        n = len(self._seen)
        if not self.refit or n < 3 or n == self._fitted_at:
            return
        if n > 64 and n < self._fitted_at * 1.1:  # past 64 results, refit every 10 % more
            return
        self._fitted_at = n
        y = ranking_levels(self._outcomes)
        if np.unique(y).size < 2:
            return
        rows = np.array(self._seen)
        if n >= 8:
            self._unlike = mean_kendall_tau(self._global[rows], y) < 0.1
        local = RankSVM(C=self.local_c, max_pairs_per_group=2000, random_state=self.seed)
        local.fit(self._local_x[rows], y)
        s = self._local_x @ local.coef_
        self._scores = (s - s.mean()) / (s.std() or 1.0)
