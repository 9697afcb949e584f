"""Policy evaluation (the paper's Algorithm 1) for any policy, exact or iterative."""

from __future__ import annotations

from typing import Any

import numpy as np

from mazeplan._kernels import pick
from mazeplan.errors import MazeplanError
from mazeplan.mdp.compact import CompactMDP
from mazeplan.solve._engine import structured
from mazeplan.solve._engine.prepare import as_compact, check_positive, prepare
from mazeplan.solve._engine.reachability import analyse, incoming


def goal_directed_policy(mdp: Any, rewards: np.ndarray | None = None) -> np.ndarray:
    """The policy that policy iteration starts from: on the states that can surely reach a terminal state, a
    shortest-path tree to them under the costs ``-rewards`` ([S, A], default the MDP's own); -1 on terminal
    states, 0 elsewhere.  # [S] int64

    Example:
        >>> from mazeplan import GridMDP, parse_text
        >>> goal_directed_policy(GridMDP(parse_text("S.G"))).tolist()  # right, right; the goal is terminal
        [1, 1, -1]
    """
    c = as_compact(mdp)
    return analyse(c, None if rewards is None else np.asarray(rewards, dtype=np.float64).reshape(-1)).policy


def unreachable_states(mdp: Any) -> np.ndarray:
    """The states that cannot surely reach a terminal state under any policy (nor, at gamma = 1, rest in a
    zero-reward end component): what a solve marks :attr:`Solution.unreachable <mazeplan.solve.Solution.unreachable>`,
    found without solving (one pass of Dijkstra).  # [S] bool

    Example:
        >>> from mazeplan import GridMDP, parse_text
        >>> unreachable_states(GridMDP(parse_text("S#.\\n.#G"), gamma=1.0)).tolist()  # cells (0, 0), (0, 2), ...
        [True, False, True, False]
    """
    return ~analyse(as_compact(mdp)).proper


def reach_probability(mdp: Any, policy: np.ndarray) -> np.ndarray:
    """Per state, the probability that the deterministic ``policy`` ever reaches a terminal state; a state
    with no action (-1) stays where it is.  # [S]

    Exact and undiscounted: 1 where every trajectory of the policy gets there (by the policy graph), 0
    where none does, and elsewhere one evaluation (worth 1 at a terminal state), block by block
    (:mod:`mazeplan.solve._engine.structured`), so a small problem needs neither scipy nor numba.

    Example:
        >>> from mazeplan import Dynamics, GridMDP, parse_text
        >>> mdp = GridMDP(parse_text("S.G"), dynamics=Dynamics(slip={"free": 0.5}))
        >>> reach_probability(mdp, np.array([1, -1, -1])).tolist()  # the middle cell stops: nothing gets past it
        [0.0, 0.0, 1.0]
    """
    c, column, can, sure = _reaching(mdp, policy)
    probability = sure.astype(np.float64)[:, None]
    maybe = np.flatnonzero(can & ~sure)
    if maybe.size:
        structured.evaluate(c.indptr, c.succ, c.prob, np.zeros((c.n_states, c.n_actions, 1)), np.ones(1), probability,
                            column, maybe, np.ones(1, dtype=bool))
    return np.clip(probability[:, 0], 0.0, 1.0)


def expected_moves(mdp: Any, policy: np.ndarray) -> np.ndarray:
    """Per state, the expected moves the deterministic ``policy`` takes to a terminal state: inf where it may
    never get there (:func:`reach_probability` below 1), else one exact undiscounted evaluation (reward 1 a
    move), block by block.  # [S]

    Example:
        >>> from mazeplan import Dynamics, GridMDP, parse_text
        >>> mdp = GridMDP(parse_text("S.G"), dynamics=Dynamics(slip={"free": 0.5}))
        >>> expected_moves(mdp, np.array([1, 1, -1])).round(6).tolist()
        [4.0, 2.0, 0.0]
    """
    c, column, _, sure = _reaching(mdp, policy)
    moves = np.where(c.terminal, 0.0, np.inf)[:, None]
    structured.evaluate(c.indptr, c.succ, c.prob, np.ones((c.n_states, c.n_actions, 1)), np.ones(1), moves, column,
                        np.flatnonzero(sure & ~c.terminal), np.ones(1, dtype=bool))
    return moves[:, 0]


def _reaching(mdp: Any, policy: np.ndarray) -> tuple[CompactMDP, np.ndarray, np.ndarray, np.ndarray]:
    """(compact MDP, policy column with -1 as 0, states the policy may get to a terminal state from, states it
    surely does from), by the policy graph alone.  # -, [S, 1], [S], [S]"""
    c = as_compact(mdp)
    acts = np.asarray(policy, dtype=np.int64) >= 0
    column = np.where(acts, policy, 0).astype(np.int64)[:, None]
    in_ptr, rows = incoming(c)
    upstream = pick("upstream", c.n_states)
    mark = np.zeros(c.n_states, dtype=bool)
    can = np.zeros(c.n_states, dtype=bool)
    can[upstream.upstream(in_ptr, rows, column, 0, acts | c.terminal, np.flatnonzero(c.terminal), c.n_actions,
                          mark)] = True
    sure = can.copy()  # it cannot get where it never does
    sure[upstream.upstream(in_ptr, rows, column, 0, ~c.terminal, np.flatnonzero(~can), c.n_actions, mark)] = False
    return c, column, can, sure


