"""Flow through pneumatic valves and restrictions: the ISO 6358 model.

ISO 6358-1:2013 characterises a component by its sonic conductance ``C`` and its critical
pressure ratio ``b``. With ``r = p2/p1`` (absolute pressures, downstream over upstream) the mass
flow is

    qm = C ρ0 p1 √(T0/T1)                                          r <= b       (choked)
    qm = C ρ0 p1 √(T0/T1) [1 - ((r - b)/(1 - b))²]^m                b < r < 1    (subsonic)

with the standard reference atmosphere (ANR, ISO 8778): T0 = 293.15 K, p0 = 100 kPa,
ρ0 = 1.185 kg/m³, and the subsonic index ``m`` (0.5 unless the catalogue says otherwise).

Near r = 1 the subsonic branch has an infinite slope (for m = 0.5 it behaves as √(1 - r)), which
makes an ODE of a chamber stiff and non-Lipschitz at equilibrium. ISO 6358-1:2013 adds a laminar
branch, linear in (1 - r), above r = 0.999; that branch is continuous in value but not in slope.
Here the laminar branch is the quadratic ``α s + β s²`` in ``s = 1 - r`` whose value *and* slope
match the subsonic branch at ``r = laminar_ratio`` (0.999 by default), so the flow and its
derivative are continuous everywhere (a property test checks it); it is linear in Δp at Δp → 0
as laminar flow is. At r = b the subsonic branch joins the choked one with zero slope, so that
join is C¹ as well.

Units: pressures [MPa] absolute, temperatures [K], the conductance in the unit system
[mm³/(s·MPa)] of ANR volume (1 dm³/(s·bar) = 1e7 mm³/(s·MPa); :func:`conductance` converts),
mass flow in the unit system [t/s] (tonne per second; 1 g/s = 1e-6 t/s).

References
----------
.. [1] ISO 6358-1:2013, Pneumatic fluid power — Determination of flow-rate characteristics of
   components using compressible fluids — Part 1, Eqs (1)-(3) and the ANR reference of ISO 8778.
.. [2] IEC 60534-1 / VDI/VDE 2173: the water flow coefficients Kv [m³/h at 1 bar] and
   Cv [US gal/min at 1 psi], Kv = 0.865 Cv.

Examples
--------
>>> v = Valve(conductance("1.5 dm3/(s*bar)"), 0.3)
>>> from lssa.units import convert
>>> round(convert(v.mass_flow(0.3, 0.08), "mass flow", "g/s"), 4)  # choked (p2/p1 < b): C ρ0 p1 = 4.5 ANR litres/s × 1.185 g/l [g/s]
5.3325
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..errors import InputError

__all__ = [
    "ANR_PRESSURE",
    "ANR_TEMPERATURE",
    "ANR_DENSITY",
    "GAS_CONSTANT",
    "HEAT_RATIO",
    "ATMOSPHERE",
    "CONDUCTANCE_PER_CV",
    "KV_PER_CV",
    "flow_function",
    "mass_flow",
    "flow_scalar",
    "conductance",
    "Valve",
]

#: ANR reference pressure p0 (ISO 8778) [MPa]
ANR_PRESSURE = 0.1
#: ANR reference temperature T0 (ISO 8778, 20 °C) [K]
ANR_TEMPERATURE = 293.15
#: ANR reference density ρ0 of (humid, 65 %) air (ISO 8778: 1.185 kg/m³) [t/mm³]
ANR_DENSITY = 1.185e-12
#: Specific gas constant of dry air, 287.05 J/(kg·K), in the unit system [mm²/(s²·K)]
GAS_CONSTANT = 287.05e6
#: Ratio of specific heats of air γ = cp/cv [-]
HEAT_RATIO = 1.4
#: Standard atmosphere, 101.325 kPa, the exhaust side and the zero of gauge pressures [MPa]
ATMOSPHERE = 0.101325
#: Kv per Cv: 1 US gal/min = 0.2271247 m³/h and 1 psi = 0.0689476 bar, so for the same valve
#: Kv = Cv · 0.2271247 / √0.0689476 = 0.86497 Cv (the factor 0.865 of IEC 60534-1). [-]
KV_PER_CV = 0.2271247 / math.sqrt(0.0689476)
#: Sonic conductance per Cv [dm³/(s·bar)]: there is no exact conversion (Cv is a water
#: coefficient at 1 psi drop). Valve catalogues use C ≈ 4 Cv; ISA-75.01's choked gas formula
#: (Q = 834 Cv p1 / √(T G), scfh, psia, °R) gives 4.1 at 20 °C in ANR litres. [dm³/(s·bar) per Cv]
CONDUCTANCE_PER_CV = 4.0
#: ISO 6358-1:2013's start of the laminar branch (p2/p1) [-]
LAMINAR_RATIO = 0.999
#: Critical pressure ratio of an ideal converging nozzle (2/(γ+1))^(γ/(γ-1)) [-]
NOZZLE_CRITICAL_RATIO = (2.0 / (HEAT_RATIO + 1.0)) ** (HEAT_RATIO / (HEAT_RATIO - 1.0))


def _laminar_coefficients(b: float, m: float, laminar_ratio: float) -> tuple[float, float]:
    """α, β of the laminar branch α s + β s² (s = 1 - r) matching value and slope at `laminar_ratio`."""
    s_l = 1.0 - laminar_ratio
    x = (laminar_ratio - b) / (1.0 - b)
    g = (1.0 - x * x) ** m
    # dψ/ds on the subsonic branch = -dψ/dr = m (1 - x²)^(m-1) 2x / (1 - b)
    dg = m * (1.0 - x * x) ** (m - 1.0) * 2.0 * x / (1.0 - b)
    beta = (dg * s_l - g) / s_l**2
    alpha = dg - 2.0 * beta * s_l
    return alpha, beta


def flow_function(
    pressure_ratio: ArrayLike,
    critical_ratio: float,
    subsonic_index: float = 0.5,
    laminar_ratio: float = LAMINAR_RATIO,
) -> np.ndarray:
    """ψ(r): the ISO 6358 flow relative to the choked flow, 0 <= ψ <= 1, for r = p2/p1 in [0, 1]. [-]

    Parameters
    ----------
    pressure_ratio : array_like
        r = p2/p1, downstream over upstream absolute pressure. [-]
    critical_ratio : float
        b, the critical pressure ratio, 0 < b < 1. [-]
    subsonic_index : float
        m (ISO 6358-1:2013; 0.5 in the 1989 edition). [-]
    laminar_ratio : float
        Where the laminar branch starts, b < laminar_ratio < 1 (default 0.999). [-]

    Examples
    --------
    >>> flow_function([0.2, 0.3], 0.3).tolist()  # choked at and below b
    [1.0, 1.0]
    >>> round(float(flow_function(0.65, 0.3)), 6)  # √(1 - 0.5²)
    0.866025
    >>> float(flow_function(1.0, 0.3))
    0.0
    """
    r = np.clip(np.asarray(pressure_ratio, dtype=float), 0.0, 1.0)
    b, m = float(critical_ratio), float(subsonic_index)
    x = np.clip((r - b) / (1.0 - b), 0.0, 1.0)
    alpha, beta = _laminar_coefficients(b, m, laminar_ratio)
    s = 1.0 - r
    subsonic = np.power(np.maximum(1.0 - x * x, 0.0), m)
    laminar = s * (alpha + beta * s)
    return np.where(r <= b, 1.0, np.where(r < laminar_ratio, subsonic, laminar))


def mass_flow(
    upstream: ArrayLike,
    downstream: ArrayLike,
    conductance: float,
    critical_ratio: float,
    subsonic_index: float = 0.5,
    temperature: ArrayLike = ANR_TEMPERATURE,
    laminar_ratio: float = LAMINAR_RATIO,
) -> np.ndarray:
    """ISO 6358 mass flow from `upstream` to `downstream` (negative where it runs back). [t/s]

    Parameters
    ----------
    upstream, downstream : array_like
        p1, p2, absolute pressures. [MPa]
    conductance : float
        C, the sonic conductance, in ANR volume. [mm³/(s·MPa)]
    critical_ratio : float
        b. [-]
    subsonic_index : float
        m. [-]
    temperature : array_like
        T1, the temperature on the side the air comes from. [K]
    laminar_ratio : float
        Start of the laminar branch. [-]

    Returns
    -------
    numpy.ndarray
        qm = C ρ0 p1 √(T0/T1) ψ(p2/p1) (ISO 6358-1 Eqs 1-3), in [t/s] (× 1e6 for g/s).
    """
    p1 = np.asarray(upstream, dtype=float)
    p2 = np.asarray(downstream, dtype=float)
    forward = p1 >= p2
    hi = np.where(forward, p1, p2)
    lo = np.where(forward, p2, p1)
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = np.where(hi > 0, lo / hi, 1.0)
    q = conductance * ANR_DENSITY * hi * np.sqrt(ANR_TEMPERATURE / np.asarray(temperature, dtype=float))
    q = q * flow_function(ratio, critical_ratio, subsonic_index, laminar_ratio)
    return np.where(forward, q, -q)


def conductance(text: str | float, *, where: str | None = None) -> float:
    """Read a sonic conductance with its unit ("1.5 dm3/(s*bar)", "1.5 l/(s bar)") into [mm³/(s·MPa)].

    A bare number is taken in dm³/(s·bar), the catalogue unit (written as text, with a
    :class:`~lssa.dynamics.quantities.UnitNote` saying so).

    Parameters
    ----------
    text : str or float
        C with a unit of volume per time per pressure (ANR volume), or a bare number in dm³/(s·bar).
    where : str, optional
        Where it came from, for messages.

    >>> conductance("1.5 dm3/(s*bar)")
    15000000.0
    >>> conductance(1.5)
    15000000.0
    """
    from .quantities import CONDUCTANCE, parse_derived

    value = parse_derived(text, CONDUCTANCE, where=where, note=isinstance(text, str))
    if value < 0:
        raise InputError(f"sonic conductance C = {text!r}: must not be negative", where=where)
    return value


@dataclass(frozen=True)
class Valve:
    """A restriction with the ISO 6358 flow characteristic (a valve, a fitting, a leak).

    Parameters
    ----------
    conductance : float
        C, sonic conductance in ANR volume. [mm³/(s·MPa)] (1 dm³/(s·bar) = 1e7)
    critical_ratio : float
        b, 0 < b < 1. [-]
    subsonic_index : float
        m, 0 < m <= 1 (0.5 by default). [-]
    laminar_ratio : float
        Start of the laminar branch, b < laminar_ratio < 1. [-]
    name : str
        What it is (for the summary).

    Examples
    --------
    >>> Valve(conductance("1 dm3/(s*bar)"), 1.2)
    Traceback (most recent call last):
    ...
    lssa.errors.InputError: valve: critical pressure ratio b = 1.2: must be in (0, 1)
    """

    conductance: float
    critical_ratio: float
    subsonic_index: float = 0.5
    laminar_ratio: float = LAMINAR_RATIO
    name: str = ""

    def __post_init__(self) -> None:
        for key in ("conductance", "critical_ratio", "subsonic_index", "laminar_ratio"):
            value = getattr(self, key)
            if (
                isinstance(value, bool)
                or not isinstance(value, (int, float, np.integer, np.floating))
                or not math.isfinite(value)
            ):
                raise InputError(f"valve: {key} = {value!r}: must be a finite number")
            object.__setattr__(self, key, float(value))
        if self.conductance < 0:
            raise InputError(
                f"valve: sonic conductance C = {self.conductance / 1e7:g} dm3/(s*bar): must not be negative"
            )
        if not 0.0 < self.critical_ratio < 1.0:
            raise InputError(f"valve: critical pressure ratio b = {self.critical_ratio:g}: must be in (0, 1)")
        if not 0.0 < self.subsonic_index <= 1.0:
            raise InputError(f"valve: subsonic index m = {self.subsonic_index:g}: must be in (0, 1]")
        if not self.critical_ratio < self.laminar_ratio < 1.0:
            raise InputError(
                f"valve: laminar_ratio = {self.laminar_ratio:g}: must be between b = {self.critical_ratio:g} and 1"
            )

    @classmethod
    def from_cv(
        cls, cv: float, critical_ratio: float = 0.3, *, per_cv: float = CONDUCTANCE_PER_CV, **kw
    ) -> "Valve":
        """From a catalogue Cv [US gal/min at 1 psi] with C = `per_cv` · Cv [dm³/(s·bar)] (≈ 4, see
        :data:`CONDUCTANCE_PER_CV`; an approximation, since Cv is measured with water)."""
        if cv < 0:
            raise InputError(f"valve: Cv = {cv:g}: must not be negative")
        return cls(per_cv * cv * 1e7, critical_ratio, **kw)

    @classmethod
    def from_kv(
        cls, kv: float, critical_ratio: float = 0.3, *, per_cv: float = CONDUCTANCE_PER_CV, **kw
    ) -> "Valve":
        """From a catalogue Kv [m³/h of water at 1 bar]: Cv = Kv / 0.865 (:data:`KV_PER_CV`), then :meth:`from_cv`."""
        if kv < 0:
            raise InputError(f"valve: Kv = {kv:g}: must not be negative")
        return cls.from_cv(kv / KV_PER_CV, critical_ratio, per_cv=per_cv, **kw)

    @classmethod
    def from_orifice(
        cls,
        diameter: float,
        discharge_coefficient: float = 0.8,
        critical_ratio: float = NOZZLE_CRITICAL_RATIO,
        **kw,
    ) -> "Valve":
        """A sharp orifice of `diameter` [mm] with a discharge coefficient Cd [-].

        Choked isentropic nozzle flow, qm = Cd A p1 √(γ/(R T1)) (2/(γ+1))^((γ+1)/(2(γ-1))), equals
        C ρ0 p1 √(T0/T1) for C = Cd A √γ (2/(γ+1))^((γ+1)/(2(γ-1))) / (ρ0 √(R T0)): about
        0.199 dm³/(s·bar) per mm² of effective area Cd A (JIS B 8390's S ≈ 5 C). b defaults to
        the ideal nozzle's 0.528.
        """
        if diameter < 0 or not 0 < discharge_coefficient <= 1:
            raise InputError(
                f"orifice: diameter {diameter:g} mm must not be negative and Cd {discharge_coefficient:g} must be in (0, 1]"
            )
        g = HEAT_RATIO
        psi = math.sqrt(g) * (2.0 / (g + 1.0)) ** ((g + 1.0) / (2.0 * (g - 1.0)))
        area = discharge_coefficient * math.pi * diameter**2 / 4.0
        return cls(
            area * psi / (ANR_DENSITY * math.sqrt(GAS_CONSTANT * ANR_TEMPERATURE)), critical_ratio, **kw
        )

    @property
    def conductance_dm3_s_bar(self) -> float:
        """C in the catalogue unit. [dm³/(s·bar)]"""
        return self.conductance / 1e7

    def mass_flow(
        self,
        upstream: ArrayLike,
        downstream: ArrayLike,
        temperature: ArrayLike = ANR_TEMPERATURE,
        opening: ArrayLike = 1.0,
    ):
        """Mass flow from `upstream` to `downstream` [MPa abs] at `opening` (0-1: C scales with it). [t/s]"""
        out = mass_flow(
            upstream,
            downstream,
            self.conductance,
            self.critical_ratio,
            self.subsonic_index,
            temperature,
            self.laminar_ratio,
        ) * np.asarray(opening, dtype=float)
        return float(out) if np.ndim(out) == 0 else out

    def __str__(self) -> str:
        """The constants by their ISO 6358 names, e.g. ``sonic conductance C = 1 dm3/(s*bar), critical
        pressure ratio b = 0.3, subsonic index m = 0.5`` (after ``name: `` if it has a name)."""
        label = f"{self.name}: " if self.name else ""
        return (
            f"{label}sonic conductance C = {self.conductance_dm3_s_bar:.4g} dm3/(s*bar), "
            f"critical pressure ratio b = {self.critical_ratio:.3g}, subsonic index m = {self.subsonic_index:.3g}"
        )


def flow_scalar(
    p1: float,
    p2: float,
    c: float,
    b: float,
    m: float,
    t1: float,
    alpha: float,
    beta: float,
    laminar_ratio: float,
) -> float:
    """:func:`mass_flow` for scalars with :func:`_laminar_coefficients` precomputed (the ODE's fast path). [t/s]"""
    if p1 < p2:
        return -flow_scalar(p2, p1, c, b, m, t1, alpha, beta, laminar_ratio)
    if p1 <= 0.0:
        return 0.0
    r = p2 / p1
    if r <= b:
        psi = 1.0
    elif r < laminar_ratio:
        x = (r - b) / (1.0 - b)
        psi = (1.0 - x * x) ** m
    else:
        s = 1.0 - r
        psi = s * (alpha + beta * s)
    return c * ANR_DENSITY * p1 * math.sqrt(ANR_TEMPERATURE / t1) * psi
