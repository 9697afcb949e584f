"""Replanning: a solved maze after some cells' terrain changes (a robot finds an obstacle), re-solved only where
values can change; the result is a fresh solve's.

The public face: :func:`replan` (a :class:`~mazeplan.planning.Plan` of the changed maze, a
:class:`ReplannedPlan` that keeps its :class:`Replanner` for the next change), :class:`Replanner` (any solved
:class:`~mazeplan.mdp.grid.GridMDP` following changes of its terrain: what :meth:`mazeplan.gym.MazeEnv.change`
drives and ``mazeplan solve --changes`` replays), :class:`ReplanReport` and :func:`replan_solution`.

Modules, top down: ``plans`` (a plan replanned), ``replanner`` (the :class:`Replanner` and its loop), and the
internal ``_region`` (the region solve: the states a change reaches, those that keep their value, the rest
re-solved) and ``_store`` (the solved grid kept per cell, rows rebuilt where cells change, an undo journal). The
searches they run are the compiled ``local`` kernels; a file of changes is a format
(:mod:`mazeplan.formats.changes`).
"""

from mazeplan.replanning.plans import ReplannedPlan, replan
from mazeplan.replanning.replanner import Replanner, ReplanReport, replan_solution

__all__ = ["ReplanReport", "ReplannedPlan", "Replanner", "replan", "replan_solution"]
