"""The chamber against closed forms: choked and subsonic filling, adiabatic heating, energy."""

from __future__ import annotations

import math

import numpy as np
import pytest
from dyn_helpers import FixedVolume

import lssa
from lssa.dynamics import Mechanics, Pneumatics, Step, System, Valve, simulate
from lssa.dynamics.valve import ANR_DENSITY, ANR_TEMPERATURE, ATMOSPHERE, GAS_CONSTANT, HEAT_RATIO
from lssa.errors import InputError

C = 1.0e7  # 1 dm³/(s·bar) [mm³/(s·MPa)]
B = 0.3
V = 50_000.0  # 50 cm³ [mm³]
SUPPLY = 0.5  # gauge [MPa]


def fill(index, duration=0.2, rtol=1e-8, **kw):
    system = System(
        FixedVolume(V), Pneumatics(SUPPLY, Valve(C, B), polytropic_index=index, **kw), Mechanics(1e-3)
    )
    return simulate(system, Step(0.0), duration, output_rate=20000, rtol=rtol)


def test_choked_isothermal_filling_is_linear():
    # ISO 6358 choked flow qm = C ρ0 p_s (T = T0) into V at constant T: dp/dt = qm R T / V, linear
    # while p/p_s <= b. p_s = 0.601325 MPa abs, C = 1e7: dp/dt = 1e7 · 1.185e-12 · 0.601325 ·
    # 287.05e6 · 293.15 / 5e4 = 11.99 MPa/s. Choked until p = b p_s = 0.1804 MPa abs.
    run = fill(1.0)
    assert run.success
    ps = SUPPLY + ATMOSPHERE
    expected = C * ANR_DENSITY * ps * GAS_CONSTANT * ANR_TEMPERATURE / V
    p = run.pressure + ATMOSPHERE
    choked = p < 0.99 * B * ps
    slope = np.polyfit(run.time[choked], p[choked], 1)[0]
    assert slope == pytest.approx(expected, rel=5e-3)  # the 0.5 %
    assert slope == pytest.approx(11.99, rel=1e-3)


@pytest.mark.parametrize("index", [1.0, HEAT_RATIO])
def test_subsonic_filling_follows_its_closed_form(index):
    # With ψ = √(1 - x²), x = (p/p_s - b)/(1 - b), and dp/dt = n R T_s qm / V (inflow at T_s):
    # dx/dt = k √(1 - x²) with k = n R T_s C ρ0 / (V (1 - b)), so x = sin(k (t - t_b)) from x = 0
    # at t_b (the end of the choked part, t_b = (b p_s - p_a) / (n R T_s C ρ0 p_s / V)), until the
    # laminar branch takes over at p/p_s = 0.999. Checked to 0.5 % of p_s.
    run = fill(index)
    ps = SUPPLY + ATMOSPHERE
    rate = index * GAS_CONSTANT * ANR_TEMPERATURE * C * ANR_DENSITY / V
    t_b = (B * ps - ATMOSPHERE) / (rate * ps)
    k = rate / (1 - B)
    t = run.time
    p = run.pressure + ATMOSPHERE
    x = np.clip(np.sin(k * np.clip(t - t_b, 0, math.pi / (2 * k))), 0, 1)
    closed = np.where(t < t_b, ATMOSPHERE + rate * ps * t, ps * (B + (1 - B) * x))
    window = (t > 0) & (closed < 0.995 * ps)
    assert np.max(np.abs(p[window] - closed[window])) < 5e-3 * ps


def test_separate_charging_index_governs_filling():
    # (n_charging, n_discharging) = (1.4, 1.0): filling a fixed volume uses only n_c, so the
    # choked slope is 1.4 times the isothermal one (dp/dt = n_c R T_s qm / V).
    ps = SUPPLY + ATMOSPHERE
    slopes = []
    for index in ((1.4, 1.0), 1.0):
        run = fill(index)
        p = run.pressure + ATMOSPHERE
        choked = p < 0.99 * B * ps
        slopes.append(np.polyfit(run.time[choked], p[choked], 1)[0])
    assert slopes[0] / slopes[1] == pytest.approx(1.4, rel=1e-3)


def test_adiabatic_filling_heats_to_the_closed_form():
    # Adiabatic filling from p0 = p_a at T_s: T = T_s p / (p0 + (p - p0)/γ) (first law for an open
    # volume); at p = 0.6 MPa abs: T = 293.15 · 0.6 / (0.101325 + 0.498675/1.4) = 384.7 K.
    run = fill(HEAT_RATIO)
    p = run.pressure + ATMOSPHERE
    p0 = ATMOSPHERE
    expected = ANR_TEMPERATURE * p / (p0 + (p - p0) / HEAT_RATIO)
    assert np.max(np.abs(run.temperature - expected) / expected) < 1e-5
    i = int(np.argmin(np.abs(p - 0.6)))
    assert run.temperature[i] == pytest.approx(ANR_TEMPERATURE * p[i] / (p0 + (p[i] - p0) / 1.4), rel=1e-6)


