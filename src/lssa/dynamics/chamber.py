"""The chamber as a polytropic control volume, and the valve arrangement that feeds it.

The air in the chamber has pressure p (absolute), mass M and temperature T = p V / (M R). The
energy balance of an open control volume with polytropic heat exchange (Richer and Hurmuzlu
[1], Eq. 6) gives

    dp/dt = (R / V) (n_c T_in q_in - n_d T q_out) - n_v p (dV/dt) / V
    dM/dt = q_in - q_out

with q_in the mass flows into the chamber at their source temperature T_in (the supply's), q_out
the flows out at the chamber's T, and the polytropic indices n_c (charging), n_d (discharging)
and n_v = (n_c + n_d) / 2 for the work of the moving walls. n = 1 everywhere is the isothermal
chamber (T stays T_supply); n = γ = 1.4 everywhere is the adiabatic one, for which the equation is
the exact first law (c_v d(MT)/dt = c_p T_in q_in - c_p T q_out - p dV/dt).

The volume comes from the sleeve's geometry: ``V(y) = dead_volume + chamber_volume(y)``
(:func:`lssa.chamber_volume`) and ``dV/dt = virtual_work_area(y) · dy/dt``
(:func:`lssa.virtual_work_area`, dV/dy).

Units: pressures [MPa] (absolute inside the ODE; the supply and the results as gauge pressure
above :data:`~lssa.dynamics.valve.ATMOSPHERE`), volumes [mm³], temperatures [K], masses [t] and
mass flows [t/s] (1 g/s = 1e-6 t/s).

References
----------
.. [1] E. Richer and Y. Hurmuzlu, "A high performance pneumatic force actuator system: Part I —
   nonlinear mathematical model", ASME J. Dyn. Sys., Meas., Control 122 (2000) 416-425.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import InputError
from ..units import convert
from .valve import ANR_TEMPERATURE, ATMOSPHERE, Valve

__all__ = ["Pneumatics", "VALVE_KINDS", "pressure_rate", "openings"]

#: Valve arrangements: on/off 3/2 (u >= 0.5 supply, else exhaust), 5/3 closed centre (u >= 0.5
#: supply, u <= -0.5 exhaust, hold between), proportional 3/2 (supply opening u, exhaust 1 - u).
VALVE_KINDS = ("3/2", "5/3", "proportional")


@dataclass(frozen=True)
class Pneumatics:
    """Supply, valve(s), dead volume, heat exchange and leakage of one chamber.

    Parameters
    ----------
    supply_pressure : float
        Gauge pressure of the supply (a regulator's setting). [MPa]
    valve : Valve
        The supply side (supply -> chamber).
    exhaust_valve : Valve, optional
        The exhaust side (chamber -> atmosphere); the same as `valve` when not given.
    kind : str
        One of :data:`VALVE_KINDS`.
    dead_volume : float
        Tube, ports and cap space added to the folded chamber's volume. [mm³]
    polytropic_index : float or (float, float)
        n (1 isothermal ... 1.4 adiabatic), or (n_charging, n_discharging). [-], in [1, 1.67]
    supply_temperature : float
        T of the supply air, also the initial chamber temperature. [K]
    leakage : Valve, optional
        A small conductance from the chamber to atmosphere (printing defects, §4 of the paper).
    atmosphere : float
        Absolute pressure of the exhaust side and of the initial chamber. [MPa]
    """

    supply_pressure: float
    valve: Valve
    exhaust_valve: Valve | None = None
    kind: str = "3/2"
    dead_volume: float = 0.0
    polytropic_index: float | tuple[float, float] = 1.0
    supply_temperature: float = ANR_TEMPERATURE
    leakage: Valve | None = None
    atmosphere: float = ATMOSPHERE

    def __post_init__(self) -> None:
        if not isinstance(self.valve, Valve) or (
            self.exhaust_valve is not None and not isinstance(self.exhaust_valve, Valve)
        ):
            raise InputError("valve and exhaust_valve must be lssa.dynamics.Valve objects", where="valve")
        for key in ("supply_pressure", "dead_volume", "supply_temperature", "atmosphere"):
            value = getattr(self, key)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise InputError(f"{key} = {value!r}: must be a finite number", where=key)
        if self.supply_pressure < 0:
            raise InputError(
                f"supply pressure {convert(self.supply_pressure, 'pressure', 'kPa'):g} kPa (gauge): must not be negative",
                where="supply_pressure",
            )
        if self.dead_volume < 0:
            raise InputError(
                f"dead volume {self.dead_volume:g} mm3: must not be negative", where="dead_volume"
            )
        if not self.supply_temperature > 0:
            raise InputError(
                f"supply temperature {self.supply_temperature:g} K: must be positive",
                where="supply_temperature",
            )
        if not self.atmosphere > 0:
            raise InputError(f"atmosphere {self.atmosphere:g} MPa: must be positive", where="atmosphere")
        if self.kind not in VALVE_KINDS:
            raise InputError(
                f"valve kind {self.kind!r}: expected one of {', '.join(VALVE_KINDS)}", where="kind"
            )
        index = self.polytropic_index
        pair = tuple(index) if isinstance(index, (tuple, list)) else (index, index)
        if len(pair) != 2:
            raise InputError(
                f"polytropic index {index!r}: one value or (charging, discharging)", where="polytropic_index"
            )
        for n in pair:
            if isinstance(n, bool) or not isinstance(n, (int, float)) or not 1.0 <= n <= 1.67:
                raise InputError(
                    f"polytropic index {n!r}: must be in [1, 1.67] (1 isothermal, 1.4 adiabatic air)",
                    where="polytropic_index",
                )
        object.__setattr__(
            self,
            "polytropic_index",
            (float(pair[0]), float(pair[1])) if pair[0] != pair[1] else float(pair[0]),
        )

    @property
    def indices(self) -> tuple[float, float, float]:
        """(n_charging, n_discharging, n_volume). [-]"""
        i = self.polytropic_index
        nc, nd = (i, i) if isinstance(i, float) else i
        return nc, nd, 0.5 * (nc + nd)

    @property
    def exhaust(self) -> Valve:
        """The exhaust side's valve."""
        return self.exhaust_valve if self.exhaust_valve is not None else self.valve

    @property
    def supply_absolute(self) -> float:
        """Absolute supply pressure. [MPa]"""
        return self.supply_pressure + self.atmosphere


def openings(kind: str, command: float) -> tuple[float, float]:
    """(supply opening, exhaust opening), each 0-1, for a valve command u [-].

    >>> openings("3/2", 1.0), openings("3/2", 0.0), openings("5/3", 0.0), openings("proportional", 0.25)
    ((1.0, 0.0), (0.0, 1.0), (0.0, 0.0), (0.25, 0.75))
    """
    if kind == "3/2":
        return (1.0, 0.0) if command >= 0.5 else (0.0, 1.0)
    if kind == "5/3":
        return (1.0, 0.0) if command >= 0.5 else (0.0, 1.0) if command <= -0.5 else (0.0, 0.0)
    u = min(max(command, 0.0), 1.0)
    return u, 1.0 - u


def pressure_rate(
    pressure: float,
    temperature: float,
    volume: float,
    volume_rate: float,
    inflow: float,
    inflow_temperature: float,
    outflow: float,
    indices: tuple[float, float, float],
    gas_constant: float,
) -> float:
    """dp/dt of the polytropic control volume (Richer and Hurmuzlu, Eq. 6). [MPa/s]

    Parameters
    ----------
    pressure, temperature, volume, volume_rate
        p [MPa], T [K], V [mm³], dV/dt [mm³/s].
    inflow, inflow_temperature, outflow
        q_in [t/s] at T_in [K]; q_out [t/s] (at T); both >= 0.
    indices
        (n_c, n_d, n_v). [-]
    gas_constant
        R. [mm²/(s²·K)]

    Examples
    --------
    >>> # choked isothermal filling: dp/dt = R T q / V; 1 g/s of air into 1 litre at 20 °C
    >>> round(pressure_rate(0.1, 293.15, 1e6, 0.0, 1e-6, 293.15, 0.0, (1, 1, 1), 287.05e6), 4)
    0.0841
    """
    nc, nd, nv = indices
    return (
        gas_constant * (nc * inflow_temperature * inflow - nd * temperature * outflow)
        - nv * pressure * volume_rate
    ) / volume
