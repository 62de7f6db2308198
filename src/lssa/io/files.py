"""Safe output: atomic writes, and nothing existing overwritten unless asked.

- :func:`write_atomic` writes through a temporary file in the same directory and renames it, so a
  reader never sees half a file and a failure leaves nothing behind.
- :func:`replace_directory` moves a finished report directory into place; an existing directory
  is replaced only when asked, and only if it is an earlier report (it holds the marker file),
  never the working directory or one above it.
- :func:`save_figure` checks the format first (.png, .pdf, .svg) and writes atomically.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path

from ..errors import InputError

__all__ = [
    "FIGURE_FORMATS",
    "REPORT_MARKER",
    "check_writable",
    "check_figure_path",
    "check_output_directory",
    "write_atomic",
    "replace_directory",
    "save_figure",
]

#: Figure formats that :func:`save_figure` writes (by suffix).
FIGURE_FORMATS = ("png", "pdf", "svg")
#: The file that marks a directory as an lssa report (so that ``--overwrite`` may replace it): JSON
#: with an ``"lssa version"`` key; a report directory holds nothing but :data:`REPORT_ENTRIES`.
REPORT_MARKER = "results.json"
REPORT_ENTRIES = frozenset({"report.html", "results.json", "figures"})


def check_writable(path: str | os.PathLike, *, overwrite: bool = False) -> Path:
    """Return `path` as a Path, or raise InputError if it cannot or may not be written.

    An existing file is refused unless `overwrite`; a directory, an empty name or a missing
    parent directory always.
    """
    text = os.fspath(path)
    if not text.strip():
        raise InputError("an output file name must not be empty", where=repr(text))
    path = Path(text)
    if path.is_dir():
        raise InputError("is a directory; give a file name", where=str(path))
    if path.exists() and not overwrite:
        raise InputError("exists; pass --overwrite to replace it", where=str(path))
    if not path.parent.is_dir():
        raise InputError(f"directory {str(path.parent)!r} does not exist", where=str(path))
    return path


def check_figure_path(path: str | os.PathLike, *, overwrite: bool = False) -> Path:
    """:func:`check_writable`, and a suffix of :data:`FIGURE_FORMATS`."""
    path = check_writable(path, overwrite=overwrite)
    if path.suffix.lstrip(".").lower() not in FIGURE_FORMATS:
        raise InputError(
            f"a figure is written as {', '.join('.' + f for f in FIGURE_FORMATS)}; got suffix {path.suffix or '(none)'!r}",
            where=str(path),
        )
    return path


def _mode() -> int:
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


def write_atomic(path: str | os.PathLike, data: str | bytes, *, overwrite: bool = False) -> Path:
    """Write `data` to `path` through a temporary file in the same directory, then rename.

    The file gets the usual permissions (0666 less the umask), like any file a program creates.
    """
    path = check_writable(path, overwrite=overwrite)
    mode = "wb" if isinstance(data, bytes) else "w"
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, mode, **({} if mode == "wb" else {"encoding": "utf-8", "newline": ""})) as f:
            f.write(data)
        os.chmod(tmp, _mode())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def check_output_directory(target: str | os.PathLike, *, overwrite: bool = False) -> Path:
    """Check that a report may be written to directory `target`; return it as a Path.

    Refused: an empty name, the working directory or one above it, an existing file, an existing
    directory without ``overwrite``, and an existing directory that is not an lssa report (no
    :data:`REPORT_MARKER` in it), whatever ``overwrite`` says.
    """
    text = os.fspath(target)
    if not text.strip():
        raise InputError("an output directory name must not be empty", where=repr(text))
    target = Path(text)
    resolved = target.resolve()
    if resolved == Path.cwd().resolve() or resolved in Path.cwd().resolve().parents:
        raise InputError("is the working directory or above it; give a new directory name", where=str(target))
    if target.exists():
        if not target.is_dir():
            raise InputError("exists and is not a directory", where=str(target))
        if not overwrite:
            raise InputError("exists; pass --overwrite to replace it", where=str(target))
        if not _is_report(target):
            raise InputError(
                "exists and is not an lssa report; lssa replaces only its own reports", where=str(target)
            )
        other = sorted(p.name for p in target.iterdir() if p.name not in REPORT_ENTRIES)
        if other:
            raise InputError(
                f"is an lssa report with other files in it ({', '.join(other[:3])}{' ...' if len(other) > 3 else ''}); "
                "move them, or write the report elsewhere",
                where=str(target),
            )
    if not resolved.parent.is_dir():
        raise InputError(f"directory {str(resolved.parent)!r} does not exist", where=str(target))
    return target


def _is_report(directory: Path) -> bool:
    import json

    try:
        marker = json.loads((directory / REPORT_MARKER).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return False
    return isinstance(marker, dict) and "lssa version" in marker and (directory / "report.html").is_file()


def replace_directory(
    build: str | os.PathLike, target: str | os.PathLike, *, overwrite: bool = False
) -> Path:
    """Move a finished directory `build` to `target` (see :func:`check_output_directory`)."""
    build, target = Path(build), check_output_directory(target, overwrite=overwrite)
    if target.exists():
        old = Path(tempfile.mkdtemp(dir=target.resolve().parent, prefix=f".{target.name}.old."))
        os.replace(target, old / target.name)
        os.replace(build, target)
        shutil.rmtree(old, ignore_errors=True)
    else:
        os.replace(build, target)
    return target


def save_figure(figure, path: str | os.PathLike, *, overwrite: bool = False, dpi: int = 150) -> Path:
    """Save a matplotlib figure atomically; the format follows the suffix (.png, .svg, .pdf)."""
    import io

    import matplotlib.pyplot as plt

    path = check_figure_path(path, overwrite=overwrite)
    buffer = io.BytesIO()
    try:
        figure.savefig(buffer, format=path.suffix.lstrip(".").lower(), dpi=dpi, bbox_inches="tight")
    finally:
        plt.close(figure)
    return write_atomic(path, buffer.getvalue(), overwrite=overwrite)
