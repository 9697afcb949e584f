"""The region solve of a replan, on a :class:`~mazeplan.replanning._store.GridStore` in place.

The states upstream of a change in the policy graph (:func:`upstream`), those of them whose value provably
holds taken out (:func:`certify`), the rest cut out with every value around them held fixed
(:func:`region_mdp`) and re-solved by exact policy iteration (:func:`solve_region`), and the states next to
a solved region (:func:`touching`) whose greedy action then changes (:func:`improve`), which widen it. Each
step records what it overwrites in the store's undo journal first. :class:`~mazeplan.replanning.Replanner`
runs the loop; the searches are the compiled ``local`` kernels (beside their numpy twins).
"""

from __future__ import annotations

import numpy as np

from mazeplan._kernels import expecting, pick
from mazeplan.mdp.compact import CompactMDP
from mazeplan.mdp.grid import GridMDP
from mazeplan.replanning._store import GridStore
from mazeplan.solve.evaluation import unreachable_states
from mazeplan.solve.policy_iteration import PolicyIteration


def upstream(st: GridStore, seeds: np.ndarray) -> np.ndarray:
    """The states whose policy leads into ``seeds``, and the cells without a proper policy that may now reach
    them, ``seeds`` included.  # [n] int64"""
    if seeds.size == 0:
        return seeds
    return pick("local", st.inside.size).upstream(st.succ, st.prob, st.width, st.n_actions, st.shape[1],
                                                  st.policy[:, 0], st.inside, st.improper, seeds, st.mark)


