"""Fuzzing file reads (issue 28): any size of content, from a regular file, a FIFO, a pipe on standard input or a
device that never ends, against any memory budget, either loads or is one of mazeplan's errors; what is over the
budget is refused (a :class:`~mazeplan.limits.ResourceLimitError`) and what is within it is read whole."""

from __future__ import annotations

import io
import os
import threading

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from mazeplan.errors import MazeplanError
from mazeplan.files import read_bounded, read_text
from mazeplan.formats import load_maze
from mazeplan.limits import BYTES_PER_CHARACTER, ResourceLimitError

EXAMPLES = int(os.environ.get("MAZEPLAN_FUZZ_EXAMPLES", "60"))
SETTINGS = settings(max_examples=EXAMPLES, suppress_health_check=[HealthCheck.function_scoped_fixture])
bodies = st.one_of(st.binary(max_size=3000), st.text(max_size=3000).map(str.encode),
                   st.integers(0, 40).map(lambda n: (("S" + "." * n + "G\n") * (n + 1)).encode()))


def _load(name: str):  # type: ignore[no-untyped-def]
    try:
        return load_maze(name)
    except ResourceLimitError:
        raise
    except MazeplanError:
        return None


@SETTINGS
@given(body=bodies, budget=st.integers(1, 40_000), kind=st.sampled_from(["file", "fifo", "stdin"]))
def test_any_content_any_budget_any_source(tmp_path_factory, monkeypatch, body, budget, kind):
    monkeypatch.setenv("MAZEPLAN_MEMORY_LIMIT", str(budget))
    folder = tmp_path_factory.mktemp("reads")
    path = folder / "m.txt"
    feeder = None
    if kind == "file":
        path.write_bytes(body)
    elif kind == "fifo":
        os.mkfifo(path)

        def feed() -> None:
            try:
                with open(path, "wb") as f:
                    f.write(body)
            except BrokenPipeError:  # the reader refused and closed: what a writer to a pipe meets
                pass

        feeder = threading.Thread(target=feed)
        feeder.start()
    else:
        monkeypatch.setattr("sys.stdin", io.TextIOWrapper(io.BytesIO(body), encoding="utf-8", newline=""))
        path = "-"  # type: ignore[assignment]
    over = len(body) > budget // BYTES_PER_CHARACTER
    try:
        if over:
            with pytest.raises(ResourceLimitError, match="needs about"):
                _load(str(path))
        else:
            _load(str(path))
    finally:
        if feeder is not None:
            feeder.join(timeout=10)
            assert not feeder.is_alive()


@SETTINGS
@given(chunk=st.integers(1, 5000), budget=st.integers(8, 100_000))
def test_an_endless_stream_is_refused_just_past_the_budget(chunk, budget):
    class Endless(io.RawIOBase):
        def __init__(self) -> None:
            self.read_total = 0

        def readinto(self, b):  # type: ignore[no-untyped-def]
            n = min(len(b), chunk)
            b[:n] = b"." * n
            self.read_total += n
            return n

        def readable(self) -> bool:
            return True

    stream = Endless()
    with pytest.raises(ResourceLimitError, match="a map of over"):
        read_bounded(stream, "endless", budget=budget)
    assert stream.read_total <= budget // BYTES_PER_CHARACTER + chunk


@pytest.mark.parametrize("device", ["/dev/zero", "/dev/urandom", "/dev/null"])
def test_devices(monkeypatch, device):
    monkeypatch.setenv("MAZEPLAN_MEMORY_LIMIT", "1M")
    if device == "/dev/null":
        assert read_text(device) == ""
        with pytest.raises(MazeplanError, match="no grid rows"):
            load_maze(device)
        return
    with pytest.raises(ResourceLimitError, match="a map of over 128.0 KiB"):
        load_maze(device)
