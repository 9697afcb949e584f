"""Every engine passes the shipped checker (as scikit-learn runs ``check_estimator`` on its own estimators), and
the checker catches an engine that breaks the contract."""

from __future__ import annotations

import os

import pytest

from mazeplan.testing import check_engine
from mazeplan.tune.engines import InlineEngine, LocalEngine, RayEngine


@pytest.mark.parametrize("make", [InlineEngine, lambda: LocalEngine(workers=1), lambda: LocalEngine(workers=2)],
                         ids=["inline", "local-1", "local-2"])
def test_every_engine_keeps_the_contract(make):
    engine = make()
    try:
        check_engine(engine)
    finally:
        engine.close()


def test_the_automatic_engine_runs_inline_until_a_call_is_slow(monkeypatch):
    """``LocalEngine()`` evaluates in this process (no pool) while calls are quick, starts the pool of all cores
    after one (not the first) that took longer than ``POOL_AFTER_S``, and keeps the contract across the switch."""
    from mazeplan.tune.engines import pool

    engine = LocalEngine()
    try:
        monkeypatch.setattr(pool, "POOL_AFTER_S", -1.0)
        assert engine.map(abs, [-1, 2]) == [1, 2] and engine.workers == 1  # the first call does not count
        engine.map(abs, [-3])
        assert engine.workers == engine.cores == (os.cpu_count() or 1)
        check_engine(engine)
    finally:
        engine.close()


def test_the_ray_engine_keeps_the_contract(ray_local):
    engine = RayEngine()
    try:
        check_engine(engine)
    finally:
        engine.close()


class Reversed(InlineEngine):
    name = "reversed"

    def map(self, fn, items):
        return [fn(x) for x in items][::-1]


def test_check_engine_catches_an_engine_that_loses_the_order():
    with pytest.raises(AssertionError, match="order"):
        check_engine(Reversed())
