"""The moving cap: mass, damping, external load, the actuator's force, end stops and a load cell.

    M d²y/dt² = Fy(P, y) - c dy/dt - F_load(t, y) - F_cell(y)

with Fy the quasi-static force of the sleeve at the gauge pressure P and extension y: Eq. 14 of
the paper (``P (A1 + A2 - A3) - FK(y)``, :class:`SleeveForce`), the same with the virtual-work
area dV/dy in place of the projected area (``area="virtual_work"``, energy-consistent with the
chamber's dV/dt), a calibrated :class:`lssa.Actuator` (any design), or a table of an FE curve
(:class:`ForceTable`). The cap cannot go below y = 0 (folds closed at rest) nor beyond the
geometric stroke (walls vertical): end stops, handled as events by :mod:`lssa.dynamics.simulate`
(the cap stops there, inelastically, and leaves when the net force turns). A load cell at
``position`` with ``stiffness`` is a one-sided spring switched on and off by contact events: the
static-load test of §3.2 in time.

Units: mass [t] (1 kg = 1e-3 t), y [mm], velocity [mm/s], forces [N], damping [N·s/mm],
stiffness [N/mm], pressure [MPa] (gauge here).

>>> import lssa
>>> f = SleeveForce.from_actuator(lssa.load_actuator("paper"))
>>> round(f.force(0.125, 0.0), 1)  # the blocked force at 125 kPa (Fig. 5 measured ≈ 112 N)
100.1
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from ..units import convert

__all__ = ["SleeveForce", "ForceTable", "Load", "LoadCell", "Mechanics"]

AREAS = ("paper", "virtual_work")


@dataclass(frozen=True)
class SleeveForce:
    """Fy(P, y), the chamber volume V(y) and dV/dy of a sleeve, as fast scalar functions.

    The same equations as :func:`lssa.net_force` (Eq. 14), :func:`lssa.chamber_volume` and
    :func:`lssa.virtual_work_area` (a test checks them against those), written with ``math``
    so that an ODE right-hand side calls them at a few microseconds each.

    Parameters
    ----------
    geometry : lssa.SleeveGeometry
    coefficients : tuple of float
        FK(y), highest power first. [N/mm**k]
    area : str
        ``"paper"``: A1 + A2 - A3 (Eq. 14); ``"virtual_work"``: dV/dy.
    """

    geometry: object
    coefficients: tuple[float, ...]
    area: str = "paper"
    _c: tuple = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        if self.area not in AREAS:
            raise InputError(f"force area {self.area!r}: expected one of {', '.join(AREAS)}")
        g = self.geometry
        gap = g.outer_wall_radius - g.inner_wall_radius
        core = math.pi * (g.outer_wall_radius**2 - g.inner_wall_radius**2)
        a1 = math.pi * (g.cap_outer_radius**2 - g.cap_inner_radius**2)
        object.__setattr__(
            self,
            "_c",
            (math.sin(g.fold_angle), g.fold_walls * g.fold_length, g.fold_length, gap, core, a1, g.stroke),
        )

    @classmethod
    def from_actuator(cls, actuator, area: str = "paper") -> "SleeveForce":
        """From an :class:`lssa.Actuator` (its geometry and stiffness polynomial)."""
        return cls(actuator.geometry, tuple(actuator.stiffness.coefficients), area)

    @property
    def stroke(self) -> float:
        """Geometric stroke. [mm]"""
        return self._c[6]

    def _cos_sin(self, y: float) -> tuple[float, float]:
        s0, ns, *_ = self._c
        s = min(max(s0 + y / ns, 0.0), 1.0)
        return math.sqrt(max(1.0 - s * s, 0.0)), s

    def volume(self, y: float) -> float:
        """V(y) of the folded chamber (:func:`lssa.chamber_volume`). [mm³]"""
        _, ns, S, gap, core, _, _ = self._c
        c, s = self._cos_sin(y)
        return ns * s * (core + math.pi * S * c * gap)

    def volume_derivative(self, y: float) -> float:
        """dV/dy (:func:`lssa.virtual_work_area`), capped at -1e6 mm² where the walls stand vertical. [mm²]"""
        _, _, S, gap, core, _, _ = self._c
        c, s = self._cos_sin(y)
        if c < 1e-9:
            return -1e6
        return max(core + math.pi * S * gap * (c * c - s * s) / c, -1e6)

    def pressure_area(self, y: float) -> float:
        """The area the pressure acts on: A1 + A2 - A3 (Eq. 14) or dV/dy. [mm²]"""
        if self.area == "virtual_work":
            return self.volume_derivative(y)
        _, _, S, gap, _, a1, _ = self._c
        c, _ = self._cos_sin(y)
        return a1 + 2.0 * math.pi * S * c * gap

    def stiffness_force(self, y: float) -> float:
        """FK(y) (Eq. 10 for the paper's actuator). [N]"""
        out = 0.0
        for a in self.coefficients:
            out = out * y + a
        return out

    def stiffness(self, y: float) -> float:
        """dFK/dy (Eq. 12). [N/mm]"""
        n = len(self.coefficients) - 1
        out = 0.0
        for i, a in enumerate(self.coefficients[:-1]):
            out = out * y + a * (n - i)
        return out

    def force(self, pressure: float, y: float) -> float:
        """Fy = P · area(y) - FK(y) at gauge pressure P [MPa] and y [mm]. [N]"""
        return pressure * self.pressure_area(y) - self.stiffness_force(y)

    def evaluate(self, y: float) -> tuple[float, float, float, float]:
        """(V [mm³], dV/dy [mm²], pressure area [mm²], FK [N]) at y [mm], in one pass (the ODE's path)."""
        s0, ns, S, gap, core, a1, _ = self._c
        s = s0 + y / ns
        s = 0.0 if s < 0.0 else 1.0 if s > 1.0 else s
        c = math.sqrt(1.0 - s * s)
        volume = ns * s * (core + math.pi * S * c * gap)
        dvdy = core + math.pi * S * gap * (c * c - s * s) / c if c > 1e-9 else -1e6
        if dvdy < -1e6:
            dvdy = -1e6
        area = dvdy if self.area == "virtual_work" else a1 + 2.0 * math.pi * S * c * gap
        fk = 0.0
        for a in self.coefficients:
            fk = fk * y + a
        return volume, dvdy, area, fk


@dataclass(frozen=True)
class ForceTable:
    """Fy(P, y) interpolated (bilinear) from a table, e.g. an FE curve; V(y) and dV/dy from a sleeve.

    Parameters
    ----------
    pressure : array_like
        Increasing gauge pressures of the table. [MPa]
    extension : array_like
        Increasing extensions. [mm]
    force : array_like
        Fy on the (pressure, extension) grid, shape (len(pressure), len(extension)). [N]
    sleeve : SleeveForce
        The chamber's volume and dV/dy come from its geometry.
    """

    pressure: tuple
    extension: tuple
    force_grid: tuple
    sleeve: SleeveForce

    def __post_init__(self):
        p, y, f = (np.asarray(a, dtype=float) for a in (self.pressure, self.extension, self.force_grid))
        if f.shape != (len(p), len(y)) or len(p) < 2 or len(y) < 2:
            raise InputError(
                f"force table: force must have shape (pressures, extensions) = ({len(p)}, {len(y)}), got {f.shape}"
            )
        if np.any(np.diff(p) <= 0) or np.any(np.diff(y) <= 0):
            raise InputError("force table: pressures and extensions must increase")
        object.__setattr__(self, "pressure", tuple(p))
        object.__setattr__(self, "extension", tuple(y))
        object.__setattr__(self, "force_grid", tuple(map(tuple, f)))

    stroke = property(lambda self: min(self.sleeve.stroke, self.extension[-1]))
    volume = property(lambda self: self.sleeve.volume)
    volume_derivative = property(lambda self: self.sleeve.volume_derivative)

    def force(self, pressure: float, y: float) -> float:
        """Bilinear Fy at P [MPa], y [mm], clamped to the table's range. [N]"""
        import bisect

        p, e, f = self.pressure, self.extension, self.force_grid
        pp = min(max(pressure, p[0]), p[-1])
        yy = min(max(y, e[0]), e[-1])
        i = min(max(bisect.bisect_right(p, pp) - 1, 0), len(p) - 2)
        j = min(max(bisect.bisect_right(e, yy) - 1, 0), len(e) - 2)
        s = (pp - p[i]) / (p[i + 1] - p[i])
        t = (yy - e[j]) / (e[j + 1] - e[j])
        return (1 - s) * ((1 - t) * f[i][j] + t * f[i][j + 1]) + s * (
            (1 - t) * f[i + 1][j] + t * f[i + 1][j + 1]
        )

    def stiffness(self, y: float) -> float:
        """-dFy/dy at zero pressure (central difference). [N/mm]"""
        h = 1e-3
        return -(self.force(0.0, y + h) - self.force(0.0, y - h)) / (2 * h)


@dataclass(frozen=True)
class Load:
    """The external load against extension: F = force + stiffness·y + function(t). [N]

    Parameters
    ----------
    force : float
        Constant part (a hung mass weighs m g). [N]
    stiffness : float
        A spring against extension. [N/mm]
    function : callable, optional
        f(t) [N] of time t [s].
    """

    force: float = 0.0
    stiffness: float = 0.0
    function: Callable[[float], float] | None = field(default=None, compare=False)

    def __post_init__(self):
        for key in ("force", "stiffness"):
            v = getattr(self, key)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise InputError(f"load {key} = {v!r}: must be a finite number", where="load")
        if self.stiffness < 0:
            raise InputError(
                f"load spring stiffness {self.stiffness:g} N/mm: must not be negative", where="load"
            )

    def __call__(self, t: float, y: float) -> float:
        out = self.force + self.stiffness * y
        if self.function is not None:
            out += float(self.function(t))
        return out


@dataclass(frozen=True)
class LoadCell:
    """A load cell (or any stiff stop) the cap meets at `position` [mm], of `stiffness` [N/mm]."""

    position: float
    stiffness: float = 1.0e4

    def __post_init__(self):
        if not self.position >= 0 or not self.stiffness > 0:
            raise InputError(
                f"load cell position {self.position:g} mm must be >= 0 and stiffness {self.stiffness:g} N/mm positive",
                where="load_cell",
            )


@dataclass(frozen=True)
class Mechanics:
    """Cap mass, damping, load and stops.

    Parameters
    ----------
    mass : float
        The moving mass (cap, fixture, payload). [t] (1 kg = 1e-3 t)
    damping : float
        Viscous damping c. [N·s/mm]
    load : Load
        The external load against extension.
    load_cell : LoadCell, optional
        Contact with a load cell.
    lower_stop, upper_stop : float, optional
        End stops [mm]; default 0 and the geometric stroke.
    stop_stiffness : float
        The stops are stiff one-sided springs of this stiffness, critically damped for `mass`
        (an inelastic stop); switched on and off by contact events. [N/mm]
    material : tuple
        Hysteresis force terms of the material (:mod:`lssa.dynamics.hysteresis_forces`: a Bouc–Wen or
        Prony fit), each adding states to the ODE and a force against extension.
    """

    mass: float
    damping: float = 0.0
    load: Load = field(default_factory=Load)
    load_cell: LoadCell | None = None
    lower_stop: float = 0.0
    upper_stop: float | None = None
    stop_stiffness: float = 1.0e3
    material: tuple = ()

    def __post_init__(self):
        terms = tuple(self.material) if isinstance(self.material, (tuple, list)) else (self.material,)
        for term in terms:
            if not all(hasattr(term, a) for a in ("size", "initial", "force", "rates")):
                raise InputError(
                    f"material term {term!r} is not a force term (see lssa.dynamics.hysteresis_forces)",
                    where="material",
                )
        object.__setattr__(self, "material", terms)
        if (
            isinstance(self.mass, bool)
            or not isinstance(self.mass, (int, float))
            or not math.isfinite(self.mass)
            or not self.mass > 0
        ):
            shown = (
                f"{convert(self.mass, 'mass', 'kg'):g} kg"
                if isinstance(self.mass, (int, float)) and not isinstance(self.mass, bool)
                else repr(self.mass)
            )
            raise InputError(f"moving mass {shown}: must be positive", where="mass")
        if not math.isfinite(self.damping) or self.damping < 0:
            raise InputError(f"damping {self.damping:g} N*s/mm: must not be negative", where="damping")
        if self.lower_stop < 0:
            raise InputError(
                f"lower stop {self.lower_stop:g} mm: must not be negative (the folds cannot close beyond rest)",
                where="lower_stop",
            )
        if not self.stop_stiffness > 0:
            raise InputError(
                f"stop stiffness {self.stop_stiffness:g} N/mm: must be positive", where="stop_stiffness"
            )
        if self.upper_stop is not None and not self.upper_stop > self.lower_stop:
            raise InputError(
                f"upper stop {self.upper_stop:g} mm must be above the lower stop {self.lower_stop:g} mm",
                where="upper_stop",
            )
