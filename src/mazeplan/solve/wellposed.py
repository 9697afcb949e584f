"""Is the MDP well posed? Refuse, before solving, rewards that make the values infinite or undefined.

Two checks, both O(nnz) (no S x S matrix):

- **Overflow** (any gamma): every reward must be finite, and the largest magnitude times the
  horizon (1 / (1 - gamma) steps, or 2**53 at gamma = 1, the most steps a float counts exactly)
  must stay below :data:`VALUE_LIMIT`; else sums of rewards could overflow.
- **Gamma = 1**: the problem must be a stochastic shortest path problem: no policy may stay away
  from the terminal states forever without losing reward every round. A policy that stays away
  forever has a closed class (a set of states whose chosen actions only lead within it); if the
  class earns 0 or more per round on average, the values are +inf, or the optimum is a policy that
  never arrives. Certificate: every action that surely stays put loses reward, and for every other
  action that may stay away (no terminal outcome), its reward plus the best such reward of each
  state it may lead to is negative; then every closed class loses on average (a class of one state
  uses an action that stays put; a larger one none, and its mean reward is a mean over its
  transitions of that pair's half-sum). When the certificate fails, a witness is sought: a closed
  class of actions earning 0 or more each (exact when no reward is positive), or two deterministic
  moves there and back earning 0 or more together (exact on 4-connected deterministic grids, whose
  cycles' means are means of such pairs). When neither is found the problem is refused too, as
  unproven.

The error names the cells (or states) of the cycle in one line.
"""

from __future__ import annotations

from mazeplan.errors import IllPosedError
from mazeplan.solve._engine.wellposed import NAMED, UNDISCOUNTED_HORIZON, VALUE_LIMIT, check_well_posed

__all__ = ["NAMED", "UNDISCOUNTED_HORIZON", "VALUE_LIMIT", "IllPosedError", "check_well_posed"]
