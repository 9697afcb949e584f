"""What a solved plan amounts to, as one frozen object: the solve's figures, the replans of a batch of changes, the
path, the arrival, the rewards and the hidden-goal diagnosis; :meth:`PlanSummary.to_dict` is its plain (JSON) form
and :meth:`PlanSummary.lines` the same for people (what ``mazeplan solve`` prints, with ``--json`` or without)."""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from mazeplan.maze import Cell
from mazeplan.planning import Plan
from mazeplan.solve import PolicyIteration, Solution
from mazeplan.solve.hidden import HiddenGoal, hidden_goal

#: Why a greedy path stops short of the goal, in words.
STOPS = {"loop": "it comes back to a cell it visited (a loop)", "dead_end": "it runs into a wall (a dead end)",
         "max_steps": "it ran past the step limit"}

#: The tolerance of the values the hidden-goal diagnosis reads (a looser one's values may blame the wrong cause).
DIAGNOSIS_THETA = PolicyIteration.fast().theta


def number(x: float) -> str:
    """A count or a reward as people write it: whole numbers in full, others to 6 significant digits.

    Example:
        >>> number(10_000_000.0), number(-7.41421356), number(float("-inf"))
        ('10000000', '-7.41421', '-inf')
    """
    if math.isfinite(x) and float(x).is_integer() and abs(x) < 1e16:
        return f"{int(x)}"
    return f"{x:.6g}" if not math.isfinite(x) or abs(x) < 1e6 else f"{x:.1f}"


def terrain_entered(hits: Mapping[str, int]) -> str:
    """The terrain a path enters, in words, an inflation cost's levels summed in one entry.

    Example:
        >>> terrain_entered({"oil": 1, "inflation_40": 2, "inflation_10": 1})
        'oil 1, inflation cost 3 (cost 10..40)'
    """
    from mazeplan.inflation import COST_PREFIX

    levels = sorted(int(k[len(COST_PREFIX):]) for k in hits if k.startswith(COST_PREFIX))
    words = [f"{k} {v}" for k, v in hits.items() if not k.startswith(COST_PREFIX)]
    if levels:
        cells = sum(hits[f"{COST_PREFIX}{c}"] for c in levels)
        words.append(f"inflation cost {cells} (cost {levels[0]}..{levels[-1]})")
    return ", ".join(words) or "none"


def stopped(result: Plan, what: str) -> str:
    """Why ``what`` (a path of ``result``) stops short of the goal, in words; when the start's value is 0, that the
    rewards give no reason to go (staying earns as much).

    Example:
        >>> from mazeplan import Dynamics, RewardPolicy, parse_text, plan
        >>> zero = RewardPolicy(step=0, goal=0, wall_bump=0)
        >>> lazy = plan(parse_text("S.G"), zero, Dynamics.deterministic(), gamma=1.0)
        >>> stopped(lazy, "the path")  # doctest: +ELLIPSIS
        'the path does not reach the goal: the rewards give no reason to move (the best the start can earn, 0, ...'
    """
    path = result.path
    where = f"after {path.steps} steps at {path.cells[-1]} {STOPS.get(path.reason, path.reason)}"
    if result.value_at_start == 0:
        return (f"{what} does not reach the goal: the rewards give no reason to move (the best the start can earn, 0, "
                f"is earned without arriving; give a negative --reward-step or a positive --reward-goal); {where}")
    return f"{what} does not reach the goal: {where}"


@dataclass(frozen=True)
class Replanned:
    """What one replan of a batch of changes did: cells changed, states touched, states re-solved in how many
    regions, its seconds; whether the start still reaches the goal, and then the start's value and path steps."""

    changed: int
    touched: int
    solved: int
    regions: int
    seconds: float
    reached: bool
    value_at_start: float | None = None
    path_steps: int | None = None

    def to_dict(self) -> dict[str, Any]:
        """The plain form (seconds to 6 decimals)."""
        return {"changed": self.changed, "touched": self.touched, "solved": self.solved, "regions": self.regions,
                "seconds": round(self.seconds, 6), "reached": self.reached, "value_at_start": self.value_at_start,
                "path_steps": self.path_steps}

    def line(self, k: int) -> str:
        """The replan in words, as the ``k``-th of a replay."""
        outcome = (f"value at start {number(self.value_at_start)}, path {self.path_steps} steps"  # type: ignore[arg-type]
                   if self.reached else "the goal is cut off from the start")
        return (f"replan {k}: {self.changed} cells changed, {self.touched} states touched ({self.solved} re-solved "
                f"in {self.regions} regions), {1000 * self.seconds:.2f} ms; {outcome}")


