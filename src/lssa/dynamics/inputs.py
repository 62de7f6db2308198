"""Valve commands in time: step, ramp, sine, chirp, PWM, or a table of commands from a CSV file.

A command ``u(t)`` is what the valve is told: for an on/off 3/2 valve 1 (supply) or 0 (exhaust),
for a 5/3 closed-centre valve 1, 0 (hold) or -1, for a proportional valve the opening 0-1.
Each command also lists its *breakpoints*, the times where it jumps or kinks, so that the
integrator restarts there instead of stepping blindly over a discontinuity.

>>> Step(0.1)(np.array([0.0, 0.1, 0.2])).tolist()
[0.0, 1.0, 1.0]
>>> PWM(10.0, 0.25).breakpoints(0.0, 0.2)
[0.0, 0.025, 0.1, 0.125]
>>> parse_command("pwm:5Hz,0.5").duty
0.5
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from ..errors import InputError

__all__ = [
    "Command",
    "Step",
    "Ramp",
    "Sine",
    "Chirp",
    "PWM",
    "Table",
    "SPELLINGS",
    "parse_command",
    "read_commands",
    "spec",
]


class Command:
    """Base class: ``command(t)`` gives u(t) [-]; :meth:`breakpoints` the jumps and kinks [s]."""

    #: True where u holds its value from one breakpoint to the next (a step, a PWM, a table):
    #: the simulation then opens the valve once per segment instead of at every evaluation.
    piecewise_constant = False
    #: The period of a command that repeats (a sine, a PWM) [s]; None for one that does not.
    period: float | None = None

    def __call__(self, t: ArrayLike) -> np.ndarray:  # pragma: no cover - abstract
        raise NotImplementedError

    def value(self, t: float) -> float:
        """u at one time t [s] (scalar fast path)."""
        return float(self(np.asarray(t, dtype=float)))

    def breakpoints(self, start: float, stop: float) -> list[float]:
        """Times in [start, stop) where u jumps or kinks. [s]"""
        return []


@dataclass(frozen=True)
class Step(Command):
    """u = `initial` before `time` [s], `level` from then on."""

    piecewise_constant = True

    time: float = 0.0
    level: float = 1.0
    initial: float = 0.0

    def __call__(self, t):
        return np.where(np.asarray(t) >= self.time, self.level, self.initial).astype(float)

    def value(self, t: float) -> float:
        return self.level if t >= self.time else self.initial

    def breakpoints(self, start, stop):
        return [self.time] if start <= self.time < stop else []


@dataclass(frozen=True)
class Ramp(Command):
    """u rises linearly from `initial` at `start` [s] to `level` at `stop` [s]."""

    start: float = 0.0
    stop: float = 1.0
    level: float = 1.0
    initial: float = 0.0

    def __post_init__(self):
        if not self.stop > self.start:
            raise InputError(f"ramp: end {self.stop:g} s must come after start {self.start:g} s")

    def __call__(self, t):
        s = np.clip((np.asarray(t, dtype=float) - self.start) / (self.stop - self.start), 0.0, 1.0)
        return self.initial + (self.level - self.initial) * s

    def value(self, t: float) -> float:
        s = min(max((t - self.start) / (self.stop - self.start), 0.0), 1.0)
        return self.initial + (self.level - self.initial) * s

    def breakpoints(self, start, stop):
        return [b for b in (self.start, self.stop) if start <= b < stop]


@dataclass(frozen=True)
class Sine(Command):
    """u = offset + amplitude sin(2π f (t - start)) from `start` [s] (offset before). f [Hz]."""

    frequency: float
    amplitude: float = 0.5
    offset: float = 0.5
    start: float = 0.0

    def __post_init__(self):
        if not self.frequency > 0:
            raise InputError(f"sine: frequency {self.frequency:g} Hz must be positive")

    @property
    def period(self) -> float:
        """1/f. [s]"""
        return 1.0 / self.frequency

    def __call__(self, t):
        t = np.asarray(t, dtype=float)
        return np.where(
            t >= self.start,
            self.offset + self.amplitude * np.sin(2 * np.pi * self.frequency * (t - self.start)),
            self.offset,
        )

    def value(self, t: float) -> float:
        if t < self.start:
            return self.offset
        return self.offset + self.amplitude * math.sin(2 * math.pi * self.frequency * (t - self.start))

    def breakpoints(self, start, stop):
        return [self.start] if start <= self.start < stop else []


@dataclass(frozen=True)
class Chirp(Command):
    """A linear sweep from `f0` to `f1` [Hz] over `duration` [s]: u = offset + amplitude sin φ(t)."""

    f0: float
    f1: float
    duration: float
    amplitude: float = 0.5
    offset: float = 0.5

    def __post_init__(self):
        if not (self.f0 > 0 and self.f1 > 0 and self.duration > 0):
            raise InputError(
                f"chirp: frequencies {self.f0:g}, {self.f1:g} Hz and duration {self.duration:g} s must be positive"
            )

    def phase(self, t):
        t = np.clip(np.asarray(t, dtype=float), 0.0, self.duration)
        return 2 * np.pi * (self.f0 * t + 0.5 * (self.f1 - self.f0) / self.duration * t**2)

    def frequency_at(self, t):
        """Instantaneous frequency [Hz]."""
        return (
            self.f0
            + (self.f1 - self.f0) * np.clip(np.asarray(t, dtype=float), 0, self.duration) / self.duration
        )

    def __call__(self, t):
        return self.offset + self.amplitude * np.sin(self.phase(t))

    def value(self, t: float) -> float:
        return float(self(t))


@dataclass(frozen=True)
class PWM(Command):
    """On/off at `frequency` [Hz] with `duty` (0-1) from `start` [s]: u = `level` for the first
    duty·period of each period, 0 otherwise."""

    piecewise_constant = True

    frequency: float
    duty: float = 0.5
    start: float = 0.0
    level: float = 1.0

    def __post_init__(self):
        if not self.frequency > 0:
            raise InputError(f"pwm: frequency {self.frequency:g} Hz must be positive")
        if not 0.0 <= self.duty <= 1.0:
            raise InputError(f"pwm: duty {self.duty:g} must be in [0, 1]")

    @property
    def period(self) -> float:
        """1/f. [s]"""
        return 1.0 / self.frequency

    def __call__(self, t):
        t = np.asarray(t, dtype=float)
        phase = np.mod(t - self.start, self.period) / self.period
        # a tolerance so that a breakpoint computed as k·T/... sits in the right half
        on = (t >= self.start) & (phase < self.duty - 1e-9)
        return np.where(on, self.level, 0.0)

    def value(self, t: float) -> float:
        if t < self.start:
            return 0.0
        phase = math.fmod(t - self.start, self.period) / self.period
        return self.level if phase < self.duty - 1e-9 else 0.0

    def breakpoints(self, start, stop):
        out = []
        k = max(0, math.floor((start - self.start) / self.period))
        while True:
            t_on = self.start + k * self.period
            if t_on >= stop:
                break
            for b in (t_on, t_on + self.duty * self.period):
                if start <= b < stop and (not out or b > out[-1] + 1e-12):
                    out.append(round(b, 12))
            k += 1
        return out


@dataclass(frozen=True)
class Table(Command):
    """Commands held from each time to the next (zero-order hold), e.g. from a CSV log.

    Parameters
    ----------
    time : array_like
        Strictly increasing. [s]
    command : array_like
        u at each time. [-]
    """

    piecewise_constant = True
    time: tuple = field(default=())
    command: tuple = field(default=())

    def __post_init__(self):
        t = np.asarray(self.time, dtype=float)
        u = np.asarray(self.command, dtype=float)
        if t.ndim != 1 or t.shape != u.shape or len(t) == 0:
            raise InputError(
                "command table: time and command must be equal-length lists of at least one value"
            )
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(u))):
            raise InputError("command table: times and commands must be finite numbers")
        bad = np.nonzero(np.diff(t) <= 0)[0]
        if len(bad):
            i = int(bad[0]) + 1
            raise InputError(
                f"command table: time goes back or repeats at row {i + 1}: {t[i]:g} s after {t[i - 1]:g} s"
            )
        object.__setattr__(self, "time", tuple(t.tolist()))
        object.__setattr__(self, "command", tuple(u.tolist()))

    def __call__(self, t):
        tt = np.asarray(self.time)
        i = np.searchsorted(tt, np.asarray(t, dtype=float), side="right") - 1
        return np.where(i >= 0, np.asarray(self.command)[np.clip(i, 0, None)], 0.0)

    def value(self, t: float) -> float:
        import bisect

        i = bisect.bisect_right(self.time, t) - 1
        return self.command[i] if i >= 0 else 0.0

    def breakpoints(self, start, stop):
        return [t for t in self.time if start <= t < stop]


def read_commands(path: str | os.PathLike) -> Table:
    """A command table from a CSV file with columns ``time [s]`` and ``command [-]`` (or ``command``).

    Lines starting with ``#`` are comments. Times must increase strictly; the error names the
    file and the row.
    """
    import pandas as pd

    where = os.fspath(path)
    try:
        frame = pd.read_csv(path, comment="#", skipinitialspace=True)
    except FileNotFoundError:
        raise InputError("no such command file", where=where) from None
    except Exception as exc:  # pandas' parser errors
        raise InputError(f"cannot read the command table ({str(exc).splitlines()[0]})", where=where) from None
    columns = {c.strip().lower(): c for c in frame.columns}
    tcol = next((columns[c] for c in columns if c.startswith("time")), None)
    ucol = next((columns[c] for c in columns if c.startswith("command") or c.startswith("opening")), None)
    if tcol is None or ucol is None:
        raise InputError(
            f"expected columns 'time [s]' and 'command [-]', found {', '.join(map(str, frame.columns))}",
            where=where,
        )
    factor = {"[s]": 1.0, "[ms]": 1e-3}.get(tcol.strip()[4:].strip() or "[s]")
    if factor is None:
        raise InputError(f"column {tcol!r}: give the time in [s] or [ms]", where=where)
    try:
        t = pd.to_numeric(frame[tcol]).to_numpy(float) * factor
        u = pd.to_numeric(frame[ucol]).to_numpy(float)
    except (ValueError, TypeError) as exc:
        raise InputError(f"not a number in the command table ({exc})", where=where) from None
    try:
        return Table(tuple(t), tuple(u))
    except InputError as exc:
        raise InputError(str(exc), where=where) from None


#: The commands' CLI spellings: name -> (class, its arguments in order as (field, unit), how many
#: are required). A unit "s" is a time, "Hz" a frequency (bare numbers are read in them, with a
#: note), "" a plain number [-].
SPELLINGS: dict[str, tuple[type, tuple[tuple[str, str], ...], int]] = {
    "step": (Step, (("time", "s"), ("level", "")), 0),
    "ramp": (Ramp, (("start", "s"), ("stop", "s"), ("level", "")), 2),
    "sine": (Sine, (("frequency", "Hz"), ("amplitude", ""), ("offset", "")), 1),
    "chirp": (Chirp, (("f0", "Hz"), ("f1", "Hz"), ("duration", "s")), 3),
    "pwm": (PWM, (("frequency", "Hz"), ("duty", ""), ("start", "s")), 2),
}


def spec(command: Command) -> str:
    """The CLI spelling of `command` (:func:`parse_command` reads it back), or its repr where it
    has none (a table, a step from a non-zero initial command).

    >>> spec(Step(0.05)), spec(PWM(5.0, 0.5))
    ('step:0.05 s', 'pwm:5 Hz,0.5')
    """
    for name, (cls, arguments, required) in SPELLINGS.items():
        if type(command) is cls:
            values = [getattr(command, f) for f, _ in arguments]
            defaults = [getattr(cls, f, None) for f, _ in arguments]
            if isinstance(command, Step) and command.initial != 0.0:
                break
            n = len(values)
            while n > max(required, 1) and values[n - 1] == defaults[n - 1]:
                n -= 1
            return f"{name}:" + ",".join(
                f"{_shortest(v)}{' ' + u if u else ''}" for v, (_, u) in zip(values[:n], arguments)
            )
    return repr(command)


def _shortest(value: float) -> str:
    """The shortest decimal that reads back as `value` ('0.05', '1000')."""
    text = repr(float(value))
    return text[:-2] if text.endswith(".0") else text


def parse_command(text: str, *, where: str = "--command", base=None) -> Command:
    """A command from its CLI spelling.

    ``step:T[,LEVEL]``, ``ramp:T0,T1[,LEVEL]``, ``sine:F[,AMPLITUDE[,OFFSET]]``,
    ``chirp:F0,F1,DURATION``, ``pwm:F,DUTY[,START]``, or ``csv:PATH`` (a file of ``time [s]``,
    ``command [-]``). Times take units ("0.1s", "100ms"; bare numbers are seconds), frequencies
    "Hz" (bare numbers are Hz); a :class:`~lssa.dynamics.quantities.UnitNote` says where a bare
    number was read in its unit.

    Parameters
    ----------
    text : str
        The spelling (:data:`SPELLINGS`).
    where : str
        Where it came from, for messages.
    base : path-like, optional
        The folder a relative ``csv:`` path is read from (a scenario file's); the working
        directory by default.
    """
    from ..units import parse
    from .quantities import FREQUENCY, is_bare, note_bare, parse_derived

    kind, _, rest = str(text).partition(":")
    kind = kind.strip().lower()
    if kind == "csv":
        path = rest.strip()
        if base is not None and not os.path.isabs(path):
            path = os.path.join(base, path)
        return read_commands(path)
    if kind not in SPELLINGS:
        raise InputError(f"{text!r}: expected step:, ramp:, sine:, chirp:, pwm: or csv:", where=where)
    cls, arguments, required = SPELLINGS[kind]
    args = [a.strip() for a in rest.split(",")] if rest.strip() else []
    if len(args) < required:
        raise InputError(f"{text!r}: too few values for {kind} (it takes {_usage(kind)})", where=where)
    if len(args) > len(arguments):
        raise InputError(f"{text!r}: too many values for {kind} (it takes {_usage(kind)})", where=where)
    values, written, bare = [], [], False
    for a, (_, unit) in zip(args, arguments):
        try:
            if unit == "Hz":
                value = parse_derived(a, FREQUENCY, note=False)
            elif unit == "s":
                value = parse(a, "time", default_unit="s")
            else:
                value = parse(a, "dimensionless")
        except InputError as exc:
            raise InputError(f"{text!r}: {exc}", where=where) from None
        values.append(value)
        if unit and is_bare(a):
            bare = True
            written.append(f"{a} {unit}")
        else:
            written.append(a)
    try:
        command = cls(*values)
    except InputError as exc:
        raise InputError(f"{text!r}: {exc}", where=where) from None
    if bare:
        note_bare(where, text, f"{kind}:" + ",".join(written))
    return command


def _usage(kind: str) -> str:
    _, arguments, required = SPELLINGS[kind]
    names = [f.upper() for f, _ in arguments]
    out = ",".join(names[:required])
    for name in names[required:]:
        out += f"[,{name}" if out else f"[{name}"
    return f"{kind}:{out}" + "]" * (len(names) - required)
