"""The report as one self-contained HTML page, and its numbers as JSON.

Everything the user gave (names, labels, file names, metadata) is HTML-escaped. Figures are
embedded as base64 PNG; formulas are MathML (:mod:`lssa.report.math`); numbers are shown to four
significant figures (:mod:`lssa.report.fmt`) while ``results.json`` keeps full precision. A print
stylesheet keeps figures and table rows whole across pages and wraps wide tables.
"""

from __future__ import annotations

import base64
import html
import math
import re
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import numpy as np

from ..json_format import jsonable  # the one JSON policy (NaN/inf spelt out), re-exported for build
from ..provenance import NO_DESIGN_FILE
from .blocks import Bullets, Formula, Note, ReportFigure, ReportTable, Section
from .fmt import MISSING, is_number, number, symbols, unit
from .math import mathml

if TYPE_CHECKING:  # pragma: no cover
    from .document import Report

__all__ = ["render_html", "jsonable", "inline", "header"]

_STYLE = """
:root{--ink:#1d1d1f;--muted:#555;--rule:#d0d0d0;--head:#f2f4f7;--accent:#0072B2}
body{font:15px/1.5 "Source Sans 3","Segoe UI",system-ui,sans-serif;max-width:58rem;margin:2rem auto;padding:0 1.2rem;color:var(--ink)}
h1{font-size:1.7rem;margin:.2rem 0 .6rem}h2{font-size:1.3rem;margin:2.2rem 0 .6rem;padding-top:.4rem;border-top:2px solid var(--accent)}
h3{font-size:1.05rem;margin:1.4rem 0 .4rem}
p{margin:.5rem 0}.lead{color:var(--muted)}
nav.toc{background:#fafafa;border:1px solid var(--rule);padding:.6rem 1.2rem;margin:1rem 0}
nav.toc ol{margin:.2rem 0;padding-left:1.4rem}nav.toc li{margin:.1rem 0}nav.toc a{color:var(--accent);text-decoration:none}
nav.toc ol ol{font-size:.9em;color:var(--muted)}
table{border-collapse:collapse;margin:.4rem 0 1.2rem;min-width:50%;font-size:.82rem;font-variant-numeric:tabular-nums}
.tablewrap{overflow-x:auto;max-width:100%}
table.wide{width:100%}td.num{white-space:nowrap}
td,th{border:1px solid var(--rule);padding:.18rem .45rem;text-align:right;vertical-align:top}
th{background:var(--head);font-weight:600;text-align:center}td.text{text-align:left}
caption{text-align:left;font-weight:600;padding:.3rem 0;caption-side:top}
.missing{color:var(--muted);font-size:.78rem;margin:-.9rem 0 1rem}
figure{margin:1rem 0 1.4rem}figure img{max-width:100%;height:auto;display:block;margin:0 auto}
figcaption{font-size:.85rem;color:var(--muted);margin-top:.3rem}figcaption b{color:var(--ink)}
.note{border-left:4px solid var(--accent);background:#f3f8fc;padding:.4rem .8rem;margin:.8rem 0}
.note.skipped{border-color:#E69F00;background:#fdf6e9}.note.warning{border-color:#D55E00;background:#fdf1ea}
ul.warning li::marker{color:#D55E00}ul{margin:.3rem 0 .8rem;padding-left:1.4rem}
math[display=block]{margin:.6rem 0;font-size:1.05em}
.formula{display:flex;align-items:center;gap:1rem}.formula math{flex:1}.formula .label{color:var(--muted);font-size:.85rem;white-space:nowrap}
footer{margin-top:2.5rem;color:var(--muted);font-size:.8rem;border-top:1px solid var(--rule);padding-top:.5rem}
footer p{margin:.2rem 0}footer code{overflow-wrap:anywhere}
@page{size:A4;margin:15mm 14mm}
@media print{
 body{font-size:10.5pt;max-width:none;margin:0;padding:0}
 h2{break-after:avoid;page-break-after:avoid}h3{break-after:avoid}
 figure,.formula,.note,tr,caption,.tablewrap.keep{break-inside:avoid;page-break-inside:avoid}
 thead{display:table-header-group}
 table{font-size:7.8pt;width:auto;max-width:100%}.tablewrap{overflow:visible}
 td,th{padding:.1rem .3rem}
 a{color:inherit;text-decoration:none}
}
"""

