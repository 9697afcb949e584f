"""Are the values bounded and defined? The proof every solver runs first, or the cycle (or the sum) that breaks
it, named in the error (public face: :mod:`mazeplan.solve.wellposed`, which says the criterion)."""

from __future__ import annotations

from collections.abc import Callable
from typing import NoReturn

import numpy as np

from mazeplan.errors import IllPosedError
from mazeplan.mdp.compact import CompactMDP
from mazeplan.solve._engine.endcomponents import cycle_through, end_component_rows, staying_rows
from mazeplan.solve._engine.reachability import incoming

#: Largest magnitude a value may reach (leaves room below the largest float, 1.8e308, for sums).
VALUE_LIMIT = 1e300
#: Steps counted at gamma = 1: the most a float counts exactly.
UNDISCOUNTED_HORIZON = 2.0**53
#: Cells named in an error before the rest is counted.
NAMED = 8


def check_well_posed(mdp: CompactMDP, label: Callable[[int], object] | None = None) -> None:
    """Raise :class:`IllPosedError` unless the values of ``mdp`` are finite and well defined.

    At gamma = 1 that is the total-reward criterion's class: every cycle a policy can repeat forever
    (every end component, :mod:`mazeplan.solve._engine.endcomponents`) either earns nothing on any of its
    moves or loses reward per round. Zero-reward cycles are allowed (staying there is worth 0), so are
    positive models whose rewards cannot repeat and negative models.

    Args:
        mdp: The compact MDP.
        label: Names a state in the message, and says the MDP is a maze of cells (e.g.
            ``GridMDP.cell_of``); default ``state N`` and its actions by number.

    Example:
        >>> from mazeplan import GridMDP, RewardPolicy, parse_text
        >>> grid = GridMDP(parse_text("S..G"), RewardPolicy(step=1.0), gamma=1.0)
        >>> check_well_posed(grid.compact(), grid.cell_of)  # doctest: +ELLIPSIS
        Traceback (most recent call last):
        ...
        mazeplan.errors.IllPosedError: with gamma = 1, the moves (0, 0) -> (0, 1) -> (0, 0) earn 2 a round ...
    """
    _check_magnitude(mdp)
    if mdp.gamma < 1.0:
        return
    reward = mdp.reward.reshape(-1)
    cyclic = _cyclic_gains(mdp)
    if cyclic is None:
        return
    gain = gaining_cycle(mdp, label, cyclic)
    if gain is not None:
        raise IllPosedError(f"with gamma = 1, {gain} and can repeat forever, so the values are infinite; "
                            "make every move's reward negative or use gamma < 1")
    found = _unproven(mdp, cyclic, reward)
    if found is None:
        return
    e, pair, x, y = found
    if pair is not None:  # it earns 0 a round (a pair that gains is a gaining cycle, refused above)
        _refuse(mdp, label, pair, "with rewards of both signs and can repeat forever, so the total is undefined")
    name = label or (lambda s: f"state {s}")
    raise IllPosedError(f"with gamma = 1, the moves from {name(x)} to {name(y)} and on earn {e / 2:g} or more "
                        "per move on average and mazeplan cannot show that no policy repeats them forever; "
                        "make every move's reward negative or use gamma < 1")


def _cyclic_gains(mdp: CompactMDP) -> np.ndarray | None:
    """The rows of end components [S * A] (rows a policy can repeat forever), or None when none of them
    gains (at gamma = 1: no gain can repeat)."""
    reward = mdp.reward.reshape(-1)
    stays = staying_rows(mdp)
    if not (stays & (reward > 0)).any():
        return None  # every cycle earns 0 on each move or loses
    cyclic, _ = end_component_rows(mdp, stays, incoming(mdp))
    return cyclic if (cyclic & (reward > 0)).any() else None  # else gains are taken only finitely often


def gaining_cycle(mdp: CompactMDP, label: Callable[[int], object] | None = None,
                  cyclic: np.ndarray | None = None) -> str | None:
    """A cycle of moves that a policy can repeat forever and that gains (its moves each earn 0 or more, or
    two sure moves there and back), in words ("the moves (0, 1) -> (0, 2) -> (0, 1) earn 0.5 a round"),
    or None; the rewards are taken
    as undiscounted whatever ``mdp.gamma`` is. ``cyclic``: the end components' rows, if known."""
    reward = mdp.reward.reshape(-1)
    rows = _cyclic_gains(mdp) if cyclic is None else cyclic
    if rows is None:
        return None
    gaining, _ = end_component_rows(mdp, rows & (reward >= 0), incoming(mdp))
    hit = np.flatnonzero(gaining & (reward > 0))
    if hit.size:
        return _describe(mdp, label, cycle_through(mdp, gaining, int(hit[0])))
    found = _unproven(mdp, rows, reward)
    pair = None if found is None else found[1]
    if pair is not None and sum(float(reward[s * mdp.n_actions + a]) for s, a in pair) > 0:
        return _describe(mdp, label, pair)  # two sure moves there and back that gain together
    return None


