"""The report of a design result: a sweep, an optimisation or a tolerance analysis (``lssa report DIR``).

:func:`detect` tells the three apart by what the directory holds: a sweep dataset by its manifest
``_lssa_sweep.json`` (:mod:`lssa.design.sweep`), an optimisation by its marker
``_lssa_optimize.json`` (:mod:`lssa.design.optimize`), a tolerance analysis by its two tables, the
force-curve bands and the Sobol indices that ``lssa tolerance DESIGN SPEC -o DIR/bands.csv
--sensitivity DIR/sensitivity.csv`` writes (.csv or .json; the design file and the tolerance spec
beside them, where they are, are read too). Anything else is refused in one line.
:func:`design_result_report` builds the :class:`~lssa.report.document.Report`: the sections of
:mod:`.sections.design_sweep`, :mod:`.sections.design_optimize` or :mod:`.sections.design_tolerance`,
each opening with what its result is built on (the spec and its hash, how many designs, how FK(y)
was had), and a closing note with the provenance: the versions now, the version that wrote the
result, and the SHA-256 of every file the report read (also in ``results.json["provenance"]``).
"""

from __future__ import annotations

import os
import time
from pathlib import Path

from ..errors import InputError
from .blocks import Bullets, Section, SectionResult
from .document import Report
from .sections.design_result import DesignSections, ResultDir

__all__ = ["ResultDir", "DesignSections", "detect", "design_result_report", "SWEEP", "OPTIMIZE", "TOLERANCE"]

SWEEP, OPTIMIZE, TOLERANCE = "sweep", "optimization", "tolerance"
_SWEEP_MANIFEST = "_lssa_sweep.json"  # lssa.design.sweep's manifest (read, never written here)
_OPTIMIZE_MARKER = "_lssa_optimize.json"  # lssa.design.optimize.MARKER
_BANDS = ("extension [mm]", "nominal force [N]", "reach [-]")  # ToleranceResult.band_frame's columns
_INDICES = ("output", "input", "S1", "S1 low", "S1 high", "ST", "ST low", "ST high")  # SobolIndices.to_frame


def _columns(path: Path) -> list[str] | None:
    """A CSV's header or a JSON list of records' keys; None where the file is neither."""
    import json

    try:
        if path.suffix.lower() == ".csv":
            with path.open(encoding="utf-8") as f:
                import csv

                return next(csv.reader(f), None)
        if path.suffix.lower() == ".json":
            data = json.loads(path.read_text(encoding="utf-8"))
            return list(data[0]) if isinstance(data, list) and data and isinstance(data[0], dict) else None
    except (OSError, ValueError, UnicodeDecodeError):
        return None
    return None


def detect(path: str | os.PathLike) -> ResultDir:
    """Which design result `path` is.

    Raises
    ------
    InputError
        One line: not a directory, an interrupted sweep, or a directory that is none of the three.
    """
    where = os.fspath(path)
    p = Path(where)
    if not p.is_dir():
        raise InputError("is not a directory (a sweep, optimisation or tolerance result)", where=where)
    if (p / _SWEEP_MANIFEST).is_file():
        return ResultDir(p, SWEEP, (p / _SWEEP_MANIFEST,))
    if (p / _OPTIMIZE_MARKER).is_file():
        return ResultDir(p, OPTIMIZE, (p / _OPTIMIZE_MARKER,))
    bands, indices = [], []
    for f in sorted(p.iterdir()):
        if f.is_file() and f.suffix.lower() in (".csv", ".json"):
            cols = _columns(f)
            if cols is None:
                continue
            if all(c in cols for c in _BANDS) and any(c.endswith(" force [N]") and c[0] == "P" for c in cols):
                bands.append(f)
            elif all(c in cols for c in _INDICES):
                indices.append(f)
    if len(bands) > 1 or len(indices) > 1:
        many = bands if len(bands) > 1 else indices
        raise InputError(
            f"holds more than one tolerance {'band' if many is bands else 'Sobol-index'} table "
            f"({', '.join(f.name for f in many)}): keep one",
            where=where,
        )
    if bands and indices:
        return ResultDir(p, TOLERANCE, (bands[0], indices[0]))
    if bands or indices:
        missing = (
            "the Sobol indices (lssa tolerance --sensitivity)" if bands else "the bands (lssa tolerance -o)"
        )
        raise InputError(f"a tolerance result without {missing}", where=where)
    raise InputError(
        f"is not a design result: no {_SWEEP_MANIFEST} (lssa sweep), no {_OPTIMIZE_MARKER} (lssa optimize), "
        "no bands and Sobol-index tables (lssa tolerance -o DIR/bands.csv --sensitivity DIR/sensitivity.csv)",
        where=where,
    )


