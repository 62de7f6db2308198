"""The layout of a data file as an instrument writes it.

:func:`sniff` finds the delimiter (comma, semicolon, tab) and the decimal mark (a decimal comma
where the delimiter is not a comma), the metadata block of ``key;value`` (or ``# key: value``)
lines above the header, the header row, a units row under it, and the tables of numbers: one per
specimen, whether the specimens stand side by side (the names repeat along the header, a row of
specimen labels above it, as Instron Bluehill writes them) or one after another in blocks (as
ZwickRoell testXpert writes them).

>>> layout = sniff("Width (mm);6\\nThickness (mm);3\\n\\nTime;Load;Extension\\ns;N;mm\\n0;0,0;0,0\\n1;1,5;2,5\\n")
>>> layout.delimiter, layout.decimal, layout.metadata
(';', ',', {'width': '6 mm', 'thickness': '3 mm'})
>>> block = layout.blocks[0]
>>> block.names, block.units, block.header_line, block.units_line
(('Time', 'Load', 'Extension'), ('s', 'N', 'mm'), 4, 5)
>>> block.rows[1], block.lines
(('1', '1.5', '2.5'), (6, 7))
"""

from __future__ import annotations

import csv
import re
from dataclasses import dataclass, field

from ..errors import InputError
from .columns import METADATA_LINE, is_unit, normal, recognise, split_header

__all__ = ["DELIMITERS", "Block", "Layout", "sniff", "is_number", "split_header", "normal"]

#: The delimiters recognised, and their names in messages.
DELIMITERS: dict[str, str] = {",": "comma", ";": "semicolon", "\t": "tab"}

_DOT = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$")
_COMMA = re.compile(r"^[+-]?(\d+,?\d*|,\d+)([eE][+-]?\d+)?$")
_NONFINITE = {"nan", "-nan", "inf", "-inf", "+inf", "infinity", "-infinity"}
_HASH_META = METADATA_LINE  # the table reader's too (lssa.io.columns)
_LABEL_KEYS = (
    "specimen",
    "specimen id",
    "specimen label",
    "specimen name",
    "specimen no",
    "sample",
    "sample id",
    "probe",
    "test",
    "name",
)


def is_number(cell: str, decimal: str = ".") -> bool:
    """Whether `cell` is a number written with `decimal` (NaN and inf count: they are refused later)."""
    if cell.lower() in _NONFINITE:
        return True
    return bool((_DOT if decimal == "." else _COMMA).match(cell))


def to_float(cell: str, decimal: str = ".") -> float:
    """A cell as a float (``'1,5'`` with a decimal comma is 1.5)."""
    return float(cell.replace(",", ".") if decimal == "," else cell)


@dataclass(frozen=True)
class Block:
    """One table of numbers: one specimen's columns.

    Attributes
    ----------
    names : tuple of str
        The header cells (units in brackets or parentheses kept).
    units : tuple of (str or None), or None
        The units row's cells, when the file has one.
    header_line, units_line : int
        Their line numbers in the file (1-based; ``units_line`` None without a units row).
    rows : tuple of tuple of str
        The cells of each data row, stripped, with the decimal mark made a point.
    lines : tuple of int
        Each row's line number.
    label : str
        The specimen's name (its label cell or block line), else ``specimen N``.
    metadata : dict
        Lines of this block only (testXpert blocks), keys in lower case.
    """

    names: tuple[str, ...]
    units: tuple[str | None, ...] | None
    header_line: int
    units_line: int | None
    rows: tuple[tuple[str, ...], ...] = field(repr=False)
    lines: tuple[int, ...] = field(repr=False)
    label: str = ""
    metadata: dict = field(default_factory=dict)


@dataclass(frozen=True)
class Layout:
    """How a file is written: delimiter, decimal mark, metadata and the tables in it."""

    delimiter: str
    decimal: str
    metadata: dict
    blocks: tuple[Block, ...]
    metadata_lines: dict = field(default_factory=dict, repr=False)
    plain: bool = False
    """lssa's own format: commas, decimal points, ``# key: value`` lines, one header, no units row."""
    thousands: str | None = None
    """The thousands separator taken out of the numbers (``','`` in ``1,013.441``), or None."""
    tables: dict = field(default_factory=dict, repr=False)
    """Tables of named rows above the data (Shimadzu Trapezium's test pieces and results): each row's
    name (normalised, ``'batch1'``) -> {column name: value with its unit}, that specimen's metadata."""

    def metadata_of(self, label: str) -> dict:
        """The metadata of the specimen `label`: its row of the tables above the data, if it has one."""
        return dict(self.tables.get(normal(label), {}))


