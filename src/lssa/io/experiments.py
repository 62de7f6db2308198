"""Test data: the paper's four tests, read from CSV files.

The four tests of the paper (§2.1, §2.3, §2.4, §3) and what their files hold:

======================== ==================================================== ===========================
kind                     columns (any unit lssa.units reads, in the header)   metadata (``# key: value``)
======================== ==================================================== ===========================
``tensile``              ``stretch`` or ``strain``, ``nominal stress``;        ``gauge_length``,
                         or ``extension``, ``force`` (coupon, §2.1)            ``cross_section`` (area;
                                                                               none: ASTM D638 type IV)
``stiffness``            ``extension``, ``force``; no ``pressure`` (Fig. 4)
``prescribed_extension`` ``extension``, ``force``, ``pressure`` (Fig. 5)      ``pressure`` if no column
``static_load``          ``pressure``, ``force``; ``mass`` or                  ``load`` (a mass or force)
                         ``external load`` (Fig. 6)                            if no column
``cyclic``               ``extension``, ``force``; optional ``time``,          ``test: cyclic`` (never
                         ``pressure`` (loading and unloading, several cycles)  guessed)
======================== ==================================================== ===========================

Headers are ``name [unit]`` (``force [kN]``, ``pressure [psi]``, ``extension [in]``) or what
instruments write (``Extension (mm)``, ``Load (N)``, ``Pressure_kPa``); the names are mapped by
:data:`lssa.io.tables.VARIABLE_MAP` (``load``, ``fy`` → force; ``displacement``, ``position``,
``crosshead`` → extension; ``p`` → pressure ...). Values come back in the unit system: mm, N,
MPa; a hung mass becomes its weight W = m g [N] in the column ``load``. Metadata (pressure,
load, temperature, specimen ...) come from ``# key: value`` lines before the header, or from
keyword arguments (the CLI's flags), which win.

The kind of test is the ``kind`` argument, else the ``# test:`` metadata line, else guessed from
the columns, by the one guesser every reader asks (:func:`lssa.io.kinds.guess_kind`).

>>> import pathlib, tempfile
>>> path = pathlib.Path(tempfile.mkdtemp()) / "fig5.csv"
>>> _ = path.write_text("# pressure: 18.13 psi\\n# specimen: LSSA-1\\n"
...                     "Position (in),Load (kN)\\n0,0.112\\n0.5,0.060\\n")
>>> test = read_experiment(path)
>>> test.kind, round(float(test.data["pressure"][0]), 4), test.data["extension"].tolist()
('prescribed_extension', 0.125, [0.0, 12.7])
>>> test.data["force"].tolist()
[112.0, 60.0]

The paper's own values are in :mod:`lssa.io.paper`.

References
----------
M. Abboodi, "Analytical and Experimental Force Analysis of a Soft Linear Pneumatic Actuator",
§2.1, §2.3, §3.
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..errors import InputError
from ..units import STANDARD_GRAVITY, UNITS, convert, parse, parse_load
from .columns import unit_kinds
from .kinds import TEST_KEYS, check_kind, declared_kind, guess_kind, resolve_kind
from .record import KINDS, Experiment, TestData
from .tables import Table, read_table

if TYPE_CHECKING:  # pragma: no cover
    pass

__all__ = [
    "KINDS",
    "Experiment",
    "TestData",
    "GuessedKindWarning",
    "read_experiment",
    "read_stiffness",
    "read_cyclic",
    "REGENERATED",
]

#: Label of a curve computed from published constants: it is not a measurement.
REGENERATED = "regenerated from published constants (Table 1), not a measurement"

#: Weight of one tonne, the unit system's mass, under standard gravity: 1000 kg × g. [N/t]
_WEIGHT_PER_TONNE = STANDARD_GRAVITY * convert(1.0, "mass", "kg")


#: Each kind's columns in lssa's own CSV: required, optional, forbidden (their units' kinds from the
#: one vocabulary, :data:`lssa.io.columns.QUANTITIES`).
_COLUMNS = {
    "tensile": ({}, unit_kinds("stretch", "strain", "nominal stress", "extension", "force", "loadcase"), ()),
    "stiffness": (unit_kinds("extension", "force"), {}, ("pressure",)),
    "prescribed_extension": (unit_kinds("extension", "force"), unit_kinds("pressure"), ()),
    "static_load": (unit_kinds("pressure", "force"), unit_kinds("mass", "external load"), ()),
    "cyclic": (unit_kinds("extension", "force"), unit_kinds("time", "pressure"), ()),
}


class GuessedKindWarning(UserWarning):
    """A test's kind was guessed from its columns (no ``# test:`` line, no ``kind`` given)."""


