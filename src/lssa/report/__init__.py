"""The report: the paper's analysis re-run from its embedded data, or the same for your design.

:func:`paper_report` (``lssa reproduce``) and :func:`design_report` (``lssa report``) run the
builders of :data:`SECTIONS` on a design and its tests and return a :class:`Report`;
:meth:`Report.write` makes ``DIR/report.html`` (one self-contained file: contents, figures as
base64 PNG, formulas as MathML, a print stylesheet), ``DIR/figures/*.png`` and
``DIR/results.json`` (every number at full precision, and the design's inputs with units).

Modules: :mod:`.blocks` (Section, Note, ReportFigure, ReportTable, ..., and SectionResult, what a
builder returns), :mod:`.context` (what builders read), :mod:`.document` (Report, its writing),
:mod:`.render` (figures to PNG), :mod:`.build` (the orchestrator), :mod:`.sections` (one module a
section; :mod:`.sections.fem` the FE section, its findings, tables and figures), :mod:`.figures`,
:mod:`.schematic` (the half-section), :mod:`.style` (one figure style), :mod:`.html`, :mod:`.fmt`
(numbers, units and symbols on the page), :mod:`.math` (MathML).
"""

from .build import (
    PAPER_CALIBRATION,
    Bullets,
    Context,
    Formula,
    Note,
    Report,
    ReportFigure,
    ReportTable,
    Section,
    SectionResult,
    SummaryRow,
    build_report,
    design_report,
    fem_available,
    paper_report,
)
from .html import render_html
from .sections import SECTIONS, paper_comparison_table

__all__ = [
    "ReportFigure",
    "ReportTable",
    "Bullets",
    "Formula",
    "Note",
    "Section",
    "SectionResult",
    "SummaryRow",
    "Report",
    "Context",
    "SECTIONS",
    "PAPER_CALIBRATION",
    "build_report",
    "paper_report",
    "design_report",
    "render_html",
    "paper_comparison_table",
    "fem_available",
]