def _rows(text: str, delimiter: str) -> list[list[str]]:
    lines = text.splitlines()
    out = []
    for line in lines:
        if '"' not in line:
            out.append([c.strip() for c in line.split(delimiter)])
            continue
        try:
            row = next(csv.reader([line], delimiter=delimiter), [])
        except csv.Error:
            row = line.split(delimiter)
        out.append([c.strip() for c in row])
    return out


#: A number with thousands separators and a decimal part: '1,013.441' (decimal point), '1.013,441' (comma).
_GROUPED = {
    ",": re.compile(r"^[+-]?\d{1,3}(?:,\d{3})+\.\d*(?:[eE][+-]?\d+)?$"),
    ".": re.compile(r"^[+-]?\d{1,3}(?:\.\d{3})+,\d*(?:[eE][+-]?\d+)?$"),
}
#: Any number grouped by that separator, with or without a decimal part ('1,013' in a file of '1,013.441').
_LOOSE = {
    ",": re.compile(r"^[+-]?\d{1,3}(?:,\d{3})+(?:\.\d*)?(?:[eE][+-]?\d+)?$"),
    ".": re.compile(r"^[+-]?\d{1,3}(?:\.\d{3})+(?:,\d*)?(?:[eE][+-]?\d+)?$"),
}


def _thousands(rows: list[list[str]]) -> str | None:
    """The thousands separator of a file whose numbers have one ('1,013.441': ','), else None."""
    for row in rows:
        for cell in row:
            if "," in cell and "." in cell:
                for separator, pattern in _GROUPED.items():
                    if pattern.match(cell):
                        return separator
    return None


def _ungroup(rows: list[list[str]], separator: str) -> list[list[str]]:
    """The rows with the thousands separators taken out of their numbers."""
    pattern = _LOOSE[separator]
    return [
        [c.replace(separator, "") if separator in c and pattern.match(c) else c for c in row] for row in rows
    ]


