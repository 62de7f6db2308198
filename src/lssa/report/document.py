"""The finished report (:class:`Report`) and how it is written to a directory (:meth:`Report.write`:
``report.html``, ``figures/*.png``, ``results.json``, atomically)."""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .blocks import ReportTable, Section
from .render import render_figures

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

__all__ = ["Report", "prepare_output"]


@dataclass
class Report:
    """A finished report: title, summary, sections, the numbers behind them.

    Attributes
    ----------
    seconds : float
        Time to build it (not on the page: the CLI prints the command's own time). [s]
    notes : list of str
        Sections skipped and how to get them (for the terminal).
    intro : list
        The blocks above the contents (the lead paragraph).
    dagger : tuple of str
        The calibrated parameters the data do not identify, which a † on the page stands for.
    """

    title: str
    sections: list[Section]
    results: dict[str, Any]
    summary: "pd.DataFrame"
    seconds: float = 0.0
    notes: list[str] = field(default_factory=list)
    intro: list[Any] = field(default_factory=list)
    dagger: tuple[str, ...] = ()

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