def _file_metadata(path: Path) -> dict[str, str]:
    from .tables import read_preamble

    return read_preamble(path)[0]


def read_experiment(
    path: str | os.PathLike,
    kind: str | None = None,
    *,
    label: str | None = None,
    columns=None,
    specimen=None,
    delimiter: str | None = None,
    decimal: str | None = None,
    sheet=None,
    tolerance=None,
    min_duration: float | None = None,
    **metadata: str,
) -> Experiment:
    """Read one test's CSV file into the unit system.

    Parameters
    ----------
    path : path-like
        The CSV file.
    kind : str, optional
        A key of :data:`KINDS`; default: the file's ``# test:`` line, else guessed from the columns.
    label : str, optional
        Name for legends (default: the file's ``specimen`` metadata, else its name).
    **metadata : str
        Metadata that override the file's ``# key: value`` lines, e.g. ``pressure="125 kPa"``,
        ``load="3.5 kg"``, ``gauge_length="25 mm"``, ``cross_section="24 mm^2"``.
    columns, specimen, delimiter, decimal, sheet, tolerance, min_duration
        Options of :func:`lssa.io.reader.read_test`, which reads every file that is not in
        lssa's own format (an instrument export, an ``.xlsx``, an actuator log: a time and a
        pressure column, whose plateaus become the points, see :mod:`lssa.io.daq`).

    Returns
    -------
    Experiment

    Raises
    ------
    InputError
        Naming file, line and column: missing or duplicated columns, an unknown unit, non-numeric
        or NaN cells, an empty or binary file, a pressure column in a stiffness test, a negative
        extension, a non-positive or (within a load case) decreasing stretch, a missing pressure or
        load, or a pressure that varies within a prescribed-extension file without a column.
    """
    from .reader import is_log, is_plain

    path = Path(path)
    where = str(path)
    options = {
        k: v
        for k, v in dict(
            columns=columns,
            specimen=specimen,
            delimiter=delimiter,
            decimal=decimal,
            sheet=sheet,
            tolerance=tolerance,
            min_duration=min_duration,
        ).items()
        if v not in (None, (), [], {})
    }
    given = {k.replace("-", "_"): str(v) for k, v in metadata.items() if v is not None}
    if kind is not None:
        kind = resolve_kind(kind, where)  # 'uniaxial' is tensile, as in a file (lssa.io.kinds)
    plain = is_plain(path)
    known = {}
    if kind is None and not options and plain:
        known = {**_file_metadata(path), **given}
        if declared_kind(known, where) == "cyclic":  # a cyclic test is read only when said, never guessed
            kind = "cyclic"
    if options or not plain or (kind in (None, "prescribed_extension", "static_load") and is_log(path)):
        return _read_instrument(path, kind, label, metadata, options)
    if kind is None:  # the one kind guesser, as read_test's (lssa.io.kinds.guess_kind)
        kind = declared_kind(known, where)
        if kind is None:
            from .tables import read_preamble

            kind = guess_kind(read_preamble(path)[1], known, where)
            warnings.warn(
                f"{path}: no '# test:' line; read as a {kind} test from its columns (add '# test: {kind}' to say so)",
                GuessedKindWarning,
                stacklevel=2,
            )
    required, optional, forbidden = _COLUMNS[kind]
    table = read_table(
        path, required, optional=optional, forbidden=forbidden, default_units={"stretch": "-", "strain": "-"}
    )
    meta = {**table.metadata, **{k.replace("-", "_"): str(v) for k, v in metadata.items() if v is not None}}
    meta = {k.replace(" ", "_"): v for k, v in meta.items()}
    data = table.data.copy()
    data = _READERS[kind](data, meta, table)
    name = label or meta.get("specimen") or meta.get("label") or path.stem
    data = data.reset_index(drop=True)
    return Experiment(
        kind,
        data,
        meta,
        where,
        str(name),
        table.lines,
        units=_units(data),
        columns={k: _raw(table, k) for k in data if k in table.units},
    )