def replay(result: Plan, batches: Sequence[Mapping[Cell, str]]) -> tuple[Plan, tuple[Replanned, ...]]:
    """``result`` after each batch of changes in turn, and what each replan did: a batch that cuts the goal off from
    the start is reported as such (``reached`` false, no value or path) and the replay goes on (a later batch may
    reopen it); the plan returned is the last maze's.

    Example:
        >>> from mazeplan import parse_text, plan
        >>> last, done = replay(plan(parse_text("S..\\n...\\n..G"), gamma=1.0), [{(0, 1): "wall", (1, 0): "wall"}])
        >>> last.path.reached, done[0].changed, done[0].reached
        (False, 2, False)
    """
    if not batches:  # no replanner: its store is a copy of the whole model (at 512 x 512 most of a solve's time)
        return result, ()
    from mazeplan.replanning import followed, replanner_of

    replanner, start, replans = replanner_of(result), result.mdp.maze.start, []
    for changes in batches:
        done = replanner.replan(changes)
        row = Replanned(done.changed, done.touched, done.solved, done.regions, done.seconds,
                        replanner.reaches_goal(start))
        if row.reached:
            result = followed(result, replanner)
            row = replace(row, value_at_start=result.value_at_start, path_steps=result.path.steps)
        replans.append(row)
    return (followed(result, replanner) if not replans[-1].reached else result), tuple(replans)


