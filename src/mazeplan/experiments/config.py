"""Sizes, seeds and budgets of the paper reproduction (full and quick)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class PaperConfig:
    """What ``mazeplan paper`` runs.

    Attributes:
        seed: Seed of every maze and every tuner run.
        simple_shape: (rows, cols) of the multi-lane maze (Figures 2, 4, 6, 7).
        complex_shape: (rows, cols) of the multi-modal maze (Figures 3, 5, 8).
        gammas: Discount factors of the convergence study.
        low_gamma: The near-sighted discount of the gamma study (Figure 9).
        high_gamma: The far-sighted discount.
        study_mazes: Number of mazes of the gamma study (the paper uses 8 of one size).
        study_shape: (rows, cols) of those mazes.
        study_seeds: Tuner seeds of the gamma study (``seed``, ``seed + 1``, ...): each picks its own pool and
            R0..R11; the verdicts are over all of them.
        top_policies: Reward policies shown per maze (the paper's R0..R11).
        tuner_seeds: Seeds per strategy in the speedup study.
        tuner_budget: Evaluations the tuner spends per maze of the gamma study.
        rerun_tuner_benchmark: Rerun the tuner benchmark (minutes) instead of showing the recorded one.
        seeds: Maze seeds of the robustness tables of Figures 2-8 (``seed``, ``seed + 1``, ...);
            the figures show the first.
        judge_seeds: Multi-modal maze seeds of Figure 8's claim (the best path is the shortest).
        repeats: Timed runs behind each wall time (median and range).
        quick_mode: Whether this is the quick configuration (the report says so at the top).
    """

    seed: int = 0
    simple_shape: tuple[int, int] = (21, 41)
    complex_shape: tuple[int, int] = (40, 40)
    gammas: tuple[float, ...] = (0.5, 0.7, 0.9, 0.95, 0.99, 0.995, 0.999)
    low_gamma: float = 0.95
    high_gamma: float = 0.995
    study_mazes: int = 8
    study_shape: tuple[int, int] = (48, 48)
    study_seeds: int = 5
    top_policies: int = 12
    tuner_seeds: int = 20
    tuner_budget: int = 120
    rerun_tuner_benchmark: bool = True
    seeds: int = 10
    judge_seeds: int = 40
    repeats: int = 7
    quick_mode: bool = False

    @classmethod
    def quick(cls, seed: int = 0) -> PaperConfig:
        """Small mazes and budgets: minutes on 2 cores."""
        return cls(seed=seed, simple_shape=(11, 21), complex_shape=(20, 20), gammas=(0.5, 0.9, 0.95, 0.99, 0.999),
                   tuner_seeds=5, tuner_budget=40, study_seeds=3,
                   rerun_tuner_benchmark=False, seeds=5, judge_seeds=20, repeats=5, quick_mode=True)
