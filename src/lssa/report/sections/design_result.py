"""What the report of a design result is made from: the directory found (:class:`ResultDir`) and
what a design result's section module returns (:class:`DesignSections`), which
:func:`lssa.report.results_report.design_result_report` assembles into the report."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from ..blocks import SectionResult

__all__ = ["ResultDir", "DesignSections"]


@dataclass(frozen=True)
class ResultDir:
    """A design result directory, as :func:`detect` found it.

    Attributes
    ----------
    path : pathlib.Path
    kind : str
        :data:`SWEEP`, :data:`OPTIMIZE` or :data:`TOLERANCE`.
    files : tuple of pathlib.Path
        The files the kind is recognised by (the manifest, the marker, the bands and indices).
    """

    path: Path
    kind: str
    files: tuple[Path, ...]


@dataclass(frozen=True)
class DesignSections:
    """What a design result's section module returns (:func:`design_result_report` assembles it).

    Attributes
    ----------
    title : str
    intro : tuple
        The blocks above the contents.
    parts : tuple of SectionResult
    files : tuple of pathlib.Path
        Every file read, the identifying one (manifest, marker, bands) first.
    identity : str
        What the footer's "Design:" line names (the identifying file).
    written_by : str or None
        The lssa version that wrote the result, where it says.
    built_on : mapping
        ``results.json["result"]``: what the result is built on.
    """

    title: str
    intro: tuple
    parts: tuple[SectionResult, ...]
    files: tuple[Path, ...]
    identity: str
    written_by: str | None
    built_on: dict
