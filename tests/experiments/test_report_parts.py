"""The report's parts: times with their spread, the quick banner, provenance, images that open full size."""

from __future__ import annotations

import time

from matplotlib.figure import Figure

from mazeplan.experiments.config import PaperConfig
from mazeplan.experiments.numbers import Spread, Timing, timed
from mazeplan.experiments.paper import banner
from mazeplan.experiments.report import Section, Table, write_report


def test_timed_repeats_and_stops_at_its_budget():
    calls = []
    _, t = timed(lambda: calls.append(1), repeats=7)
    assert len(calls) == 8 and t.seconds.n == 7  # one untimed warm-up run
    _, slow = timed(lambda: time.sleep(0.02), repeats=50, budget=0.05)
    assert 3 <= slow.seconds.n < 10


def test_spread_and_timing_print_median_and_range():
    assert str(Spread.of([5, 1, 9])) == "5 [1-9]"
    assert str(Timing(Spread.of([0.0169, 0.00046, 0.0005]))) == "0.5 ms [0.46-16.9]"


def test_quick_banner_names_the_recorded_sections():
    recorded = Section("speedup", "Speedup", recorded="recorded at commit abc")
    text = banner(PaperConfig.quick(), [Section("policies", "Policies"), recorded])
    assert text.startswith("Quick run") and "Not measured by this run" in text and "Speedup" in text
    assert banner(PaperConfig(), [Section("policies", "Policies")]) is None


def test_report_shows_banner_provenance_and_opens_images_full_size(tmp_path):
    fig = Figure(figsize=(4, 3))
    fig.add_subplot().plot([0, 1], [0, 1])
    s = Section("demo", "Demo", "Some text.", figures=[("demo_line", fig, "a line")],
                tables=[Table(["name", "value"], [["x", Spread.of([1, 2, 3])]])], recorded="recorded at commit abc")
    files = write_report([s], tmp_path, "Title", {"command": "x", "config": {"seed": 0}}, banner="Quick run here")
    html = files["html"].read_text()
    md = files["markdown"].read_text()
    assert "class='banner'>Quick run here" in html and "> **Quick run here**" in md
    assert "<b>Not measured by this run:</b> recorded at commit abc" in html and "recorded at commit abc" in md
    assert "id='lightbox'" in html and "addEventListener('click'" in html
    assert "<td>x</td><td class=num>2 [1-3]</td>" in html
    assert "config" not in md  # the whole configuration goes to data/meta.json only
    assert '"seed": 0' in (tmp_path / "data" / "meta.json").read_text()
