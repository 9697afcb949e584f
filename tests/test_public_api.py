"""The curated public API: names the issues and users rely on, kept sorted."""

import mazeplan


def test_all_is_sorted_and_importable():
    assert list(mazeplan.__all__) == sorted(mazeplan.__all__)
    for name in mazeplan.__all__:
        assert hasattr(mazeplan, name), name


def test_contract_names():
    for name in ("Maze", "Terrain", "RewardPolicy", "Dynamics", "GridMDP", "TabularMDP", "PolicyIteration",
                 "ValueIteration", "ModifiedPolicyIteration", "Solution", "evaluate_policy", "load_maze",
                 "multi_lane", "multi_modal", "perfect", "rooms", "plan"):
        assert name in mazeplan.__all__, name
