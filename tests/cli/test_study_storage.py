"""Studies in Optuna's storage as Optuna's own tools open them: ``optuna.load_study`` gives study show's best,
a resumed study reports the best of all its trials, studies differing only in --batch or --planner are told
apart, ``study plot`` draws Optuna's figures, and ``study dashboard`` shows the trials in headless Chromium."""

from __future__ import annotations

import json
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import optuna
import pytest
from PIL import Image

from mazeplan.cli import main

MAZE = "S...#....\n.##.#.b#.\n.o..b..o.\n.#b##.#..\n...o...bG\n"
CHROMEDRIVER = shutil.which("chromedriver")
ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def maze(tmp_path: Path) -> Path:
    path = tmp_path / "lanes.txt"
    path.write_text(MAZE)
    return path


def cli(capsys: pytest.CaptureFixture[str], *args: object) -> tuple[int, str, str]:
    code = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


def tune(capsys: pytest.CaptureFixture[str], maze: Path, store: Path, *options: object) -> dict:
    code, out, err = cli(capsys, "tune", maze, "--store", store, "--workers", 1, "--no-progress", "--json", *options)
    assert code == 0, err
    return json.loads(out)


def show(capsys: pytest.CaptureFixture[str], store: Path) -> list[dict]:
    code, out, err = cli(capsys, "study", "show", store, "--json")
    assert code == 0, err
    return json.loads(out)


def _bucket(p: float) -> int:
    return int(p / 1e-3 + 1e-9) if p > 1e-3 else -1


@pytest.mark.parametrize("strategy", ["random", "grid", "tpe", "qmc", "ordinal"])
def test_the_best_of_a_resumed_study_is_the_best_of_all_its_trials(tmp_path, maze, capsys, strategy):
    """Issue 28 item 6: a rerun with a smaller budget reported the best of its replayed first trials."""
    store = tmp_path / "s.db"
    tune(capsys, maze, store, "--strategy", strategy, "--budget", 24)
    for budget in (1, 3, 30):
        report = tune(capsys, maze, store, "--strategy", strategy, "--budget", budget)
        (study,) = show(capsys, store)
        assert report["best"]["design"] == study["top"][0]["design"], budget
        assert report["study_trials"] == study["trials"] >= max(24, budget)  # cache hits are trials too
        # independently, from Optuna's own reading of the study: nothing beats it
        trials = optuna.load_study(study_name=study["study"], storage=f"sqlite:///{store}").trials
        outcomes = [t.user_attrs["mazeplan_outcome"] for t in trials]
        best = report["best"]["outcome"]
        top = max(_bucket(o["success_probability"]) for o in outcomes)
        assert _bucket(best["success_probability"]) == top
        assert best["expected_true_cost"] == min(o["expected_true_cost"] for o in outcomes
                                                 if _bucket(o["success_probability"]) == top)


def test_optuna_load_study_gives_the_best_design_of_study_show(tmp_path, maze, capsys):
    store = tmp_path / "s.db"
    tune(capsys, maze, store, "--strategy", "random", "--budget", 16)
    (shown,) = show(capsys, store)
    study = optuna.load_study(study_name=None, storage=f"sqlite:///{store}")  # the one study, as a user loads it
    assert study.best_params == shown["top"][0]["design"]
    assert study.user_attrs["maze_hash"] == shown["maze_hash"] and len(study.trials) == shown["trials"] == 16


def test_studies_differing_only_in_batch_or_planner_are_told_apart(tmp_path, maze, capsys):
    """Issue 28 item 13: the same header, and neither field in the JSON."""
    store = tmp_path / "s.db"
    for options in ((), ("--batch", 4), ("--planner", "paper")):
        tune(capsys, maze, store, "--strategy", "random", "--budget", 4, *options)
    studies = show(capsys, store)
    assert [(s["batch"], s["planner"]) for s in studies] == [(8, "fast"), (4, "fast"), (8, "paper")]
    code, out, _ = cli(capsys, "study", "show", store)
    heads = [line for line in out.splitlines() if line.startswith("lanes (maze ")]
    assert code == 0 and len(set(heads)) == 3
    assert "batch 4, planner fast" in heads[1] and "batch 8, planner paper" in heads[2]


