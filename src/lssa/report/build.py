"""The report's frame: sections made of blocks, the context builders share, and the finished report.

A :class:`Report` is a title, a summary and a list of :class:`Section`; a section is a title and
an ordered list of blocks: paragraphs (text with ``$...$`` formulas, typeset as MathML),
:class:`Bullets`, :class:`Formula`, :class:`Note`, :class:`ReportFigure` and :class:`ReportTable`.
``Report.results`` holds every number the page shows, at full precision, for ``results.json``.

Sections are made by *builders*, ``builder(context) -> Section | None``, listed in
:data:`SECTIONS` (:mod:`lssa.report.sections`); a module that adds an analysis appends its
builder there or passes its own list to :func:`build_report`.

In Python (what ``lssa reproduce -o report`` does)::

    from lssa.report import paper_report
    paper_report().write("report", overwrite=True)
"""

from __future__ import annotations

import json
import math
import os
import shutil
import tempfile
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..units import convert

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd
    from matplotlib.figure import Figure as MplFigure

    from ..io.experiments import Experiment
    from ..model.actuator import Actuator

__all__ = [
    "ReportFigure",
    "ReportTable",
    "Bullets",
    "Formula",
    "Note",
    "Section",
    "Report",
    "Context",
    "PAPER_CALIBRATION",
    "build_report",
    "paper_report",
    "design_report",
    "fem_available",
    "prepare_output",
]

#: What the paper's report calibrates on Figs 5 and 6 together: the cap (the blocked force), the
#: stiffness under pressure as a factor on Eq. 10, and the static-load test's contact extension.
PAPER_CALIBRATION = ("cap_outer_radius", "stiffness_scale", "contact_extension")
#: The default pressure range of a design without test data (the paper's 0-200 kPa). [MPa]
DEFAULT_MAX_PRESSURE = 0.2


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


