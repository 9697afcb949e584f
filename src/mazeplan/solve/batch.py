"""Solve one maze under many reward policies and discounts in one call, sharing the model.

The transitions, the reachability analysis and the sweep order are built once; the kernels
then sweep :data:`TILE` value columns at a time (exact policy iteration: one; the tiles on the threads of
:func:`mazeplan.solve._engine.threads.count`, one each), so each successor lookup serves every column
of the tile while the tile's values and rewards stay in cache. Each column keeps its own
stopping rule (and, on stochastic MDPs, its own goal-directed start policy), so column k equals a
separate solve of that design point (the same arithmetic; the tests check it).
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import replace
from functools import partial
from typing import Any

import numpy as np

from mazeplan._kernels import compiled
from mazeplan.errors import MazeplanError
from mazeplan.mdp.compact import CompactMDP, check_gamma
from mazeplan.mdp.protocol import MDPLike, RewardDesignMDP, state_label
from mazeplan.rewards import RewardPolicy
from mazeplan.solve._engine import columns as cl
from mazeplan.solve._engine import threads
from mazeplan.solve._engine.prepare import Prepared, as_compact, prepare
from mazeplan.solve._engine.reachability import analyse
from mazeplan.solve.dynamic_programming import DynamicProgramming
from mazeplan.solve.policy_iteration import PolicyIteration
from mazeplan.solve.solution import Solution
from mazeplan.solve.value_iteration import ValueIteration
from mazeplan.solve.wellposed import check_well_posed
from mazeplan.values import as_array, is_number

#: Columns swept together: measured on 256 x 256 mazes with K = 64, 8 beats 4, 16 and all 64
#: (64 columns of values and rewards, 100 MB, no longer fit in cache).
TILE = 8


def solve_batch(mdp: MDPLike, rewards: Sequence[RewardPolicy | np.ndarray] | None = None,
                gammas: float | Sequence[float] | None = None, solver: DynamicProgramming | None = None,
                initial_policy: np.ndarray | None = None, initial_values: np.ndarray | None = None) -> list[Solution]:
    """Solve K design points (reward policy, gamma) of one MDP together.

    Args:
        mdp: A GridMDP (``rewards`` may then be RewardPolicy objects), or a TabularMDP/CompactMDP
            (``rewards`` as [S, A] arrays).
        rewards: K reward policies or [S, A] expected-reward arrays (default: the MDP's own, once
            per gamma).
        gammas: One discount for all, or K of them (default: the MDP's).
        solver: A :class:`~mazeplan.solve.ValueIteration` (default, ``order="goal"``),
            :class:`~mazeplan.solve.ModifiedPolicyIteration` or
            :class:`~mazeplan.solve.PolicyIteration`; its settings apply to every column.
        initial_policy: Warm start, [K, S] actions (or [S] for all).
        initial_values: Warm start, [K, S] values (or [S] for all).

    Returns:
        K solutions, in input order (``seconds`` is the wall time of the whole batch).

    Example:
        >>> from mazeplan import GridMDP, RewardPolicy, parse_text
        >>> mdp = GridMDP(parse_text("S.b.\\n....\\n...G"), gamma=0.95)
        >>> sols = solve_batch(mdp, [RewardPolicy.low_penalty(), RewardPolicy.high_penalty()], gammas=[0.9, 0.99])
        >>> [s.converged for s in sols]
        [True, True]
    """
    t0 = time.perf_counter()
    chosen = solver or ValueIteration()
    loop = chosen._loop()
    base = as_compact(mdp)
    arrays = _reward_arrays(mdp, base, rewards)
    discounts = _discounts(base, gammas, len(arrays))
    if len(arrays) == 1 and len(discounts) > 1:
        arrays = arrays * len(discounts)
    if len(arrays) != len(discounts):
        raise MazeplanError(f"got {len(arrays)} reward policies but {len(discounts)} gammas")
    k_all = len(arrays)
    pol = _per_column(initial_policy, k_all, base.n_states, "initial_policy", np.int64)
    val = _per_column(initial_values, k_all, base.n_states, "initial_values", np.float64)
    out: list[Solution | None] = [None] * k_all
    # gamma = 1 and gamma < 1 need different state sets: one shared preparation per group
    for group in (np.flatnonzero(np.array(discounts) == 1.0), np.flatnonzero(np.array(discounts) < 1.0)):
        if group.size == 0:
            continue
        g0 = float(discounts[group[0]])
        first = base.with_rewards(arrays[group[0]], g0)
        prep = prepare(first, loop.order)
        for j in group[1:]:  # prepare checked the first column's rewards and gamma: the others too
            check_well_posed(base.with_rewards(arrays[j], float(discounts[j])), state_label(mdp))
        if val is not None:
            cl.check_values(prep, val[group].T, group, state_label(mdp))
        def run_tile(tile: np.ndarray, prep: Prepared = prep) -> list[Solution]:
            reward = np.stack([arrays[j] for j in tile], axis=2)
            start = pol[tile] if pol is not None else _own_starts(prep, [arrays[j] for j in tile])
            cols = cl.make_columns(prep, reward, np.array([discounts[j] for j in tile]),
                                   None if start is None else np.ascontiguousarray(start.T),
                                   None if val is None else np.ascontiguousarray(val[tile].T))
            return loop.run(prep, cols, t0, seed_values=val is None)

        tiles = np.array_split(group, -(-group.size // _tile(chosen, base.n_states)))
        # tiles are independent: one per thread (a tile's own work then stays on its thread)
        for tile, sols in zip(tiles, threads.run([partial(run_tile, tile) for tile in tiles])):
            for j, sol in zip(tile, sols):
                out[int(j)] = sol
    seconds = time.perf_counter() - t0
    return [replace(s, seconds=seconds) for s in out if s is not None]


def _tile(solver: DynamicProgramming, n_states: int) -> int:
    """Columns per tile: :data:`TILE`, or 1 for exact policy iteration on the compiled kernels: it solves a
    tile's columns one at a time anyway, and a tile of one keeps each column's arrays contiguous (256 x 256
    with oil, 16 points: 3.5 s instead of 5.5-6.4 s in tiles of 8). On the numpy twins a tile's set-up costs
    more than the stride."""
    exact = isinstance(solver, PolicyIteration) and solver.evaluation == "exact"
    return 1 if exact and compiled(n_states) else TILE


def _own_starts(prep: Prepared, rewards: list[np.ndarray]) -> np.ndarray | None:
    """Each column's own goal-directed start policy [K, S] on a stochastic MDP, as a separate solve
    would have (measured on 128 x 128 with oil: up to 2.5x fewer improvements than the first
    column's); None on a deterministic one, whose solves take one or two improvements from either
    and where a Dijkstra search per column would cost more than the whole batch."""
    if prep.deterministic:
        return None
    return np.array([prep.reach.policy if r is prep.mdp.reward else analyse(prep.mdp, r).policy for r in rewards])


def _reward_arrays(mdp: Any, base: CompactMDP, rewards: Sequence[Any] | None) -> list[np.ndarray]:
    if rewards is None:
        return [base.reward]
    if len(rewards) == 0:
        raise MazeplanError("solve_batch needs at least one reward policy")
    arrays = []
    for i, r in enumerate(rewards):
        if isinstance(r, RewardPolicy):
            if not isinstance(mdp, RewardDesignMDP):
                raise MazeplanError("RewardPolicy rewards need a GridMDP; pass [S, A] arrays for other MDPs")
            arr = mdp.expected_rewards(r)
        else:
            arr = np.asarray(r, dtype=np.float64)
            if arr.shape != base.reward.shape:
                raise MazeplanError(f"rewards[{i}] must have shape [S, A] = {base.reward.shape}, got {arr.shape}")
            arr = arr.copy()
            arr[base.terminal] = 0.0
        if not np.all(np.isfinite(arr)):
            raise MazeplanError(f"rewards[{i}] must be finite numbers")
        arrays.append(np.ascontiguousarray(arr))
    return arrays


def _discounts(base: CompactMDP, gammas: float | Sequence[float] | None, k: int) -> list[float]:
    if gammas is None:
        return [base.gamma] * k
    if is_number(gammas) or (isinstance(gammas, np.ndarray) and gammas.ndim == 0):
        return [check_gamma(gammas)] * k  # type: ignore[arg-type]
    if isinstance(gammas, (str, bytes)) or not isinstance(gammas, (Sequence, np.ndarray)):
        raise MazeplanError(f"gammas must be a number or a sequence of numbers, got {gammas!r} "
                            f"({type(gammas).__name__})")
    return [check_gamma(g) for g in gammas]


def _per_column(x: np.ndarray | None, k: int, n_states: int, what: str, dtype: type) -> np.ndarray | None:
    if x is None:
        return None
    arr = as_array(what, x, dtype)
    if arr.shape == (n_states,):
        arr = np.repeat(arr[None], k, axis=0)
    if arr.shape != (k, n_states):
        raise MazeplanError(f"{what} must have shape [K, S] = ({k}, {n_states}) or [S], got {arr.shape}")
    return arr
