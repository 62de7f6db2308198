"""Quantities that :mod:`lssa.units` has no kind for, read through it; and the note a bare number gets.

A sonic conductance (ISO 6358's C, catalogues give dm³/(s·bar)), a viscous damping and a
frequency are read as the ratio of the text to their catalogue unit, a dimensionless number that
:func:`lssa.units.parse` computes, times the catalogue unit in the unit system:

    C [mm³/(s·MPa)] = ("1.5 dm3/(s*bar)" / dm³/(s·bar)) × 1e7      (1 dm³/(s·bar) = 1e6 mm³ / (s · 0.1 MPa))

so that "1.5 dm3/(s*bar)" and a bare 1.5 give the same float. A bare number is read in the
catalogue unit, and a :class:`UnitNote` says so (the command line prints it as
``lssa: note: <where>: read 1.5 as 1.5 dm3/(s*bar) (give a unit to say otherwise)``, as it does for
a bare pressure).

>>> parse_derived("1.5 dm3/(s*bar)", CONDUCTANCE)
15000000.0
>>> parse_derived("20 N*s/m", DAMPING), parse_derived("1 kHz", FREQUENCY)
(0.02, 1000.0)
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

from ..errors import InputError
from ..units import is_bare  # re-exported: the readers of dynamics ask it here

__all__ = [
    "UnitNote",
    "note_bare",
    "is_bare",
    "Derived",
    "CONDUCTANCE",
    "DAMPING",
    "FREQUENCY",
    "parse_derived",
]


class UnitNote(UserWarning):
    """A bare number was read in the documented unit (the CLI prints it as a note on stderr)."""


def note_bare(where: str | None, text, assumed: str) -> None:
    """Warn (:class:`UnitNote`) that `text` at `where` was read as `assumed`."""
    place = f"{where}: " if where else ""
    warnings.warn(UnitNote(f"{place}read {text} as {assumed} (give a unit to say otherwise)"), stacklevel=3)


@dataclass(frozen=True)
class Derived:
    """A quantity read as the ratio of the text to its catalogue `unit`.

    Parameters
    ----------
    name : str
        What it is ("sonic conductance"), for messages.
    unit : str
        Its catalogue unit, as written ("dm3/(s*bar)"): bare numbers are read in it.
    scale : float
        One `unit` in the unit system (1 dm³/(s·bar) = 1e7 mm³/(s·MPa)).
    example : str
        A value as a user writes it, for messages.
    """

    name: str
    unit: str
    scale: float
    example: str


#: Sonic conductance C [mm³/(s·MPa)] of ANR volume: 1 dm³/(s·bar) = 1e6 mm³ / (1 s × 0.1 MPa).
CONDUCTANCE = Derived("sonic conductance", "dm3/(s*bar)", 1e7, "1.5 dm3/(s*bar)")
#: Viscous damping [N·s/mm].
DAMPING = Derived("damping coefficient", "N*s/mm", 1.0, "0.02 N*s/mm")
#: Frequency [Hz] (1/s).
FREQUENCY = Derived("frequency", "Hz", 1.0, "5 Hz")


def parse_derived(text, quantity: Derived, *, where: str | None = None, note: bool = True) -> float:
    """`text` ("1.5 dm3/(s*bar)", "20 N*s/m", or a bare number in ``quantity.unit``) in the unit system.

    Parameters
    ----------
    text : str or float
        A value with a unit, or a bare number (read in ``quantity.unit``; a :class:`UnitNote` says so).
    quantity : Derived
        What is read (:data:`CONDUCTANCE`, :data:`DAMPING`, :data:`FREQUENCY`).
    where : str, optional
        Where the text came from, for messages.
    note : bool
        Warn (:class:`UnitNote`) when a bare number is read in ``quantity.unit``.

    Returns
    -------
    float
        The value in the unit system ([mm³/(s·MPa)], [N·s/mm], [Hz]).
    """
    from ..units import in_unit, misspellings

    if is_bare(text):
        number = float(text)
        if not math.isfinite(number):
            raise InputError(f"{quantity.name} {text!r}: must be a finite number", where=where)
        if note:
            note_bare(where, str(text).strip(), f"{str(text).strip()} {quantity.unit}")
        return number * quantity.scale
    written = str(text).strip()
    try:
        ratio = in_unit(written, quantity.unit)
    except InputError:
        raise InputError(
            f"{written!r} is not a {quantity.name} (e.g. '{quantity.example}'{misspellings(written)})",
            where=where,
        ) from None
    return ratio * quantity.scale
