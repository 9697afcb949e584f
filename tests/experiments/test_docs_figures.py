"""The README's images are what the code now draws: each was drawn by `make figures` from the code as it
is (checksums of the code that drew it and of the image, in docs/figures.json)."""

from __future__ import annotations

import json
import shutil

from mazeplan.experiments import docs_figures
from mazeplan.experiments.docs_figures import DOCS, FIGURES, MANIFEST, stale


def test_readme_images_are_drawn_by_the_code_as_it_is():
    assert stale() == [], "README images are stale; run `make figures`"
    readme = (DOCS.parent / "README.md").read_text()
    assert all(f"docs/{stem}.png" in readme for stem in FIGURES)


def test_a_change_to_the_image_or_to_its_code_is_caught(tmp_path, monkeypatch):
    for stem in FIGURES:
        shutil.copy(DOCS / f"{stem}.png", tmp_path)
    shutil.copy(DOCS / MANIFEST, tmp_path)
    assert stale(tmp_path) == []
    stem = next(iter(FIGURES))
    (tmp_path / f"{stem}.png").write_bytes((tmp_path / f"{stem}.png").read_bytes() + b"x")
    assert stale(tmp_path) == [f"{stem}.png: the image differs from the one `make figures` drew"]
    shutil.copy(DOCS / f"{stem}.png", tmp_path)
    manifest = json.loads((tmp_path / MANIFEST).read_text())
    manifest[stem]["code sha256"] = "0" * 64  # as if a module it loaded had changed since
    (tmp_path / MANIFEST).write_text(json.dumps(manifest))
    assert stale(tmp_path) == [f"{stem}.png: the code that drew it has changed since (run `make figures`)"]
    (tmp_path / MANIFEST).unlink()
    assert len(stale(tmp_path)) == len(FIGURES)


def test_the_code_checksum_covers_the_drawing_modules():
    manifest = json.loads((DOCS / MANIFEST).read_text())
    drew = {"complex_high_penalty_values": "plot/heatmap.py", "fig9_spider_gamma": "plot/radar.py"}
    for stem, module in drew.items():
        sources = manifest[stem]["sources"]
        assert "experiments/docs_figures.py" in sources and module in sources, stem
        assert docs_figures.code_checksum(sources) != docs_figures.code_checksum([s for s in sources if s != module])
    assert "experiments/docs_figures.py" in docs_figures.loaded_sources()  # what this process has imported