def test_storage_url_and_its_short_form_are_one_study(tmp_path, maze, capsys):
    store = tmp_path / "s.db"
    tune(capsys, maze, store, "--strategy", "random", "--budget", 3)
    code, out, err = cli(capsys, "tune", maze, "--storage", f"sqlite:///{store}", "--strategy", "random", "--budget",
                         5, "--workers", 1, "--no-progress", "--json")
    assert code == 0 and json.loads(out)["resumed_trials"] == 3, err
    code, _, err = cli(capsys, "tune", maze, "--storage", "postgresql://db/x", "--budget", 1)
    assert code == 2 and err.count("\n") == 1 and "only SQLite storages" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["lanes.txt", "s.db"]


def test_study_plot_draws_optunas_figures_and_the_spider(tmp_path, maze, capsys):
    store = tmp_path / "s.db"
    tune(capsys, maze, store, "--strategy", "random", "--budget", 12)
    code, out, err = cli(capsys, "study", "plot", store, "-o", tmp_path / "figs")
    assert code == 0, err
    names = sorted(p.name for p in (tmp_path / "figs").iterdir())
    assert names == [f"study0_{k}.png" for k in ("history", "importances", "parallel", "spider")]
    for name in names:
        with Image.open(tmp_path / "figs" / name) as im:
            assert min(im.size) >= 200 and len(np.unique(np.asarray(im.convert("L")))) > 10, name  # drawn, not blank


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.mark.skipif(CHROMEDRIVER is None and not os.environ.get("CI"),
                    reason="needs Debian's chromium and chromium-driver (.ci/run installs them; CI fails without)")
def test_the_dashboard_shows_the_trials_and_the_best_value_in_chromium(tmp_path, maze, capsys):
    pytest.importorskip("optuna_dashboard")
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    from selenium.webdriver.support.ui import WebDriverWait

    store = tmp_path / "s.db"
    tune(capsys, maze, store, "--strategy", "random", "--budget", 10)
    (shown,) = show(capsys, store)
    read_only = f"sqlite:///file:{store}?mode=ro&immutable=1&uri=true"  # no side files beside the store
    best = optuna.load_study(study_name=shown["study"], storage=read_only).best_value
    before = store.read_bytes()
    port = _free_port()
    server = subprocess.Popen([sys.executable, "-m", "mazeplan.cli", "study", "dashboard", str(store), "--port",
                               str(port)], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    options = webdriver.ChromeOptions()
    for flag in ("--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync", "--no-first-run", "--window-size=1400,1000",
                 f"--user-data-dir={tempfile.mkdtemp(dir=tmp_path)}"):
        options.add_argument(flag)
    options.binary_location = shutil.which("chromium") or "/usr/bin/chromium"
    driver = None
    try:
        line = server.stdout.readline()  # type: ignore[union-attr]
        assert f"at http://127.0.0.1:{port}/" in line, line
        driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
        deadline = time.monotonic() + 30
        while True:  # the server may take a moment to listen after printing its address
            try:
                driver.get(f"http://127.0.0.1:{port}/dashboard/studies/1")
                break
            except Exception:
                if time.monotonic() > deadline:
                    raise
                time.sleep(0.5)
        wanted = (shown["study"], "Best Trial (number=", f"{best}", f"of {shown['trials']}")

        def loaded(d: webdriver.Chrome) -> bool:  # the page fills in as its requests answer
            return all(w in d.find_element("tag name", "body").text for w in wanted)

        WebDriverWait(driver, 60).until(loaded)
        driver.save_screenshot(str(tmp_path / "dashboard.png"))
        out = Path(os.environ.get("MAZEPLAN_TEST_OUTPUT", ROOT / "out" / "test-dashboard"))
        out.mkdir(parents=True, exist_ok=True)
        shutil.copy(tmp_path / "dashboard.png", out / "dashboard.png")  # for a person to look at
    finally:
        if driver is not None:
            driver.quit()
        server.terminate()
        server.wait(timeout=30)
        server.stdout.close()  # type: ignore[union-attr]
    assert store.read_bytes() == before  # the dashboard only read
    assert sorted(p.name for p in tmp_path.iterdir() if not p.name.startswith("tmp")) == [
        "dashboard.png", "lanes.txt", "s.db"]