_CELL = {".": r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?", ",": r"[+-]?(?:\d+,?\d*|,\d+)(?:[eE][+-]?\d+)?"}
_ROW = {m: re.compile(rf"^ *{c} *(?:\x00 *(?:{c})? *)*$") for m, c in _CELL.items()}


def _classify(row: list[str], decimal: str) -> str:
    if row and row[0] and _ROW[decimal].match("\x00".join(row)):  # the common case, one regex per line
        return "data"
    cells = [c for c in row if c]
    if not cells:
        return "blank"
    if cells[0].startswith("#"):
        return "comment"
    numeric = sum(is_number(c, decimal) for c in cells)
    if numeric == len(cells):
        return "data"
    if numeric >= 2 and numeric >= len(cells) - 1 and len(cells) >= 3:
        return "baddata"
    return "text"


def _score(rows, decimal) -> int:
    total = 0
    for row in rows:
        cells = [c for c in row if c]
        if len(cells) >= 2 and not cells[0].startswith("#") and all(is_number(c, decimal) for c in cells):
            total += len(cells)
    return total


def _unit_like(cell: str) -> bool:
    if not cell:
        return True
    if re.match(r"^[\[(].*[\])]$", cell):
        return True
    if recognise(cell) is not None:
        return False
    return is_unit(cell)


def _unit_cell(cell: str | None) -> str | None:
    if not cell:
        return None
    cell = cell.strip()
    if re.match(r"^[\[(].*[\])]$", cell):
        cell = cell[1:-1].strip()
    return cell or None


def _key_value(row: list[str], decimal: str) -> tuple[str, str] | None:
    cells = [c for c in row if c]
    if not cells:
        return None
    if len(cells) == 1:
        key, sep, value = cells[0].partition(":")
        if not sep or not key.strip() or not value.strip():
            return None
        cells = [key.strip(), value.strip()]
    name, unit = split_header(cells[0])
    value = cells[1]
    if decimal == "," and _COMMA.match(value):
        value = value.replace(",", ".")
    if not unit and len(cells) >= 3 and is_number(value, ".") and _unit_like(cells[2]):
        unit = _unit_cell(cells[2])  # 'Specimen width;6;mm'
    if unit and is_number(value, "."):
        value = f"{value} {unit}"
    return normal(name.rstrip(":")), value


def sniff(
    text: str, *, where: str = "<data>", delimiter: str | None = None, decimal: str | None = None
) -> Layout:
    """Find the layout of `text` (a file's contents).

    Parameters
    ----------
    text : str
    where : str
        The file, for messages.
    delimiter : {",", ";", "\\t"}, optional
        The delimiter, when it cannot be guessed (``--delimiter``).
    decimal : {".", ","}, optional
        The decimal mark (``--decimal``).

    Raises
    ------
    InputError
        A file that is not a table of numbers, or a data line with a cell that is not a number.
    """
    if delimiter is not None and delimiter not in DELIMITERS:
        raise InputError(f"{delimiter!r}: expected ',', ';' or tab", where="--delimiter")
    if decimal is not None and decimal not in {".", ","}:
        raise InputError(f"{decimal!r}: expected '.' or ','", where="--decimal")
    if delimiter == "," and decimal == ",":
        raise InputError(
            "a decimal comma needs another delimiter (--delimiter ';' or tab)", where="--decimal"
        )
    candidates = []
    lines = text.splitlines()
    head = "\n".join(lines[:4000])  # enough to tell how a file is written; all of it is read below
    grouping = {}  # delimiter -> the thousands separator its cells show
    for d in [delimiter] if delimiter else list(DELIMITERS):
        rows = _rows(head, d)
        marks = [decimal] if decimal else ([".", ","] if d != "," else ["."])
        separator = _thousands(rows) if "," in head and "." in head else None
        if separator is None and decimal is not None:  # --decimal given: '1,013' beside it groups thousands
            other = "," if decimal == "." else "."
            if other in head and any(other in c and _LOOSE[other].match(c) for row in rows for c in row):
                separator = other
        if separator is not None:
            mark = "." if separator == "," else ","
            if mark in marks:  # '1,013.441': the decimal mark is the point, the comma groups thousands
                grouping[d], marks, rows = separator, [mark], _ungroup(rows, separator)
        for m in marks:
            if d == "," and m == ",":
                continue
            candidates.append((_score(rows, m), m == ".", d == ",", d, m))
    best = max(candidates, key=lambda c: c[:3])
    score, _, _, d, m = best
    rows = _rows(text, d) if len(lines) > 4000 else _rows(head, d)
    thousands = grouping.get(d)
    if thousands is not None:
        rows = _ungroup(rows, thousands)
    if score == 0:
        how = (
            f"separated by {DELIMITERS[delimiter]}s"
            if delimiter
            else "separated by commas, semicolons or tabs"
        )
        raise InputError(
            f"is not a table of numbers: no line holds two or more numbers {how} "
            "(--delimiter and --decimal say how the file is written)",
            where=where,
        )
    kinds = [_classify(r, m) for r in rows]
    # runs of data lines (a '#' line inside a run is skipped; a blank line ends it)
    runs: list[list[int]] = []
    current: list[int] = []
    for i, k in enumerate(kinds):
        if k == "data":
            if current or sum(1 for c in rows[i] if c) >= 2:
                current.append(i)
            continue
        if k == "comment" and current:
            continue
        same_width = (
            current
            and k == "text"
            and any(is_number(c, m) for c in rows[i] if c)
            and sum(1 for c in rows[i] if c) == sum(1 for c in rows[current[-1]] if c)
        )
        if (k == "baddata" or same_width) and current:  # a data row with a cell that is not a number
            bad = next(j for j, c in enumerate(rows[i]) if c and not is_number(c, m))
            raise InputError(f"line {i + 1}, cell {bad + 1}: {rows[i][bad]!r} is not a number", where=where)
        if current:
            runs.append(current)
            current = []
    if current:
        runs.append(current)

    metadata: dict[str, str] = {}
    metadata_lines: dict[str, int] = {}
    tables: dict[str, dict[str, str]] = {}
    blocks: list[Block] = []
    previous_end = -1
    last_header = None
    used_text_lines = False
    for run in runs:
        width = max(sum(1 for c in rows[i] if c) for i in run)
        first = run[0]
        above = [i for i in range(previous_end + 1, first) if kinds[i] in {"text", "baddata"}]
        header = units = label_row = None
        if above:
            h = above[-1]
            cells = rows[h]
            if (
                len([c for c in cells if c]) >= width
                and all(_unit_like(c) for c in cells)
                and len(above) >= 2
            ):
                units, header = h, above[-2]
            elif len([c for c in cells if c]) >= width:
                header = h
        if header is None and last_header is None:
            if not above:
                raise InputError(
                    f"line {first + 1}: numbers without a header row above them; add one (e.g. 'extension [mm],force [N]')",
                    where=where,
                )
            raise InputError(
                f"line {above[-1] + 1}: {len([c for c in rows[above[-1]] if c])} names for {width} columns of numbers "
                f"(line {first + 1}); the header row must name every column",
                where=where,
            )
        if header is None:
            names_cells, units_cells, header_line, units_line = last_header
            meta_rows = above
        else:
            names_cells = rows[header]
            units_cells = rows[units] if units is not None else None
            header_line, units_line = header + 1, (units + 1 if units is not None else None)
            last_header = (names_cells, units_cells, header_line, units_line)
            meta_rows = [i for i in above if i < header]
        # the labels row of specimens side by side, just above the header
        groups = _groups(names_cells)
        if len(groups) > 1 and meta_rows and meta_rows[-1] == header_line - 2:
            label_row = meta_rows[-1]
            meta_rows = meta_rows[:-1]
        block_meta: dict[str, str] = {}
        lone = []
        consumed = _row_tables(rows, meta_rows, m, tables)
        if consumed:
            used_text_lines = True
        for i in meta_rows:
            if i in consumed:  # a row of a table of specimens (Trapezium's test pieces), read above
                continue
            kv = _key_value(rows[i], m)
            if kv is None:
                cells = [c for c in rows[i] if c]
                if len(cells) == 1:
                    lone.append(cells[0])
                continue
            target = metadata if not blocks else block_meta
            if kv[0] in target and not blocks:
                raise InputError(f"line {i + 1}: {kv[0]!r} is given twice in the metadata", where=where)
            target[kv[0]] = kv[1]
            if not blocks:
                metadata_lines[kv[0]] = i + 1
            used_text_lines = True
        for i in range(previous_end + 1, first):
            if kinds[i] == "comment" and not blocks:
                match = _HASH_META.match(
                    " ".join(c for c in rows[i] if c) if d != "," else text.splitlines()[i].strip()
                )
                if match:
                    key = normal(match["key"])
                    if key in metadata:
                        raise InputError(f"line {i + 1}: '# {match['key']}:' is given twice", where=where)
                    metadata[key] = match["value"].strip()
                    metadata_lines[key] = i + 1
        above_header = meta_rows and meta_rows[-1] == header_line - 2 and header is not None
        own = block_meta if blocks else metadata
        base_label = next((own[k] for k in _LABEL_KEYS if k in own and k != "test"), None) or (
            lone[-1]
            if lone and (blocks or above_header and len([c for c in rows[meta_rows[-1]] if c]) == 1)
            else None
        )
        for g, (start, stop) in enumerate(groups):
            label = base_label if len(groups) == 1 else None
            if label_row is not None:
                label = (
                    rows[label_row][start]
                    if start < len(rows[label_row]) and rows[label_row][start]
                    else None
                )
            if label is None or label in {b.label for b in blocks}:
                label = f"specimen {len(blocks) + 1}"
            sub_rows, sub_lines = [], []
            for i in run:
                if kinds[i] != "data":
                    continue
                cells = tuple((rows[i][j] if j < len(rows[i]) else "") for j in range(start, stop))
                extra = [j for j in range(len(names_cells), len(rows[i])) if rows[i][j]]
                if extra:
                    raise InputError(
                        f"line {i + 1}: {len([c for c in rows[i] if c])} cells, the header (line {header_line}) has "
                        f"{len([c for c in names_cells if c])}",
                        where=where,
                    )
                if not any(cells):
                    continue
                sub_rows.append(tuple(c.replace(",", ".") if m == "," else c for c in cells))
                sub_lines.append(i + 1)
            if not sub_rows:
                continue
            blocks.append(
                Block(
                    tuple(names_cells[start:stop]),
                    tuple(_unit_cell(c) for c in units_cells[start:stop])
                    if units_cells is not None
                    else None,
                    header_line,
                    units_line,
                    tuple(sub_rows),
                    tuple(sub_lines),
                    str(label),
                    block_meta,
                )
            )
        previous_end = run[-1]
    first_header = blocks[0].header_line if blocks else 0
    plain = (
        d == ","
        and m == "."
        and len(blocks) == 1
        and blocks[0].units is None
        and not used_text_lines
        and all(kinds[i] in {"blank", "comment"} for i in range(first_header - 1))
    )
    return Layout(
        d, m, metadata, tuple(blocks), metadata_lines, plain and thousands is None, thousands, tables
    )


def _row_tables(rows, meta_rows, decimal, tables) -> set[int]:
    """Find tables of named rows among the lines above a header; fill `tables`, return their lines.

    A table is a header of at least three names (none a number), an optional units row, then rows
    whose first cell is a name and whose other cells are numbers: Shimadzu Trapezium's test-piece table
    (``Name, Thickness, Width, Gauge length`` over ``, mm, mm, mm``, then ``Batch1, 2, 6, 25``) and its
    results table. Each row becomes the metadata of the specimen it names.
    """
    meta = set(meta_rows)
    consumed: set[int] = set()
    for i in meta_rows:
        if i in consumed:
            continue
        head = rows[i]
        names = [c for c in head if c]
        if len(names) < 3 or not head[0] or any(is_number(c, decimal) for c in names):
            continue
        units, j = None, i + 1
        if j in meta and any(rows[j]) and all(_unit_like(c) for c in rows[j]) and len(rows[j]) <= len(head):
            units, j = rows[j], j + 1
        body = []
        while j in meta and _named_row(rows[j], decimal, len(head)):
            body.append(j)
            j += 1
        if not body:
            continue
        consumed.update({i, *body} | ({i + 1} if units is not None else set()))
        for r in body:
            entry = {}
            for col in range(1, len(head)):
                value = rows[r][col] if col < len(rows[r]) else ""
                if not head[col] or not value:
                    continue
                name, unit = split_header(head[col])
                unit = unit or (_unit_cell(units[col]) if units is not None and col < len(units) else None)
                value = value.replace(",", ".") if decimal == "," else value
                entry[normal(name)] = f"{value} {unit}" if unit else value
            tables.setdefault(normal(rows[r][0]), {}).update(entry)
    return consumed


def _named_row(row: list[str], decimal: str, width: int) -> bool:
    """A row of a table of named rows: a name, then numbers (or empty cells), at most `width` cells."""
    cells = [c for c in row[1:] if c]
    return (
        bool(row and row[0])
        and not is_number(row[0], decimal)
        and len(row) <= width
        and len(cells) >= 2
        and all(is_number(c, decimal) for c in cells)
    )


def _groups(names: list[str]) -> list[tuple[int, int]]:
    """Column ranges of specimens side by side: the header's names repeat with a period."""
    cells = list(names)
    while cells and not cells[-1]:
        cells.pop()
    keys = [normal(split_header(c)[0]) for c in cells]
    n = len(keys)
    if n < 4 or not keys[0]:
        return [(0, len(names))]
    try:
        period = keys.index(keys[0], 1)
    except ValueError:
        return [(0, len(names))]
    # a blank spacer column between groups is allowed
    step = period
    if all(keys[i] == keys[i % step] for i in range(n)) and n % step in (0, step - 1) and n >= 2 * step - 1:
        groups = [(s, min(s + step, n)) for s in range(0, n, step)]
        return [(a, b if not keys[b - 1] else b) for a, b in groups if b - a >= 2]
    return [(0, len(names))]
