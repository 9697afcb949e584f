"""Cells whose policy does not head for the goal although they could reach it, and why.

With gamma < 1 a goal bonus fades with distance: at gamma 0.99 a +200 goal 500 steps away is
worth 200 * 0.99^500, about 1.3, less than the bumps of a slippery walk along walls. The optimal
policy of such a far cell then circles where it is, and never gets to the goal although it could.
:func:`hidden_goal` finds those cells in a solution and names the cause that holds: moves that
earn reward (circling pays at any gamma), the discount (a higher gamma, checked by solving again,
makes them head for the goal), or costs on the way that no higher gamma outweighs.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from mazeplan._kernels import pick
from mazeplan.mdp.protocol import state_label
from mazeplan.solve._engine.bounded_values import gaining_cycle
from mazeplan.solve._engine.prepare import as_compact
from mazeplan.solve._engine.reachability import incoming
from mazeplan.solve.evaluation import expected_moves
from mazeplan.solve.solution import Solution

#: Causes :func:`hidden_goal` tells apart.
CAUSES = ("discount", "reward", "costs")
#: The highest discount tried when looking for one that makes hidden cells head for the goal.
HIGHEST_TRIED = 1.0 - 1e-6

#: A cell heads for the goal if its policy gets there in at most this many times the fewest moves
#: on average (slip 0.5 sideways along a wall takes twice as many moves; cells that loiter take
#: thousands of times as many).
SLACK = 4.0


@dataclass(frozen=True, eq=False)
class HiddenGoal:
    """States that can reach a terminal state but whose policy does not head for one.

    Attributes:
        states: Those states, ascending.  # [n] int64
        steps: Fewest moves from each of them to a terminal state (along moves that may happen).  # [n] int64
        gamma: The discount of the solved MDP.
        suggested_gamma: A discount of the form 0.99...9 above ``gamma`` under which every one of these
            states gets to a terminal state (found by solving again; None unless ``cause`` is ``"discount"``).
        cause: ``"discount"``; ``"reward"`` (their moves earn reward > 0: circling pays at any gamma);
            ``"costs"`` (they get there by a long way round, or no discount up to :data:`HIGHEST_TRIED`
            makes the circling ones get there); "" if none is hidden.
        earning: Where ``cause`` is ``"reward"``: the (state, reward) of the best-paid move among them.
        reward_loop: Where ``cause`` is ``"reward"``: a cycle of moves that pays and can repeat forever, in the
            MDP's own terms (cells and moves of a maze), when one is found (None otherwise).
    """

    states: np.ndarray  # [n]
    steps: np.ndarray  # [n]
    gamma: float
    suggested_gamma: float | None
    cause: str = ""
    earning: tuple[int, float] | None = None
    reward_loop: str | None = None

    @property
    def count(self) -> int:
        """How many states the discount hides the goal from."""
        return int(self.states.size)

    def summary(self, name: Callable[[int], object] | None = None) -> str:
        """One line for people, empty if nothing is hidden; ``name(state)`` words a state (default: its index)."""
        if not self.count:
            return ""
        word = name or (lambda s: f"state {s}")
        away = f"({int(self.steps.min())}-{int(self.steps.max())} moves away, median {int(np.median(self.steps))})"
        cells = f"{self.count} cells that can reach the goal {away}"
        if self.cause == "reward":
            state, reward = self.earning  # type: ignore[misc]
            loop = f" ({self.reward_loop})" if self.reward_loop else ""
            return (f"{cells} do not head for it: their moves earn reward (up to {reward:+g} a move, at "
                    f"{word(state)}){loop}, so circling pays more than arriving at any gamma; make those rewards "
                    "<= 0")
        if self.cause == "costs":
            return (f"{cells} do not head for it (they circle, or go a long way round): the costs on the short way "
                    f"outweigh the long way or circling, and no higher gamma (tried up to {HIGHEST_TRIED:g}) changes "
                    "that; lower the penalties on the way or raise the goal reward")
        return (f"discounting (gamma {self.gamma:g}) hides the goal from {self.count} cells that can reach it {away}: "
                "their policy circles instead; "
                f"--gamma {self.suggested_gamma:g} (horizon {1 / (1 - self.suggested_gamma):.0f} moves) makes "  # type: ignore[operator]
                "them head for it")


def hidden_goal(mdp: Any, solution: Solution, slack: float = SLACK) -> HiddenGoal:
    """The states that could reach a terminal state but whose policy in ``solution`` does not head
    for one: it takes, on average, more than ``slack`` times the fewest moves (or never gets there);
    with the cause (see :class:`HiddenGoal`).

    Nothing is hidden at gamma = 1. The expected moves come from one exact evaluation of the policy
    (reward -1 per move, undiscounted) on the states where it surely reaches a terminal state. Where
    no move of theirs earns reward, the MDP is solved again (exact policy iteration) at 0.9, 0.99, ...
    above its gamma, up to :data:`HIGHEST_TRIED`, until they all head for the goal (each solve starts from the
    policy of ``solution``).

    Example:
        >>> from mazeplan import Dynamics, GridMDP, PolicyIteration, RewardPolicy, parse_text
        >>> maze = parse_text("...oooooooooooooooooooG\\nS..####################\\n...####################")
        >>> rewards = RewardPolicy(step=0.0, goal=100.0, wall_bump=-1.0, penalty={"oil": 0.0})
        >>> mdp = GridMDP(maze, rewards, Dynamics(slip={"oil": 0.5}, deterministic_all=True), gamma=0.9)
        >>> hidden = hidden_goal(mdp, PolicyIteration(evaluation="exact").solve(mdp))  # 100 * 0.9^24 < the bumps
        >>> hidden.count, int(hidden.steps.max()), hidden.cause, hidden.suggested_gamma
        (11, 24, 'discount', 0.99)
    """
    c = as_compact(mdp)
    empty = np.zeros(0, dtype=np.int64)
    if c.gamma >= 1.0:
        return HiddenGoal(empty, empty, c.gamma, None)
    in_ptr, rows = incoming(c)
    steps = pick("upstream", c.n_states).moves_to(in_ptr, rows, np.flatnonzero(c.terminal), c.n_actions)
    moves = _moves(c, solution)
    hidden = np.flatnonzero(~c.terminal & (steps >= 0) & (moves > slack * steps) & np.isfinite(solution.values))
    if not hidden.size:
        return HiddenGoal(empty, empty, c.gamma, None)
    policy = np.where(solution.policy < 0, 0, solution.policy)
    earned = c.reward[hidden, policy[hidden]]
    if earned.max() > 0:
        best = int(np.argmax(earned))
        return HiddenGoal(hidden, steps[hidden], c.gamma, None, "reward", (int(hidden[best]), float(earned[best])),
                          gaining_cycle(c, state_label(mdp)))
    circling = hidden[~np.isfinite(moves[hidden])]  # the others get there, by a long way round
    digits = _digits_for(int(steps[hidden].max()), c.gamma)
    while circling.size and 1.0 - 10.0 ** -digits <= HIGHEST_TRIED * (1 + 1e-12):
        from mazeplan.solve.policy_iteration import PolicyIteration

        gamma = 1.0 - 10.0 ** -digits
        again = PolicyIteration(evaluation="exact").solve(c.with_rewards(c.reward, gamma), initial_policy=policy)
        if np.isfinite(_moves(c, again)[circling]).all():
            return HiddenGoal(hidden, steps[hidden], c.gamma, gamma, "discount")
        digits += 1
    return HiddenGoal(hidden, steps[hidden], c.gamma, None, "costs")


def _moves(c: Any, solution: Solution) -> np.ndarray:
    """Expected moves to a terminal state under the policy of ``solution`` (inf where it may never get there).  # [S]"""
    return expected_moves(c, np.where(solution.policy < 0, 0, solution.policy))


def _digits_for(steps: int, above: float) -> int:
    """The smallest d with a horizon 10^d of at least ``steps`` and 1 - 10^-d > ``above``."""
    digits = max(1, int(np.ceil(np.log10(max(steps, 1)))))
    while 1.0 - 10.0 ** -digits <= above:
        digits += 1
    return digits
