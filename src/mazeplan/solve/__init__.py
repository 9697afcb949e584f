"""Solvers: frozen configs whose ``solve(mdp)`` returns a :class:`Solution`."""

from mazeplan.solve.batch import solve_batch
from mazeplan.solve.evaluation import evaluate_policy
from mazeplan.solve.policy_iteration import PolicyIteration
from mazeplan.solve.problem import ConvergenceWarning
from mazeplan.solve.protocol import Solver
from mazeplan.solve.solution import Solution
from mazeplan.solve.value_iteration import ModifiedPolicyIteration, ValueIteration

__all__ = ["ConvergenceWarning", "ModifiedPolicyIteration", "PolicyIteration", "Solution", "Solver", "ValueIteration",
           "evaluate_policy", "solve_batch"]
