"""One reader of test data: :func:`read_test`, behind every command that takes a data file.

It reads lssa's own CSV (``name [unit]`` headers, ``# key: value`` lines) and files as
instruments write them: the delimiter and decimal mark detected (:mod:`lssa.io.sniff`), the
metadata block kept, units in brackets, parentheses or a units row, columns recognised by name
(:mod:`lssa.io.columns`), several specimens side by side or in blocks, ``.xlsx`` workbooks (the
``xlsx`` extra: openpyxl; ``sheet=`` picks the sheet, and a sheet without numbers names the
others), and actuator logs (:mod:`lssa.io.daq`). Like pvlib's ``iotools`` readers it returns the
data, with units, and the metadata: one :class:`~lssa.io.record.TestData`.

Layouts read as instruments write them (each has a test on a file made in it, ``tests/io``):
Instron Bluehill (specimens side by side, a units row, channels in parentheses such as
``Tensile strain (Extension)``, raw exports with ``Extension`` and ``Tensile extension``);
ZwickRoell testXpert II, in English or German (blocks, semicolons, decimal commas, ``Dehnung`` [%]
and ``Standardkraft`` with the specimen's ``S0``, ``b0``, ``a0``, ``L0`` in the header); Shimadzu
Trapezium (batches under their names, the test-piece table's row of each giving its size);
numbers with thousands separators (``"1,013.441"``, ``1.013,441``; whole numbers such as
``1,013`` with ``decimal="."``). Two columns of one quantity are refused only where the quantity
is used (``columns=`` says which).

Tensile data become stretch and nominal stress:

* nominal (engineering) strain and stress are used when the file has them, true ones too;
* only true ones: incompressible, λ = exp(ε_true) and P = σ_true / λ (σ = P λ for a uniaxial
  incompressible test: the area shrinks as 1/λ);
* load and extension: λ = 1 + u / L0, P = F / A0, with the gauge length L0 and the cross-section
  A0 (or width × thickness) from the metadata or ``specimen=``;
* a pull-to-failure curve is cut after its failure (the stress falls below 90 % of its maximum
  after the maximum and does not recover): the cut is in :attr:`TestData.notes`.

>>> import pathlib, tempfile
>>> path = pathlib.Path(tempfile.mkdtemp()) / "coupon.csv"
>>> _ = path.write_text("Specimen width (mm);6\\nSpecimen thickness (mm);3\\nGauge length (mm);30\\n"
...                     "Time (s);Extension (mm);Load (N)\\n0;0;0\\n1;3,0;1,8\\n2;6,0;3,0\\n")
>>> test = read_test(path)
>>> test.kind, test.data["stretch"].tolist(), test.data["nominal stress"].round(4).tolist()
('tensile', [1.0, 1.1, 1.2], [0.0, 0.1, 0.1667])
>>> test.metadata["specimen width"], test.units["nominal stress"]
('6 mm', 'MPa')
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..errors import InputError
from ..units import convert
from .columns import LSSA_NAMES, OPTION_KEYS, QUANTITIES, normal, parse_header, unit_factor
from .kinds import guess_kind, resolve_kind, specimen_key
from .record import KINDS, TestData
from .sniff import Layout, sniff

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

__all__ = [
    "ReadingNote",
    "SpecimenDefaultsWarning",
    "TestData",
    "read_test",
    "read_layout",
    "parse_specimen",
    "parse_columns",
    "FAILURE_DROP",
]

#: A pull-to-failure curve has failed where its stress falls below this fraction of its maximum. [-]
FAILURE_DROP = 0.9

#: The kind of each quantity's unit: a view of the one vocabulary (:data:`lssa.io.columns.QUANTITIES`).
_KIND_OF = {key: q.kind for key, q in QUANTITIES.items()}
_KINDS = tuple(KINDS)


class ReadingNote(UserWarning):
    """What the reader of an instrument export assumed or did (columns taken, conversions, cuts)."""


class SpecimenDefaultsWarning(ReadingNote):
    """A coupon file in lssa's own CSV did not give its specimen's size; the ASTM D638 type IV values were used."""


def default_specimen(
    spec: Mapping[str, float], *, extension: bool = True, force: bool = True
) -> tuple[dict[str, float], tuple[str, ...]]:
    """`spec` with ASTM D638 type IV's sizes where a coupon file in lssa's own CSV gives none; and which.

    lssa's own CSV documents it (:mod:`lssa.io.tensile`): load and extension columns without
    ``# gauge length:``, ``# width:``, ``# thickness:`` (or ``# area:``) lines are a type IV coupon,
    gauge length 25 mm, 6 mm x 3.2 mm, and every reader of such a file says so
    (:func:`specimen_defaults_note`). An instrument's export has no such default: its header gives
    the size, or ``--specimen``. `extension`, `force`: whether the stretch, the stress are computed.

    >>> default_specimen({"gauge_length": 30.0})
    ({'gauge_length': 30.0, 'width': 6.0, 'thickness': 3.2}, ('width', 'thickness'))
    """
    from ..materials.loadcases import ASTM_D638_TYPE_IV

    needed = (["gauge_length"] if extension else []) + (
        ["width", "thickness"] if force and "area" not in spec else []
    )
    defaulted = tuple(k for k in needed if k not in spec)
    return {**spec, **{k: ASTM_D638_TYPE_IV[k] for k in defaulted}}, defaulted


def specimen_defaults_note(defaulted: tuple[str, ...]) -> str:
    """What :func:`default_specimen` took, as every reader says it."""
    from ..materials.loadcases import ASTM_D638_TYPE_IV

    return (
        f"no {', '.join(k.replace('_', ' ') for k in defaulted)} in the file ('# gauge length: 25 mm' ...); "
        "ASTM D638 type IV values used: "
        + ", ".join(f"{k.replace('_', ' ')} {ASTM_D638_TYPE_IV[k]:g} mm" for k in defaulted)
    )


# -- options ---------------------------------------------------------------------------------------

_SPECIMEN_KEYS = {
    "width": "width",
    "w": "width",
    "b": "width",
    "thickness": "thickness",
    "t": "thickness",
    "h": "thickness",
    "gauge": "gauge_length",
    "gauge length": "gauge_length",
    "gauge_length": "gauge_length",
    "gage": "gauge_length",
    "gage length": "gauge_length",
    "length": "gauge_length",
    "l0": "gauge_length",
    "area": "area",
    "cross section": "area",
    "cross_section": "area",
    "cross-section": "area",
    "a0": "area",
}


def parse_specimen(text: str | Mapping | None, where: str = "--specimen") -> dict[str, float]:
    """``"width=6 mm, thickness=3 mm, gauge=33 mm"`` (or a dict) -> {width, thickness, gauge_length, area} [mm, mm²].

    >>> parse_specimen("width=6 mm, thickness=3 mm, gauge=33 mm")
    {'width': 6.0, 'thickness': 3.0, 'gauge_length': 33.0}
    """
    from ..units import parse

    if text is None:
        return {}
    items = text.items() if isinstance(text, Mapping) else []
    if not isinstance(text, Mapping):
        items = []
        for part in str(text).split(","):
            if not part.strip():
                continue
            key, sep, value = part.partition("=")
            if not sep:
                raise InputError(
                    f"{part.strip()!r}: expected KEY=VALUE, e.g. 'width=6 mm, thickness=3 mm, gauge=33 mm'",
                    where=where,
                )
            items.append((key, value))
    out = {}
    for key, value in items:
        name = _SPECIMEN_KEYS.get(" ".join(str(key).strip().lower().replace("_", " ").split()))
        if name is None:
            raise InputError(f"{str(key).strip()!r}: expected width, thickness, gauge or area", where=where)
        number = parse(
            str(value).strip() if not isinstance(value, (int, float)) else value,
            "area" if name == "area" else "length",
            where=f"{where} {name}",
            default_unit=None,
        )
        if not number > 0:
            raise InputError(f"{name} {value!r} must be positive", where=where)
        out[name] = number
    return out


def parse_columns(items) -> dict[str, str]:
    """``['stress=Engineering Stress (MPa)']`` or a dict -> {quantity: header}."""
    if not items:
        return {}
    pairs = items.items() if isinstance(items, Mapping) else [str(i).partition("=")[::2] for i in items]
    out = {}
    for key, header in pairs:
        k = str(key).strip().lower().replace(" ", "_").replace("-", "_")
        header = str(header).strip().strip('"').strip("'")
        if k not in OPTION_KEYS or not header:
            raise InputError(
                f"{key}={header!r}: expected KEY=HEADER with KEY one of {', '.join(OPTION_KEYS)}",
                where="--column",
            )
        out[OPTION_KEYS[k]] = header
    return out


# -- reading ---------------------------------------------------------------------------------------


def _read_text(path: Path) -> str:
    from .tables import _read_text as read

    return read(path)


def read_layout(
    path: str | os.PathLike,
    *,
    delimiter: str | None = None,
    decimal: str | None = None,
    sheet: str | int | None = None,
) -> Layout:
    """The :class:`~lssa.io.sniff.Layout` of a CSV/TSV/TXT file or an ``.xlsx`` sheet."""
    path = Path(path)
    if path.suffix.lower() in {".xlsx", ".xlsm"}:
        names, text = _xlsx_text(path, sheet)
        try:
            return sniff(text, where=str(path), delimiter="\t", decimal=".")
        except InputError as exc:
            if not str(exc).startswith(f"{path}: is not a table of numbers"):
                raise
            raise InputError(_no_table_on_sheet(path, names, sheet), where=str(path)) from None
    if path.suffix.lower() == ".xls":
        raise InputError("old .xls workbooks are not read; save the sheet as .xlsx or CSV", where=str(path))
    return sniff(_read_text(path), where=str(path), delimiter=delimiter, decimal=decimal)


def _sheet_name(names: list[str], sheet) -> str:
    """The name of `sheet` (a name, a 0-based number, None: the first) among the workbook's `names`."""
    return names[0 if sheet is None else sheet] if not isinstance(sheet, str) else sheet


