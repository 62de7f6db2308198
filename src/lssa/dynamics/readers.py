"""Reading the dynamics' inputs as a file or the command line writes them: values with units.

Each reader takes a value as written (a string with a unit, or a TOML number or list), where it
was written (for messages) and the folder a relative path is read from, and returns it in the unit
system. Units are read by :mod:`lssa.units` only. A bare number is read in the reader's unit and
a :class:`~lssa.dynamics.quantities.UnitNote` says so. Readers parse; the ranges are checked by the
objects the values go into (:class:`~lssa.dynamics.Pneumatics`, :class:`~lssa.dynamics.Mechanics`,
:class:`~lssa.dynamics.Valve` ...), each in one place.

A valve is written as its catalogue gives it:

- ``"C=1.5 dm3/(s*bar), b=0.3"`` (ISO 6358; the subsonic index ``m=0.5`` optional),
- ``"Cv=0.35, b=0.3"`` or ``"Kv=0.3, b=0.3"`` (C from Cv, :data:`~lssa.dynamics.valve.CONDUCTANCE_PER_CV`),
- ``"d=1.2 mm, Cd=0.8"`` (an orifice; ``b`` defaults to 0.528).

>>> parse_valve("C=1.5 dm3/(s*bar), b=0.3").conductance
15000000.0
>>> parse_valve("C=1.5 dm3/(s*bar), b=1.3")
Traceback (most recent call last):
...
lssa.errors.InputError: --valve: critical pressure ratio b = 1.3: must be in (0, 1)
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from ..errors import InputError
from .quantities import CONDUCTANCE, DAMPING, FREQUENCY, is_bare, note_bare, parse_derived
from .valve import NOZZLE_CRITICAL_RATIO, Valve

__all__ = ["Reader", "parse_valve", "parse_damping", "READERS"]

#: The constants a valve spec may give.
VALVE_CONSTANTS = ("C", "b", "m", "Cv", "Kv", "d", "Cd")


def _number(text: str, what: str, where: str | None) -> float:
    try:
        value = float(text)
    except ValueError:
        raise InputError(f"{what} = {text!r}: must be a number", where=where) from None
    if not math.isfinite(value):
        raise InputError(f"{what} = {text!r}: must be finite", where=where)
    return value


def parse_valve(text: str | Mapping, *, where: str | None = "--valve", name: str = "") -> Valve:
    """A :class:`Valve` from ``"C=..., b=..."``, ``"Cv=..."``, ``"Kv=..."`` or ``"d=..., Cd=..."`` (or a dict of those).

    Parameters
    ----------
    text : str or mapping
        The spec; C with a unit of conductance (bare numbers in dm³/(s·bar)), d with a length (bare
        numbers in mm), b, m, Cd, Cv and Kv plain numbers.
    where : str, optional
        Where it was written, for messages.
    name : str
        The valve's name (``"valve"``, ``"exhaust"``, ``"leak"``), for the summary.
    """
    from ..units import parse

    if isinstance(text, Mapping):
        items = {str(k).strip(): str(v).strip() for k, v in text.items()}
    else:
        items = {}
        for part in str(text).split(","):
            if not part.strip():
                continue
            key, eq, value = part.partition("=")
            if not eq:
                raise InputError(
                    f"{part.strip()!r}: expected KEY=VALUE ({', '.join(k + '=' for k in VALVE_CONSTANTS)})",
                    where=where,
                )
            items[key.strip()] = value.strip()
    for key in items:
        if key not in VALVE_CONSTANTS:
            raise InputError(
                f"unknown valve constant {key!r} (expected {', '.join(VALVE_CONSTANTS)})", where=where
            )
    kinds = [k for k in ("C", "Cv", "Kv", "d") if k in items]
    if len(kinds) != 1:
        raise InputError(
            f"{text!r}: give exactly one of C=, Cv=, Kv= or d= (an orifice diameter)", where=where
        )
    m = _number(items["m"], "subsonic index m", where) if "m" in items else 0.5
    try:
        if kinds[0] == "d":
            d = parse(items["d"], "length", where=where, default_unit="mm")
            if is_bare(items["d"]):
                note_bare(where, f"d={items['d']}", f"d={items['d']} mm")
            cd = _number(items.get("Cd", "0.8"), "discharge coefficient Cd", where)
            b = (
                _number(items["b"], "critical pressure ratio b", where)
                if "b" in items
                else NOZZLE_CRITICAL_RATIO
            )
            if d < 0:
                raise InputError(f"orifice diameter d = {items['d']}: must not be negative")
            return Valve.from_orifice(d, cd, b, subsonic_index=m, name=name)
        if "Cd" in items:
            raise InputError("Cd= goes with an orifice diameter d=")
        if "b" not in items:
            raise InputError(f"{text!r}: give the critical pressure ratio b= (from the catalogue; ISO 6358)")
        b = _number(items["b"], "critical pressure ratio b", where)
        if kinds[0] == "C":
            c = parse_derived(items["C"], CONDUCTANCE, where=where, note=False)
            if is_bare(items["C"]):
                note_bare(where, f"C={items['C']}", f"C={items['C']} {CONDUCTANCE.unit}")
            if c < 0:
                raise InputError(f"sonic conductance C = {items['C']!r}: must not be negative")
            return Valve(c, b, m, name=name)
        value = _number(items[kinds[0]], kinds[0], where)
        if kinds[0] == "Cv":
            return Valve.from_cv(value, b, subsonic_index=m, name=name)
        return Valve.from_kv(value, b, subsonic_index=m, name=name)
    except InputError as exc:
        if exc.where:
            raise
        raise InputError(str(exc).removeprefix("valve: "), where=where) from None


def parse_damping(text: str | float, *, where: str | None = "--damping") -> float:
    """A viscous damping coefficient ("20 N*s/m", "0.02 N*s/mm"; bare numbers in N·s/mm) in [N·s/mm].

    Parameters
    ----------
    text : str or float
        The coefficient with a unit of force per velocity.
    where : str, optional
        Where it was written, for messages.
    """
    return parse_derived(text, DAMPING, where=where)


@dataclass(frozen=True)
class Reader:
    """How one kind of scenario value is read, and shown.

    Parameters
    ----------
    read : callable
        ``read(value, where, base)``: the value as written, where (for messages), the folder a
        relative path is read from (or None); returns the value in the unit system.
    unit : str
        Bare numbers are read in it and values are shown in it ("" for none).
    scale : float
        One `unit` in the unit system (1 kg = 1e-3 t).
    type : object
        The Python type of the value read (for the Scenario's fields).
    internal : str
        The unit of the value read, in the unit system ("MPa", "t"), for documentation.
    """

    read: Callable[[Any, str, str | None], Any]
    unit: str = ""
    scale: float = 1.0
    type: Any = float
    internal: str = ""

    def show(self, value) -> str:
        """`value` as a file would write it ("0.1 kg", "3/2", "step:0 s", "none")."""
        from .inputs import Command, spec

        if value is None:
            return "none"
        if isinstance(value, Command):
            return spec(value)
        if isinstance(value, tuple):
            return ", ".join(f"{v:g}" for v in value)
        if isinstance(value, float):
            return f"{value / self.scale:g}{' ' + self.unit if self.unit else ''}"
        return str(value)


def _quantity(kind: str, unit: str, internal: str | None = None) -> Reader:
    """A reader of one quantity of :mod:`lssa.units` (bare numbers in `unit`, with a note)."""
    from ..units import UNITS, factor, parse

    spelled = internal or unit

    def read(value, where, base):
        out = parse(value, kind, where=where, default_unit=spelled)
        if is_bare(value):
            note_bare(where, value, f"{value} {unit}")
        return out

    return Reader(read, unit, factor(spelled, kind), internal=UNITS[kind].replace("**", "^"))


def _derived(quantity, internal: str) -> Reader:
    return Reader(
        lambda value, where, base: parse_derived(value, quantity, where=where),
        quantity.unit,
        quantity.scale,
        internal=internal,
    )


def _load(value, where, base) -> float:
    """A force ("10 N") or a hung mass ("1 kg", weighed with g); bare numbers in N. [N]"""
    from ..units import parse, parse_load

    if is_bare(value):
        note_bare(where, value, f"{value} N")
        return parse(value, "force", where=where, default_unit="N")
    return parse_load(value, where=where)


def _valve(name: str) -> Reader:
    return Reader(lambda value, where, base: parse_valve(value, where=where, name=name), type=Valve | None)


def _choice(choices: tuple[str, ...]) -> Reader:
    def read(value, where, base):
        if str(value) not in choices:
            raise InputError(f"{value!r}: expected one of {', '.join(choices)}", where=where)
        return str(value)

    return Reader(read, type=str)


def _index(value, where, base) -> float | tuple[float, float]:
    """A polytropic index: one number, or two (charging, discharging) as a list or 'NC, ND'. [-]"""
    from ..units import parse

    parts = list(value) if isinstance(value, (list, tuple)) else [p.strip() for p in str(value).split(",")]
    if len(parts) not in (1, 2):
        raise InputError(f"{value!r}: one number, or two (charging, discharging)", where=where)
    numbers = tuple(parse(p, "dimensionless", where=where) for p in parts)
    return numbers[0] if len(numbers) == 1 else numbers


def _load_cell(value, where, base):
    """'Y[, K]': a load cell at Y (bare numbers in mm) of stiffness K (bare numbers in N/mm)."""
    from dataclasses import fields

    from ..units import parse
    from .mechanics import LoadCell

    parts = list(value) if isinstance(value, (list, tuple)) else [p.strip() for p in str(value).split(",")]
    if len(parts) not in (1, 2) or not all(str(p).strip() for p in parts):
        raise InputError(
            f"{value!r}: expected 'Y[, K]', a position and a stiffness ('10 mm, 1e4 N/mm')", where=where
        )
    position = parse(parts[0], "length", where=where, default_unit="mm")
    default = next(f.default for f in fields(LoadCell) if f.name == "stiffness")
    stiffness = parse(parts[1], "stiffness", where=where, default_unit="N/mm") if len(parts) > 1 else default
    written = [f"{parts[0]} mm" if is_bare(parts[0]) else str(parts[0])] + [
        f"{p} N/mm" if is_bare(p) else str(p) for p in parts[1:]
    ]
    if any(is_bare(p) for p in parts):
        note_bare(where, value, ", ".join(written))
    try:
        return LoadCell(position, stiffness)
    except InputError as exc:
        raise InputError(str(exc).removeprefix(f"{exc.where}: "), where=where) from None


def _command(value, where, base):
    from .inputs import parse_command

    return parse_command(str(value), where=where, base=base)


def _fit(value, where, base):
    """A hysteresis fit file (``lssa fit-hysteresis -o FIT.toml``) as a force term."""
    import tomllib

    from .hysteresis_forces import from_toml

    path = str(value)
    if base is not None and not os.path.isabs(path):
        path = os.path.join(base, path)
    try:
        with open(path, "rb") as fh:
            data = tomllib.load(fh)
    except FileNotFoundError:
        raise InputError(f"{path!r}: no such file", where=where) from None
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{path!r}: not valid TOML ({exc})", where=where) from None
    return from_toml(data, where=f"{where} ({path})")


def _readers() -> dict[str, Reader]:
    from .chamber import VALVE_KINDS
    from .hysteresis_forces import BoucWenForce, PronyForce
    from .inputs import Command
    from .mechanics import AREAS, LoadCell
    from .simulate import METHODS

    return {
        "pressure": _quantity("pressure", "kPa"),
        "volume": _quantity("volume", "mm^3", "mm**3"),
        "mass": _quantity("mass", "kg"),
        "time": _quantity("time", "s"),
        "damping": _derived(DAMPING, "N*s/mm"),
        "frequency": _derived(FREQUENCY, "Hz"),
        "load": Reader(_load, "N", internal="N"),
        "valve": _valve("valve"),
        "exhaust": _valve("exhaust"),
        "leak": _valve("leak"),
        "valve_kind": _choice(VALVE_KINDS),
        "area": _choice(AREAS),
        "method": _choice(METHODS),
        "index": Reader(_index, type=float | tuple),
        "load_cell": Reader(_load_cell, type=LoadCell | None),
        "command": Reader(_command, type=Command),
        "fit": Reader(_fit, type=BoucWenForce | PronyForce | None),
    }


#: The readers of the scenario's kinds of value, by name.
READERS: Mapping[str, Reader] = _readers()
