"""The paper report as a reader sees it: every section present, every image embedded and readable
in headless Chromium (at least 600 px wide as drawn, and opening at full size on click), no page
error. A screenshot of each section is kept with the report under ``out/test-report/`` (or
``$MAZEPLAN_TEST_OUTPUT``) for a person to look at."""

from __future__ import annotations

import base64
import dataclasses
import json
import os
import re
import shutil
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from mazeplan.experiments.config import PaperConfig
from mazeplan.experiments.paper import EXPERIMENTS, run_paper
from mazeplan.experiments.report import MIN_TEXT_PX
from mazeplan.experiments.verdicts import WORDS

CHROMEDRIVER = shutil.which("chromedriver")
ROOT = Path(__file__).resolve().parents[2]
#: Smallest width, in CSS pixels, of an image as drawn in the page (else it must open full size).
MIN_WIDTH = 600


@pytest.fixture(scope="module")
def report():
    out = Path(os.environ.get("MAZEPLAN_TEST_OUTPUT", ROOT / "out" / "test-report"))
    shutil.rmtree(out, ignore_errors=True)
    # The quick configuration with fewer seeds and repeats: the layout is the same, the run shorter.
    config = dataclasses.replace(PaperConfig.quick(), seeds=2, repeats=1, tuner_budget=16)
    sections, files = run_paper(config, out, progress=False)
    assert not [s.error for s in sections if s.error]
    return files


def test_report_files(report):
    folder = report["html"].parent
    html = report["html"].read_text()
    pngs = sorted((folder / "figures").glob("*.png"))
    assert html.count("<figure") == len(pngs) >= 14
    sources = re.findall(r"""(?:src|href)=['"]([^'"#][^'"]{0,30})""", html)
    assert sources and all(x.startswith("data:image/png;base64,") for x in sources), set(sources)  # self-contained
    assert all((folder / "figures" / f"{p.stem}.svg").exists() for p in pngs)
    assert {p.stem for p in (folder / "data").glob("*.json")} >= {*EXPERIMENTS, "agreement", "meta"}
    md = report["markdown"].read_text()
    assert md.startswith("# ") and "> **Quick run" in md.split("## ")[0]
    assert "course" not in md  # no words that refer to nothing in the paper


def test_agreement_has_a_verdict_for_every_claim(report):
    rows = json.loads((report["html"].parent / "data" / "agreement.json").read_text())["rows"]
    assert len(rows) >= 20
    assert all(r[-1].startswith(WORDS) for r in rows), [r[-1] for r in rows]
    claims = " ".join(r[0] for r in rows)
    for words in ("1.48x", "1.82x", "more quickly", "differs from maze to maze", "fewest steps"):
        assert words in claims


def test_every_figure_s_smallest_text_is_readable_as_shown(report):
    # issue 19 item 9: the smallest text of each figure, scaled to the width the report draws it at
    sizes = json.loads((report["html"].parent / "data" / "figures.json").read_text())
    assert len(sizes) >= 14
    small = {k: v["smallest_text_shown_px"] for k, v in sizes.items() if v["smallest_text_shown_px"] < MIN_TEXT_PX}
    assert small == {}


def _pixels(path: Path) -> np.ndarray:
    with Image.open(path) as im:
        return np.asarray(im.convert("L"), dtype=np.int16)


def test_figure_4_is_not_figure_6_or_7(report):
    figures = report["html"].parent / "figures"
    four = _pixels(figures / "fig4_simple_values.png")
    for other in ("fig6_simple_high_penalty.png", "fig7_simple_low_penalty.png"):
        b = _pixels(figures / other)
        h, w = min(four.shape[0], b.shape[0]), min(four.shape[1], b.shape[1])
        differ = np.abs(four[:h, :w] - b[:h, :w]) > 40
        assert differ.mean() > 0.03, other


@pytest.mark.skipif(CHROMEDRIVER is None and not os.environ.get("CI"),
                    reason="needs Debian's chromium and chromium-driver (.ci/run installs them; CI fails without)")
def test_report_renders_in_headless_chromium(report):
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    from selenium.webdriver.common.keys import Keys

    options = webdriver.ChromeOptions()
    for flag in ("--headless=new", "--no-sandbox", "--disable-gpu", "--window-size=1280,1000",
                 "--force-device-scale-factor=1"):
        options.add_argument(flag)
    options.binary_location = shutil.which("chromium") or "/usr/bin/chromium"
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
    shots = report["html"].parent / "screenshots"
    shots.mkdir(exist_ok=True)
    try:
        driver.get(report["html"].as_uri())
        figures = driver.find_elements("css selector", "figure img")
        assert len(figures) >= 14
        viewport = driver.execute_script("return window.innerWidth")
        sizes = json.loads((report["html"].parent / "data" / "figures.json").read_text())
        for img in figures:
            alt = img.get_attribute("alt")
            done, natural, drawn = driver.execute_script(
                "const i = arguments[0]; return [i.complete, i.naturalWidth, i.getBoundingClientRect().width];", img)
            assert done and natural > 0, alt
            text = sizes[img.get_attribute("data-stem")]["smallest_text_px"] * drawn / natural  # as drawn
            assert text >= MIN_TEXT_PX, f"{alt}: smallest text {text:.1f} px as drawn"
            driver.execute_script("arguments[0].scrollIntoView({block: 'center'});", img)
            img.click()
            big = driver.execute_script(
                "const b = document.getElementById('lightbox'), i = b.querySelector('img');"
                "return [b.classList.contains('open'), i.src === arguments[0].src, i.naturalWidth,"
                " i.getBoundingClientRect().width];", img)
            assert big[:2] == [True, True], alt
            full = abs(big[3] - big[2]) <= 1
            assert drawn >= min(MIN_WIDTH, natural) - 1 or full, (alt, drawn, big)
            assert full, f"{alt}: opens {big[3]:.0f} px wide, its full size is {big[2]} px (viewport {viewport})"
            driver.find_element("tag name", "body").send_keys(Keys.ESCAPE)
            assert not driver.execute_script("return document.getElementById('lightbox').classList.contains('open')")
        for section in driver.find_elements("css selector", "section"):
            key = section.get_attribute("id")
            rect = driver.execute_script("const r = arguments[0].getBoundingClientRect();"
                                         "return [r.left + scrollX, r.top + scrollY, r.width, r.height];", section)
            shot = driver.execute_cdp_cmd("Page.captureScreenshot", {
                "format": "png", "captureBeyondViewport": True,
                "clip": {"x": rect[0], "y": rect[1], "width": rect[2], "height": rect[3], "scale": 1}})
            (shots / f"{key}.png").write_bytes(base64.b64decode(shot["data"]))
        assert {p.stem for p in shots.glob("*.png")} >= {*EXPERIMENTS, "agreement"}
        errors = [e for e in driver.get_log("browser") if e["level"] in ("SEVERE", "ERROR")]
        assert errors == []
    finally:
        driver.quit()
