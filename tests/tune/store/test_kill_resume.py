"""Crash tests of the tuning store: SIGKILL at random points, then resume; several processes on one store.

Children come from a fork server (a fresh interpreter with mazeplan imported), not from this process:
forking the test process itself deadlocks once an earlier test left threads in it (Ray's, a thread
pool's). Each kill costs a fraction of a second. ``MAZEPLAN_KILL_REPEATS`` sets the number of kills
(default 20).
"""

from __future__ import annotations

import contextlib
import json
import multiprocessing
import multiprocessing.process
import os
import signal
import sqlite3
import time
import traceback
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import optuna
import pytest

from mazeplan import parse_text
from mazeplan.tune.scenario import Scenario
from mazeplan.tune.space import DesignSpace, Knob
from mazeplan.tune.strategies import make_strategy
from mazeplan.tune.study import Study, StudyResult, create_study

MAZE = parse_text("S...#....\n.##.#.b#.\n.o..b..o.\n.#b##.#..\n...o...bG")
SPACE = DesignSpace([Knob("penalty.speed_bump", (0.0, -2.0, -8.0)), Knob("penalty.oil", (0.0, -4.0)),
                     Knob("gamma", (0.5, 0.9, 0.99)), Knob("slip.oil", (0.0, 0.3))])
#: Real evaluations per run: TPE draws repeats of the 36 points, and by 30 distinct ones it proposes
#: little but repeats (a run then ends only at the proposal cap, thousands of cache hits later).
BUDGET = {"random": 30, "tpe": 12}
REPEATS = int(os.environ.get("MAZEPLAN_KILL_REPEATS", "20"))
FORK = multiprocessing.get_context("forkserver") if "forkserver" in multiprocessing.get_all_start_methods() else None
if FORK is not None:
    FORK.set_forkserver_preload([__name__])
pytestmark = pytest.mark.skipif(FORK is None, reason="needs a fork server")


def _study(seed: int, store: str | None, strategy: str = "random") -> Study:
    return create_study(Scenario.default(MAZE), SPACE, make_strategy(strategy), seed=seed, store=store, batch=2)


def _run(seed: int, store: str | None, strategy: str = "random", slow: float = 0.0) -> StudyResult:
    study = _study(seed, store, strategy)
    try:
        return study.run(budget=BUDGET[strategy], on_trial=(lambda _: time.sleep(slow)) if slow else None)
    finally:
        study.close()


def _child(seed: int, store: str, strategy: str, slow: float) -> None:
    _run(seed, store, strategy, slow)
    os._exit(0)


def _outcome(text: str) -> str:
    """The outcome without its wall time (the only field that differs from run to run)."""
    data = json.loads(text)
    data.pop("seconds", None)
    return json.dumps(data, sort_keys=True)


def _join(child: multiprocessing.process.BaseProcess, seconds: float = 60.0) -> int | None:
    """Wait for ``child``; one still running after ``seconds`` is killed (a test must never hang)."""
    child.join(timeout=seconds)
    if child.is_alive():
        os.kill(child.pid, signal.SIGKILL)  # type: ignore[arg-type]
        child.join()
        return None
    return child.exitcode


def _rows(store: str) -> list[tuple[int, int, str, str]]:
    """(study id, mazeplan's trial number, design, outcome) of every trial, read with Optuna itself."""
    with contextlib.closing(sqlite3.connect(store)) as db:
        assert db.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
        tables = {r[0] for r in db.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}
        if not {"studies", "trials", "version_info", "alembic_version"} <= tables:
            return []  # killed before the store had its tables
    with _optuna(store) as storage:
        trials = [(s._study_id, t) for s in storage.get_all_studies() for t in storage.get_all_trials(s._study_id)]
    assert all(t.state == optuna.trial.TrialState.COMPLETE for _, t in trials), "only finished trials are stored"
    return sorted((sid, t.user_attrs["mazeplan_number"], json.dumps(t.params),
                   _outcome(json.dumps(t.user_attrs["mazeplan_outcome"]))) for sid, t in trials)


@contextlib.contextmanager
def _optuna(store: str) -> Iterator[optuna.storages.RDBStorage]:
    """Optuna's own storage on the file, read-only."""
    storage = optuna.storages.RDBStorage(f"sqlite:///file:{Path(store).resolve()}?mode=ro&uri=true",
                                         skip_table_creation=True)
    try:
        yield storage
    finally:
        storage.engine.dispose()


def _seeds(store: str) -> dict[int, int]:
    """Seed -> study id."""
    with _optuna(store) as storage:
        return {s.user_attrs["seed"]: s._study_id for s in storage.get_all_studies()}


def _as_rows(result: StudyResult) -> list[tuple[int, str, str]]:
    return [(t.number, json.dumps(t.point), _outcome(json.dumps(t.outcome.to_dict()))) for t in result.trials]