def _sheet_frame(path: Path, sheet):
    import pandas as pd

    return pd.read_excel(path, sheet_name=sheet, header=None, dtype=object)


def _xlsx_text(path: Path, sheet) -> tuple[list[str], str]:
    """The workbook's sheet names, and the sheet `sheet` (default: the first) as tab-separated text."""
    try:
        import openpyxl  # noqa: F401
    except ImportError:
        raise InputError(
            "reading .xlsx needs openpyxl: pip install 'lssa[xlsx]' (or save the sheet as CSV)",
            where=str(path),
        ) from None
    import pandas as pd

    if not path.exists():
        raise InputError("no such file", where=str(path))
    try:
        with pd.ExcelFile(path) as book:
            names = [str(n) for n in book.sheet_names]
    except Exception as exc:  # zipfile.BadZipFile, openpyxl errors: not a workbook
        raise InputError(f"is not an .xlsx workbook ({type(exc).__name__})", where=str(path)) from None
    listed = ", ".join(repr(n) for n in names)
    if (isinstance(sheet, str) and sheet not in names) or (
        isinstance(sheet, int) and not 0 <= sheet < len(names)
    ):
        raise InputError(
            f"--sheet {sheet!r}: no such sheet (the workbook's sheets: {listed}; a number counts from 0)",
            where=str(path),
        )
    try:
        frame = _sheet_frame(path, 0 if sheet is None else sheet)
    except Exception as exc:  # noqa: BLE001 (openpyxl raises several kinds)
        raise InputError(
            f"cannot read the sheet {_sheet_name(names, sheet)!r} ({str(exc).splitlines()[0]}); the workbook's "
            f"sheets: {listed}; --sheet names another",
            where=str(path),
        ) from None
    return names, _frame_text(frame)


