"""Shared test fixtures and paths."""

from __future__ import annotations

from pathlib import Path

import matplotlib
import pytest

matplotlib.use("Agg")

#: Outside reference data laid beside the checkout (Moving AI maps and scenarios).
SHARED = Path(__file__).resolve().parents[1].parent / "shared"
MOVINGAI = SHARED / "data" / "movingai"


@pytest.fixture(scope="session")
def movingai_dir() -> Path:
    """The Moving AI data folder; these tests need it (CI lays shared/ beside the checkout)."""
    if not MOVINGAI.is_dir():
        pytest.fail(f"reference data not found at {MOVINGAI}")
    return MOVINGAI