@pytest.mark.parametrize("strategy", ["random", "tpe"])
def test_sigkill_at_random_points_then_resume_loses_and_duplicates_nothing(tmp_path: Path, strategy: str) -> None:
    reference = _run(7, str(tmp_path / "reference.db"), strategy)
    expected = _as_rows(reference)
    store = str(tmp_path / "killed.db")
    budget = BUDGET[strategy]
    rng = np.random.default_rng(2024)
    t0 = time.perf_counter()
    _run(8, None, strategy, slow=0.004)  # how long a whole run takes, slowed a little so kills land inside it
    full = time.perf_counter() - t0
    kills = landed = 0
    stored_before = 0
    repeats = REPEATS if strategy == "random" else max(3, REPEATS // 4)
    while kills < repeats:
        child = FORK.Process(target=_child, args=(7, store, strategy, 0.004))
        child.start()
        time.sleep(float(rng.uniform(0.02, 0.5)) * full)
        os.kill(child.pid, signal.SIGKILL)  # type: ignore[arg-type]
        _join(child)
        kills += 1
        rows = _rows(store) if Path(store).exists() else []
        numbers = [n for _, n, _, _ in rows]
        assert numbers == list(range(len(rows))), "a gap or a duplicate trial number"
        assert [(n, d, o) for _, n, d, o in rows] == expected[:len(rows)], "a stored trial differs from the reference"
        landed += child.exitcode == -signal.SIGKILL and len(rows) < budget
        assert len(rows) >= stored_before  # finished trials are never lost
        stored_before = len(rows)
        if len(rows) >= budget:  # finished: start over on a fresh store so every kill can land mid-run
            store = str(tmp_path / f"killed{kills}.db")
            stored_before = 0
    assert landed >= repeats // 2, f"only {landed} of {kills} kills landed mid-run"
    resumed = _study(7, store, strategy)
    result = resumed.run(budget=budget)
    resumed.close()
    assert result.resumed == stored_before
    assert _as_rows(result) == expected
    assert [(n, d, o) for _, n, d, o in _rows(store)] == expected


def test_processes_writing_one_store_at_once_do_not_corrupt_it(tmp_path: Path) -> None:
    store = str(tmp_path / "shared.db")
    expected = {seed: _as_rows(_run(seed, None)) for seed in (1, 2)}
    children = [FORK.Process(target=_child, args=(seed, store, "random", 0.002)) for seed in (1, 2, 1, 2)]
    for child in children:  # two studies, each written by two processes at the same time
        child.start()
    assert [_join(child, 120) for child in children] == [0, 0, 0, 0]
    rows = _rows(store)
    ids = _seeds(store)
    assert sorted(ids) == [1, 2]
    for seed in (1, 2):
        mine = [(n, d, o) for study, n, d, o in rows if study == ids[seed]]
        assert mine == expected[seed]


def _open_at_once(store: str, barrier: object) -> None:
    try:
        _study(1, f"{store}.{os.getpid()}.warm").close()  # first use (numba's dispatch) done: the race is to open
        barrier.wait()  # type: ignore[attr-defined]
        _study(1, store).close()
    except Exception:  # the exit code carries the failure to the parent, the traceback goes to stderr
        traceback.print_exc()
        os._exit(1)
    os._exit(0)


def test_processes_opening_a_new_study_at_the_same_moment(tmp_path: Path) -> None:
    failures = []
    for round_ in range(5):
        barrier = FORK.Barrier(6)
        store = str(tmp_path / f"race{round_}.db")
        children = [FORK.Process(target=_open_at_once, args=(store, barrier)) for _ in range(6)]
        for child in children:
            child.start()
        failures += [code for code in (_join(child, 120) for child in children) if code != 0]
    assert failures == [], f"{len(failures)} of 30 processes failed to open the study (exit codes {failures})"


TUNE_MAZE = "S...#....\n.##.#.b#.\n.o..b..o.\n.#b##.#..\n...o...bG\n"


def _session(sid: int) -> list[int]:
    """Processes of session ``sid`` still alive (zombies count as gone)."""
    alive = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        with contextlib.suppress(OSError, ValueError, IndexError):
            fields = stat.read_text().rpartition(")")[2].split()
            if int(fields[3]) == sid and fields[0] != "Z":
                alive.append(int(stat.parent.name))
    return alive


def _stored(store: Path) -> int:
    with contextlib.suppress(sqlite3.Error), contextlib.closing(sqlite3.connect(f"{store.as_uri()}?mode=ro",
                                                                               uri=True)) as db:
        return int(db.execute("SELECT count(*) FROM trials WHERE state = 'COMPLETE'").fetchone()[0])
    return 0


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads the process table from /proc")
@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGTERM])
def test_killed_tune_leaves_no_child_and_closes_its_pipe(tmp_path: Path, sig: signal.Signals) -> None:
    """The workers and the resource tracker go with the parent; SIGTERM stops like Ctrl-C, exit 143."""
    import subprocess
    import sys

    maze, store = tmp_path / "m.txt", tmp_path / "s.db"
    maze.write_text(TUNE_MAZE)
    proc = subprocess.Popen([sys.executable, "-m", "mazeplan.cli", "tune", str(maze), "--strategy", "random",
                             "--budget", "5000", "--workers", "2", "--store", str(store), "--json"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True)
    try:
        deadline = time.monotonic() + 120
        while _stored(store) < 4 and time.monotonic() < deadline and proc.poll() is None:
            time.sleep(0.2)  # until the workers are evaluating
        assert _stored(store) >= 4, "the workers never stored a trial"
        os.kill(proc.pid, sig)
        out, err = proc.communicate(timeout=60)  # returns only once every holder of the pipes is gone
        deadline = time.monotonic() + 30
        while _session(proc.pid) and time.monotonic() < deadline:
            time.sleep(0.2)
        assert _session(proc.pid) == [], "a child of the killed tune survived"
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)
    if sig == signal.SIGTERM:
        assert proc.returncode == 143 and err.decode().strip() == "mazeplan: terminated" and out == b""
    numbers = [n for _, n, _, _ in _rows(str(store))]
    assert numbers == list(range(len(numbers))) and len(numbers) >= 4
