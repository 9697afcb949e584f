"""The well-posedness check every solver runs first (public face: :mod:`mazeplan.solve.wellposed`, which says how)."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from mazeplan.errors import IllPosedError
from mazeplan.mdp.compact import CompactMDP
from mazeplan.solve._engine.reachability import incoming
from mazeplan.solve._kernels import pick

#: Largest magnitude a value may reach (leaves room below the largest float, 1.8e308, for sums).
VALUE_LIMIT = 1e300
#: Steps counted at gamma = 1: the most a float counts exactly.
UNDISCOUNTED_HORIZON = 2.0**53
#: Cells named in an error before the rest is counted.
NAMED = 8


def check_well_posed(mdp: CompactMDP, label: Callable[[int], object] | None = None) -> None:
    """Raise :class:`IllPosedError` unless the values of ``mdp`` are finite and well defined.

    Args:
        mdp: The compact MDP.
        label: Names a state in the message (e.g. ``GridMDP.cell_of``); default ``state N``.

    Example:
        >>> from mazeplan import GridMDP, RewardPolicy, parse_text
        >>> grid = GridMDP(parse_text("S..G"), RewardPolicy(step=1.0), gamma=1.0)
        >>> check_well_posed(grid.compact(), grid.cell_of)  # doctest: +ELLIPSIS
        Traceback (most recent call last):
        ...
        mazeplan.errors.IllPosedError: with gamma = 1, the move that stays at (0, 0) (into a wall) earns 0 ...
    """
    name = label or (lambda s: f"state {s}")
    _check_magnitude(mdp)
    if mdp.gamma < 1.0:
        return
    n_actions = mdp.n_actions
    reward = mdp.reward.reshape(-1)
    may_stay = ~np.repeat(mdp.terminal, n_actions)
    candidates = np.flatnonzero(may_stay & (reward >= 0))
    if candidates.size == 0:
        return  # every action that does not end at a terminal state loses reward
    stays = _rows_without(mdp.indptr, mdp.succ, mdp.terminal, may_stay.copy())
    if not stays[candidates].any():
        return
    # only now the O(S * A) integer arrays (1.2 GB at 4096 x 4096, the peak of a solve there)
    counts = np.diff(mdp.indptr)
    row_state = np.arange(reward.size) // n_actions
    # A class of two or more states never uses an action that surely stays put (its state would be a
    # class alone): such actions are checked on their own, and left out of the pairs.
    first = mdp.succ[np.minimum(mdp.indptr[:-1], max(mdp.succ.size - 1, 0))]
    loop = stays & (counts == 1) & (first == row_state)
    moves = stays & ~loop
    best = np.full(mdp.n_states, -np.inf)
    np.maximum.at(best, row_state[moves], reward[moves])
    pair = np.repeat(np.where(moves, reward, -np.inf), counts) + best[mdp.succ]
    if pair.max(initial=-np.inf) < 0 and not (reward[loop] >= 0).any():
        return
    found = _witness(mdp, stays, reward, first, moves & (counts == 1))
    if found is not None:
        cycle, earned = found
        if len(cycle) == 2:
            what = f"the move that stays at {name(cycle[0])} (into a wall) earns {earned:g}"
        else:
            more = f" ... ({len(cycle) - 1} moves)" if len(cycle) > NAMED + 1 else ""
            what = f"the moves {' -> '.join(str(name(s)) for s in cycle[:NAMED + 1])}{more} earn {earned:g} a round"
        raise IllPosedError(f"with gamma = 1, {what} and can repeat forever, so the values are infinite or undefined; "
                            "make every move's reward negative or use gamma < 1")
    e = int(np.argmax(pair))
    x, y = int(row_state[np.searchsorted(mdp.indptr, e, side="right") - 1]), int(mdp.succ[e])
    raise IllPosedError(f"with gamma = 1, the moves from {name(x)} to {name(y)} and on earn {pair[e] / 2:g} or more "
                        "per move on average and mazeplan cannot show that no policy repeats them forever; "
                        "make every move's reward negative or use gamma < 1")


def _check_magnitude(mdp: CompactMDP) -> None:
    if not np.isfinite(mdp.reward).all():
        raise IllPosedError("every reward must be a finite number; the MDP has inf or nan rewards")
    largest = float(np.abs(mdp.reward).max(initial=0.0))
    horizon = UNDISCOUNTED_HORIZON if mdp.gamma == 1.0 else 1.0 / (1.0 - mdp.gamma)
    if largest * horizon > VALUE_LIMIT:
        steps = "2**53 steps at gamma = 1" if mdp.gamma == 1.0 else f"about {horizon:.3g} steps at gamma " \
            f"{mdp.gamma:g}"
        raise IllPosedError(f"rewards as large as {largest:g} in magnitude can sum past the largest float over the "
                            f"horizon ({steps}); keep every reward below {VALUE_LIMIT / horizon:.3g} in magnitude")


def _rows_without(indptr: np.ndarray, succ: np.ndarray, banned: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """``rows`` (bool per row) minus the rows with an outcome in ``banned``."""
    hit = np.zeros(rows.size, dtype=bool)
    counts = np.diff(indptr)
    nonempty = counts > 0
    hit[nonempty] = np.logical_or.reduceat(banned[succ], indptr[:-1][nonempty])
    return rows & ~hit


def _witness(mdp: CompactMDP, stays: np.ndarray, reward: np.ndarray, first: np.ndarray,
             sure: np.ndarray) -> tuple[list[int], float] | None:
    """(states of a cycle, first repeated at the end; its expected reward a round) whose moves earn
    0 or more and can repeat forever, or None: a closed class of actions earning 0 or more each,
    else two deterministic moves there and back (``sure``: the rows with one outcome, ``first``,
    that is not their own state)."""
    n_actions, n_states = mdp.n_actions, mdp.n_states
    alive = stays & (reward >= 0)
    pick("upstream", n_states).prune(*incoming(mdp), alive, n_actions, n_states)
    if alive.any():
        return _follow(mdp.indptr, mdp.succ, alive, reward, n_actions, int(np.flatnonzero(alive)[0]) // n_actions)
    rows = np.flatnonzero(sure)
    u, v = rows // n_actions, first[rows].astype(np.int64)
    key = u * n_states + v
    order = np.argsort(key, kind="stable")
    keys, starts = np.unique(key[order], return_index=True)
    top = np.maximum.reduceat(reward[rows][order], starts) if starts.size else np.zeros(0)  # best move u -> v
    back = np.searchsorted(keys, v * n_states + u)
    found = back < keys.size
    found[found] = keys[back[found]] == (v * n_states + u)[found]
    total = np.where(found, reward[rows] + top[np.minimum(back, max(keys.size - 1, 0))], -np.inf)
    if total.size and total.max() >= 0:
        i = int(np.argmax(total))
        return [int(u[i]), int(v[i]), int(u[i])], float(total[i])
    return None


def _follow(indptr: np.ndarray, succ: np.ndarray, alive: np.ndarray, reward: np.ndarray, n_actions: int,
            start: int) -> tuple[list[int], float]:
    """From ``start``, take each state's first alive row and its first outcome until a state repeats."""
    seen: dict[int, int] = {}
    path: list[int] = []
    earned: list[float] = []
    s = start
    while s not in seen:
        seen[s] = len(path)
        path.append(s)
        row = s * n_actions + int(np.flatnonzero(alive[s * n_actions:(s + 1) * n_actions])[0])
        earned.append(float(reward[row]))
        s = int(succ[indptr[row]])
    return [*path[seen[s]:], s], sum(earned[seen[s]:])


__all__ = ["NAMED", "UNDISCOUNTED_HORIZON", "VALUE_LIMIT", "check_well_posed"]
