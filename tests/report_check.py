"""A parsed check of a written report (html.parser, not grep), shared by the report tests."""

from __future__ import annotations

import json
import re
from html.parser import HTMLParser
from pathlib import Path

from lssa.report.fmt import number


class _Page(HTMLParser):
    def __init__(self):
        super().__init__()
        self.stack: list[str] = []
        self.text: list[str] = []  # every text node outside <style>
        self.images: list[dict] = []
        self.links: list[str] = []
        self.ids: set[str] = set()
        self.figures: list[str] = []
        self.cells: list[tuple[str, str]] = []  # (class, text) of every <td>
        self.tables: list[list[list[str]]] = []
        self.headings: list[tuple[str, str]] = []
        self._cell = None
        self._heading = None
        self._in_toc = False

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        self.stack.append(tag)
        if "id" in a:
            self.ids.add(a["id"])
        if tag == "img":
            self.images.append(a)
        if tag == "a" and a.get("href", "").startswith("#"):
            self.links.append(a["href"][1:])
        if tag == "figure":
            self.figures.append(a.get("id", ""))
        if tag == "table":
            self.tables.append([])
        if tag == "tr":
            self.tables[-1].append([])
        if tag == "td":
            self._cell = [a.get("class", ""), ""]
        if tag in {"h1", "h2", "h3"}:
            self._heading = [tag, ""]

    def handle_endtag(self, tag):
        if self.stack and self.stack[-1] == tag:
            self.stack.pop()
        if tag == "td" and self._cell is not None:
            self.cells.append(tuple(self._cell))
            self.tables[-1][-1].append(self._cell[1])
            self._cell = None
        if tag in {"h1", "h2", "h3"} and self._heading:
            self.headings.append(tuple(self._heading))
            self._heading = None

    def handle_data(self, data):
        if "style" in self.stack:
            return
        self.text.append(data)
        if self._cell is not None:
            self._cell[1] += data
        if self._heading is not None:
            self._heading[1] += data


_NUMBER = re.compile(r"^[−-]?[\d\u2009]+(?:\.\d+)?(?: × 10[⁻⁰¹²³⁴⁵⁶⁷⁸⁹]+)?$")


def significant_figures(text: str) -> int:
    """Significant figures of a number as the page writes it (4.148 × 10⁻⁴ -> 4, 13 100 -> 3, 0.01287 -> 4)."""
    mantissa = text.split(" × ")[0].replace("\u2009", "").lstrip("−-")
    digits = mantissa.replace(".", "").lstrip("0")
    if "." not in mantissa:
        digits = digits.rstrip("0") or "0"
    return len(digits)


def check_report(directory: Path) -> tuple[_Page, dict]:
    """Parse report.html and results.json and check what every report must hold. Returns both."""
    directory = Path(directory)
    html = (directory / "report.html").read_text(encoding="utf-8")
    results = json.loads((directory / "results.json").read_text(encoding="utf-8"))
    page = _Page()
    page.feed(html)
    # every figure embedded, and each referenced from the contents
    assert page.images and all(i["src"].startswith("data:image/png;base64,") for i in page.images)
    assert len(page.images) == len(page.figures) == len(list((directory / "figures").glob("*.png")))
    assert all(f.startswith("fig-") and f in page.links for f in page.figures), set(page.figures) - set(
        page.links
    )
    # every section is in the contents too, and every link lands
    assert set(page.links) <= page.ids
    text = " ".join(page.text)
    for bad in ("nan", "NaN", "None", "{'", "inf", "e+0", "e-0"):
        assert not re.search(rf"(?<![\w]){re.escape(bad)}(?![\w])", text), f"{bad!r} on the page"
    assert "-0 " not in text and "−0 " not in text
    # every number in a table cell within the precision rule (4 significant figures at most)
    for kind, cell in page.cells:
        cell = cell.strip()
        if _NUMBER.match(cell):
            assert significant_figures(cell) <= 4, f"{cell!r} has more than 4 significant figures"
    # every number the summary quotes equals results.json's
    summary = page.tables[0]
    rows = [r for r in summary if r]
    assert len(rows) == len(results["summary"])
    for row, record in zip(rows, results["summary"]):
        assert row[0] == record["quantity"]
        value = record["value"]
        value = float(value) if value in ("NaN", "inf", "-inf") else value  # JSON spells them out
        assert row[1] == number(value), (row, record)
        assert row[2] == record["unit"]
    return page, results
