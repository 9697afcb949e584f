"""End components: sets of states with actions a policy can follow forever, moving among them all.

At gamma = 1 they decide what the total reward means. A row (state, action) that lies in no end
component is taken finitely often under every policy; the rows of an end component can all be
repeated forever (choose among them at random). So the total reward is bounded exactly when no end
component offers a policy that gains, and a zero-reward end component is a place to stay at value 0
(:mod:`mazeplan.solve._engine.bounded_values`, :mod:`mazeplan.solve._engine.prepare`). The decomposition
is the classic one: keep the rows a policy can follow forever, split them into strongly connected
components, drop the rows that leave theirs, repeat until nothing changes. Each round is O(nnz)
in compiled code (or its numpy twin on a small problem).
"""

from __future__ import annotations

from collections import deque

import numpy as np

from mazeplan._kernels import pick
from mazeplan.mdp.compact import CompactMDP


def staying_rows(mdp: CompactMDP) -> np.ndarray:
    """Rows of non-terminal states with no terminal outcome: the only rows an end component can use.  # [S * A]"""
    rows = np.repeat(~mdp.terminal, mdp.n_actions)
    hit = np.zeros(rows.size, dtype=bool)
    nonempty = np.diff(mdp.indptr) > 0
    hit[nonempty] = np.logical_or.reduceat(mdp.terminal[mdp.succ], mdp.indptr[:-1][nonempty])
    return rows & ~hit


def end_component_rows(mdp: CompactMDP, rows: np.ndarray, incoming: tuple[np.ndarray, np.ndarray],
                       ) -> tuple[np.ndarray, np.ndarray]:
    """(rows, component): the rows of ``rows`` [S * A] that lie in an end component made of such rows, and
    each state's component id (-1 where no such row is kept; the rows of one id form one maximal end
    component). ``incoming``: :func:`mazeplan.solve._engine.reachability.incoming` of ``mdp``.  # [S * A], [S]"""
    n_states, n_actions = mdp.n_states, mdp.n_actions
    alive = rows.copy()
    owner = None
    upstream, blocks = pick("upstream", n_states), pick("blocks", n_states)
    while True:
        upstream.prune(*incoming, alive, n_actions, n_states)
        kept = np.zeros(n_states, dtype=bool)
        kept[np.flatnonzero(alive) // n_actions] = True
        comp = blocks.strong_components(mdp.indptr, mdp.succ, alive, kept, np.flatnonzero(kept).astype(np.int64),
                                        n_actions).astype(np.int64)
        if not kept.any():
            return alive, comp
        if owner is None:
            owner = mdp.outcome_rows()
        leaves = alive[owner] & (comp[mdp.succ] != comp[owner // n_actions])
        if not leaves.any():
            return alive, comp
        alive[owner[leaves]] = False


def cycle_through(mdp: CompactMDP, rows: np.ndarray, start: int) -> list[tuple[int, int]]:
    """A cycle of (state, action) pairs along ``rows`` (an end component's) that begins with row
    ``start`` and comes back to its state: breadth first from the row's first outcome."""
    n_actions = mdp.n_actions
    home, first = start // n_actions, int(mdp.succ[mdp.indptr[start]])
    came = {first: -1}
    queue = deque([first])
    while queue and home not in came:
        s = queue.popleft()
        for r in range(s * n_actions, (s + 1) * n_actions):
            if rows[r]:
                for t in mdp.succ[mdp.indptr[r]:mdp.indptr[r + 1]].tolist():
                    if t not in came:
                        came[t] = r
                        queue.append(t)
    back = []
    s = home
    while s != first:
        back.append(came[s])
        s = came[s] // n_actions
    return [(home, start % n_actions), *((r // n_actions, r % n_actions) for r in reversed(back))]