def _frame_text(frame) -> str:
    lines = []
    for row in frame.itertuples(index=False):
        cells = []
        for v in row:
            if v is None or (isinstance(v, float) and math.isnan(v)):
                cells.append("")
            elif isinstance(v, float):
                cells.append(repr(v))
            else:
                cells.append(str(v).replace("\t", " ").replace("\n", " "))
        lines.append("\t".join(cells))
    return "\n".join(lines) + "\n"


def _no_table_on_sheet(path: Path, names: list[str], sheet) -> str:
    """The message for a sheet without numbers: the workbook's sheets, and those that hold a table."""
    name = _sheet_name(names, sheet)
    tables = []
    for other in names:
        if other == name:
            continue
        try:
            sniff(_frame_text(_sheet_frame(path, other)), where=str(path), delimiter="\t", decimal=".")
        except Exception:  # noqa: BLE001 (not a table, or unreadable: not offered)
            continue
        tables.append(other)
    which = "the first sheet" if sheet is None else "the sheet"
    text = f"{which}, {name!r}, is not a table of numbers; the workbook's sheets: " + ", ".join(
        repr(n) for n in names
    )
    if tables:
        return (
            text
            + f"; a table of numbers is on {tables[0]!r}: give --sheet {tables[0]!r}"
            + (
                f" (tables of numbers also on {', '.join(repr(t) for t in tables[1:])})"
                if len(tables) > 1
                else ""
            )
        )
    return text + "; none holds a table of numbers (give --sheet NAME for the sheet of the data)"


@dataclass
class _Raw:
    """One specimen's recognised columns, in the unit system."""

    label: str
    values: dict  # quantity -> np.ndarray (or list of str for loadcase)
    units: dict  # quantity -> unit in the file
    headers: dict  # quantity -> header cell
    lines: np.ndarray
    metadata: dict
    unused: list
    ambiguous: dict = field(default_factory=dict)  # quantity -> the message naming its two columns

    def need(self, *keys: str) -> None:
        """Refuse a quantity that two columns give, where it is used."""
        for key in keys:
            if key in self.ambiguous:
                message, where, _ = self.ambiguous[key]
                raise InputError(message, where=where)


def _units_agree(a: str, b: str) -> bool:
    if normal(a) == normal(b):
        return True
    from ..units import same_unit

    return same_unit(a, b)


