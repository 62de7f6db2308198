"""The one vocabulary of test-file columns, and the one parser of their header cells.

Every reader of test data (:func:`lssa.read_test`, :func:`lssa.io.experiments.read_experiment`,
:func:`lssa.io.tables.read_table`, the tensile readers) recognises a column through this module:
:data:`NAMES` lists what each quantity is called by instruments and people, and
:func:`parse_header` splits a header cell into its name, its unit and the channel some instruments
name in parentheses (Instron Bluehill's ``Tensile strain (Extension)``).

>>> recognise("Engineering Stress"), recognise("True Strain"), recognise("Standard force")
('stress', 'strain:true', 'force')
>>> recognise("Eng. strain"), recognise("Crosshead displacement"), recognise("Temperature") is None
('strain', 'extension', True)
>>> h = parse_header("Tensile strain (Extension)")
>>> h.name, h.unit, h.channel, h.key
('Tensile strain', None, 'Extension', 'strain')
>>> parse_header("Load (N)").unit, parse_header("Pressure_kPa").unit, parse_header("Strain [mm]").key
('N', 'kPa', 'extension')

This module imports nothing else of :mod:`lssa.io` (the layout finder, :mod:`lssa.io.sniff`,
imports it; never the other way round).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache

__all__ = [
    "Quantity",
    "QUANTITIES",
    "NAMES",
    "UNIT_KINDS",
    "unit_kinds",
    "unit_factor",
    "KEYS",
    "LSSA_NAMES",
    "OPTION_KEYS",
    "Header",
    "parse_header",
    "split_header",
    "recognise",
    "normal",
    "is_unit",
    "STRAIN_UNITS",
    "METADATA_LINE",
]


@dataclass(frozen=True)
class Quantity:
    """One quantity of the vocabulary: what a test-file column measures.

    Attributes
    ----------
    key : str
        The reader's key (``'stress'``, ``'strain:true'``): a key of :data:`NAMES`.
    name : str
        lssa's name of the column (``'nominal stress'``), in :func:`lssa.io.tables.read_table`'s tables,
        :data:`lssa.io.tables.VARIABLE_MAP` and ``Experiment.data``.
    kind : str
        The kind of its unit: a key of :data:`lssa.units.UNITS`, or ``'text'`` for words (a load case).
    options : tuple of str
        The keys of ``--column KEY=HEADER`` that name it.
    spellings : tuple of str
        What instruments and people call it (normalised: lower case, one space, no dots).
    """

    key: str
    name: str
    kind: str
    options: tuple[str, ...]
    spellings: tuple[str, ...]


def _q(key: str, kind: str, spellings: tuple[str, ...], *, name: str | None = None, options=None) -> Quantity:
    return Quantity(key, name or key, kind, tuple(options or (key.replace(" ", "_"),)), spellings)


#: The one vocabulary of test-file columns: quantity key -> :class:`Quantity` (its name in lssa's
#: tables, the kind of its unit, its ``--column`` keys, its spellings). Every other table of names
#: (:data:`NAMES`, :data:`LSSA_NAMES`, :data:`UNIT_KINDS`, :data:`OPTION_KEYS`,
#: :data:`lssa.io.tables.VARIABLE_MAP`) is a view of this one.
QUANTITIES: dict[str, Quantity] = {
    q.key: q
    for q in (
        _q(
            "time",
            "time",
            ("time", "t", "test time", "elapsed time", "zeit", "running time", "timestamp", "prüfzeit"),
        ),
        _q(
            "extension",
            "length",
            (
                "extension",
                "displacement",
                "elongation",
                "position",
                "deflection",
                "crosshead",
                "crosshead displacement",
                "crosshead extension",
                "crosshead travel",
                "standard travel",
                "travel",
                "y",
                "tensile extension",
                "deformation",
                "weg",
                "stroke",
                "grip separation change",
                "standardweg",
                "traversenweg",
                "verlängerung",
            ),
            options=("extension", "displacement"),
        ),
        _q(
            "force",
            "force",
            (
                "force",
                "load",
                "fy",
                "standard force",
                "tensile load",
                "tensile force",
                "force y",
                "kraft",
                "standardkraft",
                "load cell",
                "actuator force",
                "blocked force",
                "prüfkraft",
            ),
            options=("force", "load"),
        ),
        _q(
            "pressure",
            "pressure",
            (
                "pressure",
                "p",
                "supply pressure",
                "chamber pressure",
                "gauge pressure",
                "druck",
                "input pressure",
            ),
        ),
        _q(
            "strain",
            "dimensionless",
            (
                "strain",
                "engineering strain",
                "nominal strain",
                "tensile strain",
                "eng strain",
                "strain engineering",
                "dehnung",
                "nominal tensile strain",
                "nominelle dehnung",
            ),
        ),
        _q(
            "strain:true",
            "dimensionless",
            (
                "true strain",
                "logarithmic strain",
                "log strain",
                "hencky strain",
                "true tensile strain",
                "wahre dehnung",
            ),
            name="true strain",
            options=("true_strain",),
        ),
        _q(
            "stress",
            "stress",
            (
                "stress",
                "engineering stress",
                "nominal stress",
                "tensile stress",
                "eng stress",
                "stress engineering",
                "spannung",
                "nominal tensile stress",
                "first piola kirchhoff stress",
            ),
            name="nominal stress",
        ),
        _q(
            "stress:true",
            "stress",
            ("true stress", "cauchy stress", "true tensile stress", "wahre spannung"),
            name="true stress",
            options=("true_stress",),
        ),
        _q("stretch", "dimensionless", ("stretch", "lambda", "stretch ratio", "λ", "stretch [-]")),
        _q("mass", "mass", ("mass", "hung mass")),
        _q("external load", "force", ("external load", "hung load", "weight")),
        _q("loadcase", "text", ("loadcase", "load case")),
    )
}

#: Spellings (normalised: lower case, one space, no dots) of what each column measures.
NAMES: dict[str, tuple[str, ...]] = {key: q.spellings for key, q in QUANTITIES.items()}

#: The name of each quantity in lssa's tables and data frames (``lssa.io.tables``, ``Experiment.data``).
LSSA_NAMES: dict[str, str] = {key: q.name for key, q in QUANTITIES.items()}

#: The kind of each quantity's unit (a key of :data:`lssa.units.UNITS`, or ``'text'``), by key and
#: by lssa's name (``'nominal stress'``, ``'true strain'``) alike.
UNIT_KINDS: dict[str, str] = {q.name: q.kind for q in QUANTITIES.values()} | {
    key: q.kind for key, q in QUANTITIES.items()
}

#: The keys of ``--column KEY=HEADER`` and the quantity each names.
OPTION_KEYS: dict[str, str] = {option: key for key, q in QUANTITIES.items() for option in q.options}

KEYS = tuple(NAMES)

#: Units of a dimensionless strain, and their factor to a fraction.
STRAIN_UNITS: dict[str, float] = {"%": 0.01, "-": 1.0, "1": 1.0, "mm/mm": 1.0, "m/m": 1.0, "in/in": 1.0}

_LOOKUP = {name: key for key, names in NAMES.items() for name in names}
_LOOKUP.update({LSSA_NAMES[key]: key for key in NAMES})  # lssa's own names ('nominal stress', 'true strain')
#: A metadata line of lssa's own CSV, ``# key: value``, as both readers read it (the key normalised
#: with :func:`normal`).
METADATA_LINE = re.compile(r"^#\s*(?P<key>[A-Za-z][A-Za-z0-9_ -]{0,40}?)\s*:\s*(?P<value>.*)$")
_TRAILING = re.compile(r"^(?P<name>.*?)\s*(?P<open>[\[(])(?P<inner>[^\[\]()]*)[\])]\s*$")
_SUFFIX = re.compile(r"^(?P<name>.*?)_(?P<unit>[A-Za-z%]+[0-9]*)$")  # Pressure_kPa
_UNITISH = re.compile(r"^[A-Za-zµμ°%/*^0-9. ²³-]+$")
_LENGTHS = {"mm", "cm", "m", "in", "inch", "µm", "um", "μm"}


def normal(name: str) -> str:
    """A name in lower case, ``_`` and ``.`` and runs of spaces read as one space."""
    name = name.replace("_", " ").replace(".", " ").replace("\ufeff", "").lower()
    return " ".join(name.split())


@lru_cache(maxsize=512)
def is_unit(text: str) -> bool:
    """Whether `text` is a unit (through :func:`lssa.units.is_unit`; ``%``, ``-``, ``mm/mm`` too)."""
    text = text.strip()
    if not text:
        return False
    if text in STRAIN_UNITS:
        return True
    if not _UNITISH.match(text):
        return False
    from ..units import is_unit as _is_unit

    return _is_unit(text)


@dataclass(frozen=True)
class Header:
    """A header cell, parsed.

    Attributes
    ----------
    text : str
        The cell as written (stripped).
    name : str
        The name without its unit and channel (``'Tensile strain'``).
    unit : str or None
        The unit written in the cell (brackets, parentheses, or ``Name_unit``).
    channel : str or None
        A parenthesised word that is not a unit (``'Extension'`` in ``Tensile strain (Extension)``).
    key : str or None
        What the column measures (a key of :data:`NAMES`), or None for a column lssa does not use.
    """

    text: str
    name: str
    unit: str | None
    channel: str | None
    key: str | None

    @property
    def column(self) -> str:
        """lssa's name of the column (``'nominal stress'``), or the normalised name of one lssa does not use."""
        return LSSA_NAMES[self.key] if self.key else normal(self.name)