@dataclass
class Context:
    """What builders read and share: the design, the tests, and results computed so far.

    Attributes
    ----------
    actuator : Actuator
    experiments : list of Experiment
    paper : bool
        True for the paper's own report (its values table, its remarks).
    free : tuple of str
        Parameters to calibrate (empty: no calibration section).
    fem : bool or None
        Add the finite-element section; None: when felupe is installed (else a note says how).
    results : dict
        Numbers for ``results.json``; builders add theirs under their own key.
    cache : dict
        Objects builders share (the calibration, the area diagnostics).
    notes : list of str
        What was skipped and how to get it (the CLI prints these on the terminal).
    fem_cache : path or None
        Directory of the on-disk FE cache (None: no cache).
    fem_full_ramp : bool
        The FE blocked ramp goes on past the reference pressure to :attr:`max_pressure`, so that
        the static-load tests up to it are predicted (the paper's Fig. 6: to 200 kPa).
    """

    actuator: "Actuator"
    experiments: list["Experiment"]
    paper: bool = False
    free: tuple[str, ...] = ()
    fem: bool | None = False
    results: dict[str, Any] = field(default_factory=dict)
    cache: dict[str, Any] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)
    fem_cache: str | os.PathLike | None = None
    fem_full_ramp: bool = False

    def of_kind(self, kind: str) -> list["Experiment"]:
        """The experiments of one kind."""
        return [e for e in self.experiments if e.kind == kind]

    # -- what the design and the data say the report is about -------------------------------
    @property
    def test_pressures(self) -> np.ndarray:
        """Every positive pressure of the actuator tests, sorted, unique. [MPa]"""
        values = [
            float(p)
            for t in self.experiments
            if t.kind in {"prescribed_extension", "static_load"}
            for p in t.data["pressure"]
            if p > 0
        ]
        return np.unique(np.round(values, 9)) if values else np.zeros(0)

    @property
    def reference_pressure(self) -> tuple[float, str]:
        """The pressure the summary quotes, and where it comes from. ([MPa], text)"""
        if self.paper:
            return 0.125, "the pressure of the paper's prescribed-extension test (Fig. 5, §3.1)"
        prescribed = [
            float(p) for t in self.of_kind("prescribed_extension") for p in t.data["pressure"] if p > 0
        ]
        if prescribed:
            return max(prescribed), "the highest pressure of the prescribed-extension tests"
        static = [float(p) for t in self.of_kind("static_load") for p in t.data["pressure"] if p > 0]
        if static:
            return max(static), "the highest pressure of the static-load tests"
        return DEFAULT_MAX_PRESSURE, "the top of the default range (no test pressure was given)"

    @property
    def max_pressure(self) -> tuple[float, str]:
        """The top of the pressure ranges drawn, and where it comes from. ([MPa], text)"""
        if self.paper:
            return 0.2, "the top of the paper's 0–200 kPa, Fig. 6"
        p = self.test_pressures
        if p.size:
            return float(p.max()), "the highest pressure of the tests"
        return (
            DEFAULT_MAX_PRESSURE,
            f"no test data: a default {convert(DEFAULT_MAX_PRESSURE, 'pressure', 'kPa'):g} kPa",
        )

    @property
    def masses(self) -> np.ndarray:
        """Hung masses of the static-load tests (the paper's four for the paper). [kg]"""
        from ..model.static_load import PAPER_LOADS
        from ..units import STANDARD_GRAVITY

        loads = [float(w) for t in self.of_kind("static_load") for w in np.unique(t.data["load"])]
        masses = np.unique(np.round(np.array(loads) / STANDARD_GRAVITY, 6)) if loads else np.zeros(0)
        if self.paper:
            masses = np.union1d(np.array(PAPER_LOADS), masses)
        return masses

    @property
    def extensions(self) -> np.ndarray:
        """Five extensions from rest to the stroke, for tables. [mm]"""
        return np.linspace(0.0, self.actuator.geometry.stroke, 5)

    def calibration(self):
        """The calibration of :attr:`free` on the actuator tests (computed once), or None."""
        if "calibration" not in self.cache:
            from ..identify.calibrate import CalibrationWarning, calibrate

            tests = [e for e in self.experiments if e.kind in {"prescribed_extension", "static_load"}]
            fit = None
            if self.free and tests:
                with warnings.catch_warnings():
                    warnings.simplefilter(
                        "ignore", CalibrationWarning
                    )  # kept in fit.warnings, shown in the report
                    fit = calibrate(self.actuator, tests, self.free)
            self.cache["calibration"] = fit
        return self.cache["calibration"]

    def unidentified(self) -> list[str]:
        """The calibrated parameters the fit itself flags (no standard error, larger than the value,
        on a bound, correlated beyond 0.99 or in a non-identifiable direction)."""
        fit = self.calibration()
        if fit is None:
            return []
        import re

        out = []
        for name in fit.names:
            se = fit.standard_errors.get(name, math.nan)
            named = any(re.search(rf"\b{re.escape(name)}\b", w) for w in fit.warnings)
            if not math.isfinite(se) or named:
                out.append(name)
        return out

    def calibrated_label(self) -> str:
        """'calibrated', marked † where the fit has unidentified parameters or did not converge."""
        fit = self.calibration()
        doubtful = fit is not None and not (
            getattr(fit, "converged", True) and getattr(fit, "identifiable", True)
        )
        return "calibrated†" if self.unidentified() or doubtful else "calibrated"


@dataclass
class Report:
    """A finished report: title, summary, sections, the numbers behind them.

    Attributes
    ----------
    seconds : float
        Time to build it (not on the page: the CLI prints the command's own time). [s]
    notes : list of str
        Sections skipped and how to get them (for the terminal).
    """

    title: str
    sections: list[Section]
    results: dict[str, Any]
    summary: "pd.DataFrame"
    seconds: float = 0.0
    notes: list[str] = field(default_factory=list)
    intro: list[Any] = field(default_factory=list)

    def to_html(self) -> str:
        """The report as one self-contained HTML page."""
        from .html import render_html

        return render_html(self)

    def tables(self) -> list[dict]:
        """Every table of the page at full precision (``results.json["tables"]``): its section,
        caption and one record per row, keyed by the column headers (with their units)."""
        return [
            {"section": section.title, "caption": block.caption, "rows": block.frame.to_dict("records")}
            for section in self.sections
            for block in section.blocks
            if isinstance(block, ReportTable)
        ]

    def write(self, out: str | os.PathLike, *, overwrite: bool = False) -> Path:
        """Write ``report.html``, ``figures/*.png``, ``results.json`` into `out` (atomically).

        Missing parent directories of `out` are created.
        """
        from ..io.files import replace_directory
        from .html import jsonable, render_html

        target = prepare_output(out, overwrite=overwrite, create=True)
        build = Path(tempfile.mkdtemp(dir=target.resolve().parent, prefix=f".{target.name}.build."))
        try:
            build.chmod(0o755)  # mkdtemp makes it private; the report is an ordinary directory
            (build / "figures").mkdir()
            pngs = render_figures([item for section in self.sections for item in section.figures])
            for name, png in pngs.items():
                (build / "figures" / f"{name}.png").write_bytes(png)
            (build / "report.html").write_text(render_html(self, pngs), encoding="utf-8")
            text = json.dumps(
                jsonable(self.results | {"tables": self.tables()}),
                indent=2,
                allow_nan=False,
                ensure_ascii=False,
            )
            (build / "results.json").write_text(text + "\n", encoding="utf-8")
            replace_directory(build, target, overwrite=overwrite)
        except BaseException:
            shutil.rmtree(build, ignore_errors=True)
            raise
        return target


