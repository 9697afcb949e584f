"""Is the MDP well posed? Refuse, before solving, rewards that make the values infinite or undefined.

Two checks, both O(nnz) (no S x S matrix):

- **Overflow** (any gamma): every reward must be finite, and the largest magnitude times the
  horizon (1 / (1 - gamma) steps, or 2**53 at gamma = 1, the most steps a float counts exactly)
  must stay below :data:`VALUE_LIMIT`; else sums of rewards could overflow.
- **Gamma = 1**: the total reward must be defined (Puterman ch. 7; Bertsekas' stochastic shortest
  paths). A policy can repeat forever only the moves of an end component (a set of states and moves
  that a policy can stay in, visiting them all); moves in none are taken finitely often. So the
  values are finite and defined when no repeatable cycle earns more than 0, and a cycle earning 0
  does so on every move: a zero-reward end component is a place to rest, worth 0 (the gambler's
  stake of 0, FrozenLake's holes when they are not marked terminal), and positive models (gains
  taken finitely often), negative models and stochastic shortest paths pass. Refused: a repeatable
  cycle whose moves each earn 0 or more and one more than 0 (the values are infinite), two sure moves
  there and back that gain together, or earn 0 with rewards of both signs (the total never settles);
  and, when a certificate fails, what mazeplan cannot show bounded. Certificate: in every end
  component with a gain and a loss, each move's reward plus the best reward of the state it leads
  to is negative, or both are 0 (a closed class's mean reward is a mean of such half-sums; exact on
  4-connected deterministic grids).

The error names the cells (or states) of the cycle in one line.
"""

from __future__ import annotations

from mazeplan.errors import IllPosedError
from mazeplan.solve._engine.bounded_values import NAMED, UNDISCOUNTED_HORIZON, VALUE_LIMIT, check_well_posed

__all__ = ["NAMED", "UNDISCOUNTED_HORIZON", "VALUE_LIMIT", "IllPosedError", "check_well_posed"]
