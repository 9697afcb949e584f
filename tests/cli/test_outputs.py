"""The output rule (issue 20 section 2): an output is never an input of the same command, an existing
file of another kind is kept unless --force, siblings included, and every output is written whole."""

from __future__ import annotations

import os

import pytest
from tests.cli import call

from mazeplan.cli import main

MAZE = "#####\n#S.G#\n#####\n"



@pytest.fixture
def folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "m.txt").write_text(MAZE)
    assert main(["generate", "multi-lane", "-o", "m.json"]) == 0
    assert main(["generate", "multi-lane", "-o", "map.yaml"]) == 0
    return tmp_path


def snapshot(folder):
    return {p.name: p.read_bytes() for p in folder.iterdir() if p.is_file()}


@pytest.mark.parametrize("argv, message", [
    (["solve", "m.json", "--path-out", "m.json"], "is an input of this command"),
    (["solve", "map.yaml", "--path-out", "map.yaml"], "is an input of this command"),
    (["solve", "m.json", "--path-out", "link.json"], "is an input of this command"),  # a symlink to the maze
    (["solve", "m.json", "--path-out", "hard.json", "--force"], "is an input of this command"),  # a hard link
    (["solve", "m.txt", "--path-out", "settings.json"], "the file exists and is not a path"),
    (["solve", "m.txt", "--path-out", "nav2_params.yaml"], "the file exists and is not a path"),
    (["solve", "m.txt", "--plot", "photo.png"], "the file exists and is not a figure"),
    (["solve", "map.yaml", "--plot", "map.terrain.png"], "is an input of this command"),  # the map reads it
    (["tune-train", "m.txt", "m.json", "-o", "precious.json"], "the file exists and is not a tuner model"),
    (["tune-train", "m.txt", "m.json", "-o", "m.json", "--force"], "is an input of this command"),
    (["generate", "rooms", "-o", "robot.yaml"], "robot.pgm, written beside it, exists and is not a PGM"),
    (["generate", "rooms", "-o", "notes.txt"], "the file exists and is not a maze"),
    (["paper", "--quick", "--out", "notes.txt"], "is a file, not a folder"),
    (["paper", "--quick", "--out", "stuff"], "the folder holds files and no earlier report"),
])
def test_no_command_overwrites_an_input_or_a_file_of_another_kind(capsys, folder, argv, message):
    (folder / "settings.json").write_text('{"theme": "dark"}\n')
    (folder / "nav2_params.yaml").write_text("controller_server:\n  ros__parameters:\n    use_sim_time: true\n")
    (folder / "photo.png").write_bytes(b"\x89PNG\r\n\x1a\n" + b"a holiday photo")
    (folder / "precious.json").write_text('{"format": "my-notes"}\n')
    (folder / "robot.pgm").write_text("my notes, not an image\n")
    (folder / "notes.txt").write_text("dear diary\n")
    (folder / "stuff").mkdir()
    (folder / "stuff" / "thesis.tex").write_text("\\chapter{}")
    (folder / "link.json").symlink_to(folder / "m.json")
    os.link(folder / "m.json", folder / "hard.json")
    before = snapshot(folder)
    code, out, err = call(capsys, *argv)
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1, err
    assert snapshot(folder) == before and sorted(os.listdir(folder / "stuff")) == ["thesis.tex"]


def test_force_overwrites_a_file_of_another_kind_and_own_outputs_are_replaced(capsys, folder):
    (folder / "settings.json").write_text('{"theme": "dark"}\n')
    code, _, err = call(capsys, "solve", "m.txt", "--path-out", "settings.json", "--force")
    assert code == 0, err
    for argv in (["solve", "m.txt", "--path-out", "p.json"], ["solve", "m.txt", "--plot", "fig.png"],
                 ["generate", "rooms", "-o", "robot.yaml"]):
        assert call(capsys, *argv)[0] == 0
        assert call(capsys, *argv)[0] == 0, "the command's own earlier output is replaced"
    (folder / "robot.pgm").write_text("not an image\n")
    assert call(capsys, "generate", "rooms", "-o", "robot.yaml", "--force")[0] == 0
    assert (folder / "robot.pgm").read_bytes()[:2] == b"P5"


def test_outputs_are_written_atomically(capsys, folder, monkeypatch):
    """A failure while writing leaves the old file whole and no temporary file behind."""
    import mazeplan.files

    assert call(capsys, "solve", "m.txt", "--path-out", "p.json")[0] == 0
    assert call(capsys, "generate", "rooms", "-o", "robot.yaml")[0] == 0
    before = snapshot(folder)

    def fail(src, dst):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(mazeplan.files.os, "replace", fail)
    for argv in (["solve", "m.txt", "--path-out", "p.json"], ["generate", "rooms", "-o", "robot.yaml"],
                 ["solve", "m.txt", "--plot", "p.svg"]):
        code, _, err = call(capsys, *argv)
        assert code == 2 and "No space left on device" in err, err
    assert snapshot(folder) == before


def test_paper_checks_its_folder_before_the_work(capsys, tmp_path, monkeypatch):
    import mazeplan.experiments.paper

    monkeypatch.setattr(mazeplan.experiments.paper, "run_paper", lambda *a, **k: pytest.fail("ran the work"))
    (tmp_path / "file").write_text("x")
    for out in (tmp_path / "file", "/proc/x", tmp_path / "file" / "sub"):
        code, _, err = call(capsys, "paper", "--quick", "--out", out)
        assert code == 2 and err.startswith("mazeplan: error: --out ") and len(err.splitlines()) == 1, err


def test_the_image_a_ros_map_reads_is_an_input_even_with_force(capsys, tmp_path, monkeypatch):
    """`solve map.yaml --plot map.png --force` replaced the map's own image (a PNG) with a figure."""
    from PIL import Image

    monkeypatch.chdir(tmp_path)
    assert main(["generate", "rooms", "-o", "map.yaml"]) == 0
    Image.open("map.pgm").save("map.png")
    (tmp_path / "map.yaml").write_text((tmp_path / "map.yaml").read_text().replace("map.pgm", "map.png"))
    before = (tmp_path / "map.png").read_bytes()
    code, out, err = call(capsys, "solve", "map.yaml", "--plot", "map.png", "--force")
    assert code == 2 and "the file is an input of this command" in err and err.count("\n") == 1
    assert (tmp_path / "map.png").read_bytes() == before