def _raw_columns(layout: Layout, where: str, overrides: Mapping[str, str]) -> list[_Raw]:
    from ..units import UNITS

    out = []
    for block in layout.blocks:
        found: dict[str, list[int]] = {}
        units: list[str | None] = []
        for i, cell in enumerate(block.names):
            parsed = parse_header(cell)
            inline = parsed.unit
            row_unit = block.units[i] if block.units is not None and i < len(block.units) else None
            if inline and row_unit and not _units_agree(inline, row_unit):
                raise InputError(
                    f"line {block.units_line}, column {cell!r}: the units row says {row_unit!r}, the header "
                    f"(line {block.header_line}) says {inline!r}; correct the file, or take the column with "
                    f"--column and its unit in the header",
                    where=where,
                )
            unit = inline or row_unit
            units.append(unit)
            key = parse_header(cell, unit).key
            if key is not None:
                found.setdefault(key, []).append(i)
        # overrides: the named header takes that quantity
        for key, header in overrides.items():
            matches = [
                i
                for i, c in enumerate(block.names)
                if c.strip().lower() == header.lower() or normal(parse_header(c).name) == normal(header)
            ]
            if not matches:
                have = ", ".join(repr(c) for c in block.names if c)
                raise InputError(
                    f"{_option_key(key)}={header!r}: no such column (the header, line "
                    f"{block.header_line}, has {have})",
                    where=f"{where}: --column",
                )
            for other in found.values():
                if matches[0] in other:
                    other.remove(matches[0])
            found[key] = [matches[0]]
        ambiguous = {}  # two columns of a quantity: refused only where the quantity is used (need)
        for key, idx in list(found.items()):
            if len(idx) > 1 and key != "time":
                names = " and ".join(repr(block.names[i]) for i in idx[:2])
                ambiguous[key] = (
                    f"line {block.header_line}: two {LSSA_NAMES[key]} columns, {names}; say which with "
                    f'--column {_option_key(key)}="{block.names[idx[0]]}"',
                    where,
                    [block.names[i] for i in idx],
                )
                del found[key]
        values, unit_of, headers = {}, {}, {}
        lines = np.array(block.lines)
        for key, (i, *_) in found.items():
            kind = _KIND_OF[key]
            header = block.names[i]
            cells = [row[i] if i < len(row) else "" for row in block.rows]
            if kind == "text":
                values[key] = [c.lower() for c in cells]
                headers[key] = header
                continue
            unit = units[i]
            if unit is None:
                if kind == "dimensionless":
                    unit = "-"
                else:  # a time too: no unit is assumed, as lssa's own CSV reader assumes none
                    raise InputError(
                        f"line {block.header_line}, column {header!r}: no unit; write it as '{header} [{UNITS[kind] if kind != 'stress' else 'MPa'}]'"
                        f"{' or add a units row' if block.units is None and not layout.plain else ''}",
                        where=where,
                    )
            try:
                scale = unit_factor(unit, kind)
            except InputError:
                example = (
                    "strain (%, mm/mm or -)" if kind == "dimensionless" else f"{kind} (e.g. {UNITS[kind]})"
                )
                raise InputError(
                    f"line {block.header_line}, column {header!r}: {unit!r} is not a unit of {example}",
                    where=where,
                ) from None
            try:  # the common case at numpy's speed; a cell that fails is found below, with its line
                numbers = np.array(cells, dtype=float) if "" not in cells else None
            except ValueError:
                numbers = None
            if numbers is not None and np.isfinite(numbers).all():
                values[key] = numbers * scale
                unit_of[key] = unit
                headers[key] = header
                continue
            numbers = np.empty(len(cells))
            for r, cell in enumerate(cells):
                if cell == "":
                    numbers[r] = np.nan
                    continue
                try:
                    numbers[r] = float(cell)
                except ValueError:
                    raise InputError(
                        f"line {lines[r]}, column {header!r}: {cell!r} is not a number", where=where
                    ) from None
                if not math.isfinite(numbers[r]):
                    raise InputError(
                        f"line {lines[r]}, column {header!r}: {cell!r} is not a finite number", where=where
                    )
            values[key] = numbers * scale
            unit_of[key] = unit
            headers[key] = header
        # rows with an empty cell in a used column (specimens of different lengths side by side) are dropped
        numeric = [k for k, v in values.items() if isinstance(v, np.ndarray)]
        keep = np.ones(len(lines), bool)
        for k in numeric:
            keep &= ~np.isnan(values[k])
        if not keep.all():
            first_gap = int(np.flatnonzero(~keep)[0])
            # a gap inside the data, not a shorter specimen; in lssa's own CSV (one table) any empty cell, as
            # its table reader refuses it: a last row without its force is not a shorter specimen
            if keep[first_gap:].any() or layout.plain:
                k = next(k for k in numeric if np.isnan(values[k][first_gap]))
                raise InputError(f"line {lines[first_gap]}, column {headers[k]!r}: empty cell", where=where)
            values = {
                k: (v[keep] if isinstance(v, np.ndarray) else [c for c, m in zip(v, keep) if m])
                for k, v in values.items()
            }
            lines = lines[keep]
        used = {headers[k] for k in headers}
        out.append(
            _Raw(
                block.label,
                values,
                unit_of,
                headers,
                lines,
                {**block.metadata, **layout.metadata_of(block.label)},
                [c for c in block.names if c and c not in used],
                ambiguous,
            )
        )
    return out


def _option_key(key: str) -> str:
    return next(k for k, v in OPTION_KEYS.items() if v == key)


def _guess_kind(raws: list[_Raw], metadata: Mapping[str, str], where: str) -> str:
    """The kind of test, by the one guesser (:func:`lssa.io.kinds.guess_kind`), from every block's columns."""
    have = set().union(*(set(r.values) | set(r.ambiguous) for r in raws)) if raws else set()
    blocks = {k: v for r in raws for k, v in r.metadata.items()}  # a specimen's size in its block's header
    return guess_kind(have, {**blocks, **metadata}, where)


def _specimen_from(
    metadata: Mapping[str, str], given: Mapping[str, float], where: str = ""
) -> dict[str, float]:
    from ..units import parse

    out = {}
    for key, value in metadata.items():
        name = specimen_key(key)
        if name is None or name in out:
            continue
        try:
            out[name] = parse(
                value, "area" if name == "area" else "length", where=f"{where}: metadata {key!r}"
            )
        except InputError:
            if where:
                raise
            continue
    out.update(given)
    return out