def _is_channel(inner: str) -> bool:
    if is_unit(inner):
        return False
    return _LOOKUP.get(normal(inner)) is not None or len(inner) > 6 or " " in inner.strip()


def split_header(text: str) -> tuple[str, str | None]:
    """``'Load (N)'`` -> ``('Load', 'N')``; ``'force [kN]'`` -> ``('force', 'kN')``; no unit: None.

    A parenthesised word that is not a unit is a channel, not a unit (see :func:`parse_header`).

    >>> split_header("Engineering Stress (MPa)"), split_header("Time"), split_header("Tensile strain (Extension)")
    (('Engineering Stress', 'MPa'), ('Time', None), ('Tensile strain', None))
    """
    header = parse_header(text, recognise_key=False)
    return header.name, header.unit


def parse_header(text: str, unit: str | None = None, *, recognise_key: bool = True) -> Header:
    """Split a header cell into name, unit and channel, and recognise what it measures.

    Parameters
    ----------
    text : str
        The cell: ``name [unit]``, ``Name (unit)``, ``Name (channel)``, ``Name (channel) (unit)`` or
        ``Name_unit``.
    unit : str, optional
        The column's unit from elsewhere (a units row): a strain whose unit is a length is an
        extension (testXpert writes ``Strain`` in mm).
    """
    raw = text.strip().lstrip("\ufeff")
    name, found, channel = raw, None, None
    for _ in range(2):  # a unit and a channel, each at most once, the unit last
        match = _TRAILING.match(name)
        if not match or not match["name"].strip():
            break
        inner = match["inner"].strip()
        if found is None and (match["open"] == "[" or not _is_channel(inner)):
            found = inner or None
        elif channel is None and match["open"] == "(" and _is_channel(inner):
            channel = inner
        else:
            break
        name = match["name"].strip()
    if found is None and channel is None:
        match = _SUFFIX.match(name)
        if match and _LOOKUP.get(normal(match["name"])) is not None:
            name, found = match["name"], match["unit"]
    key = None
    if recognise_key:
        key = _LOOKUP.get(normal(name))
        measured = unit or found
        if key in {"strain", "strain:true"} and measured and measured.strip().lower() in _LENGTHS:
            key = "extension"
    return Header(raw, name, found, channel, key)


