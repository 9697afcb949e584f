"""The report: sections of text, tables and figures, written as HTML, Markdown, PNG, SVG and JSON."""

from __future__ import annotations

import base64
import html
import json
import shutil
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from matplotlib.figure import Figure
from PIL import Image

from mazeplan.experiments.numbers import Spread, Timing, jsonable
from mazeplan.files import write_atomic
from mazeplan.plot import save_figure
from mazeplan.plot.output import PNG_DPI, smallest_text_points


@dataclass
class Table:
    """A table: a header row and data rows (floats to 4 significant digits, other values as ``str``)."""

    columns: list[str]
    rows: list[list[Any]]
    caption: str = ""


@dataclass
class Section:
    """One experiment's part of the report; ``data`` is written as JSON beside the figures.

    ``recorded`` says where the section's numbers come from when they are not measured by this
    run (e.g. a recorded full benchmark and the commit that recorded it); the report shows it
    under the section's title and in the banner. A figure given as ``None`` is already drawn: kept
    from the earlier report in the folder (:func:`kept_section`), like the rest of such a section.
    """

    key: str
    title: str
    text: str = ""
    figures: list[tuple[str, Figure | None, str]] = field(default_factory=list)  # (file stem, figure, caption)
    tables: list[Table] = field(default_factory=list)
    data: dict[str, Any] = field(default_factory=dict)
    error: str | None = None
    recorded: str | None = None
    kept: str | None = None


#: Keys of a section's JSON that are not its ``data``.
_OWN = ("title", "error", "recorded", "kept", "text", "tables", "figures", "meta")


def kept_section(key: str, stored: dict[str, Any], why: str) -> Section:
    """A section of an earlier report, from its JSON (:func:`write_report` stores text, tables and figure
    captions), kept as it was; ``why`` says so under its title."""
    return Section(key, stored["title"], stored["text"], [(stem, None, cap) for stem, cap in stored.get("figures", [])],
                   [Table(**t) for t in stored["tables"]], {k: v for k, v in stored.items() if k not in _OWN},
                   stored.get("error"), stored.get("recorded"), why)


def _cell(x: Any) -> str:
    if isinstance(x, float):
        return f"{x:.4g}"
    if isinstance(x, dict):
        return ", ".join(f"{k} {_cell(v)}" for k, v in x.items()) or "none"
    return str(x)


def _markdown_table(t: Table) -> str:
    lines = ["| " + " | ".join(t.columns) + " |", "|" + "---|" * len(t.columns)]
    lines += ["| " + " | ".join(_cell(x).replace("|", "\\|") for x in row) + " |" for row in t.rows]
    return (f"*{t.caption}*\n\n" if t.caption else "") + "\n".join(lines) + "\n"


def _align(x: Any) -> str:
    """Numbers (and their spreads) right-aligned, text left."""
    return " class=num" if isinstance(x, (int, float, Spread, Timing)) and not isinstance(x, bool) else ""


def _html_table(t: Table) -> str:
    head = "".join(f"<th>{html.escape(c)}</th>" for c in t.columns)
    body = "".join("<tr>" + "".join(f"<td{_align(x)}>{html.escape(_cell(x))}</td>" for x in row) + "</tr>"
                   for row in t.rows)
    cap = f"<caption>{html.escape(t.caption)}</caption>" if t.caption else ""
    return f"<div class='scroll'><table>{cap}<thead><tr>{head}</tr></thead><tbody>{body}</tbody></table></div>"


def _paragraphs(text: str) -> str:
    return "".join(f"<p>{html.escape(p.strip())}</p>" for p in text.split("\n\n") if p.strip())


#: Images at least this many pixels wide for each pixel of height take the report's full width
#: (others at most 820 px, so that a square maze fits on a screen); none is drawn wider than it is.
WIDE_ASPECT = 1.6
#: Images more than this many pixels wide (multi-panel grids) take the full width too.
WIDE_PIXELS = 1500

