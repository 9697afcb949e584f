"""The drawn suites of the tuner benchmark (the second rule of ``benchmarks/tuner/RULES.md``).

Every maze a suite's rule draws is kept: maze ``i`` of a suite is :func:`~mazeplan.bench.tuner.suites.candidate`
of kind ``kinds[i % len(kinds)]``, side ``sizes[(i // len(kinds)) % len(sizes)]`` and seed
``first + i``, judged in the CLI's default world for about a third of the mazes and in a drawn
site otherwise. Difficulty figures of each maze's ground truth only *stratify* the report
(:func:`stratum`: ``hard`` or ``easy``); no maze is dropped. Tables are cached under
``<cache>/<suite>/<maze>.<screen|full>.json.gz``.
"""

from __future__ import annotations

from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from mazeplan.bench.tuner.suites import Site, candidate
from mazeplan.bench.tuner.truth import OutcomeTable, build_table, difficulty, table_path
from mazeplan.maze import Maze
from mazeplan.tune.space import DesignSpace, default_space


@dataclass(frozen=True)
class DrawnSuite:
    """One drawn suite's rule.

    Attributes:
        kinds: Maze kinds, in turn.
        sizes: Maze sides, in turn (each held for one round of the kinds).
        first: Seed of maze 0 (maze ``i`` has seed ``first + i``).
        count: Mazes drawn (all kept).
        table: ``screen`` (the fixed eighth of the space: training data) or ``full`` (exhaustive).
    """

    kinds: tuple[str, ...]
    sizes: tuple[int, ...]
    first: int
    count: int
    table: str

    def draw(self, i: int) -> tuple[str, int, int]:
        """(kind, size, seed) of maze ``i``."""
        return self.kinds[i % len(self.kinds)], self.sizes[(i // len(self.kinds)) % len(self.sizes)], self.first + i

    def mazes(self) -> list[tuple[Maze, Site]]:
        """Every maze of the suite with its site, in draw order."""
        return [candidate(k, seed, size, worlds="mixed") for k, size, seed in map(self.draw, range(self.count))]


#: The drawn suites (RULES.md, second rule). Training sizes 40, 48, 64; test at 48; out of
#: distribution: kinds training never saw, at sides training never saw (32 and 96); large: 128.
DRAWN: dict[str, DrawnSuite] = {
    "training": DrawnSuite(("braided", "braided", "multi_modal"), (40, 48, 64), 10000, 36, "screen"),
    "test": DrawnSuite(("braided", "braided", "multi_modal"), (48,), 20000, 18, "full"),
    "ood": DrawnSuite(("rooms", "multi_lane", "movingai"), (32, 96, 32), 30000, 9, "full"),
    "large": DrawnSuite(("braided", "multi_modal"), (128,), 40000, 2, "full"),
}


@dataclass(frozen=True)
class Criteria:
    """The difficulty criteria of RULES.md on an exhaustive table (the first rule chose its suites
    by them): most share of the space within 1 % of the best, fewest distinct outcomes, lowest
    success probability of the best."""

    max_share: float = 0.02
    min_distinct: int = 30
    min_best_success: float = 0.5

    def fails(self, fig: dict[str, Any]) -> str:
        """'' if the figures (:func:`~mazeplan.bench.tuner.truth.difficulty`) meet the criteria, else why not.

        Example:
            >>> Criteria().fails({"share_1pct": 0.05, "distinct": 40, "best_success": 0.9})
            'share within 1 % 0.0500 > 0.02'
        """
        if fig["share_1pct"] > self.max_share:
            return f"share within 1 % {fig['share_1pct']:.4f} > {self.max_share}"
        if fig["distinct"] < self.min_distinct:
            return f"{fig['distinct']} distinct outcomes < {self.min_distinct}"
        if fig["best_success"] < self.min_best_success:
            return f"best success {fig['best_success']:.3f} < {self.min_best_success}"
        return ""


#: What makes a maze ``hard`` (the first rule's difficulty criteria, applied to the exhaustive table).
HARD = Criteria()


def stratum(figures: dict[str, Any]) -> str:
    """``hard`` if a table's difficulty figures meet :data:`HARD`, else ``easy``."""
    return "easy" if HARD.fails(figures) else "hard"


def build_suite(suite: str, cache: Path, workers: int = 1, say: Callable[[str], None] = print,
                space: DesignSpace | None = None, cached_only: bool = False) -> list[dict[str, Any]]:
    """Compute (or read from the cache) every table of ``suite`` (with ``cached_only``, only read
    those already cached: a partial run); one record per maze, in draw order (name, kind, size,
    seed, site, difficulty figures, stratum)."""
    rule = DRAWN[suite]
    space = space or default_space()
    drawn = list(enumerate(rule.mazes()))
    if cached_only:
        drawn = [(i, ms) for i, ms in drawn if table_path(cache, suite, ms[0], rule.table).is_file()]
    mazes = [ms for _, ms in drawn]
    jobs = [(suite, m, s, rule.table, str(cache), space) for m, s in mazes]
    if workers > 1:
        with ProcessPoolExecutor(workers) as pool:
            paths = list(pool.map(build_table, jobs))
    else:
        paths = [build_table(j) for j in jobs]
    out = []
    for (i, (maze, site)), path in zip(drawn, paths):
        kind, size, seed = rule.draw(i)
        fig = difficulty(OutcomeTable.load(Path(path)))
        out.append({"maze": maze.name, "kind": kind, "size": size, "seed": seed, "site": site.to_dict(),
                    "default_world": site.is_default, "figures": fig, "stratum": stratum(fig)})
        say(f"  {suite} {maze.name}: {out[-1]['stratum']}, {fig['one_core_seconds']} s")
    return out


def suite_tables(suite: str, cache: Path, cached_only: bool = False) -> list[tuple[Maze, Site, OutcomeTable]]:
    """Every maze of ``suite`` with its site and its cached table (an error names a missing one;
    with ``cached_only``, the mazes whose table is cached)."""
    rule = DRAWN[suite]
    paths = [(m, s, table_path(cache, suite, m, rule.table)) for m, s in rule.mazes()]
    return [(m, s, OutcomeTable.load(p)) for m, s, p in paths if not cached_only or p.is_file()]
