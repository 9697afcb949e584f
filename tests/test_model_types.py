"""RewardPolicy, Dynamics, Terrain: validation, immutability, pickling (process pools and Ray ship them)."""

from __future__ import annotations

import math
import pickle

import pytest

from mazeplan import Dynamics, MazeplanError, RewardPolicy, Terrain


def test_pickle_round_trip_and_hash():
    for obj in (RewardPolicy.high_penalty(), Dynamics(connectivity=8, slip={"oil": 0.3}), Terrain("mud", "m")):
        again = pickle.loads(pickle.dumps(obj))
        assert again == obj and hash(again) == hash(obj)


def test_weights_are_read_only():
    policy = RewardPolicy.low_penalty()
    with pytest.raises(TypeError):
        policy.penalty["oil"] = 0.0  # type: ignore[index]


@pytest.mark.parametrize(("make", "message"), [
    (lambda: RewardPolicy(step=math.nan), "reward step must be a finite number"),
    (lambda: RewardPolicy(goal=math.inf), "reward goal must be a finite number"),
    (lambda: RewardPolicy(penalty={"oil": math.nan}), "penalty for 'oil' must be a finite number"),
    (lambda: RewardPolicy.preset("medium"), "unknown reward preset 'medium'"),
    (lambda: Dynamics(connectivity=6), "connectivity must be 4 or 8"),
    (lambda: Dynamics(slip={"oil": -0.1}), "slip for 'oil' must be a probability"),
    (lambda: Dynamics(slip_model="diagonal"), "slip_model must be 'sideways' or 'uniform'"),
    (lambda: Terrain("bad name", "x"), "expected letters, digits and '_'"),
    (lambda: Terrain("mud", "S"), "symbol 'S' must be one printable character"),
])
def test_bad_parameters_are_refused_clearly(make, message):
    with pytest.raises(MazeplanError) as err:
        make()
    assert message in str(err.value)


def test_sideways_and_uniform_slip_tables():
    sideways = Dynamics(slip_model="sideways").outcome_table()
    assert sideways[0].tolist() == [0.0, 0.5, 0.0, 0.5]  # up slips to right or left
    uniform = Dynamics(connectivity=8, slip_model="uniform").outcome_table()
    assert uniform[3, 3] == 0.0 and uniform[3].sum() == pytest.approx(1.0)
    assert Dynamics(connectivity=8).outcome_table()[0].tolist() == [0, 0, 0.5, 0, 0, 0, 0.5, 0]
