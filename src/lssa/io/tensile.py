"""Tensile-test CSV files to :class:`~lssa.materials.LoadCaseData`.

A file has a ``stretch [-]`` or a ``strain [-]`` / ``strain [%]`` column and a
``nominal stress [unit]`` column (any stress unit: MPa, kPa, psi ...), or raw coupon columns
``force [N]`` and ``extension [mm]`` with the specimen in ``# key: value`` lines
(``# gauge length: 25 mm``, ``# width: 6 mm``, ``# thickness: 3.2 mm`` or ``# area: 19.2 mm^2``;
ASTM D638 type IV when absent). A ``loadcase`` column (uniaxial, equibiaxial, planar) holds
several load cases; without it the load case is given by the caller. Columns are read by
:func:`lssa.io.tables.read_table`, so every error names the file, line and column.
"""

from __future__ import annotations

import os
import warnings

import numpy as np

from ..errors import InputError
from ..materials.fitting import LoadCaseData
from ..materials.loadcases import ASTM_D638_TYPE_IV, LOADCASES, check_loadcase, coupon_to_stretch_stress

__all__ = ["read_tensile_data", "read_tensile_specimens", "ReadingNote"]


def read_tensile_data(
    path: str | os.PathLike, loadcase: str | None = None, **options
) -> tuple[LoadCaseData, ...]:
    """Read stretch–stress data, one :class:`LoadCaseData` per load case in the file.

    A file in lssa's own format is read as described above; any other (a tensile machine's
    export, an ``.xlsx``) by :func:`lssa.io.reader.read_test`, whose notes (the columns taken,
    conversions, a failure cut) are issued as :class:`ReadingNote` warnings. Several specimens in
    one file give their mean curve (:func:`read_tensile_specimens` gives each).

    Parameters
    ----------
    path : path-like
        The CSV file.
    loadcase : str, optional
        The load case of a file without a ``loadcase`` column; with one, only its rows of this
        load case are read. An instrument export without one is uniaxial.
    **options
        ``columns``, ``specimen``, ``delimiter``, ``decimal``, ``sheet`` of
        :func:`lssa.io.reader.read_test`.

    Raises
    ------
    InputError
        Missing columns, a unit that is not a stress, an unknown load case, NaN, stretch <= 0,
        stress of the wrong sign (naming file and line).
    """
    from .columns import unit_kinds
    from .tables import read_table

    options = {k: v for k, v in options.items() if v not in (None, (), [], {})}
    from .reader import is_plain

    if options or not is_plain(path):
        specimens = read_tensile_specimens(path, loadcase, **options)
        if len(specimens) == 1:
            return next(iter(specimens.values()))
        return _mean_of(path, specimens)
    where = str(path)
    table = read_table(
        path,
        {},
        optional=unit_kinds("stretch", "strain", "nominal stress", "force", "extension", "loadcase"),
    )
    from .kinds import check_kind
    from .tables import read_preamble

    check_kind("tensile", read_preamble(path)[1], table.metadata, where, reader="a material fit")
    df = {k: np.asarray(v) for k, v in table.columns.items()}  # no pandas: a frame is not needed here
    lines = np.array(table.lines)
    if "stretch" in df:
        stretch = df["stretch"].astype(float)
    elif "strain" in df:
        stretch = 1.0 + df["strain"].astype(float)
    elif "extension" in df and "force" in df:
        from .reader import _specimen_from, default_specimen, specimen_defaults_note

        # the one vocabulary of a specimen's size (lssa.io.kinds.specimen_key), as read_test reads it
        specimen, defaulted = default_specimen(_specimen_from(table.metadata, {}, where))
        if defaulted:
            warnings.warn(
                f"{where}: {specimen_defaults_note(defaulted)}", SpecimenDefaultsWarning, stacklevel=2
            )
        try:
            stretch, stress = coupon_to_stretch_stress(
                df["force"].astype(float),
                df["extension"].astype(float),
                gauge_length=specimen["gauge_length"],
                width=specimen.get("width", ASTM_D638_TYPE_IV["width"]),
                thickness=specimen.get("thickness", ASTM_D638_TYPE_IV["thickness"]),
                area=specimen.get("area"),
            )
        except InputError as exc:
            raise InputError(str(exc), where=where) from None
    else:
        raise InputError(
            "needs a 'stretch [-]' or 'strain [-]' column and a 'nominal stress [MPa]' column, "
            "or 'force [N]' and 'extension [mm]'",
            where=where,
        )
    if "extension" not in df or "stretch" in df or "strain" in df:
        if "nominal stress" not in df:
            raise InputError("missing column 'nominal stress [MPa]' (any stress unit)", where=where)
        stress = df["nominal stress"].astype(float)

    if "loadcase" in df:
        names = []
        for cell, line in zip(df["loadcase"], lines):
            names.append(check_loadcase(cell, where=f"{where}, line {line}, column 'loadcase'"))
        return _by_loadcase(
            np.array(names),
            np.asarray(stretch),
            np.asarray(stress),
            np.asarray(lines),
            loadcase,
            where,
            where,
        )
    if loadcase is None:
        raise InputError("has no 'loadcase' column; give the load case (--case uniaxial)", where=where)
    data = LoadCaseData(
        check_loadcase(loadcase, where="--case"), stretch, stress, source=where, lines=tuple(lines)
    )
    _check_monotonic(stretch, lines, where)
    return (data,)