def read_test(
    path: str | os.PathLike,
    kind: str | None = None,
    *,
    columns: Mapping[str, str] | list[str] | None = None,
    specimen: str | Mapping | None = None,
    delimiter: str | None = None,
    decimal: str | None = None,
    sheet: str | int | None = None,
    tolerance: Mapping[str, float] | None = None,
    min_duration: float | None = None,
    cut_failure: bool = True,
    metadata: Mapping[str, str] | None = None,
) -> TestData:
    """Read a test file as it was written (see the module's note).

    Parameters
    ----------
    path : path-like
        CSV, TSV or TXT file, or an ``.xlsx`` workbook (needs openpyxl: ``lssa[xlsx]``).
    kind : str, optional
        ``tensile``, ``stiffness``, ``prescribed_extension``, ``static_load`` or ``cyclic`` (its
        samples as they are, never guessed), or another name of one (``uniaxial``:
        :data:`lssa.io.kinds.KIND_ALIASES`); default: the metadata's ``test`` (or ``type of
        test``), else guessed from the columns, by :func:`lssa.io.kinds.guess_kind` (as every reader).
    columns : mapping or list of "KEY=HEADER", optional
        Which column is which, where the names cannot tell: ``{"stress": "Engineering Stress (MPa)"}``
        (keys: ``time, extension, force, pressure, strain, true_strain, stress, true_stress,
        stretch, mass, external_load, loadcase``).
    specimen : str or mapping, optional
        ``"width=6 mm, thickness=3 mm, gauge=33 mm"`` (or ``area=18 mm^2``): the specimen, over
        the metadata's values.
    delimiter : {",", ";", "\\t"}, optional
        The column separator, when it cannot be guessed.
    decimal : {".", ","}, optional
        The decimal mark, when it cannot be guessed.
    sheet : str or int, optional
        The sheet of a workbook (default: the first).
    tolerance : mapping, optional
        A log's plateau tolerances, signal -> half-width in the unit system (see :mod:`lssa.io.daq`).
    min_duration : float, optional
        A log's shortest plateau [s] (default 1 s).
    cut_failure : bool
        Cut a tensile curve after its failure.
    metadata : mapping, optional
        Metadata over the file's (``pressure="125 kPa"``, ``load="3.5 kg"``, ``test="stiffness"``,
        ``gauge_length="25 mm"``, as the CLI's ``--pressure``, ``--load``, ``--meta`` give them):
        they tell the kind and the specimen's size as the file's own lines would, and are in the
        result's metadata.

    Returns
    -------
    TestData

    Raises
    ------
    InputError
        One line naming the file, the line or column, and the option that resolves it.
    """
    import pandas as pd

    metadata_over = metadata
    path = Path(path)
    where = str(path)
    layout = read_layout(path, delimiter=delimiter, decimal=decimal, sheet=sheet)
    overrides = parse_columns(columns)
    raws = _raw_columns(layout, where, overrides)
    metadata = dict(layout.metadata)
    metadata.update({str(k).replace("_", " ").lower(): str(v) for k, v in (metadata_over or {}).items()})
    kind = _guess_kind(raws, metadata, where) if kind is None else resolve_kind(kind, where)
    given = parse_specimen(specimen)
    said = ()
    if layout.thousands is not None:
        said = (
            f"numbers with thousands separators ({layout.thousands!r}) read, the decimal mark {layout.decimal!r}",
        )
    if kind == "tensile":
        return _said(_tensile(raws, metadata, given, where, cut_failure, plain=layout.plain), said)
    if len(raws) > 1:
        raise InputError(
            f"holds {len(raws)} tables ({', '.join(r.label for r in raws)}); a {kind} test is one table",
            where=where,
        )
    raw = raws[0]
    if kind == "stiffness" and ("pressure" in raw.values or "pressure" in raw.ambiguous):
        header = raw.headers.get("pressure") or raw.ambiguous["pressure"][2][0]
        raise InputError(  # as lssa's own CSV reader refuses it (lssa.io.experiments: a forbidden column)
            f"line {layout.blocks[0].header_line}: unexpected column {header!r} in this kind of test",
            where=where,
        )
    # what these kinds use (two columns of another quantity are not refused: it is not read, as in lssa's CSV)
    raw.need(*(("extension", "force") if kind == "stiffness" else _USED))
    if "time" in raw.values and "pressure" in raw.values and kind in {"prescribed_extension", "static_load"}:
        return _said(_log(raw, kind, metadata, where, tolerance, min_duration), said)
    needed = {
        "stiffness": ("extension", "force"),
        "prescribed_extension": ("extension", "force"),
        "static_load": ("pressure", "force"),
        "cyclic": (),  # the columns a hysteresis fit takes are its choice (lssa.io.experiments.read_cyclic)
    }[kind]
    missing = [k for k in needed if k not in raw.values]
    if missing:
        have = ", ".join(repr(c) for c in [*raw.headers.values(), *raw.unused])
        raise InputError(
            f"line {layout.blocks[0].header_line}: a {kind} test needs {' and '.join(repr(m) for m in missing)} "
            f'columns (the columns are {have}); name them with --column {missing[0]}="...", or give the right --kind',
            where=where,
        )
    data = pd.DataFrame({k: v for k, v in raw.values.items()})
    from ..units import UNITS

    units = {k: UNITS[_KIND_OF[k]] for k in raw.values if _KIND_OF[k] != "text"}
    notes = (f"columns taken: {_taken(raw)}", *said)
    return TestData(
        kind,
        data,
        metadata,
        where,
        _label(metadata, where),
        tuple(int(x) for x in raw.lines),
        units=units,
        columns=dict(raw.headers),
        notes=notes,
        specimens=(raw.label,),
    )


def check_file_kind(
    path: str | os.PathLike,
    kind: str,
    reader: str,
    *,
    columns: Mapping[str, str] | list[str] | None = None,
    delimiter: str | None = None,
    decimal: str | None = None,
    sheet: str | int | None = None,
    **_,
) -> None:
    """Refuse a file that is another kind of test than `kind` (:func:`lssa.io.kinds.check_kind`), before
    it is read as one: its columns and metadata as :func:`read_test` finds them (the same options)."""
    from .kinds import check_kind

    layout = read_layout(path, delimiter=delimiter, decimal=decimal, sheet=sheet)
    raws = _raw_columns(layout, str(path), parse_columns(columns))
    have = set().union(*(set(r.values) | set(r.ambiguous) for r in raws)) if raws else set()
    blocks = {k: v for r in raws for k, v in r.metadata.items()}
    check_kind(kind, have, {**blocks, **layout.metadata}, str(path), reader=reader)