_TO_RENDER: list = []  # the figures a forked worker renders


def _render(index: int) -> bytes:
    from .style import to_png

    return to_png(_TO_RENDER[index].figure)


def prerender(figures: Sequence[ReportFigure]) -> None:
    """Render the figures not rendered yet now, in this process (kept in ``figure.png``)."""
    from .style import to_png

    for f in figures:
        if f.png is None:
            f.png = to_png(f.figure)


def render_figures(figures: Sequence[ReportFigure]) -> dict[str, bytes]:
    """PNG bytes of each figure; those not rendered yet are rendered now, in two forked worker
    processes where there are two or more."""
    import multiprocessing

    todo = [f for f in figures if f.png is None]
    workers = min(2, os.cpu_count() or 1)
    from ..fem.runner import can_fork

    if len(todo) < 2 or workers < 2 or not can_fork():
        prerender(todo)
    else:
        from concurrent.futures import ProcessPoolExecutor

        _TO_RENDER[:] = todo
        try:
            with ProcessPoolExecutor(
                max_workers=workers, mp_context=multiprocessing.get_context("fork")
            ) as pool:
                for f, png in zip(todo, pool.map(_render, range(len(todo)))):
                    f.png = png
        finally:
            _TO_RENDER.clear()
    return {f.name: f.png for f in figures}


def prepare_output(out: str | os.PathLike, *, overwrite: bool = False, create: bool = False) -> Path:
    """Check that a report may be written to `out`; missing parents are allowed (made if `create`).

    Raises InputError (one line) for what :func:`lssa.io.files.check_output_directory` refuses, or
    when a missing parent's nearest existing ancestor is not a writable directory.
    """
    from ..errors import InputError
    from ..io.files import check_output_directory

    target = Path(os.fspath(out))
    parent = target.resolve().parent if os.fspath(out).strip() else None
    if parent is not None and not parent.exists():
        ancestor = parent
        while not ancestor.exists():
            ancestor = ancestor.parent
        if not ancestor.is_dir():
            raise InputError(f"{str(ancestor)!r} is not a directory", where=str(target))
        if not os.access(ancestor, os.W_OK | os.X_OK):
            raise InputError(
                f"cannot create directories in {str(ancestor)!r} (permission denied)", where=str(target)
            )
        if not create:
            return target
        parent.mkdir(parents=True, exist_ok=True)
    try:
        return check_output_directory(target, overwrite=overwrite)
    except InputError as exc:  # the option of `lssa report`/`reproduce` is --overwrite
        if "--force" not in str(exc):
            raise
        raise InputError(str(exc).replace("--force", "--overwrite")) from None


def fem_available() -> bool:
    """Whether a felupe the FE supports (the ``fem`` extra) is installed, so that the report can add
    its FE section (:func:`lssa.felupe_compat.check_felupe`)."""
    return fem_unavailable() is None


def fem_unavailable() -> str | None:
    """Why the FE section cannot be run here (felupe missing, or a version the FE does not
    support), or None where it can."""
    from ..felupe_compat import felupe_problem

    return felupe_problem()