#: The unit of each column of an experiment's data (the unit system): the vocabulary's columns by the
#: kind of their unit, and the columns the readers add (a hung load, a log's plateaus).
_UNITS = {
    name: ("-" if kind == "dimensionless" else UNITS[kind])
    for name, kind in unit_kinds(
        "extension", "force", "pressure", "time", "stretch", "nominal stress"
    ).items()
} | {
    "load": "N",
    "extension std": "mm",
    "pressure std": "MPa",
    "force std": "N",
    "start": "s",
    "end": "s",
    "samples": "-",
}


def _units(data) -> dict[str, str]:
    return {c: _UNITS[c] for c in data if c in _UNITS}


def read_stiffness(path: str | os.PathLike, **options) -> Experiment:
    """Read an axial stiffness test (Fig. 4) as every command that fits one does.

    :command:`lssa fit-stiffness` and :command:`lssa fem-calibrate` read their file through this:
    :func:`read_experiment` with ``kind="stiffness"``, after checking that a file in lssa's own
    format does not say it is another test (``# test:``) or at a pressure other than zero
    (``# pressure:``).

    Parameters
    ----------
    path : path-like
    **options
        ``columns``, ``specimen``, ``delimiter``, ``decimal``, ``sheet``, ``tolerance``,
        ``min_duration`` of :func:`read_experiment`.

    Returns
    -------
    Experiment
        ``extension`` [mm] and ``force`` [N].
    """
    from .reader import is_plain
    from .tables import read_preamble

    options = {k: v for k, v in options.items() if v not in (None, (), [], {})}
    where = str(path)
    plain = not options and is_plain(path)
    if plain:  # said before the columns are read: a tensile file's columns are not a stiffness test's
        _check_stiffness(*read_preamble(Path(path)), where)
    else:  # an instrument's export: its metadata block and columns, as read_test finds them
        from .reader import check_file_kind, read_layout

        layout = {k: v for k, v in options.items() if k in ("delimiter", "decimal", "sheet")}
        _check_stiffness(read_layout(path, **layout).metadata, (), where)
        check_file_kind(path, "stiffness", "a stiffness fit", **options)
    return read_experiment(path, "stiffness", **options)


def _check_stiffness(said: Mapping[str, str], columns, where: str) -> None:
    """A file that says it is another test (or its columns and metadata do: a sized coupon), or at a pressure
    other than zero, is no stiffness test (lssa.io.kinds.check_kind, as every reader classifies it)."""
    declared = declared_kind(said, where)
    if declared not in (None, "stiffness"):
        key = next((k for k in TEST_KEYS if str(said.get(k) or "").strip()), "test")
        name = {"test": "# test", "kind": "# kind"}.get(key, key)
        fit = {"tensile": "; a tensile test is fitted with lssa fit-material"}.get(declared, "")
        raise InputError(
            f"'{name}: {said[key]}' (a {declared} test): a stiffness polynomial is fitted to a stiffness test "
            f"(zero pressure){fit}",
            where=where,
        )
    if "pressure" in said and parse(said["pressure"], "pressure", where=f"{where}: metadata 'pressure'") != 0:
        raise InputError(
            f"'# pressure: {said['pressure']}': a stiffness test is at zero pressure", where=where
        )
    check_kind("stiffness", columns, said, where, reader="a stiffness fit")


def read_cyclic(
    path: str | os.PathLike, needs: tuple[str, ...] = ("extension", "force"), **options
) -> Experiment:
    """Read a cyclic test (loading and unloading, several cycles) as :command:`lssa fit-hysteresis` does.

    Parameters
    ----------
    path : path-like
    needs : tuple of str
        The columns the caller uses, of ``time``, ``extension``, ``force``, ``pressure``: each
        must be in the file.
    **options
        ``columns``, ``delimiter``, ``decimal``, ``sheet`` of :func:`read_experiment`.

    Returns
    -------
    Experiment
        ``time`` [s], ``extension`` [mm], ``force`` [N], ``pressure`` [MPa] as the file has them,
        the samples in the file's order.
    """
    kinds = unit_kinds("time", "extension", "force", "pressure")
    options = {k: v for k, v in options.items() if v not in (None, (), [], {})}
    from .reader import is_plain

    if options or not is_plain(path):
        test = read_experiment(path, "cyclic", **options)
        check_kind(
            "cyclic", (), test.metadata, str(path), reader="a hysteresis fit"
        )  # says it is another test
        missing = [n for n in needs if n not in test.data]
        if missing:
            have = ", ".join(repr(c) for c in test.columns.values())
            raise InputError(
                f'missing column {missing[0]!r} (columns taken: {have}); name it with --column {missing[0]}="..."',
                where=str(path),
            )
        return test
    table = read_table(
        path, {n: kinds[n] for n in needs}, optional={n: k for n, k in kinds.items() if n not in needs}
    )
    check_kind("cyclic", (), table.metadata, str(path), reader="a hysteresis fit")  # says it is another test
    data = table.data[[c for c in kinds if c in table.data]].reset_index(drop=True)
    meta = {k.replace(" ", "_"): v for k, v in table.metadata.items()}
    return Experiment(
        "cyclic",
        data,
        meta,
        str(path),
        str(meta.get("specimen") or meta.get("label") or Path(path).stem),
        table.lines,
        units=_units(data),
        columns={k: _raw(table, k) for k in data if k in table.units},
    )


