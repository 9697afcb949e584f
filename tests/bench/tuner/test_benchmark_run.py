"""The tuner benchmark's driver end to end on tiny drawn suites: every strategy on every maze, the result, its
tables and the record the paper reads."""

from __future__ import annotations

import json

import numpy as np

from mazeplan.bench.tuner import benchmark, drawn
from mazeplan.bench.tuner.record import load_record, rule_of
from mazeplan.bench.tuner.suites import Site, candidate
from mazeplan.tune.space import DesignSpace, Knob

SPACE = DesignSpace([Knob("penalty.speed_bump", (0.0, -3.0, -12.0)), Knob("penalty.oil", (0.0, -5.0)),
                     Knob("gamma", (0.8, 0.95, 0.99)), Knob("slip.oil", (0.0, 0.3))])
TINY = {"training": drawn.DrawnSuite(("braided", "multi_modal"), (13,), 10, 2, "full"),
        "test": drawn.DrawnSuite(("braided", "multi_modal"), (13,), 20, 2, "full"),
        "ood": drawn.DrawnSuite(("rooms",), (15,), 30, 1, "full")}


def test_the_benchmark_runs_every_strategy_on_every_drawn_maze_and_records_it(tmp_path, monkeypatch):
    monkeypatch.setattr(drawn, "DRAWN", TINY)
    out, rec_path = tmp_path / "out" / "tuner.json", tmp_path / "record.json"
    result = benchmark.run_benchmark(tmp_path / "cache", out, seeds=2, peer_seeds=1, workers=1,
                                     strategies=["random", "grid", "qmc", "ordinal"], record_out=rec_path,
                                     progress=False, space=SPACE)
    test = [m.name for m, _ in TINY["test"].mazes()]
    ood = [m.name for m, _ in TINY["ood"].mazes()]
    assert result["test"] == test and result["ood"] == ood
    assert {m["maze"] for m in result["per_maze"]} == set(test + ood)
    for m in result["per_maze"]:  # the rule's seeds: grid once, the costly peers at --peer-seeds
        assert {s: len(r) for s, r in m["runs"].items()} == {"random": 2, "grid": 1, "qmc": 1, "ordinal": 2}
        random = [r["evals"]["0.0"] for r in m["runs"]["random"]]
        assert result["summary"]["mazes"][m["maze"]]["random"]["0.0"]["median_evals"] == np.median(random)
    assert json.loads(out.read_text())["rule"] == benchmark.RULE
    assert all(name in out.with_suffix(".md").read_text() for name in test + ood)
    rec = load_record(rec_path)  # what the paper's speedup section and Figure 9 read
    assert rule_of(rec) == benchmark.RULE and rec["peer_seeds"] == {"qmc": 1} and set(rec["curves"]) == set(test + ood)
    assert "ordinal_vs_random" in rec["summary"]["speedup"]["test"]
    for e, name in zip(rec["suites"]["test"], test):
        maze, _ = candidate(e["kind"], e["seed"], e["size"])
        assert maze.name == name and Site(**e["site"]).scenario(maze).maze is maze
    # the paper's speedup section shows such a record (as it shows the shipped one), naming its rule and seeds
    from mazeplan.bench.tuner import record
    from mazeplan.experiments.config import PaperConfig
    from mazeplan.experiments.speedup import speedup

    monkeypatch.setattr(record, "load_record", lambda: rec)
    section = speedup(PaperConfig.quick())
    assert benchmark.RULE in section.data["source"] and "2 seeds per strategy (1 for qmc)" in section.recorded
    assert any(row[:3] == ["test", "ordinal vs qmc", "0.01"] for row in section.tables[0].rows)
