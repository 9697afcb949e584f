"""Solvers: frozen configs whose ``solve(mdp)`` returns a :class:`Solution`.

The public API is this package's modules without a leading underscore: one contract,
:class:`~mazeplan.solve.protocol.Solver`, and mazeplan's solvers that meet it. ``_engine`` (what every solver
shares, the loops included) is internal; the compiled kernels are :mod:`mazeplan._kernels`.
"""

from mazeplan.errors import IllPosedError
from mazeplan.solve.batch import solve_batch
from mazeplan.solve.evaluation import evaluate_policy, goal_directed_policy, unreachable_states
from mazeplan.solve.policy_iteration import PolicyIteration
from mazeplan.solve.protocol import Solver
from mazeplan.solve.solution import ConvergenceWarning, Solution
from mazeplan.solve.value_iteration import ModifiedPolicyIteration, ValueIteration
from mazeplan.solve.wellposed import check_well_posed

__all__ = ["ConvergenceWarning", "IllPosedError", "ModifiedPolicyIteration", "PolicyIteration", "Solution", "Solver",
           "ValueIteration", "check_well_posed", "evaluate_policy", "goal_directed_policy", "solve_batch",
           "unreachable_states"]