def _read_instrument(path: Path, kind, label, metadata, options) -> Experiment:
    """A file as an instrument wrote it, through :func:`lssa.io.reader.read_test`; its notes as warnings."""
    from .reader import ReadingNote, mean_curve, read_test

    where = str(path)
    given = {k.replace("-", "_"): str(v) for k, v in metadata.items() if v is not None}
    test = read_test(path, kind, metadata=given, **options)  # the caller's metadata tell the kind too
    if kind is None and declared_kind(test.metadata) is None:
        warnings.warn(
            f"{path}: read as a {test.kind} test from its columns (--kind to say otherwise)",
            GuessedKindWarning,
            stacklevel=3,
        )
    for note in test.notes:
        warnings.warn(f"{path}: {note}", ReadingNote, stacklevel=3)
    meta = {**test.metadata, **given}
    meta = {k.replace(" ", "_"): v for k, v in meta.items()}
    data = test.data.copy()
    lines = test.lines
    if test.kind == "tensile" and "specimen" in data:
        mean = mean_curve(test)
        warnings.warn(
            f"{path}: {len(test.specimens)} specimens: their mean curve is used ({len(mean)} points)",
            ReadingNote,
            stacklevel=3,
        )
        data, lines = mean[["stretch", "nominal stress"]].copy(), ()
    units = {k: test.units.get(k, "") for k in data}
    table = Table(data, meta, where, units, tuple(lines))
    out = _READERS[test.kind](data.copy(), meta, table)
    if test.series is not None:  # the points' uncertainty and where they came from
        for c in ("extension std", "pressure std", "force std", "start", "end", "samples"):
            if c in data:
                out[c] = data[c].to_numpy()
    name = label or meta.get("specimen") or meta.get("label") or path.stem
    out = out.reset_index(drop=True)
    return Experiment(
        test.kind,
        out,
        meta,
        where,
        str(name),
        tuple(lines),
        units=_units(out),
        columns=dict(test.columns),
        notes=test.notes,
        specimens=test.specimens,
        series=test.series,
        plateaus=test.plateaus,
    )


def _meta_quantity(meta: Mapping[str, str], key: str, kind: str, table: Table) -> float:
    return parse(meta[key], kind, where=f"{table.path}: metadata {key!r}")


def _check_extension(data, table: Table) -> None:
    bad = np.flatnonzero(data["extension"].to_numpy() < 0.0)
    if bad.size:
        row = int(bad[0])
        raise InputError(
            f"extension {data['extension'].iloc[row]:g} mm is negative: the sleeve cannot be folded tighter than at rest",
            where=table.where(row, _raw(table, "extension")),
        )


def _raw(table: Table, name: str) -> str:
    unit = table.units.get(name)
    return f"{name} [{unit}]" if unit else name


def _stiffness(data, meta, table):
    _check_extension(data, table)
    return data[["extension", "force"]]


def _cyclic(data, meta, table):
    """A cyclic test as :command:`lssa fit-hysteresis` reads it: the samples in time order, as they are."""
    if len(data) < 10:
        raise InputError(
            f"a cyclic test needs at least 10 samples (loading and unloading, several cycles), got {len(data)}",
            where=table.path,
        )
    return data[[c for c in ("time", "extension", "force", "pressure") if c in data]]


def _prescribed(data, meta, table):
    _check_extension(data, table)
    if "pressure" not in data:
        if "pressure" not in meta:
            raise InputError(
                "no pressure: give a 'pressure [kPa]' column, a line '# pressure: 125 kPa', or --pressure",
                where=table.path,
            )
        data["pressure"] = _meta_quantity(meta, "pressure", "pressure", table)
    _check_pressure(data, table)
    return data[["extension", "pressure", "force"]]