def _check_monotonic(stretch: np.ndarray, lines: np.ndarray, where: str) -> None:
    """A load case's stretches run one way (loading only): hysteresis loops are not fitted here."""
    signs = np.sign(np.diff(stretch))
    moving = signs[signs != 0]
    if moving.size == 0:
        return
    back = np.flatnonzero(signs == -moving[0])
    if back.size:
        i = int(back[0])
        raise InputError(
            f"line {lines[i + 1]}: stretch turns back ({stretch[i]:g} -> {stretch[i + 1]:g}); "
            "give one loading branch, in order, not a loop",
            where=where,
        )


from .reader import ReadingNote, SpecimenDefaultsWarning  # noqa: E402  (re-exported)


def read_tensile_specimens(
    path: str | os.PathLike, loadcase: str | None = None, **options
) -> dict[str, tuple[LoadCaseData, ...]]:
    """Each specimen of a tensile export: label -> its :class:`LoadCaseData` (see :func:`read_tensile_data`)."""
    from .reader import read_test

    options = {k: v for k, v in options.items() if v not in (None, (), [], {})}
    from .reader import check_file_kind

    check_file_kind(
        path, "tensile", "a material fit", **options
    )  # a file that is another test, as all read it
    test = read_test(path, "tensile", **options)
    where = str(path)
    for note in test.notes:
        warnings.warn(f"{where}: {note}", ReadingNote, stacklevel=2)
    data = test.data
    lines = np.array(test.lines)
    out = {}
    groups = (
        data.groupby("specimen", sort=False).indices
        if "specimen" in data
        else {test.specimens[0]: np.arange(len(data))}
    )
    if "loadcase" not in data and loadcase is None:
        warnings.warn(
            f"{where}: no 'loadcase' column: read as uniaxial (--case to say otherwise)",
            ReadingNote,
            stacklevel=2,
        )
    for label, rows in groups.items():
        rows = np.asarray(rows)
        stretch = data["stretch"].to_numpy(float)[rows]
        stress = data["nominal stress"].to_numpy(float)[rows]
        source = where if len(groups) == 1 else f"{where} ({label})"
        if "loadcase" in data:
            names = np.array(
                [
                    check_loadcase(c, where=f"{where}, line {ln}, column 'loadcase'")
                    for c, ln in zip(data["loadcase"].to_numpy()[rows], lines[rows])
                ]
            )
        else:
            names = np.array([check_loadcase(loadcase or "uniaxial", where="--case")] * rows.size)
        out[str(label)] = _by_loadcase(names, stretch, stress, lines[rows], loadcase, where, source)
    return out


def _by_loadcase(
    names, stretch, stress, lines, loadcase, where: str, source: str
) -> tuple[LoadCaseData, ...]:
    """The rows of each load case (only `loadcase` when given), each checked to load one way."""
    wanted = (
        [check_loadcase(loadcase, where="--case")] if loadcase else [lc for lc in LOADCASES if lc in names]
    )
    sets = []
    for lc in wanted:
        m = names == lc
        if not m.any():
            raise InputError(
                f"no rows of load case {lc!r} (the file has {', '.join(sorted(set(names)))})", where=where
            )
        _check_monotonic(stretch[m], lines[m], where)
        sets.append(LoadCaseData(lc, stretch[m], stress[m], source=source, lines=tuple(lines[m])))
    return tuple(sets)


def _mean_of(path, specimens: dict) -> tuple[LoadCaseData, ...]:
    """The mean curve of several specimens, per load case (points on a common stretch grid)."""
    import pandas as pd

    from .reader import TestData, mean_curve

    out = []
    cases = dict.fromkeys(d.loadcase for sets in specimens.values() for d in sets)
    for lc in cases:
        frames = [
            pd.DataFrame({"stretch": d.stretch, "nominal stress": d.stress, "specimen": label})
            for label, sets in specimens.items()
            for d in sets
            if d.loadcase == lc
        ]
        test = TestData("tensile", pd.concat(frames, ignore_index=True), source=str(path))
        mean = mean_curve(test)
        warnings.warn(
            f"{path}: {len(frames)} specimens: their mean {lc} curve is fitted ({len(mean)} points, "
            f"stretch {mean['stretch'].iloc[0]:.4g}-{mean['stretch'].iloc[-1]:.4g}, the range every specimen reaches)",
            ReadingNote,
            stacklevel=3,
        )
        out.append(
            LoadCaseData(
                lc,
                mean["stretch"].to_numpy(),
                mean["nominal stress"].to_numpy(),
                source=f"{path} (mean of {len(frames)} specimens)",
            )
        )
    return tuple(out)