def test_isothermal_filling_stays_at_supply_temperature():
    run = fill(1.0)
    assert np.max(np.abs(run.temperature - ANR_TEMPERATURE)) < 1e-6 * ANR_TEMPERATURE


def test_energy_balance_of_adiabatic_filling():
    # First law, fixed adiabatic volume: the enthalpy brought in, cp T_s M_in, is the rise of the
    # internal energy, V Δp / (γ - 1). Closed to 1e-6 of the supplied enthalpy.
    run = fill(HEAT_RATIO, rtol=1e-10)
    cp = HEAT_RATIO * GAS_CONSTANT / (HEAT_RATIO - 1)
    supplied = cp * ANR_TEMPERATURE * run.supplied_mass[-1]
    gained = V * (run.pressure[-1] - run.pressure[0]) / (HEAT_RATIO - 1)
    assert abs(supplied - gained) < 1e-6 * supplied


def test_sealed_adiabatic_actuator_conserves_energy(paper):
    # A 5/3 valve in its closed centre seals the chamber; with the virtual-work area the gas force
    # is exactly P dV/dy, so with no damping U + p_a V + ½ M v² + ∫FK dy stays constant
    # (U = p V / (γ - 1)). Checked to 1e-6 of the gas's internal energy change scale.
    system = System.from_actuator(
        paper,
        Pneumatics(0.1, Valve(C, B), kind="5/3", polytropic_index=HEAT_RATIO, dead_volume=5000.0),
        Mechanics(1e-3),
        area="virtual_work",
    )
    run = simulate(system, Step(0.0, 0.0), 0.3, initial_pressure=0.1, initial_extension=5.0, rtol=1e-10)
    assert run.success
    p = run.pressure + ATMOSPHERE
    y = run.extension
    vol = 5000.0 + lssa.chamber_volume(y, paper.geometry)
    spring = np.polyval(np.polyint(paper.stiffness.coefficients), y)
    energy = p * vol / (HEAT_RATIO - 1) + ATMOSPHERE * vol + 0.5 * 1e-3 * run.velocity**2 + spring
    swing = np.ptp(0.5 * 1e-3 * run.velocity**2)
    assert swing > 1.0  # it does move: kinetic energy swings by more than 1 N·mm
    assert np.max(np.abs(energy - energy[0])) < 1e-6 * energy[0]


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"supply_pressure": -0.1}, "supply pressure -100 kPa"),
        ({"dead_volume": -1.0}, "dead volume -1 mm3"),
        ({"polytropic_index": 1.8}, r"polytropic index 1.8: must be in \[1, 1.67\]"),
        ({"polytropic_index": (1.4, 0.9)}, "polytropic index 0.9"),
        ({"kind": "4/2"}, "valve kind"),
    ],
)
def test_bad_pneumatics(kwargs, match):
    base = {"supply_pressure": 0.2, "valve": Valve(C, B)}
    with pytest.raises(InputError, match=match):
        Pneumatics(**(base | kwargs))


def test_choked_leak_empties_exponentially():
    # A sealed chamber (5/3 closed centre) with a leak C_l = 0.01 dm³/(s·bar), b = 0.5, isothermal:
    # while p_a/p <= b the leak is choked, qm = C_l ρ0 p, so dp/dt = -R T C_l ρ0 p / V and
    # p = p0 exp(-t/τ), τ = V / (R T C_l ρ0) = 5e4 / (287.05e6 · 293.15 · 1e5 · 1.185e-12) = 5.014 s.
    leak = Valve(1e5, 0.5)
    system = System(FixedVolume(V), Pneumatics(0.5, Valve(C, B), kind="5/3", leakage=leak), Mechanics(1e-3))
    run = simulate(system, Step(0.0, 0.0), 1.0, initial_pressure=0.5, output_rate=1000, rtol=1e-9)
    p = run.pressure + ATMOSPHERE
    tau = V / (GAS_CONSTANT * ANR_TEMPERATURE * 1e5 * ANR_DENSITY)
    choked = ATMOSPHERE / p <= 0.5
    expected = (0.5 + ATMOSPHERE) * np.exp(-run.time / tau)
    assert np.max(np.abs(p[choked] / expected[choked] - 1)) < 5e-3
    assert tau == pytest.approx(5.014, rel=1e-3)
    assert p[-1] < 0.85 * p[0]  # it did leak
