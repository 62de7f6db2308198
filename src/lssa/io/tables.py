"""Reading test data: CSV files whose headers carry their units.

A column header is ``name [unit]`` (``extension [mm]``, ``force [kN]``, ``pressure [psi]``) with
any unit lssa.units reads; values are converted to the unit system (mm, N, MPa). Instrument exports
are understood too: ``Extension (mm)``, ``Load (N)``, ``Pressure_kPa``. The names they may use are
mapped by :data:`VARIABLE_MAP`. Lines ``# key: value`` before the header are metadata; other
``#`` lines are comments.

Every problem (missing or duplicated column, unknown unit, non-numeric cell, NaN, empty file, a
file that is not text) is an :class:`~lssa.InputError` naming the file, line and column.

>>> import pathlib, tempfile
>>> path = pathlib.Path(tempfile.mkdtemp()) / "stiffness.csv"
>>> _ = path.write_text("# specimen: LSSA-1\\nExtension (in),Load (kN)\\n0,0\\n1,0.05\\n")
>>> table = read_table(path, {"extension": "length", "force": "force"})
>>> table.data["extension"].tolist(), table.data["force"].tolist()
([0.0, 25.4], [0.0, 50.0])
>>> table.metadata
{'specimen': 'LSSA-1'}
"""

from __future__ import annotations

import csv
import io
import math
import os
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING

from ..errors import InputError
from ..units import UNITS
from .columns import METADATA_LINE, QUANTITIES, normal, unit_factor
from .columns import parse_header as _parse_header

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

__all__ = ["VARIABLE_MAP", "Table", "read_table", "read_preamble", "parse_header"]

#: Names that instrument exports use, mapped to lssa's column names: a view of the one vocabulary,
#: :data:`lssa.io.columns.QUANTITIES` (kept for the callers of this name; not a second list).
VARIABLE_MAP: dict[str, str] = {
    spelling: quantity.name for quantity in QUANTITIES.values() for spelling in quantity.spellings
}

_METADATA = METADATA_LINE  # the instrument reader's too (lssa.io.sniff)


def parse_header(header: str) -> tuple[str, str | None]:
    """Split a column header into (lssa name, unit or None), by :func:`lssa.io.columns.parse_header`.

    >>> parse_header("Extension (mm)"), parse_header("force [kN]"), parse_header("Pressure_kPa")
    (('extension', 'mm'), ('force', 'kN'), ('pressure', 'kPa'))
    >>> parse_header("loadcase"), parse_header("Engineering Stress (MPa)")
    (('loadcase', None), ('nominal stress', 'MPa'))
    """
    parsed = _parse_header(header)
    return parsed.column, parsed.unit


@dataclass(frozen=True)
class Table:
    """A data file read into the unit system.

    Attributes
    ----------
    columns : dict
        One list per requested name, values in the unit system (mm, N, MPa, rad, -).
    metadata : dict
        The ``# key: value`` lines before the header (keys in lower case).
    path : str
        Where the data came from.
    units : dict
        The unit each column had in the file.
    lines : tuple of int
        The file's line number of each row, for messages about a row.
    """

    columns: dict[str, list]
    metadata: dict[str, str]
    path: str
    units: dict[str, str] = field(default_factory=dict)
    lines: tuple[int, ...] = ()

    @cached_property
    def data(self) -> "pd.DataFrame":
        """The columns as a pandas DataFrame (built on first use: pandas is slow to import)."""
        import pandas as pd

        return pd.DataFrame(self.columns)

    def where(self, row: int, column: str | None = None) -> str:
        """'file, line N, column C' for row index `row`."""
        text = f"{self.path}, line {self.lines[row]}" if self.lines else self.path
        return f"{text}, column {column!r}" if column else text


def _read_text(path: Path) -> str:
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        raise InputError("no such file", where=str(path)) from None
    except IsADirectoryError:
        raise InputError("is a directory, not a CSV file", where=str(path)) from None
    except OSError as exc:
        raise InputError(f"cannot read ({exc.strerror})", where=str(path)) from None
    if b"\x00" in raw[:4096]:
        raise InputError("is not a text CSV file (binary content)", where=str(path))
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        import warnings

        from ..errors import InputWarning

        line = raw[: exc.start].count(b"\n") + 1
        warnings.warn(
            f"{path}: line {line}: byte {raw[exc.start]:#04x} is not UTF-8; the file is read as latin-1 "
            "(save it as UTF-8 if a character looks wrong)",
            InputWarning,
            stacklevel=3,
        )
        return raw.decode("latin-1")


def _preamble(lines: list[str], where: str) -> tuple[dict[str, str], int]:
    """The ``# key: value`` metadata before the header, and the header's line index."""
    metadata: dict[str, str] = {}
    for start, line in enumerate(lines):
        stripped = line.strip()
        if not stripped:
            continue
        if not stripped.startswith("#"):
            return metadata, start
        match = _METADATA.match(stripped)
        if match:
            key = normal(match["key"])
            if key in metadata:
                raise InputError(f"line {start + 1}: '# {match['key']}:' is given twice", where=where)
            metadata[key] = match["value"].strip()
    raise InputError("is empty: no header line and no data", where=where)


