"""Cells from which the discount hides the goal.

With gamma < 1 a goal bonus fades with distance: at gamma 0.99 a +200 goal 500 steps away is
worth 200 * 0.99^500, about 1.3, less than the bumps of a slippery walk along walls. The optimal
policy of such a far cell then circles where it is, and never gets to the goal although it could.
:func:`hidden_goal` finds those cells in a solution and suggests a larger discount whose horizon
1 / (1 - gamma) reaches past the farthest of them, or an undiscounted run. Where a cycle of moves
pays (a terrain that rewards entering it), the policy circles to collect it whatever the discount:
that cause is named instead, and no discount is suggested.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from mazeplan.mdp.protocol import state_label
from mazeplan.solve._engine import structured
from mazeplan.solve._engine.prepare import as_compact
from mazeplan.solve._engine.reachability import incoming
from mazeplan.solve._engine.wellposed import gaining_cycle
from mazeplan.solve._kernels import upstream
from mazeplan.solve.solution import Solution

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
        suggested_gamma: A discount of the form 0.99...9, above ``gamma``, whose horizon 1 / (1 - gamma) is at
            least the largest of ``steps`` (None if no state is hidden, or a reward loop is the cause).
        reward_loop: A cycle of moves that pays and can repeat forever, in words, when one exists: then the
            policy circles to collect it, not because of the discount (None otherwise).
    """

    states: np.ndarray  # [n]
    steps: np.ndarray  # [n]
    gamma: float
    suggested_gamma: float | None
    reward_loop: str | None = None

    @property
    def count(self) -> int:
        """How many states the discount hides the goal from."""
        return int(self.states.size)

    def summary(self) -> str:
        """One line for people, empty if nothing is hidden."""
        if not self.count:
            return ""
        if self.reward_loop is not None:
            return (f"{self.count} cells that can reach the goal circle instead on a reward loop, whatever the "
                    f"discount: {self.reward_loop}; make the loop's rewards negative (a terrain penalty below 0)")
        return (f"discounting (gamma {self.gamma:g}) hides the goal from {self.count} cells that can reach it "
                f"({int(self.steps.min())}-{int(self.steps.max())} moves away, median {int(np.median(self.steps))}): "
                f"their policy circles instead; try --gamma {self.suggested_gamma:g} (horizon "
                f"{1 / (1 - self.suggested_gamma):.0f} moves) or --gamma 1 (undiscounted)")  # type: ignore[operator]


def hidden_goal(mdp: Any, solution: Solution, slack: float = SLACK) -> HiddenGoal:
    """The states that could reach a terminal state but whose policy in ``solution`` does not head
    for one: it takes, on average, more than ``slack`` times the fewest moves (or never gets there).

    Nothing is hidden at gamma = 1. The expected moves come from one exact evaluation of the policy
    (reward -1 per move, undiscounted) on the states where it surely reaches a terminal state.

    Example:
        >>> from mazeplan import Dynamics, GridMDP, PolicyIteration, RewardPolicy, parse_text
        >>> maze = parse_text("...oooooooooooooooooooG\\nS..####################\\n...####################")
        >>> rewards = RewardPolicy(step=0.0, goal=1.0, wall_bump=-1.0, penalty={"oil": 0.0})
        >>> mdp = GridMDP(maze, rewards, Dynamics(slip={"oil": 0.5}, deterministic_all=True), gamma=0.9)
        >>> hidden = hidden_goal(mdp, PolicyIteration(evaluation="exact").solve(mdp))  # bumps cost more than the goal
        >>> hidden.count, int(hidden.steps.max()), hidden.suggested_gamma
        (18, 24, 0.99)
    """
    c = as_compact(mdp)
    empty = np.zeros(0, dtype=np.int64)
    if c.gamma >= 1.0:
        return HiddenGoal(empty, empty, c.gamma, None)
    in_ptr, rows = incoming(c)
    terminal = np.flatnonzero(c.terminal)
    steps = upstream.moves_to(in_ptr, rows, terminal, c.n_actions)
    policy = np.where(solution.policy < 0, 0, solution.policy)[:, None]
    everywhere = np.ones(c.n_states, dtype=bool)
    mark = np.zeros(c.n_states, dtype=bool)
    can = np.zeros(c.n_states, dtype=bool)  # the policy may get to a terminal state
    can[upstream.upstream(in_ptr, rows, policy, 0, everywhere, terminal, c.n_actions, mark)] = True
    sure = can.copy()  # ... and surely does: it cannot get where it never does
    sure[upstream.upstream(in_ptr, rows, policy, 0, everywhere, np.flatnonzero(~can), c.n_actions, mark)] = False
    moves = np.full((c.n_states, 1), np.inf)
    moves[c.terminal] = 0.0
    states = np.flatnonzero(sure & ~c.terminal)
    structured.evaluate(c.indptr, c.succ, c.prob, np.ones((c.n_states, c.n_actions, 1)), np.ones(1), moves, policy,
                        states, np.ones(1, dtype=bool))
    hidden = np.flatnonzero(~c.terminal & (steps >= 0) & (moves[:, 0] > slack * steps) & np.isfinite(solution.values))
    if not hidden.size:
        return HiddenGoal(hidden, steps[hidden], c.gamma, None)
    loop = gaining_cycle(c, state_label(mdp))
    far = int(steps[hidden].max(initial=0))
    return HiddenGoal(hidden, steps[hidden], c.gamma, None if loop else _gamma_for(far, c.gamma), loop)


def _gamma_for(steps: int, above: float) -> float:
    """1 - 10^-d for the smallest d with a horizon 10^d of at least ``steps`` and 1 - 10^-d above ``above``.

    Example:
        >>> _gamma_for(24, 0.9), _gamma_for(5, 0.95)
        (0.99, 0.99)
    """
    digits = max(1, int(np.ceil(np.log10(max(steps, 1)))))
    while 1.0 - 10.0 ** -digits <= above:
        digits += 1
    return float(1.0 - 10.0 ** -digits)
