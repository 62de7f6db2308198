"""What a report is made of: sections of blocks, and what a section builder returns.

A :class:`Section` is a title and an ordered list of blocks: paragraphs (text with ``$...$``
formulas, typeset as MathML), :class:`Bullets`, :class:`Formula`, :class:`Note`,
:class:`ReportFigure` and :class:`ReportTable`. A section builder (``builder(context)``) returns a
:class:`SectionResult`: its section, its rows of the report's summary, its numbers for
``results.json`` and its lines of the closing note (pvlib's ``ModelChainResult`` is the model: one
record of what a run made, no shared dictionary that builders write into and read from).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd
    from matplotlib.figure import Figure as MplFigure

__all__ = [
    "ReportFigure",
    "ReportTable",
    "Bullets",
    "Formula",
    "Note",
    "Section",
    "SummaryRow",
    "SectionResult",
]


@dataclass
class ReportFigure:
    """A figure: file stem (``figures/NAME.png``), matplotlib figure, caption (what it shows)."""

    name: str
    figure: "MplFigure"
    caption: str
    title: str = ""
    png: bytes | None = field(default=None, repr=False)  # once rendered (:func:`render_figures`)


@dataclass
class ReportTable:
    """A table: caption, a DataFrame (headers ``name [unit]``), and what a missing cell means."""

    caption: str
    frame: "pd.DataFrame"
    missing: str = ""
    name: str = ""


@dataclass
class Bullets:
    """A short list (warnings, assumptions); `title` is a lead-in line."""

    items: list[str]
    title: str = ""
    kind: str = "plain"  # "plain", "warning" or "assumption"


@dataclass
class Formula:
    """A displayed formula (TeX subset of :mod:`lssa.report.math`) with an optional label."""

    tex: str
    label: str = ""


@dataclass
class Note:
    """A boxed remark: ``kind`` "skipped" (a section not run, and how to run it), "warning", "info"."""

    text: str
    kind: str = "info"


@dataclass
class Section:
    """One titled part of the report: an ordered list of blocks (str = a paragraph)."""

    title: str
    blocks: list[Any] = field(default_factory=list)
    anchor: str = ""

    def add(self, *blocks: Any) -> "Section":
        self.blocks.extend(blocks)
        return self

    @property
    def paragraphs(self) -> list[str]:
        return [b for b in self.blocks if isinstance(b, str)] + [
            b.text for b in self.blocks if isinstance(b, Note)
        ]

    @property
    def figures(self) -> list[ReportFigure]:
        return [b for b in self.blocks if isinstance(b, ReportFigure)]

    @property
    def tables(self) -> list[ReportTable]:
        return [b for b in self.blocks if isinstance(b, ReportTable)]


@dataclass(frozen=True)
class SummaryRow:
    """One row of the report's summary: a quantity, its value at full precision, its unit."""

    quantity: str
    value: float
    unit: str

    def to_tuple(self) -> tuple[str, float, str]:
        return (self.quantity, self.value, self.unit)


@dataclass(frozen=True)
class SectionResult:
    """What a section builder returns.

    Attributes
    ----------
    section : Section or None
        The section on the page (None: the builder adds none, e.g. no data of its kind).
    summary : tuple of SummaryRow
        Its rows of the report's summary, in order.
    results : mapping
        Its entries of ``results.json`` (key -> record, at full precision), in order.
    findings : tuple of str
        Its lines of the closing note.
    notes : tuple of str
        What it skipped and how to get it (printed on the terminal).
    dagger : tuple of str
        The parameters that a † on the page stands for: those of the calibration the data do not
        identify (the summary's footnote names them).
    """

    section: Section | None = None
    summary: tuple[SummaryRow, ...] = ()
    results: Mapping[str, Any] = field(default_factory=dict)
    findings: tuple[str, ...] = ()
    notes: tuple[str, ...] = ()
    dagger: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "summary", tuple(self.summary))
        object.__setattr__(self, "findings", tuple(self.findings))
        object.__setattr__(self, "notes", tuple(self.notes))
        object.__setattr__(self, "dagger", tuple(self.dagger))
        object.__setattr__(self, "results", MappingProxyType(dict(self.results)))