def _refuse(mdp: CompactMDP, label: Callable[[int], object] | None, cycle: list[tuple[int, int]], why: str) -> NoReturn:
    """Raise the error that names ``cycle`` [(state, action)] and what it earns a round."""
    raise IllPosedError(f"with gamma = 1, {_describe(mdp, label, cycle)} {why}; "
                        "make every move's reward negative or use gamma < 1")


def _describe(mdp: CompactMDP, label: Callable[[int], object] | None, cycle: list[tuple[int, int]]) -> str:
    """``cycle`` [(state, action)] and what it earns a round, in the MDP's own terms."""
    n_actions = mdp.n_actions
    earned = sum(float(mdp.reward.reshape(-1)[s * n_actions + a]) for s, a in cycle)
    row = cycle[0][0] * n_actions + cycle[0][1]
    sure = len(cycle) == 1 and mdp.indptr[row + 1] - mdp.indptr[row] == 1
    if label is not None:  # a maze: cells and moves
        if sure:
            what = f"the move that stays at {label(cycle[0][0])} (into a wall) earns {earned:g}"
        else:
            cells = [str(label(s)) for s, _ in cycle[:NAMED]] + [str(label(cycle[0][0]))]
            more = f" ... ({len(cycle)} moves)" if len(cycle) > NAMED else ""
            what = f"the moves {' -> '.join(cells)}{more} earn {earned:g} a round"
    elif sure:
        what = f"action {cycle[0][1]} at state {cycle[0][0]}, which stays there, earns {earned:g}"
    else:
        steps = [f"state {s} (action {a})" for s, a in cycle[:NAMED]] + [f"state {cycle[0][0]}"]
        more = f" ... ({len(cycle)} actions)" if len(cycle) > NAMED else ""
        what = f"the actions {' -> '.join(steps)}{more} earn {earned:g} a round"
    return what


def _unproven(mdp: CompactMDP, cyclic: np.ndarray, reward: np.ndarray,
              ) -> tuple[float, list[tuple[int, int]] | None, int, int] | None:
    """None when every cycle of ``cyclic`` rows (end components with a gain and a loss) either earns 0 on
    each move or loses on average; else (the largest pair bound, two sure moves there and back that gain or
    earn 0 with rewards of both signs or None, the states of the pair bound).

    Certificate: a policy's closed class of two or more states uses no move that surely stays put, and
    its mean reward is a mean over its transitions of the half-sums of the two moves' rewards; so if each
    move's reward plus the best reward of the next state is negative, or both are 0, every class loses or
    earns nothing at all. A move that surely stays put and earns 0 is a class of its own worth 0."""
    n_actions, n_states = mdp.n_actions, mdp.n_states
    counts = np.diff(mdp.indptr)
    row_state = np.arange(reward.size) // n_actions
    first = mdp.succ[np.minimum(mdp.indptr[:-1], max(mdp.succ.size - 1, 0))]
    loop = cyclic & (counts == 1) & (first == row_state)
    moves = cyclic & ~loop
    best = np.full(n_states, -np.inf)
    np.maximum.at(best, row_state[moves], reward[moves])
    own = np.repeat(np.where(moves, reward, -np.inf), counts)
    pair = own + best[mdp.succ]
    bad = (pair > 0) | ((pair == 0) & (own != 0))
    if not bad.any():
        return None
    e = int(np.flatnonzero(bad)[np.argmax(pair[bad])])
    x, y = int(row_state[np.searchsorted(mdp.indptr, e, side="right") - 1]), int(mdp.succ[e])
    return float(pair[e]), _sure_pair(mdp, moves & (counts == 1), first, reward), x, y


def _sure_pair(mdp: CompactMDP, sure: np.ndarray, first: np.ndarray, reward: np.ndarray,
               ) -> list[tuple[int, int]] | None:
    """Two sure moves u -> v -> u of ``sure`` rows that gain together, or earn 0 with a move that is not 0
    (exact on 4-connected deterministic grids, whose cycles' means are means of such pairs), or None."""
    n_actions, n_states = mdp.n_actions, mdp.n_states
    rows = np.flatnonzero(sure)
    u, v = rows // n_actions, first[rows].astype(np.int64)
    key = u * n_states + v
    order = np.argsort(key, kind="stable")
    keys, starts = np.unique(key[order], return_index=True)
    if not keys.size:
        return None
    top = np.maximum.reduceat(reward[rows][order], starts)  # best move u -> v
    back = np.minimum(np.searchsorted(keys, v * n_states + u), keys.size - 1)
    found = keys[back] == v * n_states + u
    total = np.where(found, reward[rows] + top[back], -np.inf)
    bad = (total > 0) | ((total == 0) & (reward[rows] != 0))
    if not bad.any():
        return None
    i = int(np.flatnonzero(bad)[np.argmax(total[bad])])
    back_rows = rows[(u == v[i]) & (v == u[i])]
    j = int(back_rows[np.argmax(reward[back_rows])])
    return [(int(u[i]), int(rows[i] % n_actions)), (j // n_actions, j % n_actions)]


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


__all__ = ["NAMED", "UNDISCOUNTED_HORIZON", "VALUE_LIMIT", "check_well_posed", "gaining_cycle"]
