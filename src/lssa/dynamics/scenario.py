"""A run through the valve as one frozen :class:`Scenario`, made from one table of keys.

Every setting of a simulation — the supply, the valves, the chamber, the cap, the command, the
integrator — is a key of :data:`KEYS`: its kind of value (:data:`~lssa.dynamics.readers.READERS`:
how it is read, its unit, bare numbers in that unit with a note), its default and what it means.
A default is stated once: the library's own where one exists (a field of
:class:`~lssa.dynamics.Pneumatics` or :class:`~lssa.dynamics.Mechanics`, an argument of
:func:`~lssa.dynamics.simulate`), else here.

The same keys are read from three places, each over the one before (:meth:`Scenario.read`):

1. a design file's ``[pneumatics]`` table (:meth:`Layer.from_table`),
2. a scenario file, a TOML file of keys (:meth:`Layer.from_file`; ``examples/step-125kPa.toml``),
3. ``--set KEY=VALUE`` on the command line (:meth:`Layer.from_settings`).

An unknown key is an error that names the close ones. A value that does not read is one line
naming where it was written (the file and key, or ``--set KEY``) and the value; so is a value the
objects it goes into refuse (a polytropic index 1.8, a negative mass), and a chamber with no
volume (``dead_volume``). Optional keys take ``"none"``. Relative paths (a ``csv:`` command, a
hysteresis fit) are read from the folder of the file that names them.

>>> s = Scenario.read(Layer.from_settings(["supply=125 kPa", "valve=C=1 dm3/(s*bar), b=0.3", "mass=0.1 kg"]))
>>> s.supply, s.mass, s.valve_kind, s.duration          # [MPa], [t], -, [s]
(0.125, 0.0001, '3/2', 1.0)
>>> s.where("supply"), s.where("duration")
('--set supply', 'duration (default 1 s)')
>>> Layer.from_settings(["suply=125 kPa"])
Traceback (most recent call last):
...
lssa.errors.InputError: --set: unknown key 'suply' (did you mean supply?)
"""

from __future__ import annotations

import difflib
import inspect
import os
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import MISSING, dataclass, field, fields, make_dataclass
from types import MappingProxyType, UnionType
from typing import Any

from ..errors import InputError
from .chamber import Pneumatics
from .inputs import Step
from .mechanics import AREAS, Load, LoadCell, Mechanics, SleeveForce
from .readers import READERS
from .simulate import METHODS, System, check_run, simulate

__all__ = ["Key", "KEYS", "REQUIRED", "Layer", "Scenario"]


class _Required:
    def __repr__(self) -> str:
        return "REQUIRED"


#: The default of a key that has none: a scenario must set it.
REQUIRED = _Required()


def _field_default(cls, name: str):
    """The default of field `name` of the dataclass `cls`, where the library states it."""
    f = next(f for f in fields(cls) if f.name == name)
    return f.default_factory() if f.default is MISSING else f.default


def _argument_default(function, name: str):
    """The default of argument `name` of `function`, where the library states it."""
    return inspect.signature(function).parameters[name].default


@dataclass(frozen=True)
class Key:
    """One key of a scenario.

    Parameters
    ----------
    name : str
        As written in files and after ``--set``.
    kind : str
        A name of :data:`~lssa.dynamics.readers.READERS`: how the value is read, its unit.
    default : object
        The value in the unit system where nothing sets it; :data:`REQUIRED` for none.
    help : str
        What it means.
    """

    name: str
    kind: str
    default: Any
    help: str

    @property
    def reader(self):
        """The :class:`~lssa.dynamics.readers.Reader` of its kind."""
        return READERS[self.kind]

    @property
    def optional(self) -> bool:
        """True where "none" unsets it (its default is None)."""
        return self.default is None

    def shown_default(self) -> str:
        """The default as a file writes it ("0.1 kg"; "required")."""
        return "required" if self.default is REQUIRED else self.reader.show(self.default)


