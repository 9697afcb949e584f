"""The committed results the README and the report quote are what main computes: each records the digest of
the code that computed it and of the shipped model, and `make results` refreshes them."""

from __future__ import annotations

import json
import shutil

from mazeplan.experiments import results
from mazeplan.experiments.results import PRODUCERS, REFRESH, RESULTS, stale


def test_committed_results_are_computed_by_the_code_as_it_is():
    assert stale() == [], f"committed results are stale; run `{REFRESH}`"


def test_a_change_to_the_code_or_the_model_is_caught_and_names_the_refresh(tmp_path, monkeypatch):
    for name in PRODUCERS:
        shutil.copytree(RESULTS / name, tmp_path / name)
    assert stale(tmp_path) == []
    name = next(iter(PRODUCERS))
    path = tmp_path / name / "provenance.json"
    p = json.loads(path.read_text())
    path.write_text(json.dumps({**p, "code sha256": "0" * 64}))  # as if a module it loaded had changed since
    assert stale(tmp_path) == [f"{name}: the code that computed it (`{PRODUCERS[name][0]}`) has changed since; "
                               f"run `{REFRESH}`"]
    path.write_text(json.dumps({**p, "model sha256": "0" * 64}))
    assert stale(tmp_path) == [f"{name}: the shipped tuner model or benchmark record has changed since; run "
                               f"`{REFRESH}`"]
    path.unlink()
    assert stale(tmp_path)[0].startswith(f"{name}: no provenance.json")


def test_the_digest_covers_the_modules_that_computed_it_and_the_model():
    p = json.loads((RESULTS / "paper_quick" / "provenance.json").read_text())
    for module in ("experiments/gamma_study.py", "experiments/agreement.py", "experiments/verdicts.py",
                   "solve/policy_iteration.py"):
        assert module in p["sources"], module
    assert p["model files"] == results.MODEL_FILES and p["refresh"] == REFRESH
