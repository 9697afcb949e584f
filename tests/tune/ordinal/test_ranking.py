import numpy as np
import pytest

from mazeplan import MazeplanError
from mazeplan.tune.ordinal.features import joint_features
from mazeplan.tune.ordinal.ranking import fit_ranker, kendall_tau_b, mean_kendall_tau, ranking_levels, ranking_pairs
from mazeplan.tune.ordinal.ranksvm import RankSVM, select_c
from mazeplan.tune.outcome import Outcome


def out(sp, cost, sweeps=10):
    return Outcome(sp, -cost, cost, {}, 1, sp > 0, 1, sweeps, 0.0)


def test_partial_ranking_ties_and_failures_are_incomparable():
    outs = [out(1.0, 10), out(1.0, 10), out(1.0, 12), out(0.0, 5), out(0.0, 50), out(0.9995, 11), out(0.5, 1)]
    y = ranking_levels(outs)
    assert y[0] == y[1]  # tie
    assert y[3] == y[4] == 0  # failures
    assert y[0] > y[5] > y[2] > y[6] > y[3]  # 0.9995 is "equally successful" as 1.0, then cheaper
    pairs = {tuple(p) for p in ranking_pairs(y, np.zeros(len(y), int))}
    assert (0, 1) not in pairs and (1, 0) not in pairs and (3, 4) not in pairs and (4, 3) not in pairs
    assert (0, 2) in pairs and (6, 3) in pairs and (2, 0) not in pairs
    assert len(pairs) == sum(y[i] > y[j] for i in range(len(y)) for j in range(len(y)))


def synthetic(n_mazes=8, n_points=25, seed=0):
    """Utility -(t - q)^2: the best design t depends on the maze feature q."""
    rng = np.random.default_rng(seed)
    qs = np.linspace(0.0, 1.0, n_mazes)
    t = rng.random((n_points, 1))
    data = []
    for g, q in enumerate(qs):
        utility = -((t[:, 0] - q) ** 2)
        y = np.argsort(np.argsort(utility))  # levels: higher is better
        data.append((np.array([q]), t, y, np.full(n_points, g)))
    return data


@pytest.mark.parametrize("kind", ["joint", "concat"])
def test_joint_map_ranks_maze_dependent_optimum_and_concat_cannot(kind):
    data = synthetic()
    X = np.vstack([joint_features(q, t, kind) for q, t, _, _ in data])
    y = np.concatenate([d[2] for d in data])
    groups = np.concatenate([d[3] for d in data])
    model = RankSVM(C=1e4).fit(X, y, groups)
    tau = mean_kendall_tau(model.predict(X), y, groups)
    orders = [tuple(np.argsort(-model.predict(joint_features(q, t, kind)))) for q, t, _, _ in data]
    if kind == "joint":
        assert tau > 0.9
        assert len(set(orders)) == len(data)
    else:
        # inside a maze the q part cancels: every maze gets the same ranking
        assert len(set(orders)) == 1
        assert tau < 0.5


def test_select_c_cross_validates_across_mazes():
    data = synthetic(n_mazes=6, n_points=15)
    X = np.vstack([joint_features(q, t) for q, t, _, _ in data])
    y = np.concatenate([d[2] for d in data])
    groups = np.concatenate([d[3] for d in data])
    best, table = select_c(X, y, groups, cs=(1.0, 1e4), n_splits=3)
    assert set(table) == {1.0, 1e4} and table[best] == max(table.values())


def test_estimator_contract_and_errors():
    from sklearn.base import clone

    model = RankSVM(C=3.0)
    assert clone(model).get_params()["C"] == 3.0
    assert not hasattr(model, "coef_")
    with pytest.raises(MazeplanError, match="no comparable pairs"):
        RankSVM().fit(np.ones((3, 2)), np.zeros(3))
    with pytest.raises(MazeplanError, match="C must be positive"):
        RankSVM(C=0.0).fit(np.ones((3, 2)), np.arange(3))


@pytest.mark.parametrize("seed", range(5))
def test_numpy_ranker_is_linearsvc_squared_hinge_optimum(seed):
    """``fit_ranker`` (numpy) against scikit-learn's LinearSVC on the same pairs, run to a tight tolerance."""
    from sklearn.svm import LinearSVC

    from mazeplan.tune.ordinal.ranking import pair_differences

    rng = np.random.default_rng(seed)
    X = rng.normal(size=(12, 4))
    y = rng.integers(0, 5, size=12)
    C = [0.1, 1.0, 10.0, 100.0, 3.0][seed]
    got = fit_ranker(X, y, C=C, max_pairs_per_group=2000, seed=seed)
    diff, sign, scale = pair_differences(X, y, np.zeros(12, int), 2000, seed)
    svm = LinearSVC(C=C / len(diff), loss="squared_hinge", fit_intercept=False, dual=False, tol=1e-12,
                    max_iter=100000).fit(diff, sign)
    np.testing.assert_allclose(got, svm.coef_.ravel() / scale, rtol=1e-6, atol=1e-9)
    ours = RankSVM(C=C, loss="squared_hinge", max_pairs_per_group=2000, random_state=seed).fit(X, y).coef_
    np.testing.assert_allclose(got, ours, rtol=1e-2, atol=1e-4)  # LinearSVC at its default tolerance


@pytest.mark.parametrize("seed", range(5))
def test_kendall_tau_b_is_scipy(seed):
    from scipy.stats import kendalltau

    rng = np.random.default_rng(seed)
    x, y = rng.integers(0, 4, size=15).astype(float), rng.integers(0, 3, size=15)
    assert kendall_tau_b(x, y) == pytest.approx(kendalltau(x, y).statistic, abs=1e-12)
    assert kendall_tau_b(np.ones(4), np.arange(4)) == 0.0