#: The one table of keys (name -> Key), in the order the help lists them.
KEYS: Mapping[str, Key] = MappingProxyType(
    {
        k.name: k
        for k in (
            Key("supply", "pressure", REQUIRED, "supply gauge pressure (the regulator's setting)"),
            Key(
                "valve",
                "valve",
                REQUIRED,
                "supply-side valve: 'C=1.5 dm3/(s*bar), b=0.3[, m=0.5]' (ISO 6358: sonic conductance, "
                "critical pressure ratio, subsonic index), 'Cv=0.35, b=0.3', 'Kv=0.3, b=0.3' or 'd=1.2 mm, Cd=0.8' (an orifice)",
            ),
            Key(
                "exhaust_valve",
                "exhaust",
                _field_default(Pneumatics, "exhaust_valve"),
                "exhaust-side valve, as valve (none: the supply side's)",
            ),
            Key(
                "valve_kind",
                "valve_kind",
                _field_default(Pneumatics, "kind"),
                "3/2 on/off, 5/3 closed centre, or proportional 3/2 (the command is the opening 0-1)",
            ),
            Key(
                "dead_volume",
                "volume",
                _field_default(Pneumatics, "dead_volume"),
                "tube and ports, beside the sleeve's chamber",
            ),
            Key(
                "polytropic_index",
                "index",
                _field_default(Pneumatics, "polytropic_index"),
                "1 isothermal ... 1.4 adiabatic, or 'NC, ND' (charging, discharging)",
            ),
            Key("leakage", "leak", _field_default(Pneumatics, "leakage"), "a leak to atmosphere, as valve"),
            Key("mass", "mass", 1e-4, "moving mass: cap, fixture, payload"),  # 0.1 kg
            Key("damping", "damping", _field_default(Mechanics, "damping"), "viscous damping of the cap"),
            Key(
                "load",
                "load",
                _field_default(Load, "force"),
                "constant load against extension: a force, or a hung mass weighed with g",
            ),
            Key(
                "load_cell",
                "load_cell",
                _field_default(Mechanics, "load_cell"),
                f"'Y[, K]': a load cell the cap meets at Y, of stiffness K ({_field_default(LoadCell, 'stiffness'):g} N/mm if not given)",
            ),
            Key(
                "area",
                "area",
                _field_default(SleeveForce, "area"),
                "pressure area: paper (Eq. 14's A1 + A2 - A3) or virtual_work (dV/dy)",
            ),
            Key(
                "hysteresis",
                "fit",
                None,
                "the material's hysteresis: a Bouc-Wen or Prony fit file (lssa fit-hysteresis -o)",
            ),
            Key(
                "command",
                "command",
                Step(),
                "valve command: step:T[,LEVEL], ramp:T0,T1[,LEVEL], sine:F[,AMPLITUDE[,OFFSET]], "
                "chirp:F0,F1,T, pwm:F,DUTY[,START] or csv:FILE (time [s], command [-])",
            ),
            Key("duration", "time", 1.0, "simulated time"),
            Key(
                "output_rate",
                "frequency",
                _argument_default(simulate, "output_rate"),
                "output samples per second",
            ),
            Key(
                "method",
                "method",
                _argument_default(simulate, "method"),
                "integrator: LSODA, BDF or Radau of solve_ivp (restarted at each contact), or odeint (the same ODE, faster for PWM)",
            ),
        )
    }
)

#: Library fields whose scenario key has another name (an InputError's `where` -> the key).
_FIELD_KEYS = {"supply_pressure": "supply", "kind": "valve_kind", "material": "hysteresis"}


def _unknown(name: str, origin: str) -> InputError:
    close = difflib.get_close_matches(name, list(KEYS), n=3, cutoff=0.6)
    close += [k for k in KEYS if k not in close and len(name) > 2 and name in k]  # 'rate' for output_rate
    hint = f"did you mean {' or '.join(close)}?" if close else f"the keys are {', '.join(KEYS)}"
    return InputError(f"unknown key {name!r} ({hint})", where=origin)


