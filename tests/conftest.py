"""Shared test fixtures and paths."""

from __future__ import annotations

from pathlib import Path

import matplotlib
import pytest

matplotlib.use("Agg")

#: Outside reference data vendored with the tests (Moving AI maps and scenarios; see its README.md).
MOVINGAI = Path(__file__).resolve().parent / "data" / "movingai"


@pytest.fixture(scope="session")
def movingai_dir() -> Path:
    """The vendored Moving AI data folder."""
    if not MOVINGAI.is_dir():
        pytest.fail(f"reference data not found at {MOVINGAI}")
    return MOVINGAI