_INLINE = re.compile(r"\$([^$]+)\$")


def inline(text: str) -> str:
    """A paragraph: escaped text, ``$...$`` as inline MathML, ``**bold**`` as <b>."""
    out, last = [], 0
    for m in _INLINE.finditer(text):
        out.append(_bold(html.escape(text[last : m.start()])))
        try:
            out.append(mathml(m.group(1)))
        except ValueError:  # not a formula (e.g. a '$' in a file name): shown as written
            out.append(html.escape(m.group(0)))
        last = m.end()
    out.append(_bold(html.escape(text[last:])))
    return "".join(out)


def _bold(escaped: str) -> str:
    return re.sub(r"\*\*(.+?)\*\*", r"<b>\1</b>", escaped)


def header(name: str) -> str:
    """A column header ``name [unit]`` with the unit typeset (mm², N/mm³); ``$...$`` in the name as math."""
    m = re.fullmatch(r"(.*?)\s*\[([^\]]*)\]\s*", str(name))
    if not m:
        return inline(str(name))
    return f"{inline(m.group(1))} [{html.escape(unit(m.group(2)))}]"


def _cell(value: Any) -> tuple[str, str]:
    if value is None or (is_number(value) and not math.isfinite(float(value))):
        return MISSING, "missing"
    if isinstance(value, (bool, np.bool_)):
        return ("yes" if value else "no"), "text"
    if is_number(value):
        return number(value), "num"
    return str(value), "text"


def _table(table: ReportTable, anchor: str) -> str:
    e = html.escape
    head = "".join(f"<th>{header(c)}</th>" for c in table.frame.columns)
    body, missing = [], False
    for row in table.frame.itertuples(index=False):
        cells = []
        for value in row:
            text, kind = _cell(value)
            missing |= kind == "missing"
            cells.append(
                f'<td class="text">{inline(text)}</td>'
                if kind == "text"
                else f'<td class="num">{e(text)}</td>'
            )
        body.append("<tr>" + "".join(cells) + "</tr>")
    ident = f' id="{anchor}"' if anchor else ""
    if len(table.frame.columns) >= 7:
        ident += ' class="wide"'
    keep = " keep" if len(table.frame) <= 18 else ""
    out = (
        f'<div class="tablewrap{keep}"><table{ident}><caption>{inline(table.caption)}</caption>'
        f"<thead><tr>{head}</tr></thead><tbody>{''.join(body)}</tbody></table></div>"
    )
    if missing:
        out += f'<p class="missing">{MISSING}: {inline(table.missing or "no value")}</p>'
    return out


def _figure(item: ReportFigure, number_: int, pngs: Mapping[str, bytes] | None) -> str:
    from .style import to_png

    png = (pngs or {}).get(item.name) or to_png(item.figure)
    data = base64.b64encode(png).decode("ascii")
    alt = html.escape(re.sub(r"\$|\*\*", "", item.title or _short(item.caption)))
    width = (
        item.figure.get_figwidth() * 96
    )  # CSS px: the figure prints at its own size, fonts at their points
    return (
        f'<figure id="fig-{html.escape(item.name)}"><img alt="{alt}" style="width:{width:.0f}px" src="data:image/png;base64,{data}">'
        f"<figcaption><b>Figure {number_}.</b> {inline(item.caption)}</figcaption></figure>"
    )


def _block(block: Any, counters: dict[str, int], pngs, anchor: str) -> str:
    if isinstance(block, str):
        if block.startswith("### "):
            return f"<h3>{inline(block[4:])}</h3>"
        return f"<p>{inline(block)}</p>"
    if isinstance(block, Bullets):
        title = f"<p>{inline(block.title)}</p>" if block.title else ""
        items = "".join(f"<li>{inline(i)}</li>" for i in block.items)
        return f'{title}<ul class="{block.kind}">{items}</ul>'
    if isinstance(block, Formula):
        label = f'<span class="label">{inline(block.label)}</span>' if block.label else ""
        return f'<div class="formula">{mathml(block.tex, display=True)}{label}</div>'
    if isinstance(block, Note):
        return f'<div class="note {block.kind}">{inline(block.text)}</div>'
    if isinstance(block, ReportFigure):
        counters["figure"] += 1
        return _figure(block, counters["figure"], pngs)
    if isinstance(block, ReportTable):
        counters["table"] += 1
        return _table(block, f"{anchor}-t{counters['table']}")
    raise TypeError(f"unknown report block {type(block).__name__}")