def read_preamble(path: str | os.PathLike) -> tuple[dict[str, str], list[str]]:
    """The metadata lines and the column names (as lssa names) of a CSV file, without its data.

    >>> import pathlib, tempfile
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "t.csv"
    >>> _ = path.write_text("# test: stiffness\\nDisplacement (mm),Load (N)\\n0,0\\n")
    >>> read_preamble(path)
    ({'test': 'stiffness'}, ['extension', 'force'])
    """
    path = Path(path)
    lines = _read_text(path).splitlines()
    metadata, start = _preamble(lines, str(path))
    header = next(csv.reader([lines[start]]))
    return metadata, [parse_header(cell)[0] for cell in header]


def read_table(
    path: str | os.PathLike,
    columns: Mapping[str, str],
    *,
    optional: Mapping[str, str] | None = None,
    forbidden: Iterable[str] = (),
    default_units: Mapping[str, str] | None = None,
) -> Table:
    """Read a CSV file of test data into the unit system.

    Parameters
    ----------
    path : path-like
        The CSV file.
    columns : mapping
        Required columns: lssa name -> kind of quantity (a key of :data:`lssa.units.UNITS`, or
        ``"text"`` for a column of words such as ``loadcase``).
    optional : mapping, optional
        Columns read when present, same form.
    forbidden : iterable of str
        Columns that must not be there (e.g. a pressure column in a zero-pressure stiffness test).
    default_units : mapping, optional
        Unit of a column whose header has none; without one such a header is an error.

    Returns
    -------
    Table

    Raises
    ------
    InputError
        For every problem in the file, naming the file, line and column.
    """
    path = Path(path)
    where = str(path)
    optional = dict(optional or {})
    default_units = dict(default_units or {})
    text = _read_text(path)
    lines = text.splitlines()

    metadata, start = _preamble(lines, where)
    try:
        rows = list(csv.reader(io.StringIO("\n".join(lines[start:]))))
    except csv.Error as exc:
        raise InputError(f"is not a readable CSV file ({exc})", where=where) from None
    header = rows[0]
    header_line = start + 1
    if len(header) == 1 and len(columns) + len(optional) > 1:
        for delimiter, name in ((";", "semicolons"), ("\t", "tabs")):
            if delimiter in header[0]:
                raise InputError(
                    f"line {header_line}: the columns are separated by {name}; lssa reads comma-separated files "
                    "(a decimal point, not a comma)",
                    where=where,
                )
    found: dict[str, tuple[int, str | None, str]] = {}
    asked = {*columns, *optional, *forbidden}  # a column not read may be there twice, as read_test reads it
    for index, raw in enumerate(header):
        name, unit = parse_header(raw)
        if not name:
            continue
        if name in found and name in asked:
            raise InputError(
                f"line {header_line}: duplicated column {name!r} ({header[found[name][0]].strip()!r} and {raw.strip()!r})",
                where=where,
            )
        found.setdefault(name, (index, unit, raw.strip()))

    for name in forbidden:
        if name in found:
            raise InputError(
                f"line {header_line}: unexpected column {found[name][2]!r} in this kind of test", where=where
            )
    missing = [name for name in columns if name not in found]
    if missing:
        have = ", ".join(repr(h.strip()) for h in header)
        raise InputError(
            f"line {header_line}: missing column {missing[0]!r} (columns are {have})", where=where
        )

    wanted = {**columns, **{k: v for k, v in optional.items() if k in found}}
    body = []
    numbers = []
    for offset, row in enumerate(rows[1:], start=header_line + 1):
        if not any(cell.strip() for cell in row) or row[0].lstrip().startswith("#"):
            continue
        if len(row) != len(header):
            raise InputError(f"line {offset}: {len(row)} cells, the header has {len(header)}", where=where)
        body.append(row)
        numbers.append(offset)
    if not body:
        raise InputError(f"has a header but no data rows after line {header_line}", where=where)

    data: dict[str, list] = {}
    units: dict[str, str] = {}
    for name, kind in wanted.items():
        index, unit, raw = found[name]
        cells = [row[index].strip() for row in body]
        if kind == "text":
            data[name] = [cell.lower() for cell in cells]
            continue
        if unit is None:
            unit = default_units.get(name)
            if (
                unit is None and kind != "dimensionless"
            ):  # as read_test: no unit is assumed (a time's neither)
                raise InputError(
                    f"line {header_line}, column {raw!r}: no unit; write it as '{name} [{UNITS[kind]}]'",
                    where=where,
                )
        unit = unit or "-"
        try:
            # one factor for both readers (lssa.io.columns.unit_factor): '-' and '1' only for a strain or
            # stretch, never a force or a pressure without its unit
            scale = unit_factor(unit, kind)
        except InputError:
            raise InputError(
                f"line {header_line}, column {raw!r}: {unit!r} is not a unit of {kind} (e.g. {UNITS[kind]})",
                where=where,
            ) from None
        values = []
        for cell, line_number in zip(cells, numbers):
            if cell == "":  # said as read_test says it
                raise InputError(f"line {line_number}, column {raw!r}: empty cell", where=where)
            try:
                value = float(cell)
            except ValueError:
                raise InputError(
                    f"line {line_number}, column {raw!r}: {cell!r} is not a number", where=where
                ) from None
            if not math.isfinite(value):
                raise InputError(
                    f"line {line_number}, column {raw!r}: {cell!r} is not a finite number", where=where
                )
            values.append(value * scale)
        data[name] = values
        units[name] = unit
    return Table(data, metadata, where, units, tuple(numbers))