STYLE = """body{font-family:system-ui,sans-serif;max-width:1180px;margin:2em auto;padding:0 1em;color:#222}
h1{border-bottom:2px solid #446}h2{margin-top:2em;border-bottom:1px solid #ccc}
figure{display:block;margin:1em auto;max-width:min(100%,820px)}figure.wide{max-width:100%}
figure img{width:100%;height:auto;cursor:zoom-in;border:1px solid #eee}
figcaption{font-size:.9em;color:#555}table{border-collapse:collapse;margin:1em 0}.scroll{overflow-x:auto}
td,th{border:1px solid #ccc;padding:.25em .6em;text-align:left;vertical-align:top}td.num{text-align:right}
caption{text-align:left;color:#555}
.error{background:#fee;border:1px solid #c33;padding:.5em}.meta{color:#666;font-size:.9em}
.banner{background:#fff6d6;border:2px solid #e0a800;padding:.6em 1em;font-size:1.05em}
.recorded{background:#eef4ff;border-left:4px solid #4a7bd0;padding:.4em .8em}
#lightbox{display:none;position:fixed;inset:0;background:rgba(0,0,0,.85);overflow:auto;z-index:10;cursor:zoom-out}
#lightbox.open{display:block}#lightbox img{display:block;margin:1em auto;background:#fff;max-width:none}
#lightbox p{color:#fff;text-align:center;margin:.5em}"""

#: Click an image: it opens at its full size over the page; click again or press Escape to close.
SCRIPT = """const box=document.getElementById('lightbox'),big=box.querySelector('img'),cap=box.querySelector('p');
document.querySelectorAll('figure img').forEach(i=>i.addEventListener('click',()=>{big.src=i.src;big.alt=i.alt;
cap.textContent=i.alt+' (click or Escape to close)';box.classList.add('open');}));
box.addEventListener('click',()=>box.classList.remove('open'));
document.addEventListener('keydown',e=>{if(e.key==='Escape')box.classList.remove('open');});"""


#: Widths in CSS pixels of the report's text column and of a figure that is not wide (see STYLE).
PAGE_WIDTH, NARROW_WIDTH = 1180, 820


def is_wide(width: int, height: int) -> bool:
    """Whether an image of ``width`` x ``height`` pixels takes the report's full width."""
    return width >= WIDE_ASPECT * height or width > WIDE_PIXELS


def shown_width(width: int, height: int) -> int:
    """CSS pixels an image of ``width`` x ``height`` pixels is drawn at in the report (never wider than
    it is; on a page at least :data:`PAGE_WIDTH` wide).

    Example:
        >>> shown_width(1259, 1208), shown_width(3000, 1000), shown_width(500, 400)
        (820, 1180, 500)
    """
    return min(width, PAGE_WIDTH if is_wide(width, height) else NARROW_WIDTH)


#: Smallest text, in CSS pixels as displayed in the report, that every figure must reach.
MIN_TEXT_PX = 10.0


def text_size(fig: Figure, png: Path) -> dict[str, Any]:
    """How big ``fig``'s smallest text is in its PNG and as the report displays it (scaled to
    :func:`shown_width`): the numbers the report's readability test checks against :data:`MIN_TEXT_PX`."""
    with Image.open(png) as im:
        width, height = im.size
    px = smallest_text_points(fig) * PNG_DPI / 72
    shown = shown_width(width, height)
    return {"pixels": [width, height], "shown_width": shown, "smallest_text_px": round(px, 1),
            "smallest_text_shown_px": round(px * shown / width, 1)}


def _figure_html(png: Path, caption: str) -> str:
    with Image.open(png) as im:
        width, height = im.size
    wide = is_wide(width, height)
    encoded = base64.b64encode(png.read_bytes()).decode("ascii")
    return (f"<figure{' class=wide' if wide else ''} style='width:{width}px'><img alt='{html.escape(caption)}' "
            f"data-stem='{png.stem}' width='{width}' "
            f"height='{height}' src='data:image/png;base64,{encoded}'><figcaption>{html.escape(caption)}"
            "</figcaption></figure>")