def induced_chain(mdp: CompactMDP, policy: np.ndarray) -> CompactMDP:
    """The Markov chain a stochastic policy induces, as a one-action compact MDP.

    Args:
        mdp: The MDP.
        policy: Action probabilities per state.  # [S, A], rows sum to 1
    """
    outcome_rows = mdp.outcome_rows()
    weights = policy[outcome_rows // mdp.n_actions, outcome_rows % mdp.n_actions]
    keep = weights > 0
    rows = outcome_rows[keep] // mdp.n_actions
    counts = np.bincount(rows, minlength=mdp.n_states)
    reward = (policy * mdp.reward).sum(axis=1, keepdims=True)
    return CompactMDP(np.r_[0, np.cumsum(counts)].astype(np.int64), mdp.succ[keep],
                      (mdp.prob * weights)[keep], reward, mdp.terminal, mdp.gamma)


def _check_policy(mdp: CompactMDP, policy: Any) -> np.ndarray:
    pi = np.asarray(policy)
    s_count, a_count = mdp.n_states, mdp.n_actions
    if pi.shape == (s_count,):
        if not np.issubdtype(pi.dtype, np.integer):
            raise MazeplanError("a deterministic policy must hold integer actions")
        live = ~mdp.terminal
        if np.any((pi[live] < 0) | (pi[live] >= a_count)):
            raise MazeplanError(f"policy actions must be in 0..{a_count - 1} on non-terminal states")
        one_hot = np.zeros((s_count, a_count))
        one_hot[np.flatnonzero(live), pi[live]] = 1.0
        one_hot[mdp.terminal, 0] = 1.0
        return one_hot
    if pi.shape == (s_count, a_count):
        pi = pi.astype(np.float64)
        if np.any(pi < 0) or not np.allclose(pi.sum(axis=1), 1.0, atol=1e-8):
            raise MazeplanError("a stochastic policy must be [S, A] probabilities with rows summing to 1")
        return pi
    raise MazeplanError(f"policy must be [S] actions or [S, A] probabilities, got shape {pi.shape}")


def evaluate_policy(mdp: Any, policy: Any, *, method: str = "exact", theta: float = 1e-10,
                    max_sweeps: int = 1_000_000) -> np.ndarray:
    """Values of a given policy (the paper's Algorithm 1 when ``method="iterative"``).

    Args:
        mdp: A GridMDP, TabularMDP or CompactMDP.
        policy: [S] actions (deterministic) or [S, A] action probabilities.
        method: ``"exact"`` (block by block, see :mod:`mazeplan.solve._engine.structured`) or ``"iterative"``
            (Gauss-Seidel sweeps until the largest change is below ``theta``).
        theta: Threshold of the iterative method.
        max_sweeps: Sweep limit of the iterative method.

    Returns:
        [S] values; 0 at terminal states; -inf (gamma = 1) where the policy does not surely
        reach a terminal state.

    Example:
        >>> import numpy as np
        >>> from mazeplan import TabularMDP
        >>> P = np.array([[[0.5, 0.5], [0.0, 1.0]]])
        >>> mdp = TabularMDP(P, np.array([[-1.0], [0.0]]), 1.0, terminal=np.array([False, True]))
        >>> evaluate_policy(mdp, np.array([0, 0])).round(6).tolist()
        [-2.0, 0.0]
    """
    compact = as_compact(mdp)
    chain = induced_chain(compact, _check_policy(compact, policy))
    prepared = prepare(chain) if compact.gamma == 1.0 else None
    active = prepared.active if prepared is not None else np.flatnonzero(~compact.terminal).astype(np.int64)
    values = np.zeros((chain.n_states, 1))
    zeros = np.zeros((chain.n_states, 1), dtype=np.int64)
    gamma = np.array([chain.gamma])
    live = np.ones(1, dtype=bool)
    bellman = pick("bellman", chain.n_states)
    if method == "exact":
        if chain.succ.shape[0] == chain.n_states:  # one outcome per state: one pass over the policy graph
            bellman.evaluate_chain(chain.indptr, chain.succ, chain.reward[:, :, None], gamma, zeros, values, active,
                                    live)
        else:  # block by block in the chain's topological order
            structured.evaluate(chain.indptr, chain.succ, chain.prob, chain.reward[:, :, None], gamma, values, zeros,
                                active, live)
    elif method == "iterative":
        check_positive("theta", theta)
        history = np.zeros((1, 1))
        counts = np.zeros(1, dtype=np.int64)
        bellman.sweep_blocks(chain.indptr, chain.succ, chain.prob, chain.reward[:, :, None], gamma, values, zeros,
                              False, active, np.array([0, active.size], dtype=np.int64), float(theta),
                              int(max_sweeps), False, live, history, counts, counts.copy())
    else:
        raise MazeplanError(f"evaluation method must be 'exact' or 'iterative', got {method!r}")
    out = values[:, 0]
    if prepared is not None:
        out[prepared.unreachable] = -np.inf
    return out