def build_report(
    actuator: "Actuator",
    experiments: Sequence["Experiment"] = (),
    *,
    title: str | None = None,
    paper: bool = False,
    free: Sequence[str] = (),
    fem: bool | None = False,
    sections: Sequence[Callable[[Context], Section | None]] | None = None,
    fem_cache: str | os.PathLike | None = None,
    fem_full_ramp: bool = False,
    design: str | os.PathLike | None = None,
    _started=None,
) -> Report:
    """Run the builders on a design and its tests.

    Parameters
    ----------
    actuator : Actuator
    experiments : sequence of Experiment
    title : str, optional
    paper : bool
        The paper's report: its values table and its remarks.
    free : sequence of str
        Parameters to calibrate on the prescribed-extension and static-load tests (none: no
        calibration).
    fem : bool or None
        Add the finite-element section; None: when felupe is installed (else the report says how
        to get it).
    sections : sequence of builders, optional
        Default :data:`lssa.report.sections.SECTIONS`.
    fem_cache : path, optional
        Directory of the on-disk FE cache (results keyed by design, mesh and lssa version).
    fem_full_ramp : bool
        Take the FE blocked ramp on to the report's top pressure (:attr:`Context.max_pressure`).
    design : str or path-like, optional
        The design file (or shipped design's name) `actuator` was read from, for the provenance:
        ``results["provenance"]`` and the page's last lines give its SHA-256 and the versions
        (:func:`lssa.provenance.provenance`); None: the design is said not read from a file.
    """
    import time

    from .. import __version__
    from ..provenance import provenance
    from .sections import SECTIONS, design_inputs, summary_frame

    start = time.perf_counter()
    ctx = Context(
        actuator,
        list(experiments),
        paper=paper,
        free=tuple(free),
        fem=fem,
        fem_cache=fem_cache,
        fem_full_ramp=fem_full_ramp,
    )
    if _started is not None:  # the FE cases the paper's report started before it read its data
        ctx.cache["fem_pending"] = _started
    builders = list(SECTIONS if sections is None else sections)
    from . import fem_section

    ctx.results["lssa version"] = __version__
    ctx.results["provenance"] = provenance(design).to_dict()
    built: list[Section] = []
    ctx.cache["built"] = built  # the sections so far (the FE section draws their figures while it waits)
    try:
        if fem_section.fem_section in builders:
            from ..identify.compare import predict

            for e in (
                experiments
            ):  # data the design cannot meet (an extension past its stroke) fail before the FE starts
                if e.kind == "prescribed_extension":
                    predict(e, actuator)
            # first: the FE cases solve in worker processes while the inputs and the other sections are built
            fem_section.prepare(ctx)
        ctx.results["inputs"] = design_inputs(ctx)
        ctx.results["data"] = [
            {
                "label": e.label,
                "kind": e.kind,
                "source": e.source,
                "points": len(e),
                "metadata": dict(e.metadata),
            }
            for e in experiments
        ]
        for builder in builders:
            section = builder(ctx)
            if section is not None:
                built.append(section)
    finally:
        ctx.cache.pop("built", None)
        fem_section.finish(ctx)
    summary = summary_frame(ctx)
    ctx.results["summary"] = summary.to_dict("records")
    seconds = time.perf_counter() - start
    name = actuator.name or "design"
    return Report(
        title or f"Force analysis of the soft sleeve actuator “{name}”",
        built,
        ctx.results,
        summary,
        seconds,
        list(ctx.notes),
        ctx.cache.get("intro", []),
    )


def paper_report(
    *, fem: bool | None = None, fem_cache: str | os.PathLike | None = None, fem_full_ramp: bool = False
) -> Report:
    """The paper's analysis re-run from the embedded data (what ``lssa reproduce`` writes).

    Parameters
    ----------
    fem : bool or None
        Add the finite-element section; None: when felupe is installed.
    fem_cache : path, optional
        See :func:`build_report`.
    fem_full_ramp : bool
        The FE blocked ramp on to 200 kPa, so that all of Fig. 6 is predicted (about 20 s more).
    """
    from ..io.design import load_actuator
    from ..io.paper import paper_experiments
    from . import fem_section

    actuator = load_actuator("paper")
    # the FE first: the paper's pressure and stroke need none of its data (it solves while the data are read)
    early = Context(actuator, [], paper=True, fem=fem, fem_cache=fem_cache, fem_full_ramp=fem_full_ramp)
    fem_section.prepare(early)
    try:
        data = paper_experiments()
    except BaseException:
        fem_section.finish(early)
        raise
    return build_report(
        actuator,
        [data["fig5"], data["fig6"]],
        title="LSSA force analysis (Abboodi): the paper re-run by lssa",
        paper=True,
        free=PAPER_CALIBRATION,
        fem=fem,
        fem_cache=fem_cache,
        fem_full_ramp=fem_full_ramp,
        design="paper",
        _started=early.cache.get("fem_pending"),
    )


def design_report(
    actuator: "Actuator",
    experiments: Sequence["Experiment"],
    *,
    free: Sequence[str] = (),
    fem: bool | None = None,
    fem_cache: str | os.PathLike | None = None,
    fem_full_ramp: bool = False,
    design: str | os.PathLike | None = None,
) -> Report:
    """The same report for your design and your data (what ``lssa report`` writes).

    Parameters are those of :func:`build_report` (`design`: the file `actuator` was read from).
    """
    return build_report(
        actuator,
        experiments,
        free=free,
        fem=fem,
        fem_cache=fem_cache,
        fem_full_ramp=fem_full_ramp,
        design=design,
    )