@dataclass(frozen=True)
class PlanSummary:
    """A solved plan and what was done to it, for a report: how the problem was set (``source``, the solver's
    ``algorithm`` and ``evaluation`` and the solver in words, ``gamma``, the ``connectivity`` and why, the robot's
    ``footprint`` options and their line), the first solve (``solved``), the replay of ``changes`` (``replans``),
    the last maze's ``plan``, whether its path is the most likely trajectory rather than the intended moves
    (``likely``) and the hidden-goal diagnosis (``hidden``).

    Example:
        >>> from mazeplan import parse_text, plan
        >>> s = summarize(plan(parse_text("S.G"), gamma=1.0), source="m.txt", gamma=1.0)
        >>> s.to_dict()["path_steps"], s.exit_code, s.lines()[-1]
        (2, 0, 'accumulated reward 198 (discounted 198)')
    """

    source: str
    plan: Plan
    solved: Solution
    hidden: HiddenGoal
    likely: bool
    gamma: float
    algorithm: str = "pi"
    evaluation: str | None = "exact"
    solver_words: str = ""
    connectivity: int = 4
    connectivity_why: str = ""
    footprint: Mapping[str, float | None] | None = None
    footprint_line: str | None = None
    changes: str | None = None
    replans: tuple[Replanned, ...] = ()

    @property
    def reaches(self) -> bool:
        """The path reaches the goal, and the policy surely arrives or the path is its intended moves."""
        path, arrives = self.plan.path, self.plan.arrival
        return path.reached and (arrives.sure or not self.likely)

    @property
    def exit_code(self) -> int:
        """0 if :attr:`reaches`, else 1."""
        return 0 if self.reaches else 1

    def to_dict(self) -> dict[str, Any]:
        """The plain form, JSON-ready (infinite numbers as None)."""
        result, sol, path = self.plan, self.solved, self.plan.path
        maze, arrives, hidden = result.mdp.maze, result.arrival, self.hidden
        return {
            "maze": self.source,
            "algorithm": self.algorithm,
            "evaluation": self.evaluation,
            "gamma": self.gamma,
            "connectivity": self.connectivity,
            **(dict(self.footprint) if self.footprint is not None else {}),
            "converged": bool(sol.converged),
            "iterations": sol.iterations,
            "sweeps": sol.sweeps,
            "seconds": round(sol.seconds, 6),
            **({"changes": self.changes, "replans": [r.to_dict() for r in self.replans]} if self.changes else {}),
            "start": list(maze.start),
            "goal": list(maze.goal),
            "value_at_start": result.value_at_start if math.isfinite(result.value_at_start) else None,
            "reached_goal": path.reached,
            "success_probability": arrives.success_probability,
            "expected_steps": arrives.expected_steps if math.isfinite(arrives.expected_steps) else None,
            "path_kind": "most_likely" if self.likely else "intended",
            "path": [list(c) for c in path.cells],
            "path_steps": path.steps,
            "path_length": path.length,
            "terrain_hits": path.terrain_hits,
            "accumulated_reward": result.accumulated_reward(),
            "discounted_reward": result.accumulated_reward(discounted=True),
            "hidden_goal": {"cells": hidden.count, "cause": hidden.cause, "suggested_gamma": hidden.suggested_gamma,
                            "reward_loop": hidden.reward_loop,
                            **({"min_moves": int(hidden.steps.min()), "median_moves": float(np.median(hidden.steps)),
                                "max_moves": int(hidden.steps.max())} if hidden.count else {})},
        }

    def to_json(self) -> str:
        """:meth:`to_dict` as one line of JSON."""
        return json.dumps(self.to_dict())

    def lines(self) -> list[str]:
        """The summary for people, line by line."""
        result, sol, path = self.plan, self.solved, self.plan.path
        maze, arrives = result.mdp.maze, result.arrival
        out = [f"{maze.name}: {maze.shape[0]} x {maze.shape[1]}, start {maze.start}, goal {maze.goal}, "
               f"{self.connectivity}-connected ({self.connectivity_why})"]
        if self.footprint_line:
            out.append(self.footprint_line)
        out.append(f"{self.solver_words}, gamma {self.gamma:g}: {'converged' if sol.converged else 'NOT converged'} "
                   f"after {sol.iterations} iterations, {sol.sweeps} sweeps, {sol.seconds:.3f} s")
        out += [r.line(k) for k, r in enumerate(self.replans, start=1)]
        out.append(f"value at start {number(result.value_at_start)}")
        kind = " (the most likely trajectory: the intended moves alone do not reach the goal)" if self.likely else ""
        reached = "reached the goal" if path.reached else f"did not reach the goal ({path.reason})"
        out.append(f"path{kind}: {reached}, {path.steps} steps, length {number(path.length)}, terrain entered: "
                   f"{terrain_entered(path.terrain_hits)}")
        out.append(f"the policy arrives with probability {arrives.success_probability:.6g}"
                   + (f", in {number(arrives.expected_steps)} moves on average" if arrives.sure else ""))
        out.append(f"accumulated reward {number(result.accumulated_reward())} "
                   f"(discounted {number(result.accumulated_reward(discounted=True))})")
        if self.hidden.count:
            out.append(self.hidden.summary(result.mdp.cell_of))
        return out

    def failure(self) -> str | None:
        """Why the exit code is 1, in one line (None when it is 0)."""
        if self.reaches:
            return None
        result, maze = self.plan, self.plan.mdp.maze
        if result.path.reached:
            return (f"the policy reaches the goal only with probability {result.arrival.success_probability:.6g} "
                    "and its intended moves do not")
        if self.replans and not self.replans[-1].reached:
            source = "standard input" if self.changes == "-" else self.changes
            return (f"after the last batch of {source} the goal {maze.goal} cannot be reached from the start "
                    f"{maze.start}")
        return stopped(result, "the greedy path from the start")


def summarize(result: Plan, batches: Sequence[Mapping[Cell, str]] = (), *, source: str, gamma: float,
              theta: float = DIAGNOSIS_THETA, **setup: Any) -> PlanSummary:
    """The summary of ``result`` (a first solve) after replaying ``batches`` of changes (:func:`replay`), with the
    hidden-goal diagnosis from values to :data:`DIAGNOSIS_THETA` (solved again if the solver's ``theta`` was looser);
    ``setup``: :class:`PlanSummary`'s fields of how the problem was set (``algorithm``, ``connectivity``, ...).

    Example:
        >>> from mazeplan import parse_text, plan
        >>> summarize(plan(parse_text("S.G"), gamma=1.0), source="m.txt", gamma=1.0).to_dict()["value_at_start"]
        198.0
    """
    from mazeplan.rollout import greedy_path

    solved = result.solution  # the first solve's figures; the replans report their own
    result, replans = replay(result, batches)
    likely = result.path.reached and not greedy_path(result.mdp, result.solution.policy).reached
    exact = result.solution if theta <= DIAGNOSIS_THETA else PolicyIteration.fast().solve(result.mdp)
    return PlanSummary(source=source, plan=result, solved=solved, hidden=hidden_goal(result.mdp, exact), likely=likely,
                       gamma=gamma, replans=replans, **setup)


__all__ = ["DIAGNOSIS_THETA", "STOPS", "PlanSummary", "Replanned", "number", "replay", "stopped", "summarize",
           "terrain_entered"]