def _section(s: Section, out: Path, md: list[str], body: list[str]) -> None:
    md.append(f"\n## {s.title}\n\n")
    body.append(f"<section id='{s.key}'><h2>{html.escape(s.title)}</h2>")
    if s.kept:
        md.append(f"> **Kept from the earlier report in this folder:** {s.kept}\n\n")
        body.append(f"<p class='recorded'><b>Kept from the earlier report in this folder:</b> "
                    f"{html.escape(s.kept)}</p>")
    if s.recorded:
        md.append(f"> **Not measured by this run:** {s.recorded}\n\n")
        body.append(f"<p class='recorded'><b>Not measured by this run:</b> {html.escape(s.recorded)}</p>")
    md.append(f"{s.text}\n")
    body.append(_paragraphs(s.text))
    if s.error:
        md.append(f"\n**This experiment failed:** `{s.error}`\n")
        body.append(f"<div class='error'>This experiment failed: {html.escape(s.error)}</div>")
    for t in s.tables:
        md.append("\n" + _markdown_table(t))
        body.append(_html_table(t))
    for stem, _, caption in s.figures:
        png = out / "figures" / f"{stem}.png"
        md.append(f"\n![{caption}](figures/{stem}.png)\n\n*{caption}*\n")
        body.append(_figure_html(png, caption))
    body.append("</section>")
    write_atomic(out / "data" / f"{s.key}.json", json.dumps(jsonable(
        {"title": s.title, "error": s.error, "recorded": s.recorded, "kept": s.kept, "text": s.text,
         "tables": [{"columns": t.columns, "rows": [[_cell(x) for x in row] for row in t.rows],
                     "caption": t.caption} for t in s.tables],
         "figures": [[stem, cap] for stem, _, cap in s.figures], **s.data}), indent=1, default=str))


def write_report(sections: list[Section], out: Path, title: str, meta: dict[str, Any],
                 banner: str | None = None, started: float | None = None,
                 earlier: Path | None = None) -> dict[str, Path]:
    """Write every figure (PNG and SVG), each section's JSON, ``report.md`` and a self-contained
    ``report.html`` (figures embedded, each opening full size on click) under ``out``; returns the
    main files. ``banner`` (e.g. that this is a quick run) goes at the top of both. With ``started``
    (a ``time.perf_counter()`` reading), ``meta["seconds"]`` is the time from it to the last figure written.
    ``data/figures.json`` gives each figure's smallest text as displayed (:func:`text_size`). A figure that
    is ``None`` (a kept section's) is copied, with its sizes, from the report in ``earlier``."""
    out.mkdir(parents=True, exist_ok=True)
    (out / "figures").mkdir(exist_ok=True)
    (out / "data").mkdir(exist_ok=True)
    sizes = {}
    old_sizes = json.loads((earlier / "data" / "figures.json").read_text()) if earlier else {}
    for s in sections:
        for stem, fig, _ in s.figures:
            if fig is None:
                for ext in ("png", "svg"):
                    shutil.copy2(earlier / "figures" / f"{stem}.{ext}", out / "figures" / f"{stem}.{ext}")  # type: ignore[operator]
                sizes[stem] = old_sizes[stem]
                continue
            sizes[stem] = text_size(fig, save_figure(fig, out / "figures" / f"{stem}.png"))
            save_figure(fig, out / "figures" / f"{stem}.svg")
    if started is not None:
        meta = {**meta, "seconds": round(time.perf_counter() - started, 1)}
    shown = {k: v for k, v in meta.items() if k != "config"}
    md = [f"# {title}\n\n"]
    body = [f"<h1>{html.escape(title)}</h1>"]
    if banner:
        md.append(f"> **{banner}**\n\n")
        body.append(f"<p class='banner'>{html.escape(banner)}</p>")
    md.append("".join(f"- {k}: {v}\n" for k, v in shown.items()))
    body.append("<p class='meta'>" + "<br>".join(f"{html.escape(str(k))}: {html.escape(str(v))}"
                                                 for k, v in shown.items()) + "</p>")
    md.append("\nSections: " + ", ".join(s.title for s in sections) + "\n")
    body.append("<nav><ul>" + "".join(f"<li><a href='#{s.key}'>{html.escape(s.title)}</a></li>" for s in sections)
                + "</ul></nav>")
    for s in sections:
        _section(s, out, md, body)
    write_atomic(out / "report.md", "".join(md))
    lightbox = "<div id='lightbox' role='dialog'><p></p><img alt=''></div>"
    page = (f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>{html.escape(title)}</title>"
            f"<style>{STYLE}</style></head><body>{''.join(body)}{lightbox}<script>{SCRIPT}</script></body></html>")
    write_atomic(out / "report.html", page)
    write_atomic(out / "data" / "meta.json", json.dumps(jsonable({**meta, "sections": [s.key for s in sections]}),
                                                        indent=1, default=str))
    write_atomic(out / "data" / "figures.json", json.dumps(sizes, indent=1))
    return {"html": out / "report.html", "markdown": out / "report.md"}
