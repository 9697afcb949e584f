"""SMAC3 as a bench-only peer: it keeps the strategy contract (skipped where SMAC is not installed)."""

from __future__ import annotations

import pytest

from mazeplan.testing import check_strategy

pytest.importorskip("smac")


def test_smac_keeps_the_strategy_contract():
    from mazeplan.bench.tuner.smac_peer import SMACSearch

    check_strategy(SMACSearch(n_initial=4))
