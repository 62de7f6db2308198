"""Valve, chamber and cap in time: the ODE, its integration with events, and the result.

The state is ``[p, M, y, v, M_supply, M_exhaust, W]``: the chamber's absolute pressure [MPa] and
air mass [t], the cap's extension [mm] and velocity [mm/s], and three running totals: the air
taken from the supply and sent to the exhaust (leak included) [t], and the work of the gauge
pressure on the walls ``W = ∫ (p - p_atm) dV`` [N·mm]. The chamber follows
:mod:`lssa.dynamics.chamber`, the cap :mod:`lssa.dynamics.mechanics`.

Integration: a solver of :func:`scipy.integrate.solve_ivp` with a stiff-capable method (LSODA by
default: near equilibrium the laminar valve branch makes the pressure's time constant tens of
microseconds while the cap moves over tens of milliseconds), stepped by solve_ivp's own loop
(:func:`_integrate`: the same steps, events located alike, less overhead per step), restarted at
each jump of the command (its breakpoints) and at each event: the cap reaching an end stop (it stops there, inelastically, and
is held until the net force turns), and the cap touching or leaving a load cell. A failure of
the integrator ends the run with ``success = False`` and a message saying at what time and why;
what was computed up to then is kept, and is never presented as a finished run.

>>> import lssa
>>> from lssa.dynamics import System, Valve, Pneumatics, Mechanics, Step, simulate
>>> system = System.from_actuator(lssa.load_actuator("paper"),
...     Pneumatics(0.2, Valve(1.5e7, 0.3)), Mechanics(1e-3))
>>> run = simulate(system, Step(0.01), 0.3)
>>> run.success, round(convert(float(run.pressure[-1]), "pressure", "kPa"), 1)   # near the 200 kPa supply
(True, 198.6)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import InputError
from ..units import convert
from .chamber import Pneumatics, openings
from .inputs import Command
from .mechanics import ForceTable, Mechanics, SleeveForce
from .valve import ANR_DENSITY, GAS_CONSTANT, HEAT_RATIO, _laminar_coefficients, flow_scalar

__all__ = ["METHODS", "System", "SimulationResult", "StepMetrics", "check_run", "simulate", "step_metrics"]

#: Penetration over which an end stop's damping grows to critical (continuity at contact). [mm]
STOP_DEPTH = 0.01
#: cp of air in the unit system [mm²/(s²·K)] (γ R / (γ - 1))
HEAT_CAPACITY = HEAT_RATIO * GAS_CONSTANT / (HEAT_RATIO - 1.0)
#: The solvers of :func:`scipy.integrate.solve_ivp` that `simulate` steps (by their names there)
_METHODS = ("LSODA", "BDF", "Radau", "RK45", "RK23", "DOP853")
#: Every integrator `simulate` takes: those of solve_ivp, and scipy's odeint
METHODS = (*_METHODS, "odeint")


@dataclass(frozen=True)
class System:
    """Everything a simulation needs: the sleeve's force and volume, the pneumatics, the mechanics.

    Parameters
    ----------
    force_model : SleeveForce or ForceTable
        Fy(P, y), V(y) and dV/dy.
    pneumatics : Pneumatics
    mechanics : Mechanics
    name : str

    Raises
    ------
    InputError
        Where the chamber's volume (the sleeve's and the dead volume) is not positive at a stop
        (flat folds at rest, sin θ0 = 0, and no dead volume): a chamber that holds no air.
    """

    force_model: SleeveForce | ForceTable
    pneumatics: Pneumatics
    mechanics: Mechanics
    name: str = ""

    def __post_init__(self) -> None:
        # The chamber must hold air wherever the cap can be: its volume is smallest at a stop (the
        # sleeve's V(y) is 0 only at rest with flat folds, sin θ0 = 0). An InputError whose
        # `where` is the Pneumatics field that fixes it (a Scenario names the key's source).
        dead = self.pneumatics.dead_volume
        for y in dict.fromkeys(self.stops):
            volume = self.volume(y)
            if not volume > 0:
                raise InputError(
                    f"chamber volume {volume:g} mm3 at y = {y:g} mm (sleeve {volume - dead:g} mm3 + dead volume {dead:g} mm3): "
                    "must be positive (give a dead volume: the tube and ports)",
                    where="dead_volume",
                )

    @classmethod
    def from_actuator(
        cls, actuator, pneumatics: Pneumatics, mechanics: Mechanics, *, area: str = "paper"
    ) -> "System":
        """From an :class:`lssa.Actuator` (the paper's or a calibrated design)."""
        return cls(
            SleeveForce.from_actuator(actuator, area), pneumatics, mechanics, getattr(actuator, "name", "")
        )

    @property
    def stops(self) -> tuple[float, float]:
        """(lower, upper) end stops. [mm]"""
        m = self.mechanics
        upper = m.upper_stop if m.upper_stop is not None else self.force_model.stroke
        return m.lower_stop, min(upper, self.force_model.stroke)

    def volume(self, y: float) -> float:
        """Chamber volume with the dead volume. [mm³]"""
        return self.pneumatics.dead_volume + self.force_model.volume(y)


@dataclass(frozen=True)
class StepMetrics:
    """Rise time (10-90 %), settling time (2 % band), overshoot of a step response.

    Attributes
    ----------
    rise_time, settling_time : float
        [s] from the step; NaN where the signal does not get there.
    overshoot : float
        (peak - final) / (final - initial). [%]
    initial, final : float
        The signal before the step and at the end.
    """

    rise_time: float
    settling_time: float
    overshoot: float
    initial: float
    final: float


def step_metrics(time, signal, step_time: float = 0.0, *, band: float = 0.02) -> StepMetrics:
    """:class:`StepMetrics` of `signal` (any unit) after a step at `step_time` [s].

    The final value is the last sample; the run should be long enough to settle.

    >>> t = np.linspace(0, 30, 30001)
    >>> m = step_metrics(t, 1 - np.exp(-t))   # first order, τ = 1 s: rise ln 9, settling ln 50 [s]
    >>> round(m.rise_time, 3), round(m.settling_time, 2)
    (2.197, 3.91)
    """
    t = np.asarray(time, dtype=float)
    x = np.asarray(signal, dtype=float)
    before = x[t <= step_time]
    x0 = float(before[-1]) if len(before) else float(x[0])
    x1 = float(x[-1])
    after = t >= step_time
    ta, xa = t[after], x[after]
    span = x1 - x0
    if len(ta) < 2 or span == 0 or not np.isfinite(span):
        return StepMetrics(math.nan, math.nan, math.nan, x0, x1)
    s = (xa - x0) / span

    def crossing(level: float) -> float:
        i = np.nonzero(s >= level)[0]
        if not len(i):
            return math.nan
        k = int(i[0])
        if k == 0:
            return float(ta[0])
        return float(ta[k - 1] + (level - s[k - 1]) / (s[k] - s[k - 1]) * (ta[k] - ta[k - 1]))

    rise = crossing(0.9) - crossing(0.1)
    outside = np.nonzero(np.abs(s - 1.0) > band)[0]
    if not len(outside):
        settling = 0.0
    elif outside[-1] == len(s) - 1:
        settling = math.nan
    else:
        k = int(outside[-1])
        # interpolate where |s - 1| enters the band
        e0, e1 = abs(s[k] - 1.0), abs(s[k + 1] - 1.0)
        frac = (e0 - band) / (e0 - e1) if e0 != e1 else 1.0
        settling = float(ta[k] + frac * (ta[k + 1] - ta[k]) - step_time)
    overshoot = float(max(np.max(s) - 1.0, 0.0) * 100.0)
    return StepMetrics(float(rise), settling, overshoot, x0, x1)


@dataclass(frozen=True)
class SimulationResult:
    """A run in time. Arrays at the output times; pressures gauge.

    Attributes
    ----------
    time : numpy.ndarray
        [s]
    pressure : numpy.ndarray
        Gauge pressure in the chamber. [MPa]
    temperature : numpy.ndarray
        Chamber air temperature. [K]
    extension, velocity : numpy.ndarray
        y [mm], dy/dt [mm/s].
    force : numpy.ndarray
        The actuator's net force Fy(P, y), less the material's hysteresis force if any. [N]
    contact_force : numpy.ndarray
        The load cell's force (0 out of contact). [N]
    mass_flow, supply_flow : numpy.ndarray
        Net flow into the chamber and flow drawn from the supply. [t/s] (× 1e6 for g/s)
    supplied_mass, exhausted_mass : numpy.ndarray
        Running totals. [t]
    gas_work : numpy.ndarray
        ∫ (p - p_atm) dV, the pneumatic work on the walls. [N·mm]
    command : numpy.ndarray
        The valve command. [-]
    success : bool
    status : str
        ``"done"`` or ``"failed"``.
    message : str
    events : tuple of (float, str)
        Stops and contacts: (time [s], what).
    material_force : numpy.ndarray
        The hysteresis terms' force against extension (zeros without any). [N]
    """

    time: np.ndarray
    pressure: np.ndarray
    temperature: np.ndarray
    extension: np.ndarray
    velocity: np.ndarray
    force: np.ndarray
    contact_force: np.ndarray
    mass_flow: np.ndarray
    supply_flow: np.ndarray
    supplied_mass: np.ndarray
    exhausted_mass: np.ndarray
    gas_work: np.ndarray
    command: np.ndarray
    success: bool
    status: str
    message: str
    events: tuple = ()
    system: Any = field(default=None, repr=False, compare=False)
    material_force: Any = field(default=None, repr=False, compare=False)

    @property
    def air_used(self) -> float:
        """Air taken from the supply over the run, as ANR volume (20 °C, 100 kPa). [dm³]"""
        return (
            float(convert(self.supplied_mass[-1] / ANR_DENSITY, "volume", "l"))
            if len(self.time)
            else math.nan
        )

    @property
    def supply_energy(self) -> float:
        """Energy drawn from the supply as air power (exergy), M R T ln(p_s/p_atm) (Cai & Kagawa). [J]"""
        if self.system is None or not len(self.time):
            return math.nan
        pn = self.system.pneumatics
        return float(
            convert(
                self.supplied_mass[-1]
                * GAS_CONSTANT
                * pn.supply_temperature
                * math.log(pn.supply_absolute / pn.atmosphere),
                "energy",
                "J",
            )
        )

    def step_metrics(self, quantity: str = "extension", step_time: float = 0.0) -> StepMetrics:
        """:func:`step_metrics` of ``"extension"``, ``"pressure"`` or ``"force"``."""
        return step_metrics(self.time, getattr(self, quantity), step_time)

    def air_per_cycle(self, period: float, *, skip: int = 1) -> float:
        """Mean ANR air volume per cycle of `period` [s], leaving out the first `skip` cycles. [dm³]"""
        t = self.time
        n = int(math.floor((t[-1] - t[0]) / period + 1e-9))
        if n <= skip:
            return math.nan
        t0, t1 = t[0] + skip * period, t[0] + n * period
        m0, m1 = np.interp([t0, t1], t, self.supplied_mass)
        return float(convert((m1 - m0) / (n - skip) / ANR_DENSITY, "volume", "l"))

    def to_frame(self):
        """The run as a table with units in the headers."""
        import pandas as pd

        return pd.DataFrame(
            {
                "time [s]": self.time,
                "pressure [kPa]": convert(self.pressure, "pressure", "kPa"),
                "extension [mm]": self.extension,
                "velocity [mm/s]": self.velocity,
                "force [N]": self.force,
                "mass flow [g/s]": convert(self.mass_flow, "mass flow", "g/s"),
                "supply flow [g/s]": convert(self.supply_flow, "mass flow", "g/s"),
                "temperature [K]": self.temperature,
                "contact force [N]": self.contact_force,
                "command [-]": self.command,
            }
        )

    def plot(self, ax=None):
        """Pressure (left axis) and extension (right axis) against time. Returns the axes."""
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots(figsize=(7, 4))
        ax.plot(self.time, convert(self.pressure, "pressure", "kPa"), color="C0", label="pressure")
        ax.set_xlabel("time t [s]")
        ax.set_ylabel("gauge pressure P [kPa]", color="C0")
        right = ax.twinx()
        right.plot(self.time, self.extension, color="C1", label="extension")
        right.set_ylabel("extension y [mm]", color="C1")
        if not self.success:
            ax.set_title(f"INCOMPLETE: {self.message}", color="red", fontsize=8)
        return ax

    def plot_panels(self):
        """A figure of pressure, extension, force and mass flow against time."""
        import matplotlib.pyplot as plt

        fig, axes = plt.subplots(4, 1, figsize=(7, 8), sharex=True)
        for ax, (values, label) in zip(
            axes,
            [
                (convert(self.pressure, "pressure", "kPa"), "pressure [kPa]"),
                (self.extension, "extension [mm]"),
                (self.force, "force [N]"),
                (convert(self.mass_flow, "mass flow", "g/s"), "mass flow [g/s]"),
            ],
        ):
            ax.plot(self.time, values)
            ax.set_ylabel(label)
            ax.grid(alpha=0.3)
        axes[-1].set_xlabel("time [s]")
        if not self.success:
            axes[0].set_title(f"INCOMPLETE: {self.message}", color="red", fontsize=8)
        return fig


class _Model:
    """The right-hand side and events, with every constant unpacked for speed."""

    def __init__(self, system: System, command: Command):
        pn, me, fm = system.pneumatics, system.mechanics, system.force_model
        self.system, self.command = system, command
        self.kind = pn.kind
        self.ps, self.pa, self.ts = pn.supply_absolute, pn.atmosphere, pn.supply_temperature
        self.nc, self.nd, self.nv = pn.indices

        def args(v):
            if v is None:
                return None
            a, b = _laminar_coefficients(v.critical_ratio, v.subsonic_index, v.laminar_ratio)
            return (v.conductance, v.critical_ratio, v.subsonic_index, a, b, v.laminar_ratio)

        self.sv, self.ev, self.lv = args(pn.valve), args(pn.exhaust), args(pn.leakage)
        self.v_dead = pn.dead_volume
        self.force, self.vol, self.dvol = fm.force, fm.volume, fm.volume_derivative
        self.fused = getattr(fm, "evaluate", None)
        self.material = me.material
        self.slices = []
        start = 7
        for term in self.material:
            self.slices.append(slice(start, start + term.size))
            start += term.size
        self.size = start
        self.stiffness_of = getattr(fm, "stiffness", None)
        self.mass, self.damping, self.load = me.mass, me.damping, me.load
        self.cell = me.load_cell
        self.lower, self.upper = system.stops
        self.k_stop, self.c_stop = (
            me.stop_stiffness,
            2.0 * math.sqrt(me.stop_stiffness * me.mass),
        )  # critically damped stops
        self.mode = "free"  # kept for the output flags
        self.at_lower = self.at_upper = self.contact = False
        self.t_end = math.inf
        self.t_start = 0.0
        self.held = None  # the valve's openings while the command holds still (see segment)

    def segment(self, start: float, end: float) -> None:
        """Integrate the command segment [`start`, `end`] next: a command that holds its value
        between breakpoints (:attr:`Command.piecewise_constant`) opens the valve once for it."""
        self.t_start, self.t_end = start, end
        self.held = None
        if getattr(self.command, "piecewise_constant", False) and math.isfinite(end):
            self.held = openings(self.kind, self.command.value(0.5 * (start + end)))

    def u(self, t: float) -> float:
        if t >= self.t_end:  # at a segment's end, keep the segment's command (the jump is the next one's)
            t = self.t_end - 1e-9 * max(self.t_end - self.t_start, 1e-9)
        return self.command.value(t)

    def flows(self, t, p, temp):
        """(supply flow, inflow at T_s, outflow at T, exhaust+leak out) [t/s], signed for the chamber."""
        so, eo = self.held if self.held is not None else openings(self.kind, self.u(t))
        ts = self.ts
        q_s = 0.0
        if so > 0.0:
            c, b, m, a, bb, r = self.sv
            q_s = so * flow_scalar(self.ps, p, c, b, m, ts if self.ps >= p else temp, a, bb, r)
        q_e = 0.0
        if eo > 0.0:
            c, b, m, a, bb, r = self.ev
            q_e = eo * flow_scalar(p, self.pa, c, b, m, temp if p >= self.pa else ts, a, bb, r)
        if self.lv is not None:
            c, b, m, a, bb, r = self.lv
            q_e += flow_scalar(p, self.pa, c, b, m, temp if p >= self.pa else ts, a, bb, r)
        return q_s, q_e

    def contact_force(self, y: float) -> float:
        """The load cell's force on the cap (against extension) from the penetration. [N]"""
        if self.cell is not None and y > self.cell.position:
            return self.cell.stiffness * (y - self.cell.position)
        return 0.0

    def stop_force(self, y: float, v: float) -> float:
        """Force of the end stops on the cap (positive: outwards). [N]

        A stiff spring k δ on the penetration δ with a damping that grows from 0 to the
        critical c over the first 0.01 mm (c min(δ/δ0, 1) dδ/dt): continuous in the state at
        contact, and an inelastic stop once in. Pushes only, never pulls.
        """
        if y < self.lower:
            d = self.lower - y
            return max(self.k_stop * d - self.c_stop * min(d / STOP_DEPTH, 1.0) * v, 0.0)
        if y > self.upper:
            d = y - self.upper
            return -max(self.k_stop * d + self.c_stop * min(d / STOP_DEPTH, 1.0) * v, 0.0)
        return 0.0

    def net_force(self, t, p, y, v):
        return (
            self.force(p - self.pa, min(max(y, self.lower), self.upper))
            - self.damping * v
            - self.load(t, y)
            - self.contact_force(y)
            + self.stop_force(y, v)
        )

    def rhs(self, t, x):
        # as Python floats, whose arithmetic is faster than numpy scalars' (x is an array from the
        # integrators, a sequence from linearize)
        p, mair, y, v = x[:4].tolist() if type(x) is np.ndarray else map(float, x[:4])
        yc = (
            self.lower if y < self.lower else self.upper if y > self.upper else y
        )  # the geometry ends at the stops
        if self.fused is not None:
            vol, dvdy, area, fk = self.fused(yc)
            f_act = (p - self.pa) * area - fk
        else:
            vol, dvdy = self.vol(yc), self.dvol(yc)
            f_act = self.force(p - self.pa, yc)
        vol += self.v_dead
        dvol = dvdy * v if yc == y else 0.0
        temp = p * vol / (mair * GAS_CONSTANT) if mair > 0 else self.ts
        q_s, q_e = self.flows(t, p, temp)
        q_in = (q_s if q_s > 0 else 0.0) + (-q_e if q_e < 0 else 0.0)
        q_out = (-q_s if q_s < 0 else 0.0) + (q_e if q_e > 0 else 0.0)
        dp = (GAS_CONSTANT * (self.nc * self.ts * q_in - self.nd * temp * q_out) - self.nv * p * dvol) / vol
        f = f_act - self.damping * v - self.load(t, y)
        extra = []
        if self.material:
            k = self.stiffness_of(yc) if self.stiffness_of is not None else 0.0
            for term, sl in zip(self.material, self.slices):
                states = x[sl]
                f -= term.force(states, y, v)
                extra += term.rates(states, y, v, k)
        if self.cell is not None:
            f -= self.contact_force(y)
        if y < self.lower or y > self.upper:
            f += self.stop_force(y, v)
        acc = f / self.mass
        if not (math.isfinite(dp) and math.isfinite(acc)):
            raise FloatingPointError(
                f"the right-hand side is not finite at t = {t:.6g} s (p = {p:.6g} MPa, y = {y:.6g} mm, force {f_act!r} N)"
            )
        return [dp, q_s - q_e, v, acc, q_s, q_e, (p - self.pa) * dvol, *extra]

    def events(self):
        """Contact switches: the lower stop, the upper stop and the load cell, each on and off."""

        def lower(t, x):
            return x[2] - self.lower

        def upper(t, x):
            return x[2] - self.upper

        lower.terminal, lower.direction = True, (1 if self.at_lower else -1)
        upper.terminal, upper.direction = True, (-1 if self.at_upper else 1)
        out = [lower, upper]
        if self.cell is not None:

            def touch(t, x):
                return x[2] - self.cell.position

            touch.terminal, touch.direction = True, (-1 if self.contact else 1)
            out.append(touch)
        return out

    def flags(self) -> int:
        return int(self.at_lower) + 2 * int(self.at_upper) + 4 * int(self.contact)


def _initial_state(model: _Model, initial_pressure: float, initial_extension: float | None):
    from scipy.optimize import brentq

    pn = model.system.pneumatics
    p = pn.atmosphere + initial_pressure
    lo, hi = model.lower, model.upper
    if initial_extension is None:
        f = lambda y: model.force(initial_pressure, y) - model.load(0.0, y)  # noqa: E731
        if f(lo) <= 0:
            y = lo
            # resting on the lower stop: the stop carries what the sleeve does not
            model.at_lower = True
            y = lo - max(-f(lo), 0.0) / model.k_stop
        elif f(hi) >= 0:
            model.at_upper = True
            y = hi + max(f(hi), 0.0) / model.k_stop
        else:
            y = brentq(f, lo, hi, xtol=1e-12)
    else:
        if not lo <= initial_extension <= hi:
            raise InputError(
                f"initial extension {initial_extension:g} mm: outside the stops {lo:g} to {hi:g} mm"
            )
        y = initial_extension
    if model.cell is not None and y > model.cell.position:
        raise InputError(f"initial extension {y:g} mm is beyond the load cell at {model.cell.position:g} mm")
    vol = model.system.volume(min(max(y, lo), hi))
    mair = p * vol / (GAS_CONSTANT * pn.supply_temperature)
    extra = [value for term in model.material for value in term.initial()]
    return np.array([p, mair, y, 0.0, 0.0, 0.0, 0.0, *extra])


#: The most output samples a run may ask for (duration × output rate): 5e6 samples of the ten
#: outputs are 400 MB of float64.
MOST_SAMPLES = 5e6


def check_run(duration: float, output_rate: float) -> None:
    """Refuse a run's `duration` [s] and `output_rate` [Hz] unless both are positive and finite and
    give at most :data:`MOST_SAMPLES` output samples. The InputError's `where` is the argument's name.

    Parameters
    ----------
    duration : float
        Simulated time. [s]
    output_rate : float
        Output samples per second. [Hz]
    """
    for name, value, unit in (("duration", duration, "s"), ("output_rate", output_rate, "Hz")):
        if (
            isinstance(value, bool)
            or not isinstance(value, (int, float))
            or not math.isfinite(value)
            or not value > 0
        ):
            shown = (
                f"{value:g}"
                if isinstance(value, (int, float)) and not isinstance(value, bool)
                else repr(value)
            )
            raise InputError(f"{shown} {unit}: must be positive", where=name)
    if duration * output_rate > MOST_SAMPLES:
        raise InputError(
            f"{duration:g} s at {output_rate:g} Hz: {duration * output_rate:.3g} output samples, at most {MOST_SAMPLES:g}",
            where="output_rate",
        )


def simulate(
    system: System,
    command: Command,
    duration: float,
    *,
    output_rate: float = 1000.0,
    initial_pressure: float = 0.0,
    initial_extension: float | None = None,
    method: str = "LSODA",
    rtol: float = 1e-5,
    atol: float | None = None,
    max_step: float = math.inf,
    progress=None,
) -> SimulationResult:
    """Run `system` under the valve `command` for `duration` seconds.

    Parameters
    ----------
    system : System
    command : Command
        u(t) (:mod:`lssa.dynamics.inputs`).
    duration : float
        [s]
    output_rate : float
        Output samples per second (1 kHz by default). [Hz]
    initial_pressure : float
        Gauge pressure at t = 0. [MPa]
    initial_extension : float, optional
        y at t = 0 [mm]; by default the static equilibrium at the initial pressure and load
        (held at a stop if the net force pushes into it).
    method : str
        A stiff-capable method of :func:`scipy.integrate.solve_ivp`: ``"LSODA"`` (default; it
        switches between Adams and BDF as the stiffness changes), ``"BDF"`` or ``"Radau"``
        (the explicit ``"RK45"``, ``"RK23"``, ``"DOP853"`` also run, slowly: the pressure is
        stiff); these restart at every contact event. Or ``"odeint"``: the same ODE with
        :func:`scipy.integrate.odeint` (LSODA looping in Fortran), restarted only at the command's
        breakpoints, contacts read off the output; about twice as fast for PWM runs.
    rtol, atol : float
        Tolerances; `atol` is scaled per state (pressure, air mass, extension ...).
    max_step : float
        Largest step. [s]
    progress : callable, optional
        Called with the fraction of `duration` done.

    Returns
    -------
    SimulationResult
        ``success`` False, with the time and the integrator's reason, if the run did not finish.
    """
    check_run(duration, output_rate)
    if initial_pressure < 0:
        raise InputError(
            f"initial pressure {convert(initial_pressure, 'pressure', 'kPa'):g} kPa: must not be negative (gauge)"
        )
    model = _Model(system, command)
    x = _initial_state(model, initial_pressure, initial_extension)
    n_out = int(math.floor(duration * output_rate + 1e-9)) + 1
    grid = np.arange(n_out) / output_rate
    n_states = model.size
    # typical size of each state (material states: z [mm], q [N] of order 1)
    scale = np.r_[1e-3, x[1], 1e-2, 1e-1, x[1], x[1], 1e-2, np.ones(n_states - 7)]
    tol = scale * (atol if atol is not None else rtol)
    sparsity = np.zeros((n_states, n_states))
    sparsity[:, :4] = 1.0  # nothing depends on the running totals
    sparsity[:, 7:] = 1.0

    times: list[np.ndarray] = []
    states: list[np.ndarray] = []
    modes: list[np.ndarray] = []
    events: list[tuple[float, str]] = []
    breaks = sorted({0.0, *[b for b in command.breakpoints(0.0, duration) if b > 0.0], duration})
    if method == "odeint":
        return _simulate_odeint(model, x, grid, breaks, rtol, tol, duration, progress)
    import scipy.integrate

    if method not in _METHODS:
        raise InputError(f"method {method!r}: one of {', '.join(_METHODS)} or 'odeint'")
    solver_class = getattr(scipy.integrate, method)
    success, message = True, "done"
    k = 0  # next output index
    t = 0.0
    if progress is not None:
        progress(0.0)
    for seg_end in breaks[1:]:
        model.segment(t, seg_end)
        guard = 0
        while t < seg_end - 1e-12:
            guard += 1
            if guard > 2000:
                success, message = (
                    False,
                    f"stopped at t = {t:.6g} s: more than 2000 stop/contact events in one command segment (chattering)",
                )
                break
            kw = {"jac_sparsity": sparsity} if method in ("BDF", "Radau") else {}
            try:
                sol = _integrate(
                    model, solver_class, t, seg_end, x, grid, k, rtol=rtol, atol=tol, max_step=max_step, **kw
                )
            except (ValueError, ZeroDivisionError, OverflowError, FloatingPointError) as exc:
                # the integrator raised inside this chunk: say where it was, and what
                success, message = False, f"stopped after t = {t:.6g} s (start of the last chunk): {exc}"
                break
            if sol.outputs:
                t_eval = grid[k : sol.next_output]
                times.append(t_eval)
                states.append(np.concatenate(sol.outputs, axis=1))
                modes.append(np.full(t_eval.size, model.flags()))
                k = sol.next_output
            if sol.status == -1:
                success, message = False, f"the integrator stopped at t = {sol.t:.6g} s: {sol.message}"
                break
            x = sol.y
            t = sol.t
            if sol.status == 1:  # an event
                events.append((t, _transition(model, sol.event, t, x)))
            else:
                t = seg_end
            if not np.all(np.isfinite(x)) or x[0] <= 0 or x[1] <= 0:
                success, message = (
                    False,
                    f"stopped at t = {t:.6g} s: the chamber state became invalid (p = {x[0]:.4g} MPa, M = {x[1]:.4g} t)",
                )
                break
        if progress is not None:
            progress(min(seg_end / duration, 1.0))
        if not success:
            break
    t_out = np.concatenate(times) if times else np.zeros(0)
    X = np.concatenate(states, axis=1) if states else np.zeros((model.size, 0))
    M = np.concatenate(modes) if modes else np.zeros(0, dtype=int)
    return _result(model, t_out, X, M, success, message, events)


@dataclass
class _Chunk:
    """What :func:`_integrate` hands back: where it stopped, why, and the output samples it passed."""

    t: float
    y: np.ndarray
    status: int  # 0: reached the end, 1: a contact event, -1: the integrator failed
    message: str
    event: int | None
    outputs: list
    next_output: int


def _integrate(model: _Model, solver_class, t0: float, t_bound: float, x0, grid, k: int, **options) -> _Chunk:
    """Integrate from `t0` until `t_bound` or the first contact event, stepping `solver_class`.

    The loop :func:`scipy.integrate.solve_ivp` runs with terminal events and dense output, with
    the same solver, the same event location (Brent's method on the step's interpolant, to 4
    machine epsilons) and the same steps, less its per-step overhead: the events are the
    extension's distance to the stops and the load cell, compared as floats; the interpolant is
    built only for a step that holds an output time or an event, and evaluated only at the
    output times `grid[k:]` it covers.
    """
    from scipy.optimize import brentq

    eps4 = 4 * np.finfo(float).eps
    # (which, level, direction): the stops and the load cell, each watched in the direction that
    # switches its contact
    watched = [(0, model.lower, 1 if model.at_lower else -1), (1, model.upper, -1 if model.at_upper else 1)]
    if model.cell is not None:
        watched.append((2, model.cell.position, -1 if model.contact else 1))
    solver = solver_class(model.rhs, t0, x0, t_bound, **options)
    y_old = float(x0[2])
    outputs: list = []
    n_grid = len(grid)
    next_output = float(grid[k]) if k < n_grid else math.inf
    while True:
        message = solver.step()
        if solver.status == "failed":
            return _Chunk(solver.t, solver.y.copy(), -1, message or "failed", None, outputs, k)
        t_new = solver.t
        y_new = float(solver.y[2])
        dense = None
        event, t_event = None, math.inf
        for which, level, direction in watched:
            a, b = y_old - level, y_new - level
            # a crossing moves the cap (a != b): a cap held exactly on a level (at rest on a stop
            # with no force on it) crosses nothing, step after step
            if (direction > 0 and a <= 0 <= b and a < b) or (direction < 0 and a >= 0 >= b and a > b):
                if dense is None:
                    dense = solver.dense_output()
                # leaving from exactly on the level (a cap that rested on its stop), the crossing is
                # the step's start (the interpolant there may differ from y_old by round-off)
                root = (
                    solver.t_old
                    if a == 0.0
                    else brentq(
                        lambda s: float(dense(s)[2]) - level, solver.t_old, t_new, xtol=eps4, rtol=eps4
                    )
                )
                if root < t_event:
                    event, t_event = which, root
        if event is not None:
            t_new = t_event
        if t_new >= next_output:
            j = int(np.searchsorted(grid, t_new, side="right"))
            if dense is None:
                dense = solver.dense_output()
            outputs.append(np.reshape(dense(grid[k:j]), (len(x0), -1)))
            k = j
            next_output = float(grid[k]) if k < n_grid else math.inf
        if event is not None:
            return _Chunk(t_event, np.asarray(dense(t_event), dtype=float).copy(), 1, "", event, outputs, k)
        if solver.status == "finished":
            return _Chunk(solver.t, solver.y.copy(), 0, "", None, outputs, k)
        y_old = y_new


def _simulate_odeint(model: _Model, x, grid, breaks, rtol, tol, duration, progress) -> SimulationResult:
    """The same ODE with scipy's odeint (LSODA looping in Fortran): no event restarts, the stop
    and load-cell contacts being continuous in the state; much less overhead per step."""
    import warnings

    from scipy.integrate import odeint

    times, states = [], []
    success, message = True, "done"
    k = 0
    for a, b in zip(breaks[:-1], breaks[1:]):
        model.segment(a, b)
        j = int(np.searchsorted(grid, b, side="right"))
        inner = grid[k:j]
        ts = np.unique(np.r_[a, inner[inner > a], b])
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                sol, info = odeint(
                    model.rhs, x, ts, rtol=rtol, atol=tol, mxstep=200000, full_output=True, tfirst=True
                )
        except Exception as exc:  # an exception in the right-hand side, passed through odeint
            success, message = False, f"stopped after t = {a:.6g} s (start of the command segment): {exc}"
            break
        if info["message"] != "Integration successful.":
            reached = float(info["tcur"][info["tcur"] > 0].max()) if np.any(info["tcur"] > 0) else a
            success, message = False, f"the integrator stopped at t = {reached:.6g} s: {info['message']}"
            keep = ts <= reached
            sol, ts = sol[keep], ts[keep]
        take = np.isin(ts, inner)
        if take.any():
            times.append(ts[take])
            states.append(sol[take].T)
        k = j
        if not success:
            break
        x = sol[-1].copy()
        if not np.all(np.isfinite(x)) or x[0] <= 0 or x[1] <= 0:
            success, message = (
                False,
                f"stopped at t = {b:.6g} s: the chamber state became invalid (p = {x[0]:.4g} MPa, M = {x[1]:.4g} t)",
            )
            break
        if progress is not None:
            progress(min(b / duration, 1.0))
    t_out = np.concatenate(times) if times else np.zeros(0)
    X = np.concatenate(states, axis=1) if states else np.zeros((model.size, 0))
    y = X[2]
    flags = np.zeros(t_out.size, dtype=int)
    if t_out.size:
        flags += (y < model.lower).astype(int) + 2 * (y > model.upper).astype(int)
        if model.cell is not None:
            flags += 4 * (y > model.cell.position).astype(int)
    # the contacts, read off the output (to the output's resolution)
    events = []
    names = [(1, f"the lower stop ({model.lower:g} mm)"), (2, f"the upper stop ({model.upper:g} mm)")]
    if model.cell is not None:
        names.append((4, f"the load cell ({model.cell.position:g} mm)"))
    for bit, what in names:
        on = (flags & bit) > 0
        for i in np.nonzero(on[1:] != on[:-1])[0]:
            events.append((float(t_out[i + 1]), f"{'reached' if on[i + 1] else 'left'} {what}"))
    events.sort()
    return _result(model, t_out, X, flags, success, message, events)


def _transition(model: _Model, which: int, t: float, x: np.ndarray) -> str:
    """Toggle the contact `which` (0 lower stop, 1 upper stop, 2 load cell) at time t; say what happened."""
    if which == 0:
        model.at_lower = not model.at_lower
        return f"{'reached' if model.at_lower else 'left'} the lower stop ({model.lower:g} mm)"
    if which == 1:
        model.at_upper = not model.at_upper
        return f"{'reached' if model.at_upper else 'left'} the upper stop ({model.upper:g} mm)"
    model.contact = not model.contact
    return f"{'reached' if model.contact else 'left'} the load cell ({model.cell.position:g} mm)"


def _result(model: _Model, t, X, modes, success, message, events) -> SimulationResult:
    system = model.system
    n = t.size
    y, v = X[2], X[3]
    p_abs = X[0]
    pressure = p_abs - model.pa
    command = np.asarray(model.command(t), dtype=float) if n else np.zeros(0)
    model.segment(0.0, math.inf)
    contact = np.zeros(n)
    yc = np.clip(y, model.lower, model.upper)
    fm = system.force_model
    if type(fm) is SleeveForce and n:
        # vectorised: the same formulas as SleeveForce.evaluate and the ISO 6358 flow
        s0, ns, S, gap, core, a1, _ = fm._c
        sine = np.clip(s0 + yc / ns, 0.0, 1.0)
        cosine = np.sqrt(1.0 - sine * sine)
        vol = system.pneumatics.dead_volume + ns * sine * (core + np.pi * S * cosine * gap)
        if fm.area == "virtual_work":
            with np.errstate(divide="ignore", invalid="ignore"):
                area = np.where(cosine > 1e-9, core + np.pi * S * gap * (cosine**2 - sine**2) / cosine, -1e6)
            area = np.maximum(area, -1e6)
        else:
            area = a1 + 2.0 * np.pi * S * cosine * gap
        force = pressure * area - np.polyval(fm.coefficients, yc)
        temperature = p_abs * vol / (X[1] * GAS_CONSTANT)
        supply_flow, mass_flow = _flows_vector(model, command, p_abs, temperature)
    else:
        force = np.empty(n)
        temperature = np.empty(n)
        mass_flow = np.empty(n)
        supply_flow = np.empty(n)
        for i in range(n):
            vol = system.volume(yc[i])
            temperature[i] = p_abs[i] * vol / (X[1, i] * GAS_CONSTANT)
            q_s, q_e = model.flows(t[i], p_abs[i], temperature[i])
            supply_flow[i], mass_flow[i] = q_s, q_s - q_e
            force[i] = model.force(pressure[i], yc[i])
    material = np.zeros(n)
    for term, sl in zip(model.material, model.slices):
        material = material + np.array([term.force(X[sl, i], y[i], v[i]) for i in range(n)])
    force = force - material
    if model.cell is not None and n:
        in_contact = y > model.cell.position
        contact[in_contact] = model.cell.stiffness * (y[in_contact] - model.cell.position)
    return SimulationResult(
        t,
        pressure,
        temperature,
        y,
        v,
        force,
        contact,
        mass_flow,
        supply_flow,
        X[4],
        X[5],
        X[6],
        command,
        bool(success),
        "done" if success else "failed",
        message,
        tuple(events),
        system,
        material,
    )


def _flows_vector(model: _Model, command: np.ndarray, p: np.ndarray, temp: np.ndarray):
    """(supply flow, net flow into the chamber) [t/s] at many output times (as _Model.flows)."""
    from .valve import mass_flow

    pn = model.system.pneumatics
    if model.kind == "3/2":
        so = (command >= 0.5).astype(float)
        eo = 1.0 - so
    elif model.kind == "5/3":
        so = (command >= 0.5).astype(float)
        eo = (command <= -0.5).astype(float)
    else:
        so = np.clip(command, 0.0, 1.0)
        eo = 1.0 - so

    def flow(valve, up, down, t_up):
        return mass_flow(
            up, down, valve.conductance, valve.critical_ratio, valve.subsonic_index, t_up, valve.laminar_ratio
        )

    ts = model.ts
    q_s = so * flow(pn.valve, model.ps, p, np.where(model.ps >= p, ts, temp))
    t_out = np.where(p >= model.pa, temp, ts)
    q_e = eo * flow(pn.exhaust, p, model.pa, t_out)
    if pn.leakage is not None:
        q_e = q_e + flow(pn.leakage, p, model.pa, t_out)
    return q_s, q_s - q_e