#: The quantities a prescribed-extension, static-load or cyclic test (or a log of one) may use.
_USED = ("time", "extension", "force", "pressure", "mass", "external load")


def _said(test: TestData, notes: tuple[str, ...]) -> TestData:
    """`test` with `notes` added to its own."""
    from dataclasses import replace

    return replace(test, notes=test.notes + notes) if notes else test


def _label(metadata: Mapping[str, str], where: str) -> str:
    """A test's name for legends: its metadata's specimen (or label), else the file's name."""
    return str(metadata.get("specimen") or metadata.get("label") or Path(where).stem)


def _taken(raw: _Raw) -> str:
    return ", ".join(f"{LSSA_NAMES[k]} from {h!r}" for k, h in raw.headers.items())


def _tensile(raws, metadata, given, where, cut_failure, plain=False) -> TestData:
    import pandas as pd

    frames, lines, notes, used = [], [], [], {}
    for raw in raws:
        v, h = raw.values, raw.headers
        meta = {**metadata, **raw.metadata}
        taken, note, took = [], "", set()

        def first(*keys):
            for key in keys:
                raw.need(key)  # two columns of the quantity taken: say which
                if key in v:
                    took.add(key)
                    return key
            return None

        stretch = stress = None
        key = first("stretch", "strain", "strain:true")
        if key == "stretch":
            stretch = v["stretch"]
            taken.append(f"stretch from {h['stretch']!r}")
        elif key == "strain":
            stretch = 1.0 + v["strain"]
            taken.append(f"stretch = 1 + strain from {h['strain']!r}")
        elif key == "strain:true":
            stretch = np.exp(v["strain:true"])
            taken.append(f"stretch = exp(true strain) from {h['strain:true']!r}")
        key = first("stress") or (first("stress:true") if stretch is not None else None)
        if key == "stress":
            stress = v["stress"]
            taken.append(f"nominal stress from {h['stress']!r}")
        elif key == "stress:true":
            stress = v["stress:true"] / stretch
            taken.append(f"nominal stress = true stress / stretch from {h['stress:true']!r}")
            note = "true stress converted as incompressible: P = σ_true / λ"
        if stretch is None or stress is None:
            # from load and extension: the specimen's size (the file's header, or --specimen)
            if {"extension", "force"} <= set(v):  # load and extension give both (as they always did)
                use = ["extension", "force"]
            elif stretch is None and stress is None:
                raw.need("extension", "force")
                use = [k for k in ("extension", "force") if k in v]
            elif stretch is None:  # a stress and an extension: the gauge length
                raw.need("extension")
                use = ["extension"] if "extension" in v else []
            else:  # a strain and a force (testXpert's 'Dehnung' and 'Standardkraft'): the cross-section
                raw.need("force")
                use = ["force"] if "force" in v else []
            if not use or (stretch is None and stress is None and len(use) < 2):
                have = ", ".join(repr(x) for x in [*h.values(), *raw.unused])
                raise InputError(
                    "a tensile test needs strain (or stretch) and stress columns, or load and extension; the columns "
                    f'are {have}; name them with --column strain="..." --column stress="..."',
                    where=where,
                )
            spec = _specimen_from(meta, given, where)
            if plain:  # lssa's own CSV: the documented ASTM D638 type IV sizes where it gives none, said
                spec, defaulted = default_specimen(spec, extension="extension" in use, force="force" in use)
                if defaulted:
                    taken.append(specimen_defaults_note(defaulted))
            missing = [k for k in ("gauge_length",) if k not in spec and "extension" in use]
            if "force" in use and "area" not in spec and not {"width", "thickness"} <= set(spec):
                missing.append("area")
            if missing:
                what = " and ".join(
                    {"gauge_length": "gauge length", "area": "cross-section"}[m] for m in missing
                )
                if len(use) == 2:
                    what_for = f"load and extension columns ({h['force']!r}, {h['extension']!r})"
                    goal = "stress and stretch"
                else:
                    what_for = f"the {use[0]} column {h[use[0]]!r}"
                    goal = "stretch" if use == ["extension"] else "stress"
                raise InputError(
                    f"{what_for} need{'s' if len(use) == 1 else ''} the specimen's {what} to give {goal}, and the "
                    "file's metadata has none; give --specimen "
                    '"width=6 mm, thickness=3 mm, gauge=33 mm"',
                    where=where,
                )
            took.update(use)
            parts = []
            if "extension" in use:
                length = spec["gauge_length"]
                stretch = 1.0 + v["extension"] / length
                parts.append(f"stretch = 1 + {h['extension']!r} / {length:g} mm")
            if "force" in use:
                area = spec.get("area") or spec["width"] * spec["thickness"]
                stress = v["force"] / area
                parts.append(f"nominal stress = {h['force']!r} / {area:g} mm²")
            taken.append(", ".join(parts))
        skipped = [
            x
            for k, x in h.items()
            if k in {"strain:true", "stress:true", "extension", "force"} and k not in took
        ]
        skipped += [name for message, _, names in raw.ambiguous.values() for name in names]
        if skipped and took & {"strain", "stress", "stretch"}:
            taken.append(f"not used: {', '.join(repr(s) for s in skipped)} (nominal values preferred)")
        if note:
            taken.append(note)
        rows = raw.lines
        keep = np.ones(stretch.size, bool)
        if cut_failure and stress.size > 3:
            peak = int(np.argmax(stress))
            after = stress[peak + 1 :]
            if after.size and stress[peak] > 0 and after.min() < FAILURE_DROP * stress[peak]:
                keep[peak + 1 :] = False
                taken.append(
                    f"failure: cut after line {rows[peak]} (stretch {stretch[peak]:.4g}, the maximum "
                    f"stress {stress[peak]:.4g} MPa), {after.size} points dropped"
                )
        toe = drop_toe(stretch[keep], stress[keep])
        if toe and toe < keep.sum():
            first = np.flatnonzero(keep)[:toe]
            keep[first] = False
            taken.append(
                f"{toe} leading point{'s' if toe > 1 else ''} (line{'s' if toe > 1 else ''} {rows[first[0]]}"
                f"{f'-{rows[first[-1]]}' if toe > 1 else ''}) with stress of the wrong sign dropped "
                "(slack or a load-cell offset)"
            )
        label = raw.label
        notes.append(f"{label}: " + "; ".join(taken) if len(raws) > 1 else "; ".join(taken))
        frame = pd.DataFrame({"stretch": stretch[keep], "nominal stress": stress[keep]})
        if "loadcase" in v:
            frame["loadcase"] = np.asarray(v["loadcase"])[keep]
        if len(raws) > 1:
            frame["specimen"] = label
        frames.append(frame)
        lines.extend(int(x) for x in rows[keep])
        used.update({f"{label}: {k}" if len(raws) > 1 else k: x for k, x in h.items()})
    data = pd.concat(frames, ignore_index=True)
    units = {"stretch": "-", "nominal stress": "MPa"}
    return TestData(
        "tensile",
        data,
        metadata,
        where,
        _label(metadata, where),
        tuple(lines),
        units=units,
        columns=used,
        notes=tuple(notes),
        specimens=tuple(r.label for r in raws),
    )


