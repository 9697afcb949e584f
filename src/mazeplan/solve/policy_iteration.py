"""Policy iteration: the paper's Algorithms 1-3, and its fast variants."""

from __future__ import annotations

from dataclasses import dataclass

from mazeplan.errors import MazeplanError
from mazeplan.solve._engine.loops import PolicyIterationLoop
from mazeplan.solve.dynamic_programming import DynamicProgramming


@dataclass(frozen=True, kw_only=True)
class PolicyIteration(DynamicProgramming):
    """Policy iteration: evaluate the policy, improve it greedily, stop when it is stable.

    Starts from a goal-directed policy (see :mod:`mazeplan.solve._engine.reachability`) unless
    ``initial_policy`` is given to ``solve``. Improvement keeps the current action unless
    another is better by more than ``tie_tol`` (relative to ``max(1, |Q|)``); a replaced action
    becomes the lowest-index action within that tolerance of the best.

    The defaults are the paper's algorithm (Algorithms 1-3): Gauss-Seidel evaluation sweeps over
    the states in index order until the largest change is below ``theta``. The fast paths are
    options: ``order="goal"`` (blocks downstream first, self-loops solved exactly) and
    ``evaluation="exact"``: the policy graph's strongly connected blocks evaluated exactly in
    topological order from the goal (:mod:`mazeplan.solve._engine.structured`), after the first step only
    upstream of the changed actions, with the tie margin capped at ``theta / 2`` so that the
    stable policy's Bellman residual is below ``theta``. :meth:`fast` is that choice.
    In every variant, states that reach no terminal state (gamma < 1: walled-off pockets) are solved apart first
    by exact policy iteration (their values do not depend on the rest), so that sweeps and improvement steps count
    the reachable part. (So ``PolicyIteration()`` sweeps in ``"index"`` order, the paper's, where
    :class:`~mazeplan.solve.ValueIteration` and :class:`~mazeplan.solve.ModifiedPolicyIteration`, which are not the
    paper's, default to the faster ``"goal"``.)

    Attributes:
        evaluation: ``"iterative"`` (Gauss-Seidel sweeps to ``theta``, alternating forward and
            backward) or ``"exact"``.
        theta: Evaluation threshold on the largest change in a sweep.
        max_iter: Limit on improvement steps; hitting it warns and sets ``converged=False``.
        max_sweeps: Limit on sweeps of one evaluation.
        tie_tol: Improvement tolerance.
        order: Sweep order, ``"index"`` (the paper) or ``"goal"`` (see :data:`~mazeplan.solve._engine.prepare.ORDERS`).

    Example:
        >>> from mazeplan import GridMDP, parse_text
        >>> sol = PolicyIteration().solve(GridMDP(parse_text("S..G"), gamma=1.0))
        >>> sol.values.round(6).tolist(), sol.converged
        ([197.0, 198.0, 199.0, 0.0], True)
        >>> PolicyIteration(evaluation="exact", order="goal").solve(GridMDP(parse_text("S..G"), gamma=1.0)).iterations
        1
    """

    evaluation: str = "iterative"
    theta: float = 1e-6
    max_iter: int = 10_000
    max_sweeps: int = 1_000_000
    tie_tol: float = 1e-9
    order: str = "index"

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.evaluation not in ("iterative", "exact"):
            raise MazeplanError(f"evaluation must be 'iterative' or 'exact', got {self.evaluation!r}")

    @classmethod
    def fast(cls, theta: float = 1e-6, max_iter: int = 10_000) -> PolicyIteration:
        """The fastest exact method, what :func:`~mazeplan.planning.plan` and ``mazeplan solve`` use
        unless told otherwise: exact evaluation by the policy's own blocks, in goal order. The paper's
        algorithm is one flag away: ``PolicyIteration(evaluation="iterative")``
        (``mazeplan solve --evaluation iterative``).

        Example:
            >>> PolicyIteration.fast().name
            'pi-exact-goal'
        """
        return cls(evaluation="exact", theta=theta, max_iter=max_iter, order="goal")

    @property
    def name(self) -> str:
        """Short label for tables: ``pi-iterative``, ``pi-exact``, with ``-goal`` in goal order."""
        return f"pi-{self.evaluation}" + ("-goal" if self.order == "goal" else "")

    def _loop(self) -> PolicyIterationLoop:
        return PolicyIterationLoop(name=self.name, order=self.order, evaluation=self.evaluation, theta=self.theta,
                                   max_iter=self.max_iter, max_sweeps=self.max_sweeps, tie_tol=self.tie_tol)