@dataclass(frozen=True)
class Layer:
    """The keys one source sets, as written: a design's ``[pneumatics]`` table, a scenario file, ``--set``.

    Parameters
    ----------
    values : mapping
        Key -> value as written (a string with a unit, a TOML number or list).
    where : mapping
        Key -> where it was written ("run.toml: supply", "--set supply"), for messages.
    origin : str
        The source, for an unknown key ("run.toml", "--set").
    base : str, optional
        The folder relative paths are read from (a file's); the working directory if None.
    """

    values: Mapping[str, Any]
    where: Mapping[str, str]
    origin: str
    base: str | None = None

    def __post_init__(self) -> None:
        for name in self.values:
            if name not in KEYS:
                raise _unknown(name, self.origin)
        object.__setattr__(self, "values", MappingProxyType(dict(self.values)))
        object.__setattr__(
            self, "where", MappingProxyType({k: self.where.get(k, f"{self.origin} {k}") for k in self.values})
        )

    @classmethod
    def from_table(
        cls, table: Mapping[str, Any], origin: str, *, base: str | os.PathLike | None = None
    ) -> "Layer":
        """A design file's ``[pneumatics]`` table (parsed TOML); `origin` as ``"sleeve.toml: [pneumatics]"``."""
        return cls(
            dict(table),
            {k: f"{origin} {k}" for k in table},
            origin,
            None if base is None else os.fspath(base),
        )

    @classmethod
    def from_file(cls, path: str | os.PathLike) -> "Layer":
        """A scenario file: a TOML file of keys (relative paths in it are read from its folder)."""
        import tomllib

        where = os.fspath(path)
        try:
            with open(path, "rb") as fh:
                data = tomllib.load(fh)
        except FileNotFoundError:
            raise InputError("no such scenario file", where=where) from None
        except IsADirectoryError:
            raise InputError("a directory, not a scenario file", where=where) from None
        except tomllib.TOMLDecodeError as exc:
            raise InputError(f"not valid TOML ({exc})", where=where) from None
        return cls(data, {k: f"{where}: {k}" for k in data}, where, os.path.dirname(os.path.abspath(where)))

    @classmethod
    def from_settings(cls, settings: Iterable[str], *, option: str = "--set") -> "Layer":
        """``KEY=VALUE`` strings (the first ``=`` splits; a later one with the same key wins)."""
        values = {}
        for text in settings:
            name, eq, value = str(text).partition("=")
            if not eq or not name.strip():
                raise InputError(f"{text!r}: expected KEY=VALUE, e.g. 'supply=125 kPa'", where=option)
            values[name.strip()] = value.strip()
        return cls(values, {k: f"{option} {k}" for k in values}, option)

    @classmethod
    def from_options(cls, given: Sequence[tuple[str, Any, str]]) -> "Layer":
        """(key, value, option) triples: values given under options of their own (``--supply``)."""
        return cls(
            {k: v for k, v, _ in given}, {k: o for k, _, o in given}, ", ".join(o for _, _, o in given)
        )


def _is_none(value) -> bool:
    return isinstance(value, str) and value.strip().lower() == "none"


