"""Transfer levers: the greedy portfolio, RGPE's ensemble weights, the fallback's exploration share."""

from __future__ import annotations

import itertools

import numpy as np

from mazeplan.tune.ordinal._transfer import ensemble_weights, explore_share, greedy_portfolio, ranking_mistakes


def test_greedy_portfolio_covers_a_small_table_as_the_best_cover_does():
    # 5 mazes, 6 points: point 0 covers mazes 0-2, point 3 covers 3-4, point 5 covers 1 and 4
    hits = np.zeros((5, 6), bool)
    hits[[0, 1, 2], 0] = True
    hits[[3, 4], 3] = True
    hits[[1, 4], 5] = True
    hits[2, 2] = True
    pick = greedy_portfolio(hits, np.zeros_like(hits, float), 2)
    assert pick == [0, 3]
    # the brute-force best pair covers as many mazes
    best = max(hits[:, list(c)].any(axis=1).sum() for c in itertools.combinations(range(6), 2))
    assert hits[:, pick].any(axis=1).sum() == best == 5


def test_greedy_portfolio_breaks_ties_by_quality_and_covers_again_once_all_are_covered():
    hits = np.array([[1, 1, 0], [0, 0, 1]], bool)
    quality = np.array([[0.0, 5.0, 0.0], [0.0, 0.0, 0.0]])
    pick = greedy_portfolio(hits, quality, 3)
    assert pick[0] == 1 and set(pick[:2]) == {1, 2}
    assert pick[2] == 0  # second cover: the one point left that hits a maze


def test_ranking_mistakes_and_rgpe_weights_prefer_the_ranker_that_orders_the_results():
    levels = np.array([3, 2, 1, 0])
    good = np.array([4.0, 3.0, 2.0, 1.0])
    noisy = np.array([4.0, 1.0, 3.0, 2.0])
    bad = -good
    scores = np.stack([bad, noisy, good], axis=1)
    pairs = np.array([[0, 1], [1, 2]])
    assert ranking_mistakes(scores, pairs).tolist() == [[True, False, False], [True, True, False]]
    w = ensemble_weights(scores, levels, np.random.default_rng(0))
    assert w.sum() == 1.0 and w[2] > 0.9 and w[0] == 0.0
    # no two results differ: uniform
    assert ensemble_weights(scores, np.zeros(4, int), np.random.default_rng(0)).tolist() == [1 / 3] * 3


def test_fallback_explores_more_as_the_models_edge_over_random_picks_vanishes():
    base, most = 0.2, 0.8
    assert explore_share([0.9] * 3, [0.2] * 3, base, most) == base
    assert explore_share([0.3] * 3, [0.6] * 3, base, most) == most  # the model's picks are worse: fall back
    middle = explore_share([0.55] * 3, [0.5] * 3, base, most)
    assert base < middle < most
    assert explore_share([0.1] * 2, [0.9] * 5, base, most) == base  # too few model picks to judge
