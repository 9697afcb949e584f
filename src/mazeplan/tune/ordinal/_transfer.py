"""Transfer from the training mazes to the maze in front of the tuner.

Three levers from the transfer-HPO literature, all linear in the design terms so that a
search scores every candidate with one numpy product:

* a **zero-shot portfolio** (:func:`greedy_portfolio`, Wistuba et al. 2015; Feurer et al. 2018):
  points chosen greedily on the training tables so that some point is near-best on as many
  training mazes as possible; the search proposes them first;
* a **ranking-weighted ensemble** (:func:`ensemble_weights`, after RGPE, Feurer et al. 2018): one
  small ranker per training maze (:func:`fit_members`), each weighted by how often it makes the
  fewest ranking mistakes on bootstrap resamples of this maze's results so far;
* a **fallback** (:func:`explore_share`): the share of random proposals grows when the model's
  picks on this maze rank no better than the random ones.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from mazeplan.tune.ordinal.ranking import regret_levels
from mazeplan.tune.outcome import Outcome, best_outcome, within


def greedy_portfolio(hits: np.ndarray, quality: np.ndarray, k: int) -> list[int]:
    """``k`` columns chosen greedily so that as many rows as possible have a hit among them.

    ``hits`` [M, N]: whether point n is near-best on training maze m; ``quality`` [M, N]: a
    tie-break (higher is better, e.g. the regret level). Each step takes the point that covers
    the most uncovered mazes (ties: the largest summed quality over the uncovered mazes); once
    every maze that can be covered is covered, coverage starts again (a second cover).

    Example:
        >>> hits = np.array([[1, 0, 1], [0, 1, 1], [0, 1, 0]], bool)
        >>> greedy_portfolio(hits, hits.astype(float), 2)
        [1, 0]
    """
    hits = np.asarray(hits, bool)
    quality = np.asarray(quality, float)
    m, n = hits.shape
    open_ = np.ones(m, bool)
    taken = np.zeros(n, bool)
    out: list[int] = []
    tie = quality / (np.abs(quality).max() * m + 1.0)  # below one covered maze in total
    while len(out) < min(k, n):
        gain = hits[open_].sum(axis=0) + tie[open_].sum(axis=0)
        gain[taken] = -np.inf
        if hits[open_][:, ~taken].sum() == 0 and open_.sum() < m:
            open_[:] = True  # everything coverable is covered: cover again
            continue
        j = int(np.argmax(gain))
        out.append(j)
        taken[j] = True
        open_ &= ~hits[:, j]
    return out


def portfolio_tables(tables: Sequence[tuple[Sequence[str], Sequence[Outcome]]], eps: float = 0.01
                     ) -> tuple[list[str], np.ndarray, np.ndarray]:
    """(keys, hits [M, N], quality [M, N]) of training tables, each (point keys, outcomes), over the
    keys every table holds: whether each point comes within ``eps`` of that maze's best, and its
    regret level (the tie-break of :func:`greedy_portfolio`); no keys where the tables share no point."""
    common = set(tables[0][0]).intersection(*(set(keys) for keys, _ in tables[1:]))
    keys = [k for k in tables[0][0] if k in common]
    hits = np.zeros((len(tables), len(keys)), bool)
    quality = np.zeros((len(tables), len(keys)))
    for r, (row_keys, row_outcomes) in enumerate(tables if keys else ()):
        where = dict(zip(row_keys, row_outcomes))
        outcomes = [where[k] for k in keys]
        best = best_outcome(outcomes)
        hits[r] = [within(o, best, eps) for o in outcomes]
        quality[r] = regret_levels(outcomes)
    return keys, hits, quality


def fit_members(terms: Sequence[np.ndarray], levels: Sequence[np.ndarray], n_design: int, seed: int = 0,
                C: float = 10.0) -> np.ndarray:  # noqa: N803
    """One ranking SVM per training maze over its design terms ``terms[m]`` [N_m, D] (knobs and
    their context in that maze's world, no maze features) and regret levels ``levels[m]``; its
    weights, one row per maze that has two levels at least (training: scikit-learn's, which a study never
    imports).  # [M, D]"""
    from mazeplan.tune.ordinal.ranksvm import RankSVM

    rows = [RankSVM(C=C, max_pairs_per_group=3000, random_state=seed, loss="squared_hinge").fit(t, y).coef_
            for t, y in zip(terms, levels) if np.unique(y).size >= 2]
    return np.array(rows) if rows else np.zeros((0, n_design))


def ranking_mistakes(scores: np.ndarray, pairs: np.ndarray) -> np.ndarray:
    """Which (better, worse) ``pairs`` [P, 2] of results each ranker orders wrongly (or ties), from
    the rankers' scores of the results ``scores`` [N, M].  # [P, M] bool

    Example:
        >>> ranking_mistakes(np.array([[1.0, 0.0], [0.0, 1.0]]), np.array([[0, 1]])).tolist()
        [[False, True]]
    """
    return scores[pairs[:, 0]] <= scores[pairs[:, 1]]


def result_pairs(levels: np.ndarray, rng: np.random.Generator, most: int = 2000) -> np.ndarray:
    """(better, worse) index pairs of results with different levels, all or a sample of ``most``.  # [P, 2]"""
    j, k = np.nonzero(levels[:, None] > levels[None, :])
    pairs = np.stack([j, k], axis=1)
    if len(pairs) > most:
        pairs = pairs[rng.choice(len(pairs), most, replace=False)]
    return pairs


def ensemble_weights(scores: np.ndarray, levels: np.ndarray, rng: np.random.Generator,
                     resamples: int = 64) -> np.ndarray:
    """RGPE's weights: for each ranker (a column of ``scores`` [N, M], its scores of this maze's
    results), the share of bootstrap resamples of the result pairs on which it makes the fewest
    ranking mistakes (ties split evenly); uniform while no two results differ.  # [M]

    Example:
        >>> s = np.array([[3.0, 0.0], [2.0, 1.0], [1.0, 2.0]])
        >>> ensemble_weights(s, np.array([2, 1, 0]), np.random.default_rng(0)).tolist()
        [1.0, 0.0]
    """
    m = scores.shape[1]
    pairs = result_pairs(np.asarray(levels), rng)
    if len(pairs) == 0:
        return np.full(m, 1.0 / m)
    wrong = ranking_mistakes(scores, pairs).astype(np.float64)
    counts = rng.poisson(1.0, size=(resamples, len(pairs))).astype(np.float64)
    losses = counts @ wrong  # [B, M]
    best = losses == losses.min(axis=1, keepdims=True)
    return (best / best.sum(axis=1, keepdims=True)).mean(axis=0)


def explore_share(model_ranks: Sequence[float], random_ranks: Sequence[float], base: float, most: float,
                  margin: float = 0.15) -> float:
    """The share of random proposals: ``base`` while the model's picks on this maze rank at least
    ``margin`` better (mean rank among the results, on [0, 1]) than the random picks, ``most`` when
    they rank no better, linear between; ``base`` until both kinds of pick have 3 results.

    Example:
        >>> explore_share([0.9, 0.8, 0.85], [0.3, 0.5, 0.4], 0.2, 0.8)
        0.2
        >>> explore_share([0.4, 0.5, 0.45], [0.6, 0.5, 0.4], 0.2, 0.8)
        0.8
    """
    if len(model_ranks) < 3 or len(random_ranks) < 3:
        return base
    edge = float(np.mean(model_ranks) - np.mean(random_ranks))
    return float(base + (most - base) * np.clip(1.0 - edge / margin, 0.0, 1.0))