def file_record(path: Path, base: Path) -> dict[str, str]:
    """A file the report read: its path (relative to the result) and its SHA-256."""
    from ..provenance import file_sha256

    try:
        name = str(path.relative_to(base))
    except ValueError:
        name = str(path)
    return {"file": name, "sha256": file_sha256(path)}


def closing(
    result: ResultDir, written_by: str | None, files: list[dict[str, str]], findings
) -> SectionResult:
    """The closing note: the findings, the versions that wrote the result and this report, the files read."""
    from .. import __version__

    items = list(findings)
    wrote = (
        f"The result was written by lssa {written_by}"
        if written_by
        else "The result's files do not record the lssa version that wrote them"
    )
    items.append(
        f"{wrote}; this report by lssa {__version__} (the versions of its dependencies are in the page's "
        "last lines)."
    )
    parts = [f for f in files if f["file"].startswith("part-") and f["file"].endswith(".parquet")]
    if len(parts) > 3:  # a sweep's parts: counted here, each hash in results.json
        files = [f for f in files if f not in parts]
        items.append(f"{len(parts)} Parquet parts read (each one's SHA-256 in results.json, “provenance”).")
    items.append(
        "Files read (SHA-256): "
        + "; ".join(f"{f['file']} {f['sha256'][:16]}…" for f in files)
        + " (in full in "
        "results.json, “provenance”)."
    )
    return SectionResult(Section("Closing note", [Bullets(items)], anchor="closing"))


def design_result_report(path: str | os.PathLike) -> Report:
    """The report of the sweep, optimisation or tolerance result in directory `path`.

    Raises
    ------
    InputError
        Where `path` is none of them (:func:`detect`) or its files cannot be read as one.
    """
    import pandas as pd

    from .. import __version__
    from ..provenance import Provenance, provenance

    start = time.perf_counter()
    found = detect(path)
    if found.kind == SWEEP:
        from .sections.design_sweep import sweep_sections as build
    elif found.kind == OPTIMIZE:
        from .sections.design_optimize import optimize_sections as build
    else:
        from .sections.design_tolerance import tolerance_sections as build
    out = build(found)
    files = [file_record(f, found.path) for f in out.files]
    now = provenance(None)
    record = Provenance(
        now.versions, f"{out.identity} ({found.kind} result)", files[0]["sha256"] if files else ""
    ).to_dict()
    record["result"] = str(found.path)
    record["kind"] = found.kind
    record["written by lssa"] = out.written_by
    record["files"] = files
    parts = [
        *out.parts,
        closing(found, out.written_by, files, [f for part in out.parts for f in part.findings]),
    ]
    results = {"lssa version": __version__, "provenance": record, "result": dict(out.built_on)}
    for part in parts:
        results.update(part.results)
    rows = [row for part in parts for row in part.summary]
    summary = pd.DataFrame([row.to_tuple() for row in rows], columns=["quantity", "value", "unit"])
    results["summary"] = summary.to_dict("records")
    return Report(
        out.title,
        [part.section for part in parts if part.section is not None],
        results,
        summary,
        time.perf_counter() - start,
        [n for part in parts for n in part.notes],
        out.intro,
    )
