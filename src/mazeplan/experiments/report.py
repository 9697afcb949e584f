"""The report: sections of text, tables and figures, written as HTML, Markdown, PNG, SVG and JSON."""

from __future__ import annotations

import base64
import html
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from matplotlib.figure import Figure

from mazeplan.plot import save_figure


@dataclass
class Table:
    """A table: a header row and data rows (numbers are formatted to 4 significant digits)."""

    columns: list[str]
    rows: list[list[Any]]
    caption: str = ""


@dataclass
class Section:
    """One experiment's part of the report; ``data`` is written as JSON beside the figures."""

    key: str
    title: str
    text: str = ""
    figures: list[tuple[str, Figure, str]] = field(default_factory=list)  # (file stem, figure, caption)
    tables: list[Table] = field(default_factory=list)
    data: dict[str, Any] = field(default_factory=dict)
    error: str | None = None


def _cell(x: Any) -> str:
    if isinstance(x, float):
        return f"{x:.4g}"
    if isinstance(x, dict):
        return ", ".join(f"{k} {_cell(v)}" for k, v in x.items()) or "none"
    return str(x)


def _markdown_table(t: Table) -> str:
    lines = ["| " + " | ".join(t.columns) + " |", "|" + "---|" * len(t.columns)]
    lines += ["| " + " | ".join(_cell(x) for x in row) + " |" for row in t.rows]
    return (f"*{t.caption}*\n\n" if t.caption else "") + "\n".join(lines) + "\n"


def _html_table(t: Table) -> str:
    head = "".join(f"<th>{html.escape(c)}</th>" for c in t.columns)
    body = "".join("<tr>" + "".join(f"<td>{html.escape(_cell(x))}</td>" for x in row) + "</tr>" for row in t.rows)
    cap = f"<caption>{html.escape(t.caption)}</caption>" if t.caption else ""
    return f"<table>{cap}<thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def _paragraphs(text: str) -> str:
    return "".join(f"<p>{html.escape(p.strip())}</p>" for p in text.split("\n\n") if p.strip())


STYLE = """body{font-family:system-ui,sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}
h1{border-bottom:2px solid #446}h2{margin-top:2em;border-bottom:1px solid #ccc}
figure{display:inline-block;margin:.5em;vertical-align:top;max-width:48%}figure img{max-width:100%}
figcaption{font-size:.9em;color:#555}table{border-collapse:collapse;margin:1em 0}
td,th{border:1px solid #ccc;padding:.25em .6em;text-align:right}caption{text-align:left;color:#555}
.error{background:#fee;border:1px solid #c33;padding:.5em}.meta{color:#666;font-size:.9em}"""


def write_report(sections: list[Section], out: Path, title: str, meta: dict[str, Any]) -> dict[str, Path]:
    """Write every figure (PNG and SVG), each section's JSON, ``report.md`` and a self-contained
    ``report.html`` (figures embedded) under ``out``; returns the main files."""
    out.mkdir(parents=True, exist_ok=True)
    (out / "figures").mkdir(exist_ok=True)
    (out / "data").mkdir(exist_ok=True)
    md = [f"# {title}\n", "".join(f"- {k}: {v}\n" for k, v in meta.items())]
    body = [f"<h1>{html.escape(title)}</h1><p class='meta'>" +
            "<br>".join(f"{html.escape(str(k))}: {html.escape(str(v))}" for k, v in meta.items()) + "</p>"]
    for s in sections:
        md.append(f"\n## {s.title}\n\n{s.text}\n")
        body.append(f"<h2 id='{s.key}'>{html.escape(s.title)}</h2>{_paragraphs(s.text)}")
        if s.error:
            md.append(f"\n**This experiment failed:** `{s.error}`\n")
            body.append(f"<div class='error'>This experiment failed: {html.escape(s.error)}</div>")
        for t in s.tables:
            md.append("\n" + _markdown_table(t))
            body.append(_html_table(t))
        for stem, fig, caption in s.figures:
            png = save_figure(fig, out / "figures" / f"{stem}.png")
            save_figure(fig, out / "figures" / f"{stem}.svg")
            md.append(f"\n![{caption}](figures/{stem}.png)\n\n*{caption}*\n")
            encoded = base64.b64encode(png.read_bytes()).decode("ascii")
            body.append(f"<figure><img alt='{html.escape(caption)}' src='data:image/png;base64,{encoded}'>"
                        f"<figcaption>{html.escape(caption)}</figcaption></figure>")
        (out / "data" / f"{s.key}.json").write_text(json.dumps({"title": s.title, "error": s.error, **s.data},
                                                              indent=1, default=str))
    (out / "report.md").write_text("".join(md))
    page = (f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>{html.escape(title)}</title>"
            f"<style>{STYLE}</style></head><body>{''.join(body)}</body></html>")
    (out / "report.html").write_text(page)
    (out / "data" / "meta.json").write_text(json.dumps(meta, indent=1, default=str))
    return {"html": out / "report.html", "markdown": out / "report.md"}