def _log(raw: _Raw, kind, metadata, where, tolerance, min_duration) -> TestData:
    import pandas as pd

    from .daq import check_time, find_plateaus

    v = raw.values
    t = v["time"]
    check_time(t, where, raw.lines)
    held = {"pressure": v["pressure"]}
    if "extension" in v:
        held["extension"] = v["extension"]
    averaged = {k: v[k] for k in ("force", "external load", "mass") if k in v}
    if "force" not in v:
        raise InputError(
            "an actuator log needs a force column (e.g. 'force [N]'); name it with --column force=\"...\"",
            where=where,
        )
    if kind == "prescribed_extension" and "extension" not in v:
        raise InputError(
            'a prescribed-extension log needs an extension column; name it with --column extension="..."',
            where=where,
        )
    plateaus = find_plateaus(
        t,
        held,
        averaged=averaged,
        tolerance=tolerance,
        min_duration=1.0 if min_duration is None else min_duration,
    )
    if not plateaus:
        raise InputError(
            f"no plateau in the log: pressure{' and extension' if 'extension' in held else ''} never held within "
            f"the tolerance for {1.0 if min_duration is None else min_duration:g} s (lines {raw.lines[0]}-"
            f"{raw.lines[-1]}); widen --tolerance or shorten --min-duration",
            where=where,
        )
    rows = []
    zeroed = []
    for n, p in enumerate(plateaus, start=1):
        row = {}
        for k in ("extension", "pressure", "force", "mass", "external load"):
            if k in p.mean:
                row[k] = p.mean[k]
        for k in ("extension", "pressure"):  # a hold at zero whose mean the noise made slightly negative
            if k in row and row[k] < 0 and -row[k] <= ((tolerance or {}).get(k) or _auto_tol(k, held[k])):
                zeroed.append(
                    f"{k} of plateau {n} ({row[k] * (1000 if k == 'pressure' else 1):.3g} "
                    f"{'kPa' if k == 'pressure' else 'mm'}, within its tolerance of 0) read as 0"
                )
                row[k] = 0.0
        for k in ("extension", "pressure", "force"):
            if k in p.std:
                row[f"{k} std"] = p.std[k]
        row.update({"start": p.start, "end": p.end, "samples": p.samples})
        rows.append(row)
    data = pd.DataFrame(rows)
    from ..units import UNITS

    units = {}
    for c in data.columns:
        base = c.removesuffix(" std")
        if base in _KIND_OF:
            units[c] = UNITS[_KIND_OF[base]]
    units.update({"start": "s", "end": "s", "samples": "-"})
    series = pd.DataFrame(
        {("load" if k == "external load" else k): val for k, val in v.items() if k != "loadcase"}
    )
    if "mass" in series:
        from ..units import STANDARD_GRAVITY

        series["load"] = (
            series.pop("mass") * STANDARD_GRAVITY * convert(1.0, "mass", "kg")
        )  # t × m/s² × 1000 kg/t = N
    tol = ", ".join(
        f"{k} ±{_tolerance_text(k, p_tol if (p_tol := (tolerance or {}).get(k)) is not None else _auto_tol(k, held[k]))}"
        for k in held
    )
    notes = (
        f"columns taken: {_taken(raw)}",
        f"read as an actuator log: {len(plateaus)} plateaus ({tol}, at least "
        f"{1.0 if min_duration is None else min_duration:g} s), each point their mean, the std its uncertainty",
        *zeroed,
    )
    lines = tuple(int(raw.lines[p.first]) for p in plateaus)
    return TestData(
        kind,
        data,
        metadata,
        where,
        _label(metadata, where),
        lines,
        units=units,
        columns=dict(raw.headers),
        notes=notes,
        specimens=(raw.label,),
        series=series,
        plateaus=tuple(plateaus),
    )