class _ScenarioMethods:
    """What a :class:`Scenario` does (its fields come from :data:`KEYS`)."""

    def __post_init__(self) -> None:
        for key in KEYS.values():
            if key.default is REQUIRED and getattr(self, key.name) is None:
                raise InputError(
                    f"not set: give it in a scenario file, the design's [pneumatics] table or with --set {key.name}=VALUE",
                    where=key.name,
                )
        for name, choices in (("area", AREAS), ("method", METHODS)):
            if getattr(self, name) not in choices:
                raise InputError(
                    f"{getattr(self, name)!r}: expected one of {', '.join(choices)}", where=self.where(name)
                )
        self._checked(self.pneumatics)
        self._checked(self.mechanics)
        self._checked(check_run, self.duration, self.output_rate)

    @classmethod
    def read(cls, *layers: Layer) -> "Scenario":
        """The scenario the `layers` set, each over the ones before it; the rest at their defaults.

        Parameters
        ----------
        *layers : Layer
            In order of precedence, lowest first (design table, scenario file, ``--set``).
        """
        values, sources = {}, {}
        for name, key in KEYS.items():
            layer = next((layer for layer in reversed(layers) if name in layer.values), None)
            if layer is None:
                continue
            written, where = layer.values[name], layer.where[name]
            values[name] = (
                None if key.optional and _is_none(written) else key.reader.read(written, where, layer.base)
            )
            sources[name] = where
        return cls(**values, sources=sources)

    def where(self, name: str) -> str:
        """Where key `name` was set ("run.toml: supply"), or that it is at its default."""
        if name in self.sources:
            return self.sources[name]
        key = KEYS[name]
        return f"{name} (default {key.shown_default()})" if getattr(self, name) == key.default else name

    def _checked(self, build, *args):
        """``build(*args)``, its InputError named by the key it is about and where that was set."""
        try:
            return build(*args)
        except InputError as exc:
            name = _FIELD_KEYS.get(exc.where, exc.where)
            if name not in KEYS:
                raise
            message = str(exc).removeprefix(f"{exc.where}: ")
            raise InputError(message, where=self.where(name)) from None

    def pneumatics(self) -> Pneumatics:
        """Supply, valves, chamber and leak as a :class:`~lssa.dynamics.Pneumatics`."""
        return Pneumatics(
            self.supply,
            self.valve,
            self.exhaust_valve,
            self.valve_kind,
            self.dead_volume,
            self.polytropic_index,
            leakage=self.leakage,
        )

    def mechanics(self) -> Mechanics:
        """Mass, damping, load, load cell and hysteresis as a :class:`~lssa.dynamics.Mechanics`."""
        return Mechanics(
            self.mass,
            self.damping,
            Load(self.load),
            self.load_cell,
            material=(self.hysteresis,) if self.hysteresis is not None else (),
        )

    def system(self, actuator) -> System:
        """The :class:`~lssa.dynamics.System` of `actuator` (an :class:`lssa.Actuator`) in this scenario.

        Raises
        ------
        InputError
            Where the chamber holds no air (no volume at a stop), naming where ``dead_volume`` was set.
        """
        return self._checked(
            lambda: System.from_actuator(actuator, self.pneumatics(), self.mechanics(), area=self.area)
        )

    def run(self, actuator, *, progress=None):
        """Simulate `actuator` in this scenario (:func:`~lssa.dynamics.simulate`): its command, for its
        duration, at its output rate, with its method.

        Parameters
        ----------
        actuator : lssa.Actuator
        progress : callable, optional
            Called with the fraction of the duration done.

        Returns
        -------
        SimulationResult
        """
        return simulate(
            self.system(actuator),
            self.command,
            self.duration,
            output_rate=self.output_rate,
            method=self.method,
            progress=progress,
        )


def _docstring() -> str:
    lines = [
        "A simulation's settings, one field per key of :data:`KEYS`, in the unit system.",
        "",
        "Made by :meth:`read` from layers of keys as written (a design's ``[pneumatics]`` table, a",
        "scenario file, ``--set``), or directly from values in the unit system. Frozen; ``sources``",
        "says where each key that was set came from (for messages).",
        "",
        "Parameters",
        "----------",
    ]
    for key in KEYS.values():
        reader = key.reader
        unit = f" [{reader.internal}]" if reader.internal else ""
        bare = f"; bare numbers in {reader.unit}" if reader.unit else ""
        default = "required" if key.default is REQUIRED else f"default {key.shown_default()}"
        kind = getattr(reader.type, "__name__", None) if not isinstance(reader.type, UnionType) else None
        kind = kind or str(reader.type).replace("lssa.dynamics.valve.", "").replace(
            "lssa.dynamics.mechanics.", ""
        ).replace("lssa.dynamics.hysteresis_forces.", "")
        lines += [f"{key.name} : {kind}", f"    {key.help[0].upper()}{key.help[1:]}.{unit} ({default}{bare})"]
    lines += ["sources : mapping", "    Key -> where it was set.", ""]
    return "\n".join(lines)


Scenario = make_dataclass(
    "Scenario",
    [
        (key.name, key.reader.type, field(default=None if key.default is REQUIRED else key.default))
        for key in KEYS.values()
    ]
    + [("sources", Mapping, field(default_factory=dict, compare=False, repr=False))],
    bases=(_ScenarioMethods,),
    frozen=True,
    namespace={"__doc__": _docstring(), "__module__": __name__},
)