def upstream_kept(st: GridStore, solver: PolicyIteration, seeds: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """On a deterministic store (one outcome a row): the states upstream of ``seeds`` whose value may change,
    searched as LPA* does (``local.upstream_kept``: a state that keeps its value with an action whose successor's
    value holds takes that action and is not expanded). Returns them, and the seeds that kept their value (their
    changed rows may offer a better action).  # [n], [m] int64"""
    if seeds.size == 0:
        return seeds, seeds
    region, kept = pick("local", st.inside.size).upstream_kept(
        st.succ, st.reward[:, :, 0], st.gamma, st.n_actions, st.shape[1], st.values, st.policy, st.inside,
        st.improper, st.terminal, seeds, st.local, solver.tie_tol, 0.5 * solver.theta)
    st.save(kept)
    st.policy[kept, 0] = st.local[kept]
    st.local[kept] = -1
    return region, np.intersect1d(kept, seeds)


def certify(st: GridStore, solver: PolicyIteration, region: np.ndarray,
            seeds: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Take the states whose values provably stay out of ``region`` (see ``local.certify``), each given an action
    that keeps its value. Returns the rest of the region, to re-solve, and the ``seeds`` (changed states) taken
    out, whose changed rows may offer a better action.  # [n], [m] int64"""
    st.save(region)
    st.mark[region] = True
    kept = pick("local", st.inside.size).certify(st.succ, st.prob, st.reward[:, :, 0], st.gamma, st.width,
                                                 st.n_actions, st.shape[1], st.values, st.policy, region, st.mark,
                                                 st.improper, solver.tie_tol, 0.5 * solver.theta)
    rest = region[st.mark[region]]
    st.mark[region] = False
    st.mark[seeds] = True
    changed_kept = np.sort(kept[st.mark[kept]])
    st.mark[seeds] = False
    return rest, changed_kept


def touching(st: GridStore, region: np.ndarray) -> np.ndarray:
    """The states outside ``region`` with an outcome in it (their greedy action may change).  # [m] int64"""
    return pick("local", st.inside.size).touching(st.succ, st.prob, st.width, st.n_actions, st.shape[1], st.inside,
                                                  region, st.mark)


def region_mdp(st: GridStore, region: np.ndarray) -> CompactMDP:
    """The MDP on the cells of ``region`` (ascending) with every value outside it held fixed: state
    i is ``region[i]``; an outcome leaving the region goes to state n (terminal), its value folded
    into the reward, or, into a cell with no proper policy, to state n + 1 (a trap that stays put,
    worth 0: its value is folded in; at gamma = 1, where that cell's value is -inf, it loses 1 a step)."""
    n, a, w = region.size, st.n_actions, st.width
    local = st.local
    local[region] = np.arange(n)
    slots = ((region[:, None] * a + np.arange(a)).ravel()[:, None] * w + np.arange(w)).ravel()
    succ, prob = st.succ[slots].astype(np.int64), st.prob[slots]
    keep = prob > 0
    row = np.repeat(np.arange(n * a), w)[keep]
    succ, prob = succ[keep], prob[keep]
    target = local[succ]
    local[region] = -1
    out = target < 0
    trap = out & st.improper[succ]
    value = np.where(out & ~trap, st.values[succ, 0], 0.0)
    if st.gamma < 1.0:
        value = np.where(trap, st.values[succ, 0], value)
    reward = st.reward[region, :, 0].reshape(-1) + st.gamma * np.bincount(row, prob * value, minlength=n * a)
    target = np.where(trap, n + 1, np.where(out, n, target))
    indptr = np.zeros(n * a + 2 * a + 1, dtype=np.int64)
    np.cumsum(np.bincount(row, minlength=n * a), out=indptr[1:n * a + 1])
    indptr[n * a + 1:] = indptr[n * a] + np.arange(1, 2 * a + 1)
    terminal = np.zeros(n + 2, dtype=bool)
    terminal[n] = True
    trap_reward = np.full(a, -1.0 if st.gamma == 1.0 else 0.0)  # at gamma 1 the trap state is improper
    targets = np.concatenate([target, np.repeat([n, n + 1], a)])
    return CompactMDP(indptr, targets, np.concatenate([prob, np.ones(2 * a)]),
                      np.concatenate([reward, np.zeros(a), trap_reward]).reshape(-1, a), terminal, st.gamma)


def solve_region(st: GridStore, solver: PolicyIteration, region: np.ndarray) -> None:
    """Re-solve ``region`` with the values around it fixed, from the stored policy."""
    st.save(region)
    sub = region_mdp(st, region)
    if not _leaves(sub) and st.gamma == 1.0:  # nothing in it reaches the goal or the values around it
        st.improper[region] = True
        st.values[region] = -np.inf
        st.update_inside(region)
        return
    # the stored policy where it is known; where a cell had no proper policy (walled in, just opened) its
    # action is stale, so the solver's goal-directed start takes over there (-1)
    start = np.concatenate([np.where(st.improper[region], -1, st.policy[region, 0]), np.full(2, -1)])
    # a region of a grid counts as the whole grid's work: a large grid's regions run compiled, not on the twins
    with expecting(-(-st.passable.size // max(1, region.size))):
        sol = solver.solve(sub, initial_policy=start)
    st.values[region, 0] = sol.values[:region.size]
    st.policy[region, 0] = np.maximum(sol.policy[:region.size], 0)
    st.improper[region] = sol.unreachable[:region.size] if _leaves(sub) else True
    st.update_inside(region)


def improve(st: GridStore, solver: PolicyIteration, states: np.ndarray) -> np.ndarray:
    """Greedy improvement of ``states`` (the solver's tie rule); returns those whose action changed."""
    if states.size == 0:
        return states
    st.save(states)
    before = st.policy[states, 0].copy()
    bellman = pick("bellman", st.inside.size)
    bellman.improve(st.indptr, st.succ, st.prob, st.reward, np.array([st.gamma]), st.values, st.policy, states,
                    solver.tie_tol, 0.5 * solver.theta, np.ones(1, dtype=bool), np.zeros(1, dtype=np.int64),
                    np.zeros(1))
    return states[st.policy[states, 0] != before]


def solve_afresh(st: GridStore, solver: PolicyIteration) -> None:
    """Solve the current maze from scratch and take its values, policy and flags (the rows are current)."""
    cells = np.flatnonzero(st.passable)
    st.save(np.arange(st.passable.size))
    mdp = GridMDP(st.maze(), st.rewards, st.dynamics, st.gamma)
    sol = solver.solve(mdp)
    st.values[cells, 0] = sol.values
    st.policy[cells, 0] = np.maximum(sol.policy, 0)
    st.improper[cells] = sol.unreachable if sol.unreachable.size else False
    st.improper &= ~st.terminal
    st.update_inside()


def may_cut(st: GridStore, before: np.ndarray, after: np.ndarray) -> bool:
    """Whether changing terrain codes ``before`` to ``after`` may cut a route (a cell closed, a slip changed)."""
    slip = st.dynamics.slip_by_code(st.legend)
    passable = np.array([t.passable for t in st.legend.terrains])
    return bool(np.any(passable[before] & ~passable[after]) or np.any(slip[before] != slip[after]))


def recompute_improper(st: GridStore) -> None:
    """The flags of the cells with no proper policy, over the whole grid (a pass of Dijkstra)."""
    st.save(np.arange(st.passable.size))
    whole = CompactMDP(st.indptr, st.succ, st.prob, st.reward[:, :, 0], st.terminal, st.gamma)
    st.improper = st.passable & ~st.terminal & unreachable_states(whole)
    st.update_inside()


def _leaves(sub: CompactMDP) -> bool:
    """Whether any outcome of the region's MDP reaches its terminal state."""
    n = sub.n_states - 2
    return bool(np.any(sub.succ[:sub.indptr[n * sub.n_actions]] == n))
