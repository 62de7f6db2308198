"""The report's orchestrator: run the section builders on a design and its tests, and assemble
the :class:`~lssa.report.document.Report` from what they return.

Sections are made by *builders*, ``builder(context) -> SectionResult | None``, listed in
:data:`lssa.report.sections.SECTIONS`; a module that adds an analysis appends its builder there or
passes its own list to :func:`build_report` (a builder may also return a bare
:class:`~lssa.report.blocks.Section`). Each builder returns its section, its summary rows, its
``results.json`` entries and its lines of the closing note (:class:`~lssa.report.blocks.SectionResult`);
the report is their concatenation, in the builders' order, after the report's own entries (the
version, the provenance, the design's inputs, the data given) and its headline rows (the stroke, the
blocked force and the extension limit at the reference pressure).

In Python (what ``lssa reproduce -o report`` does)::

    from lssa.report import paper_report
    paper_report().write("report", overwrite=True)
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

from .blocks import Bullets, Formula, Note, ReportFigure, ReportTable, Section, SectionResult, SummaryRow
from .context import DEFAULT_MAX_PRESSURE, Context
from .document import Report, prepare_output
from .render import prerender, render_figures
from .sections.fem import fem_available, fem_unavailable

if TYPE_CHECKING:  # pragma: no cover
    from ..io.experiments import Experiment
    from ..model.actuator import Actuator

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
    "DEFAULT_MAX_PRESSURE",
    "PAPER_CALIBRATION",
    "build_report",
    "paper_report",
    "design_report",
    "fem_available",
    "fem_unavailable",
    "prepare_output",
    "prerender",
    "render_figures",
]

#: What the paper's report calibrates on Figs 5 and 6 together: the cap (the blocked force), the
#: stiffness under pressure as a factor on Eq. 10, and the static-load test's contact extension.
PAPER_CALIBRATION = ("cap_outer_radius", "stiffness_scale", "contact_extension")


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
    fem_sector: bool = False,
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
    fem_sector : bool
        Add the 3D sector's discrete-tie study (:func:`lssa.fem.sector.solve_tie_study`; minutes).
    design : str or path-like, optional
        The design file (or shipped design's name) `actuator` was read from, for the provenance:
        ``results["provenance"]`` and the page's last lines give its SHA-256 and the versions
        (:func:`lssa.provenance.provenance`); None: the design is said not read from a file.
    """
    import time

    import pandas as pd

    from .. import __version__
    from ..provenance import provenance
    from .sections import SECTIONS, design_inputs, headline, intro
    from .sections import fem as fe

    start = time.perf_counter()
    ctx = Context(
        actuator,
        list(experiments),
        paper=paper,
        free=tuple(free),
        fem=fem,
        fem_cache=fem_cache,
        fem_full_ramp=fem_full_ramp,
        fem_sector=fem_sector,
        started=_started,  # the FE cases the paper's report started before it read its data
    )
    builders = list(SECTIONS if sections is None else sections)
    results = {"lssa version": __version__, "provenance": provenance(design).to_dict()}
    try:
        if fe.fem_section in builders:
            from ..identify.compare import predict

            # data the design cannot meet (an extension past its stroke) fail before the FE starts
            for e in experiments:
                if e.kind == "prescribed_extension":
                    predict(e, actuator)
            # first: the FE cases solve in worker processes while the inputs and the other sections are built
            fe.prepare(ctx)
        results["inputs"] = design_inputs(ctx)
        results["data"] = [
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
            out = builder(ctx)
            if isinstance(out, Section):
                out = SectionResult(out)
            if out is not None:
                ctx.done.append(out)
    finally:
        fe.finish(ctx)
    for out in ctx.done:
        results.update(out.results)
    rows = [*headline(ctx), *(row for out in ctx.done for row in out.summary)]
    summary = pd.DataFrame([row.to_tuple() for row in rows], columns=["quantity", "value", "unit"])
    results["summary"] = summary.to_dict("records")
    seconds = time.perf_counter() - start
    name = actuator.name or "design"
    return Report(
        title or f"Force analysis of the soft sleeve actuator “{name}”",
        [out.section for out in ctx.done if out.section is not None],
        results,
        summary,
        seconds,
        [note for out in ctx.done for note in out.notes],
        intro(ctx),
        dagger=tuple(dict.fromkeys(name for out in ctx.done for name in out.dagger)),
    )


def paper_report(
    *,
    fem: bool | None = None,
    fem_cache: str | os.PathLike | None = None,
    fem_full_ramp: bool = False,
    fem_sector: bool = False,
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
    fem_sector : bool
        Add the 3D sector's discrete-tie study at 125 kPa (about 7 minutes on two cores).
    """
    from ..io.design import load_actuator
    from ..io.paper import paper_experiments
    from .sections import fem as fe

    actuator = load_actuator("paper")
    # the FE first: the paper's pressure and stroke need none of its data (it solves while the data are read)
    early = Context(
        actuator,
        [],
        paper=True,
        fem=fem,
        fem_cache=fem_cache,
        fem_full_ramp=fem_full_ramp,
        fem_sector=fem_sector,
    )
    fe.prepare(early)
    try:
        data = paper_experiments()
    except BaseException:
        fe.finish(early)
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
        fem_sector=fem_sector,
        design="paper",
        _started=early.started,
    )


def design_report(
    actuator: "Actuator",
    experiments: Sequence["Experiment"],
    *,
    free: Sequence[str] = (),
    fem: bool | None = None,
    fem_cache: str | os.PathLike | None = None,
    fem_full_ramp: bool = False,
    fem_sector: bool = False,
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
        fem_sector=fem_sector,
        design=design,
    )
