"""The tuner benchmark's maze suites: 16 training, 8 held-out test and 4 out-of-distribution
mazes, all 25 x 25, generated from fixed seeds (so the suites never change).

Training and test mazes come from ``multi_modal`` (varied wall, bump and oil fractions) and
``multi_lane`` (3 to 5 lanes, lane width 1 or 2, random bump counts per lane); the
out-of-distribution mazes are ``perfect`` mazes and ``rooms`` with speed bumps and oil.

Terrain is dense (multi_modal: bumps 12-28 %, oil 8-20 % of inner cells; out-of-distribution:
15 % bumps, 12 % oil): with the sparse terrain of the first version (3-12 %) a clean shortest
path usually existed and three quarters of all design points were optimal, so there was nothing
to tune. The ranges were set once for every suite alike, before any strategy was run on them.
"""

from __future__ import annotations

import numpy as np

from mazeplan.maze import Maze

SIZE = 25


def _multi_modal(seed: int) -> Maze:
    from mazeplan.generate import multi_modal

    rng = np.random.default_rng([seed, 1])
    return multi_modal(SIZE, SIZE, seed=seed, wall_fraction=float(rng.uniform(0.1, 0.3)),
                       bump_fraction=float(rng.uniform(0.12, 0.28)), oil_fraction=float(rng.uniform(0.08, 0.2)))


def _multi_lane(seed: int) -> Maze:
    from mazeplan.generate import multi_lane

    rng = np.random.default_rng([seed, 2])
    lanes = int(rng.integers(3, 6))
    width = int(rng.integers(1, 3)) if lanes <= 4 else 1
    length = SIZE - 2 - 2 * width
    bumps = sorted((int(b) for b in rng.integers(0, length // 2, size=lanes)), reverse=True)
    return multi_lane(SIZE, SIZE, lanes=lanes, seed=seed, bumps=bumps, lane_width=width)


def training_mazes() -> list[Maze]:
    """16 training mazes: 11 multi_modal, 5 multi_lane."""
    return [_multi_modal(100 + i) for i in range(11)] + [_multi_lane(150 + i) for i in range(5)]


def test_mazes() -> list[Maze]:
    """8 held-out test mazes: 5 multi_modal, 3 multi_lane (other seeds than training)."""
    return [_multi_modal(200 + i) for i in range(5)] + [_multi_lane(250 + i) for i in range(3)]


def ood_mazes() -> list[Maze]:
    """4 out-of-distribution mazes: 2 perfect (corridor width 1 and 2), 2 rooms, with bumps and oil."""
    from mazeplan.generate import perfect, rooms

    return [perfect(SIZE, SIZE, corridor_width=1, seed=300, bump_fraction=0.15, oil_fraction=0.12),
            perfect(SIZE, SIZE, corridor_width=2, seed=301, bump_fraction=0.15, oil_fraction=0.12),
            rooms(SIZE, SIZE, room_size=5, seed=302, bump_fraction=0.15, oil_fraction=0.12),
            rooms(SIZE, SIZE, room_size=7, seed=303, bump_fraction=0.15, oil_fraction=0.12)]
