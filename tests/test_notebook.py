"""Jupyter: how mazes, plans, solutions and study results show themselves; examples/notebook.ipynb runs cleanly."""

from __future__ import annotations

import io
import re
from pathlib import Path

import nbformat
from IPython.core.formatters import DisplayFormatter
from nbclient import NotebookClient
from PIL import Image

from mazeplan import GridMDP, PolicyIteration, RewardPolicy, parse_text, plan
from mazeplan.tune.scenario import Scenario
from mazeplan.tune.space import DesignSpace, Knob
from mazeplan.tune.strategies import GridSearch
from mazeplan.tune.study import create_study

NOTEBOOK = Path(__file__).resolve().parents[1] / "examples" / "notebook.ipynb"
MAZE = parse_text("S.b.\n.#..\n...G")


def shown(obj) -> dict:
    """What IPython would send to the notebook for ``obj``: mime type -> data."""
    data, _ = DisplayFormatter().format(obj)
    return data


def png_size(data: bytes) -> tuple[int, int]:
    with Image.open(io.BytesIO(data)) as img:
        return img.size


def test_maze_and_plan_show_as_pictures():
    for obj in (MAZE, plan(MAZE, RewardPolicy.high_penalty())):
        data = shown(obj)
        assert "image/png" in data and "text/html" not in data
        w, h = png_size(data["image/png"])
        assert 100 < w < 1200 and 100 < h < 1200


def test_solution_shows_a_summary_table():
    sol = PolicyIteration().solve(GridMDP(MAZE, gamma=0.9))
    html = shown(sol)["text/html"]
    assert "<td>pi-iterative</td><td>11</td><td>True</td>" in html and f"<td>{sol.iterations}</td>" in html


def test_study_result_shows_its_top_designs():
    space = DesignSpace([Knob("penalty.speed_bump", (0.0, -10.0)), Knob("gamma", (0.9, 0.99))])
    result = create_study(Scenario.default(MAZE), space, GridSearch()).run()
    html = shown(result)["text/html"]
    assert html.count("<tr>") == 1 + 4  # header + the 4 distinct design points
    assert "<th>penalty.speed_bump</th><th>gamma</th>" in html and "<td>R0</td>" in html
    assert "4 trials: 4 evaluations, 0 cache hits" in html


def _text_outputs(nb) -> list[list[str]]:
    """Per code cell, its printed text (per stream, joined: the kernel splits a cell's prints into outputs as
    they arrive, differently from run to run) and its HTML tables with the timings masked (they vary too)."""
    out = []
    for c in (c for c in nb.cells if c.cell_type == "code"):
        streams = sorted({o.name for o in c.outputs if o.output_type == "stream"})
        texts = ["".join(o.text for o in c.outputs if o.output_type == "stream" and o.name == name)
                 for name in streams]
        texts += [_untimed(o.data["text/html"]) for o in c.outputs if "text/html" in o.get("data", {})]
        out.append(texts)
    return out


def _untimed(html: str) -> str:
    """An HTML table with its 'seconds' column and any 'N s' duration masked."""
    html = re.sub(r"\b\d+(\.\d+)? s<", "(time) s<", html)
    head = re.findall(r"<th>(.*?)</th>", html)
    if "seconds" not in head:
        return html
    k = head.index("seconds")
    rows = [re.findall(r"<td>(.*?)</td>", row) for row in re.findall(r"<tr>(.*?)</tr>", html)]
    return " | ".join(",".join(r[:k] + ["(time)"] + r[k + 1:]) for r in rows if r) + "".join(head)


def test_example_notebook_runs_without_errors_and_shows_what_it_stores():
    nb = nbformat.read(NOTEBOOK, as_version=4)
    stored = _text_outputs(nb)
    NotebookClient(nb, timeout=180, kernel_name="python3", resources={"metadata": {"path": NOTEBOOK.parent}}).execute()
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs]
    assert not [o for o in outputs if o.output_type == "error"]
    assert not [o.text for o in outputs if o.output_type == "stream" and o.name == "stderr"]  # no warnings
    mimes = [set(o.get("data", {})) for o in outputs]
    assert sum("image/png" in m for m in mimes) >= 5 and sum("text/html" in m for m in mimes) == 2
    # the saved outputs are what the code prints now (else: `make notebook`)
    assert _text_outputs(nb) == stored, "examples/notebook.ipynb's saved outputs are stale: run `make notebook`"
