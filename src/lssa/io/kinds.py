"""The one kind guesser: which of the paper's tests a file holds (issue 26, item 2).

Every reader of a test (:func:`lssa.read_test`, :func:`lssa.io.experiments.read_experiment`,
:func:`lssa.io.experiments.read_stiffness`) and so every command that reads one (compare,
calibrate, plot, report, fit-stiffness, fem-calibrate, fit-material, extract) tells the kind of
a file by :func:`guess_kind`, so that all classify it alike:

1. a kind the caller gives (``--case``);
2. else the file's declaration, ``# test: KIND`` (or an instrument's ``Test``, ``Kind``,
   ``Type of test`` line): a key of :data:`~lssa.io.record.KINDS`, or a name of
   :data:`KIND_ALIASES` (``uniaxial`` → ``tensile``, ``pull-to-failure`` → ``tensile`` ...).
   A declaration that names no kind is refused (a load case other than uniaxial too: it
   belongs in a ``loadcase`` column), never passed over;
3. else the columns: a strain, stretch or stress column → ``tensile``; a pressure column with a
   hung load (a ``mass`` or ``external load`` column, or a ``load`` line) → ``static_load``,
   without one → ``prescribed_extension`` with an extension column, else ``static_load``; a
   pressure only in the metadata with an extension column → ``prescribed_extension``; an
   extension and a force with a coupon's size in the metadata (a gauge length, a cross-section,
   or a width and a thickness) → ``tensile``; an extension → ``stiffness``. A ``cyclic`` test is
   never guessed: it is declared.

>>> guess_kind({"extension", "force"}, {"test": "Uniaxial"})
'tensile'
>>> guess_kind({"extension", "force", "pressure", "mass"}, {})
'static_load'
>>> guess_kind({"extension", "force"}, {"pressure": "125 kPa"})
'prescribed_extension'
>>> guess_kind({"extension", "force"}, {"gauge length": "25 mm", "cross section": "24 mm^2"})
'tensile'
>>> guess_kind({"extension", "force"}, {"wall thickness": "1.2 mm"})
'stiffness'

This module imports only :mod:`lssa.io.record` and :mod:`lssa.io.columns` of :mod:`lssa.io`.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping

from ..errors import InputError
from .columns import LSSA_NAMES
from .record import KINDS, kind_name

__all__ = [
    "KIND_ALIASES",
    "TEST_KEYS",
    "guess_kind",
    "declared_kind",
    "resolve_kind",
    "check_kind",
    "specimen_key",
]

#: Other names of the kinds of test (in :func:`~lssa.io.record.kind_name`'s form): name -> key of KINDS.
#: ``uniaxial`` is the load case of a tensile coupon (``examples/coupon.csv`` says ``# test: uniaxial``).
KIND_ALIASES: dict[str, str] = {
    "uniaxial": "tensile",
    "uniaxial_tension": "tensile",
    "uniaxial_tensile": "tensile",
    "tension": "tensile",
    "tensile_test": "tensile",
    "pull": "tensile",
    "pull_to_failure": "tensile",
    "coupon": "tensile",
    "axial_stiffness": "stiffness",
    "stiffness_test": "stiffness",
    "prescribed_extension_test": "prescribed_extension",
    "static_load_test": "static_load",
    "hung_load": "static_load",
    "hysteresis": "cyclic",
    "cyclic_test": "cyclic",
    "cyclic_loading": "cyclic",
}

#: Words of a longer declaration that name a kind ('Tensile ISO 527', 'Pull-to-failure'): word -> kind.
_WORDS = {
    "tensile": "tensile",
    "pull": "tensile",
    "uniaxial": "tensile",
    "stiffness": "stiffness",
    "cyclic": "cyclic",
}

#: Load cases of a tensile test other than uniaxial: a declaration naming one is refused (where it goes: a column).
_LOADCASES = ("equibiaxial", "biaxial", "planar", "pure_shear")

#: The metadata keys (lower case) that declare a test's kind, first found first.
TEST_KEYS = ("test", "kind", "type of test")


def resolve_kind(text: str, where: str | None = None, *, key: str | None = None) -> str:
    """A kind of test as written (``'Uniaxial'``, ``static-load``, ``Pull-to-failure``) as a key of KINDS.

    `key` is the metadata key that said it (for the message), None for a kind the caller gives.
    Raises :class:`~lssa.InputError` for a name of no kind (a load case other than uniaxial too).

    >>> resolve_kind("Prescribed extension"), resolve_kind("uniaxial"), resolve_kind("Pull-to-failure")
    ('prescribed_extension', 'tensile', 'tensile')
    """
    name = kind_name(str(text))
    if name in KINDS:
        return name
    if name in KIND_ALIASES:
        return KIND_ALIASES[name]
    words = [w for w in re.split(r"[^a-z]+", name.replace("_", " ")) if w]
    said = f"'# {key}: {str(text).strip()}'" if key else f"kind {str(text).strip()!r}"
    if name in _LOADCASES or any(w in _LOADCASES for w in words):
        raise InputError(
            f"{said} is a load case, not a kind of test: write '# test: tensile' and give "
            "the load case in a 'loadcase' column (or --case for fit-material)",
            where=where,
        )
    kinds = {_WORDS[w] for w in words if w in _WORDS}
    if key and len(kinds) == 1:  # a longer declaration ('Tensile ISO 527'); a given kind is a name
        return kinds.pop()
    raise InputError(
        f"{said} is not a kind of test lssa reads (expected one of {', '.join(KINDS)}; 'uniaxial' is read "
        "as tensile)" + ("; correct the line, or give the kind (--case)" if key else ""),
        where=where,
    )


def declared_kind(metadata: Mapping[str, str], where: str | None = None) -> str | None:
    """The kind the metadata declare (``test``, ``kind`` or ``type of test``), or None; see :func:`resolve_kind`."""
    for key in TEST_KEYS:
        for k in (key, key.replace(" ", "_")):
            value = metadata.get(k)
            if value is not None and str(value).strip():
                return resolve_kind(value, where, key=key)
    return None


def guess_kind(columns: Iterable[str], metadata: Mapping[str, str], where: str | None = None) -> str:
    """The kind of test a file holds: its declaration, else its columns (see the module's note).

    Parameters
    ----------
    columns : iterable of str
        The quantities of the file's columns: keys of :data:`lssa.io.columns.QUANTITIES`
        (``'strain:true'``) or lssa's names (``'true strain'``, ``'nominal stress'``).
    metadata : mapping
        The file's metadata and the caller's (``pressure``, ``load``, ``gauge length`` ...).
    where : str, optional
        The file, for messages.

    Raises
    ------
    InputError
        A declaration that names no kind, or columns that tell none.
    """
    declared = declared_kind(metadata, where)
    if declared is not None:
        return declared
    have = {_KEY_OF.get(c, c) for c in columns}
    if have & {"strain", "strain:true", "stress", "stress:true", "stretch"}:
        return "tensile"
    meta = {str(k).replace("_", " ").lower(): v for k, v in metadata.items()}
    if "pressure" in have:  # force against pressure (Fig. 6) under a hung load, else at prescribed extensions
        hung = {"mass", "external load"} & have or any(k in meta for k in ("load", "mass", "weight"))
        return "prescribed_extension" if "extension" in have and not hung else "static_load"
    if "pressure" in meta and "extension" in have:  # one pressure, the extensions prescribed (Fig. 5)
        return "prescribed_extension"
    if {"extension", "force"} <= have and _coupon_sized(meta):
        return "tensile"
    if "extension" in have:
        return "stiffness"
    raise InputError(
        "cannot tell which test this is from its columns; add a line '# test: KIND' or give --case "
        f"(KIND one of {', '.join(KINDS)})",
        where=where,
    )


def check_kind(
    kind: str, columns: Iterable[str], metadata: Mapping[str, str], where: str | None, *, reader: str
) -> None:
    """Refuse a file that is another kind of test than `kind`, the one `reader` (a command) reads.

    Another kind is one the file declares (``# test:``), or one its columns and metadata tell
    (:func:`guess_kind`) other than the weakest guess, a stiffness test from an extension and a
    force alone (which a coupon in lssa's own CSV also is); a zero-pressure prescribed-extension
    file is a stiffness test (its pressure is checked by the stiffness reader).
    """
    other = declared_kind(metadata, where)
    said = other is not None
    if other is None:
        try:
            other = guess_kind(columns, metadata, where)
        except InputError:
            return
        if other == "stiffness" or (kind == "stiffness" and other == "prescribed_extension"):
            return
    if other == kind:
        return
    found = [(k, metadata.get(k) or metadata.get(k.replace(" ", "_"))) for k in TEST_KEYS]
    key, value = next(((k, v) for k, v in found if str(v or "").strip()), (None, None))
    why = f"'# {key}: {value}' makes" if said and key else "its columns and metadata make"
    use = {
        "tensile": "lssa fit-material",
        "stiffness": "lssa fit-stiffness",
        "cyclic": "lssa fit-hysteresis",
    }.get(other, "lssa compare or lssa calibrate")
    raise InputError(
        f"{why} it a {other} test, and {reader} reads a {kind} test; read it with {use}"
        + ("" if said else f", or say '# test: {kind}' if it is one"),
        where=where,
    )


def _coupon_sized(metadata: Mapping[str, str]) -> bool:
    """Whether the metadata give a tensile coupon's size: a gauge length, a cross-section, or a width and a thickness.

    (A thickness alone, a sleeve's wall thickness, does not make an actuator test a coupon.)
    """
    sizes = {specimen_key(k) for k, v in metadata.items() if str(v).strip()}
    return bool({"gauge_length", "area"} & sizes) or {"width", "thickness"} <= sizes


#: lssa's name of a column -> its quantity key ('true strain' -> 'strain:true').
_KEY_OF = {name: key for key, name in LSSA_NAMES.items()}

#: Symbols of a specimen's size as testXpert and ISO 6892 / ISO 527 write them (a0 thickness, b0 width,
#: S0 cross-section, L0 gauge length), each a word of a header key ('Probenbreite b0').
_SPECIMEN_SYMBOLS = {
    "a0": "thickness",
    "b0": "width",
    "s0": "area",
    "l0": "gauge_length",
    "lo": "gauge_length",
}
#: German words of a specimen's size (testXpert II 'Probenbreite', 'Probendicke', 'Anfangsquerschnitt',
#: 'Anfangsmesslänge'), as parts of a key.
_SPECIMEN_GERMAN = (
    ("dicke", "thickness"),
    ("breite", "width"),
    ("querschnitt", "area"),
    ("messlänge", "gauge_length"),
)


def specimen_key(key: str) -> str | None:
    """What a metadata key gives of a tensile specimen's size (width, thickness, area, gauge_length), or None.

    >>> specimen_key("Gauge length"), specimen_key("cross_section"), specimen_key("Probenbreite b0")
    ('gauge_length', 'area', 'width')
    """
    k = str(key).replace("_", " ").strip().lower()
    if "thickness" in k:
        return "thickness"
    if "width" in k:
        return "width"
    if "cross section" in k or "cross-section" in k or k in {"area", "specimen area", "cross sectional area"}:
        return "area"
    if any(
        w in k for w in ("gauge length", "gage length", "gauge", "initial length", "specimen length")
    ) or k in {"length", "l0", "lo"}:
        return "gauge_length"
    for word, name in _SPECIMEN_GERMAN:
        if word in k:
            return name
    for word in k.split():
        if word in _SPECIMEN_SYMBOLS:
            return _SPECIMEN_SYMBOLS[word]
    return None
