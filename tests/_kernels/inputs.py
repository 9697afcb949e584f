"""What the kernel tests feed both implementations: generated MDPs with random columns and policies."""

from __future__ import annotations

from types import ModuleType

import numpy as np
import pytest

from mazeplan import GridMDP


def pair(name: str) -> list[ModuleType]:
    """The compiled kernel module ``name`` and its numpy twin, as pytest parameters."""
    import importlib

    return [pytest.param(importlib.import_module(f"mazeplan._kernels.{name}{tail}"), id=kind)
            for tail, kind in (("", "compiled"), ("_np", "twin"))]


def columns(mdp: GridMDP, k: int, seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """[S, A, K] rewards (the MDP's, scaled per column), [K] gammas, [S, K] random values and policies."""
    c = mdp.compact()
    rng = np.random.default_rng(seed)
    reward = np.stack([c.reward * rng.uniform(0.5, 2.0) for _ in range(k)], axis=2)
    reward[c.terminal] = 0.0
    gamma = np.full(k, c.gamma)
    values = rng.normal(size=(c.n_states, k)) * 5
    values[c.terminal] = 0.0
    policy = rng.integers(0, c.n_actions, size=(c.n_states, k))
    return reward, gamma, values, policy
