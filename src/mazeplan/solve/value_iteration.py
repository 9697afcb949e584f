"""Value iteration and modified policy iteration."""

from __future__ import annotations

from dataclasses import dataclass

from mazeplan.errors import MazeplanError
from mazeplan.solve._engine.loops import ModifiedPolicyIterationLoop, ValueIterationLoop
from mazeplan.solve.dynamic_programming import DynamicProgramming


@dataclass(frozen=True, kw_only=True)
class ValueIteration(DynamicProgramming):
    """Gauss-Seidel value iteration, sweeps alternating forward and backward.

    Stops when the largest change of a sweep is below ``theta``; for gamma < 1 the values are
    then within ``theta * gamma / (1 - gamma)`` of optimal. The policy is greedy with respect
    to the final values (same tie rule as :class:`~mazeplan.solve.policy_iteration.PolicyIteration`,
    starting from ``initial_policy`` when given). In ``order="goal"`` (the default) each
    strongly connected block is swept to ``theta`` downstream first, nearest the goal first, with
    self-loops solved exactly; ``order="index"`` sweeps the states in index order. In both, states that
    reach no terminal state (gamma < 1, walled-off pockets) are solved apart by exact policy iteration.

    Example:
        >>> from mazeplan import GridMDP, parse_text
        >>> ValueIteration().solve(GridMDP(parse_text("S..G"), gamma=1.0)).values.round(6).tolist()
        [197.0, 198.0, 199.0, 0.0]
    """

    theta: float = 1e-8
    max_iter: int = 1_000_000

    @property
    def name(self) -> str:
        """Short label for tables."""
        return "vi" + ("-index" if self.order == "index" else "")

    def _loop(self) -> ValueIterationLoop:
        return ValueIterationLoop(name=self.name, order=self.order, theta=self.theta, max_iter=self.max_iter,
                                  tie_tol=self.tie_tol)


@dataclass(frozen=True, kw_only=True)
class ModifiedPolicyIteration(DynamicProgramming):
    """Modified policy iteration: greedy improvement, then ``sweeps_per_eval`` evaluation sweeps.

    Stops when the Bellman residual ``max_s |max_a Q(s, a) - V(s)|`` falls below ``theta`` (so the tie
    margin of the improvement is capped at ``theta / 2``: a kept, nearly tied action would hold the
    residual above ``theta``). ``order`` as for :class:`ValueIteration`.

    Example:
        >>> from mazeplan import GridMDP, parse_text
        >>> ModifiedPolicyIteration().solve(GridMDP(parse_text("S..G"), gamma=1.0)).values.round(6).tolist()
        [197.0, 198.0, 199.0, 0.0]
    """

    theta: float = 1e-8
    sweeps_per_eval: int = 20
    max_iter: int = 100_000

    def __post_init__(self) -> None:
        super().__post_init__()
        if not (isinstance(self.sweeps_per_eval, int) and self.sweeps_per_eval >= 1):
            raise MazeplanError(f"sweeps_per_eval must be a positive integer, got {self.sweeps_per_eval!r}")

    @property
    def name(self) -> str:
        """Short label for tables."""
        return "mpi" + ("-index" if self.order == "index" else "")

    def _loop(self) -> ModifiedPolicyIterationLoop:
        return ModifiedPolicyIterationLoop(name=self.name, order=self.order, theta=self.theta,
                                           sweeps_per_eval=self.sweeps_per_eval, max_iter=self.max_iter,
                                           tie_tol=self.tie_tol)
