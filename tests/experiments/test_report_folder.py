"""A report folder is one unit: an --only run keeps the other sections, a second writer is refused, an
interrupted run keeps what finished and says it is partial, and the folder changes only when the report
is complete."""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap

import pytest
from matplotlib.figure import Figure

import mazeplan.experiments.paper as paper
from mazeplan.errors import MazeplanError
from mazeplan.experiments.config import PaperConfig
from mazeplan.experiments.report import Section, Table
from mazeplan.experiments.report_folder import report_folder


def _figure(label: str) -> Figure:
    fig = Figure(figsize=(3, 2))
    fig.add_subplot().set_title(label)
    return fig


def _experiment(key: str, value: int):
    def run(config: PaperConfig) -> Section:
        return Section(key, f"title {key}", f"text {key} {value}", [(f"fig_{key}", _figure(key), f"cap {key}")],
                       [Table(["a", "b"], [[value, 1.5]], "t")], {"value": value})
    return run


@pytest.fixture
def experiments(monkeypatch):
    table = {"first": _experiment("first", 1), "second": _experiment("second", 2)}
    monkeypatch.setattr(paper, "EXPERIMENTS", table)
    return table


def _meta(out):
    return json.loads((out / "data" / "meta.json").read_text())


def test_an_only_run_keeps_the_other_sections_and_says_so(tmp_path, experiments):
    out = tmp_path / "r"
    paper.run_paper(PaperConfig.quick(), out, progress=False)
    experiments["first"] = _experiment("first", 10)
    paper.run_paper(PaperConfig.quick(), out, ["first"], progress=False, command="mazeplan paper --only first")
    md = (out / "report.md").read_text()
    assert "text first 10" in md and "text second 2" in md  # rerun, kept
    assert "Kept from the earlier report in this folder, not rerun by this run: title second." in md
    assert md.count("**Kept from the earlier report in this folder:**") == 1  # under the kept section's title
    assert sorted(p.name for p in (out / "figures").iterdir()) == ["fig_first.png", "fig_first.svg",
                                                                 "fig_second.png", "fig_second.svg"]
    assert (out / "report.html").read_text().count("<figure") == 2
    meta = _meta(out)
    assert meta["command"] == "mazeplan paper --only first" and meta["kept sections"] == ["second"]
    assert json.loads((out / "data" / "second.json").read_text())["value"] == 2
    assert set(json.loads((out / "data" / "figures.json").read_text())) == {"fig_first", "fig_second"}


def test_a_second_writer_is_refused_and_the_folder_is_left_alone(tmp_path, experiments):
    out = tmp_path / "r"
    paper.run_paper(PaperConfig.quick(), out, progress=False)
    before = (out / "report.md").read_text()
    with pytest.raises(KeyboardInterrupt), report_folder(out):  # the holder is stopped: it moves nothing in
        with pytest.raises(MazeplanError, match="another mazeplan paper is writing"):
            paper.run_paper(PaperConfig.quick(), out, progress=False)
        assert (out / "report.md").read_text() == before
        raise KeyboardInterrupt
    assert (out / "report.md").read_text() == before


def test_the_lock_is_held_across_processes(tmp_path):
    out = tmp_path / "r"
    holder = subprocess.Popen([sys.executable, "-c", textwrap.dedent(f"""
        import sys, time
        from pathlib import Path
        from mazeplan.experiments.report_folder import report_folder
        with report_folder(Path({str(out)!r})):
            print("held", flush=True)
            sys.stdin.readline()
        """)], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "held"
        with pytest.raises(MazeplanError, match="another mazeplan paper"), report_folder(out):
            pass
    finally:
        holder.communicate("\n", timeout=60)
    with report_folder(out):  # released when the holder ends
        pass


def test_the_folder_changes_only_when_the_report_is_complete(tmp_path, experiments):
    out = tmp_path / "r"
    paper.run_paper(PaperConfig.quick(), out, progress=False)
    before = {p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file()}
    seen = {}

    def look(config):
        seen.update({p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file()})
        return _experiment("second", 3)(config)

    experiments["second"] = look
    paper.run_paper(PaperConfig.quick(), out, progress=False)
    assert seen == before  # mid-run, the earlier report is whole and untouched
    assert "text second 3" in (out / "report.md").read_text()
    assert not [p for p in tmp_path.iterdir() if ".staging-" in p.name or ".old-" in p.name]


def test_an_interrupted_run_keeps_what_finished_and_says_it_is_partial(tmp_path, experiments):
    def interrupted(config):
        raise KeyboardInterrupt

    experiments["second"] = interrupted
    out = tmp_path / "r"
    with pytest.raises(KeyboardInterrupt):
        paper.run_paper(PaperConfig.quick(), out, progress=False)
    md = (out / "report.md").read_text()
    assert "text first 1" in md and "Partial report: the run was interrupted" in md and "before second" in md
    meta = _meta(out)
    assert meta["partial"] is True and meta["not run (interrupted)"] == ["second"]


def test_the_command_line_run_is_interrupted_by_sigterm_and_keeps_what_finished(tmp_path):
    """A real `mazeplan paper --only` stopped by SIGTERM during its second experiment."""
    import signal
    import time

    out = tmp_path / "r"
    script = textwrap.dedent("""
        import os, signal, sys, time
        import mazeplan.experiments.paper as paper
        from mazeplan.cli import main
        def slow(config):
            print("started", flush=True)
            time.sleep(120)
        paper.EXPERIMENTS["convergence"] = slow
        sys.exit(main(sys.argv[1:]))
        """)
    run = subprocess.Popen([sys.executable, "-c", script, "paper", "--quick", "--no-progress", "--out", str(out),
                            "--only", "choices", "convergence"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           text=True)
    assert run.stdout.readline().strip() == "started"
    time.sleep(0.5)
    run.send_signal(signal.SIGTERM)
    _, err = run.communicate(timeout=120)
    assert run.returncode == 143, err
    assert "partial report" in err
    md = (out / "report.md").read_text()
    assert "## Our choices" in md and "Partial report" in md
    assert "--only choices convergence" in _meta(out)["command"]