def recognise(header: str, unit: str | None = None) -> str | None:
    """What a column measures (a key of :data:`NAMES`), or None for a column lssa does not use.

    Parameters
    ----------
    header : str
        The header cell; a unit in brackets or parentheses is ignored here.
    unit : str, optional
        The column's unit: a strain in a length unit is an extension.
    """
    return parse_header(header, unit).key


def unit_kinds(*names: str) -> dict[str, str]:
    """The kind of unit of each column named (lssa's names or keys), from :data:`QUANTITIES`.

    >>> unit_kinds("extension", "force", "nominal stress", "loadcase")
    {'extension': 'length', 'force': 'force', 'nominal stress': 'stress', 'loadcase': 'text'}
    """
    return {name: UNIT_KINDS[name] for name in names}


def unit_factor(unit: str, kind: str) -> float:
    """The factor from `unit` to the unit system for a column of `kind` (a strain's ``%``, ``mm/mm`` too).

    Raises :class:`~lssa.InputError` (without a place: the reader names it) for a unit not of `kind`.

    >>> unit_factor("%", "dimensionless"), unit_factor("kN", "force"), unit_factor("psi", "stress") > 0
    (0.01, 1000.0, True)
    """
    from ..units import factor

    if kind == "dimensionless":
        scale = STRAIN_UNITS.get(unit.strip())
        if scale is not None:
            return scale
    return factor(unit, kind)