def _short(caption: str) -> str:
    """The caption's first sentence (not cut at "Fig. 5" or "Eq. 14"), for the contents."""
    m = re.search(r"(?<!Fig)(?<!Eq)(?<!Eqs)(?<!§)[.:;] ", caption)
    text = caption[: m.start()] if m else caption
    return text.rstrip(".")


def _anchor(section: Section, i: int) -> str:
    if section.anchor:
        return section.anchor
    slug = re.sub(r"[^a-z0-9]+", "-", section.title.lower()).strip("-")[:40]
    return f"s{i}-{slug}"


def render_html(report: Report, pngs: Mapping[str, bytes] | None = None) -> str:
    """The report as one HTML page: contents, summary, sections; figures embedded as base64 PNG."""
    e = html.escape
    parts = [
        f'<!DOCTYPE html><html lang="en"><head><meta charset="utf-8"><title>{e(report.title)}</title>',
        '<meta name="viewport" content="width=device-width, initial-scale=1">',
        f"<style>{_STYLE}</style></head><body><h1>{e(report.title)}</h1>",
    ]
    counters = {"figure": 0, "table": 0}
    anchors = [_anchor(s, i) for i, s in enumerate(report.sections, start=2)]
    toc = ['<nav class="toc"><b>Contents</b><ol><li><a href="#summary">Summary</a></li>']
    figure_no = 0
    for section, anchor in zip(report.sections, anchors):
        toc.append(f'<li><a href="#{anchor}">{inline(section.title)}</a>')
        if section.figures:
            items = []
            for f in section.figures:
                figure_no += 1
                items.append(
                    f'<li><a href="#fig-{e(f.name)}">Figure {figure_no}</a>: {inline(f.title or _short(f.caption))}</li>'
                )
            toc.append("<ol>" + "".join(items) + "</ol>")
        toc.append("</li>")
    toc.append("</ol></nav>")
    parts.extend(report.intro and [_block(b, counters, pngs, "intro") for b in report.intro] or [])
    parts.append("".join(toc))
    parts.append('<section id="summary"><h2>Summary</h2>')
    parts.append(
        _table(
            ReportTable(
                "The main numbers of this report (each explained in its section).",
                report.summary,
                missing="not computed (see its section)",
            ),
            "summary-table",
        )
    )
    dagger = report.dagger
    if dagger:
        parts.append(
            f'<p class="missing">†: from a calibration whose parameter{"s" if len(dagger) > 1 else ""} '
            f"{inline(symbols(', '.join(dagger)))} the data do not identify (see Calibration).</p>"
        )
    parts.append("</section>")
    for section, anchor in zip(report.sections, anchors):
        parts.append(f'<section id="{anchor}"><h2>{inline(section.title)}</h2>')
        parts.extend(_block(b, counters, pngs, anchor) for b in section.blocks)
        parts.append("</section>")
    parts.append(
        f"<footer id=\"provenance\">{_provenance(report.results)}<p>The summary's and every table's numbers are in "
        "results.json at full precision (“summary”, “tables”; these lines in “provenance”); figures are also in "
        "figures/.</p></footer></body></html>"
    )
    return "\n".join(parts)


def _provenance(results: Mapping[str, Any]) -> str:
    """The page's last lines: the versions that wrote it, and the design file with its SHA-256."""
    e = html.escape
    record = results.get("provenance")
    if not record:  # a report built without it: its lssa version alone
        return f"<p>Written by lssa {e(str(results.get('lssa version', '')))}.</p>"
    versions = dict(record["versions"])
    lssa, python = versions.pop("lssa", ""), versions.pop("python", "")
    others = ", ".join(f"{e(name)} {e(version)}" for name, version in versions.items())
    if record["design_sha256"] == NO_DESIGN_FILE:
        design = "<p>Design: not read from a file (made in Python), so no SHA-256 of it.</p>"
    else:
        design = f"<p>Design: {e(record['design'])}; SHA-256 <code>{e(record['design_sha256'])}</code>.</p>"
    return f"<p>Written by lssa {e(lssa)} with Python {e(python)}, {others}.</p>{design}"