def _tolerance_text(kind: str, value: float) -> str:
    """A plateau tolerance as printed: a pressure in kPa, an extension in mm."""
    return f"{convert(value, 'pressure', 'kPa'):.3g} kPa" if kind == "pressure" else f"{value:.3g} mm"


def _auto_tol(name, values):
    from .daq import FLOORS, noise

    return max(4.0 * noise(values), FLOORS.get(name, 0.0))


def parse_tolerance(text: str | None, where: str = "--tolerance") -> dict[str, float]:
    """``"pressure=2 kPa, extension=0.2 mm"`` -> {pressure: MPa, extension: mm}."""
    from ..units import parse

    out = {}
    for part in (text or "").split(","):
        if not part.strip():
            continue
        key, sep, value = part.partition("=")
        key = key.strip().lower()
        if not sep or key not in {"pressure", "extension"}:
            raise InputError(
                f"{part.strip()!r}: expected pressure=VALUE or extension=VALUE, e.g. "
                "'pressure=2 kPa, extension=0.2 mm'",
                where=where,
            )
        kind = "pressure" if key == "pressure" else "length"
        value = parse(
            value.strip(), kind, where=f"{where} {key}", default_unit="kPa" if kind == "pressure" else "mm"
        )
        if not value > 0:
            raise InputError(f"{key} {value:g} must be positive", where=where)
        out[key] = value
    return out


# -- what the older readers ask ------------------------------------------------------------------------

#: Keyword arguments of :func:`read_test` that only the instrument reader understands.
READER_OPTIONS = ("columns", "specimen", "delimiter", "decimal", "sheet", "tolerance", "min_duration")


def is_plain(path: str | os.PathLike) -> bool:
    """Whether `path` is in lssa's own CSV format, read by :func:`lssa.io.tables.read_table` as before.

    That is: commas and decimal points, ``# key: value`` lines only above one header, no units
    row, and no true strain or true stress column (which only :func:`read_test` converts; every
    other column both readers recognise alike, through :mod:`lssa.io.columns`). A file that cannot
    be sniffed is plain too (the table reader's own message names its fault), unless no cell of its
    first line is a column lssa knows: then it is not a table at all, and :func:`read_test` says so.
    """
    path = Path(path)
    if path.suffix.lower() in {".xlsx", ".xlsm", ".xls"}:
        return False
    try:
        layout = read_layout(path)
    except InputError:
        try:
            from .tables import read_preamble

            names = read_preamble(path)[1]
        except InputError:
            return True
        return any(n in _COLUMN_NAMES for n in names)
    if not layout.plain:
        return False
    # both readers recognise a column alike (one vocabulary, one header parser); the table reader's
    # callers ask for no true strain or true stress, so a file with one goes to read_test
    return not any(parse_header(cell).key in _TRUE_ONLY for cell in layout.blocks[0].names)


#: Quantities that only :func:`read_test` converts (a true strain or stress to nominal ones).
_TRUE_ONLY = ("strain:true", "stress:true")
_COLUMN_NAMES = frozenset(LSSA_NAMES.values())


def is_log(path: str | os.PathLike) -> bool:
    """Whether a plain file is an actuator log (a time and a pressure column)."""
    from .tables import read_preamble

    try:
        names = set(read_preamble(Path(path))[1])
    except InputError:
        return False
    return {"time", "pressure"} <= names


def mean_curve(test: TestData, points: int = 100) -> "pd.DataFrame":
    """The specimens' mean nominal stress on a common stretch grid, with their scatter.

    The grid spans the stretches every specimen reaches (the largest first stretch to the
    smallest last one); each specimen is interpolated linearly onto it.

    Returns
    -------
    pandas.DataFrame
        ``stretch`` [-], ``nominal stress`` (the mean) [MPa], ``std`` (sample standard deviation
        over the specimens) [MPa], ``min``, ``max`` [MPa].
    """
    import pandas as pd

    groups = (
        [g for _, g in test.data.groupby("specimen", sort=False)] if "specimen" in test.data else [test.data]
    )
    lo = max(float(g["stretch"].min()) for g in groups)
    hi = min(float(g["stretch"].max()) for g in groups)
    if not lo < hi:
        raise InputError("the specimens' stretch ranges do not overlap: no mean curve", where=test.path)
    grid = np.linspace(lo, hi, points)
    curves = []
    for g in groups:
        order = np.argsort(g["stretch"].to_numpy(), kind="stable")
        curves.append(np.interp(grid, g["stretch"].to_numpy()[order], g["nominal stress"].to_numpy()[order]))
    curves = np.array(curves)
    std = curves.std(axis=0, ddof=1) if len(curves) > 1 else np.zeros(points)
    return pd.DataFrame(
        {
            "stretch": grid,
            "nominal stress": curves.mean(axis=0),
            "std": std,
            "min": curves.min(axis=0),
            "max": curves.max(axis=0),
        }
    )


def drop_toe(stretch: np.ndarray, stress: np.ndarray) -> int:
    """How many leading points have a stress of the wrong sign for their stretch (slack, load-cell offset)."""
    wrong = (stretch - 1.0) * stress < 0
    count = 0
    while count < wrong.size and wrong[count]:
        count += 1
    return count
