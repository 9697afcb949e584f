"""Choosing the tuner benchmark's suites from ground truth alone (``benchmarks/tuner/RULES.md``).

Candidates are screened on a fixed eighth of the space; test and out-of-distribution candidates
that pass get their exhaustive ground truth and must meet the difficulty criteria on it; the test
suite also keeps any one design point from being near-best on more than 3 of its mazes. Tables
are cached under the cache folder (``<suite>/<maze>.screen.json.gz`` and ``.full.json.gz``), the
decisions written to ``suites.json`` there.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from mazeplan.bench.tuner.suites import SUITES, Site, candidate
from mazeplan.bench.tuner.truth import Table, evaluate_table
from mazeplan.errors import MazeplanError
from mazeplan.maze import Maze
from mazeplan.tune.outcome import best_outcome, within
from mazeplan.tune.space import DesignSpace, default_space

#: Most test mazes on which one design point may be within 1 % of the best.
MAX_SHARED_WINS = 3
#: Candidates considered at most per suite (a suite that cannot be filled is an error, not a hang).
MAX_CANDIDATES = 200


@dataclass(frozen=True)
class Criteria:
    """The difficulty criteria of RULES.md: most share within 1 % of the best, the looser share of
    the screen, fewest distinct outcomes, lowest success probability of the best."""

    max_share: float = 0.02
    screen_share: float = 0.03
    min_distinct: int = 30
    min_best_success: float = 0.5

    def fails(self, fig: dict[str, Any], share: float) -> str:
        """'' if the figures meet the criteria (with ``share`` as the most share within 1 %), else why not."""
        if fig["share_1pct"] > share:
            return f"share within 1 % {fig['share_1pct']:.4f} > {share}"
        if fig["distinct"] < self.min_distinct:
            return f"{fig['distinct']} distinct outcomes < {self.min_distinct}"
        if fig["best_success"] < self.min_best_success:
            return f"best success {fig['best_success']:.3f} < {self.min_best_success}"
        return ""


def screen_indices(space: DesignSpace) -> np.ndarray:
    """The screening sample: a fixed random eighth of the space, sorted.  # [N / 8] int64"""
    return np.sort(np.random.default_rng(7).choice(space.size, space.size // 8, replace=False))


def difficulty(table: Table) -> dict[str, Any]:
    """The table's difficulty figures: share within 1 %, 0.1 % and 0 of its best, distinct outcomes,
    the best's success probability and true cost, the share of failures, and the one-core seconds."""
    outcomes = table.outcomes()
    best = best_outcome(outcomes)
    distinct = {(float(f"{o.success_probability:.6g}"), float(f"{o.expected_true_cost:.6g}")) for o in outcomes}
    return {"points": len(outcomes), **{f"share_{name}": round(sum(within(o, best, e) for o in outcomes)
                                                              / len(outcomes), 5)
                                        for name, e in (("1pct", 0.01), ("0.1pct", 0.001), ("0", 0.0))},
            "distinct": len(distinct), "best_success": round(best.success_probability, 6),
            "best_cost": round(best.expected_true_cost, 4), "failed": round(sum(o.failed for o in outcomes)
                                                                             / len(outcomes), 4),
            "one_core_seconds": round(table.seconds, 1)}


def wins(table: Table, eps: float = 0.01) -> np.ndarray:
    """Which points of an exhaustive table are within ``eps`` of its best.  # [N] bool"""
    outcomes = table.outcomes()
    best = best_outcome(outcomes)
    return np.array([within(o, best, eps) for o in outcomes])


def build_table(job: tuple[str, Maze, Site, str, str, DesignSpace]) -> str:
    """Compute and cache one table, ``(suite, maze, site, "screen" or "full", cache folder, space)``,
    unless it is cached already; its path (for a process pool)."""
    suite, maze, site, which, cache, space = job
    path = table_path(Path(cache), suite, maze, which)
    if not path.is_file():
        idx = screen_indices(space) if which == "screen" else None
        evaluate_table(site.scenario(maze), space, None if idx is None else idx.tolist()).save(path)
    return str(path)


def table_path(cache: Path, suite: str, maze: Maze | str, which: str) -> Path:
    """Where a candidate's ``screen`` or ``full`` table is cached."""
    name = maze if isinstance(maze, str) else maze.name
    return cache / suite / f"{name}.{which}.json.gz"


def select_suite(suite: str, cache: Path, workers: int = 2, say: Any = print,
                 make: Callable[[str, int], tuple[Maze, Site]] = candidate, space: DesignSpace | None = None,
                 wanted: int | None = None, criteria: Criteria = Criteria()) -> list[dict[str, Any]]:
    """Apply the rules to ``suite``'s candidates (``make(kind, seed)``, default :func:`candidate`) in
    seed order until it holds ``wanted`` (default the suite's number): one record per candidate
    considered (name, site, figures, taken or the reason it was dropped)."""
    kinds, first, default_wanted = SUITES[suite]
    wanted = default_wanted if wanted is None else wanted
    space = space or default_space()
    exhaustive = suite != "training"
    records: list[dict[str, Any]] = []
    taken_wins: list[np.ndarray] = []
    taken = 0
    start = 0
    with ProcessPoolExecutor(workers) as pool:
        while taken < wanted:
            if start >= MAX_CANDIDATES:
                raise MazeplanError(f"suite {suite!r}: {start} candidates considered, only {taken} of {wanted} taken")
            batch = [make(kinds[(start + i) % len(kinds)], first + start + i) for i in range(workers)]
            start += workers
            list(pool.map(build_table, [(suite, m, s, "screen", str(cache), space) for m, s in batch]))
            screened = []
            for maze, site in batch:
                fig = difficulty(Table.load(table_path(cache, suite, maze, "screen")))
                why = criteria.fails(fig, criteria.screen_share if exhaustive else criteria.max_share)
                screened.append((maze, site, fig, why))
            if exhaustive:
                list(pool.map(build_table, [(suite, m, s, "full", str(cache), space) for m, s, _, why in screened
                                           if not why]))
            for maze, site, fig, why in screened:
                if taken >= wanted:
                    break
                rec: dict[str, Any] = {"maze": maze.name, "site": site.to_dict(), "screen": fig}
                if why:
                    rec["dropped"] = f"screen: {why}"
                elif exhaustive:
                    full = Table.load(table_path(cache, suite, maze, "full"))
                    rec["exhaustive"] = figs = difficulty(full)
                    why = criteria.fails(figs, criteria.max_share)
                    if why:
                        rec["dropped"] = f"exhaustive: {why}"
                    elif suite == "test":
                        won = wins(full)
                        shared = int((np.sum(taken_wins, axis=0) + won).max()) if taken_wins else 1
                        if shared > MAX_SHARED_WINS:
                            rec["dropped"] = f"a design point would be within 1 % of the best on {shared} test mazes"
                        else:
                            taken_wins.append(won)
                if "dropped" not in rec:
                    rec["taken"] = True
                    taken += 1
                records.append(rec)
                say(f"  {suite} {maze.name}: " + ("taken" if rec.get("taken") else rec["dropped"]))
    return records


def select_all(cache: Path, workers: int = 2, suites: Sequence[str] = tuple(SUITES),
               say: Any = print) -> dict[str, list[dict[str, Any]]]:
    """Every suite's selection, written to ``cache/suites.json``."""
    out = {s: select_suite(s, cache, workers, say) for s in suites}
    (cache / "suites.json").write_text(json.dumps(out, indent=1) + "\n")
    return out


def taken(cache: Path, suite: str) -> list[dict[str, Any]]:
    """The records of the candidates ``suites.json`` lists as taken into ``suite``, with their kind and seed."""
    records = json.loads((cache / "suites.json").read_text())[suite]
    kinds, first, _ = SUITES[suite]
    return [{**rec, "kind": kinds[i % len(kinds)], "seed": first + i} for i, rec in enumerate(records)
            if rec.get("taken")]


def chosen(cache: Path, suite: str) -> list[tuple[Maze, Site]]:
    """The mazes (and sites) of ``suite``, in the order they were taken."""
    return [candidate(rec["kind"], rec["seed"]) for rec in taken(cache, suite)]
