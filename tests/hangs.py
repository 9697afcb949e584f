"""An alarm for the fuzz tests: a call that runs too long raises :class:`HangError` instead of hanging."""

from __future__ import annotations

import signal
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any


class HangError(Exception):
    """A call ran past the alarm."""


@contextmanager
def alarm(seconds: float) -> Iterator[None]:
    """Raise :class:`HangError` if the block runs longer than ``seconds``."""
    def on_alarm(signum: int, frame: Any) -> None:
        raise HangError(f"no answer within {seconds} s")

    previous = signal.signal(signal.SIGALRM, on_alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
