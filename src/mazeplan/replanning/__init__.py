"""Replanning: a solved maze after some cells' terrain changes (a robot finds an obstacle), re-solved only where
values can change; the result is a fresh solve's.

The public face is this module's: :func:`replan` (a :class:`~mazeplan.planning.Plan` of the changed maze, a
:class:`ReplannedPlan` that keeps its :class:`Replanner` for the next change), with :func:`replanner_of` and
:func:`followed` for a caller that goes on past a change that cuts the goal off (``mazeplan solve --changes``);
:class:`Replanner` (any solved :class:`~mazeplan.mdp.grid.GridMDP` following changes of its terrain: what
:meth:`mazeplan.gym.MazeEnv.change` drives), :class:`ReplanReport` and :func:`replan_solution`.

The private modules, top down: ``_plans`` (a plan replanned), ``_replanner`` (the :class:`Replanner` and its
loop), ``_region`` (the region solve: the states a change reaches, those that keep their value, the rest
re-solved) and ``_store`` (the solved grid kept per cell: rows rebuilt where cells change, an undo journal). The
searches they run are the compiled ``local`` kernels; a file of changes is a format
(:mod:`mazeplan.formats.changes`).
"""

from mazeplan.replanning._plans import ReplannedPlan, followed, replan, replanner_of
from mazeplan.replanning._replanner import Replanner, ReplanReport, replan_solution

__all__ = ["ReplanReport", "ReplannedPlan", "Replanner", "followed", "replan", "replan_solution", "replanner_of"]
