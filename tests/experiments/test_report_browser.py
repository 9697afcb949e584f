"""The paper report opens in headless Chromium: every image loads and the page logs no error."""

from __future__ import annotations

import os
import shutil

import pytest

from mazeplan.experiments.config import PaperConfig
from mazeplan.experiments.paper import run_paper

CHROMEDRIVER = shutil.which("chromedriver")


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("paper")
    sections, files = run_paper(PaperConfig.quick(), out, only=["maze_kinds", "policies"], progress=False)
    assert not [s.error for s in sections if s.error]
    return files


def test_report_files(report):
    html = report["html"].read_text()
    assert html.count("<img") >= 4 and "data:image/png;base64," in html and "src='figures" not in html
    md = report["markdown"].read_text()
    assert "Figure 8" in md and (report["html"].parent / "figures" / "fig8_complex_policies.svg").exists()
    assert (report["html"].parent / "data" / "policies.json").exists()


@pytest.mark.skipif(CHROMEDRIVER is None and not os.environ.get("CI"),
                    reason="needs Debian's chromium and chromium-driver (.ci/run installs them; CI fails without)")
def test_report_renders_in_headless_chromium(report, tmp_path):
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    for flag in ("--headless=new", "--no-sandbox", "--disable-gpu", "--window-size=1200,2000"):
        options.add_argument(flag)
    options.binary_location = shutil.which("chromium") or "/usr/bin/chromium"
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
    try:
        driver.get(report["html"].as_uri())
        images = driver.execute_script(
            "return [...document.images].map(i => [i.complete, i.naturalWidth, i.alt]);")
        assert len(images) >= 4
        assert all(done and width > 0 for done, width, _ in images), images
        shot = tmp_path / "report.png"
        assert driver.save_screenshot(str(shot)) and shot.stat().st_size > 10_000
        errors = [e for e in driver.get_log("browser") if e["level"] in ("SEVERE", "ERROR")]
        assert errors == []
    finally:
        driver.quit()