def _check_pressure(data, table):
    bad = np.flatnonzero(data["pressure"].to_numpy() < 0.0)
    if bad.size:
        raise InputError(
            f"pressure {convert(data['pressure'].iloc[bad[0]], 'pressure', 'kPa'):g} kPa is negative (the model takes gauge pressure >= 0)",
            where=table.where(int(bad[0]), _raw(table, "pressure")),
        )


def _static(data, meta, table):
    _check_pressure(data, table)
    if "mass" in data and "external load" in data:
        raise InputError("both a 'mass' and an 'external load' column; give one", where=table.path)
    if "mass" in data:
        data["load"] = data.pop("mass") * _WEIGHT_PER_TONNE
    elif "external load" in data:
        data["load"] = data.pop("external load")
    else:
        key = next((k for k in ("load", "mass", "weight") if k in meta), None)
        if key is None:
            raise InputError(
                "no load: give a 'mass [kg]' column, a line '# load: 3.5 kg', or --load", where=table.path
            )
        data["load"] = parse_load(meta[key], where=f"{table.path}: metadata {key!r}")
        if data["load"].iloc[0] < 0.0:
            raise InputError(
                f"{meta[key]!r}: the load is negative; a hung load opposes extension, give its size",
                where=f"{table.path}: metadata {key!r}",
            )
    bad = np.flatnonzero(data["load"].to_numpy() < 0.0)
    if bad.size:
        raise InputError(
            "the load is negative; a hung load opposes extension, give its size",
            where=table.where(int(bad[0])),
        )
    return data[["pressure", "load", "force"]]


def _tensile(data, meta, table):
    if "stretch" in data and "strain" in data:
        raise InputError("both a 'stretch' and a 'strain' column; give one", where=table.path)
    if "strain" in data:
        data["stretch"] = 1.0 + data.pop("strain")
    if "stretch" in data:
        if "nominal stress" not in data:
            raise InputError("missing column 'nominal stress' (e.g. 'stress [MPa]')", where=table.path)
    elif {"extension", "force"} <= set(data):
        # the specimen's size in the one vocabulary (lssa.io.kinds.specimen_key) and, where lssa's own CSV
        # gives none, its documented ASTM D638 type IV sizes, said: as read_test and read_tensile_data read it
        from .reader import SpecimenDefaultsWarning, _specimen_from, default_specimen, specimen_defaults_note

        spec, defaulted = default_specimen(_specimen_from(meta, {}, table.path))
        if defaulted:
            warnings.warn(
                f"{table.path}: {specimen_defaults_note(defaulted)}", SpecimenDefaultsWarning, stacklevel=4
            )
        length = spec["gauge_length"]
        area = spec["area"] if "area" in spec else spec["width"] * spec["thickness"]
        if length <= 0 or area <= 0:
            raise InputError("gauge_length and cross_section must be positive", where=table.path)
        data["stretch"] = 1.0 + data.pop("extension") / length
        data["nominal stress"] = data.pop("force") / area
    else:
        raise InputError(
            "missing columns: a tensile test needs 'stretch' (or 'strain') and 'stress', or 'extension' and 'force'",
            where=table.path,
        )
    if "loadcase" not in data:
        data["loadcase"] = meta.get("loadcase", "uniaxial").lower()
    stretch = data["stretch"].to_numpy()
    bad = np.flatnonzero(stretch <= 0.0)
    if bad.size:
        raise InputError(
            f"stretch {stretch[bad[0]]:g} is not positive: a material cannot be compressed to nothing",
            where=table.where(int(bad[0]), "stretch"),
        )
    for case in dict.fromkeys(data["loadcase"]):
        rows = np.flatnonzero(data["loadcase"].to_numpy() == case)
        drop = np.flatnonzero(np.diff(stretch[rows]) < 0.0)
        if drop.size:
            row = int(rows[drop[0] + 1])
            raise InputError(
                f"stretch decreases ({stretch[rows[drop[0]]]:g} -> {stretch[row]:g}) in load case {case!r}: "
                "give the loading curve only (split an unloading branch into its own file)",
                where=table.where(row, "stretch"),
            )
    return data[["loadcase", "stretch", "nominal stress"]]


#: Each kind's own checks and columns, after its file is read (read_experiment and instrument files).
_READERS = {
    "tensile": _tensile,
    "stiffness": _stiffness,
    "prescribed_extension": _prescribed,
    "static_load": _static,
    "cyclic": _cyclic,
}
