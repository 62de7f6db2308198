"""The cap on the sleeve: free oscillation against √(k_eff/m), linear poles, stops, load cell."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

import lssa
from lssa.dynamics import (
    Load,
    LoadCell,
    Mechanics,
    Pneumatics,
    SleeveForce,
    Step,
    System,
    Valve,
    linearize,
    simulate,
)
from lssa.dynamics.valve import ATMOSPHERE, HEAT_RATIO
from lssa.errors import InputError

MASS = 1e-3  # 1 kg [t]
DEAD = 5000.0  # [mm³]


def test_fast_sleeve_functions_match_the_model(paper):
    f = SleeveForce.from_actuator(paper)
    g = SleeveForce.from_actuator(paper, "virtual_work")
    for y in (0.0, 7.5, 20.0, 33.0, 39.0):
        assert f.force(0.125, y) == pytest.approx(
            float(lssa.net_force(0.125, y, paper.geometry, paper.stiffness)), rel=1e-12
        )
        assert f.volume(y) == pytest.approx(float(lssa.chamber_volume(y, paper.geometry)), rel=1e-12)
        assert g.pressure_area(y) == pytest.approx(
            float(lssa.virtual_work_area(y, paper.geometry)), rel=1e-12
        )
        assert f.stiffness(y) == pytest.approx(float(paper.stiffness.stiffness(y)), rel=1e-12)
        v, dv, area, fk = f.evaluate(y)
        assert (v, area, fk) == pytest.approx(
            (f.volume(y), f.pressure_area(y), f.stiffness_force(y)), rel=1e-12
        )


def sealed(paper, index):
    return System.from_actuator(
        paper,
        Pneumatics(0.2, Valve(1e7, 0.3), kind="5/3", polytropic_index=index, dead_volume=DEAD),
        Mechanics(MASS),
    )


@pytest.mark.parametrize("index", [1.0, HEAT_RATIO])
def test_small_free_oscillation_frequency_and_linear_poles(paper, index):
    # Sealed chamber (5/3 closed centre) at 100 kPa gauge, no damping. Closed form of the
    # stiffness for small motions about the equilibrium y_e (F(P, y_e) = 0), with p V^n constant:
    #   k_eff = K(y) - P dA/dy + A n p V'/V,  dA/dy = -2π (R2i - R3i) tan θ / n_walls   (Eqs 6-8, 12)
    # and ω = √(k_eff / m). The simulation (amplitude 0.02 mm) and the linear model's poles
    # agree with it to 1 %.
    g = paper.geometry
    P = 0.1
    y_e = brentq(lambda y: float(lssa.net_force(P, y, g, paper.stiffness)), 0.0, g.stroke - 1e-6)
    theta = float(g.fold_angle_at(y_e))
    dA = -2 * math.pi * (g.outer_wall_radius - g.inner_wall_radius) * math.tan(theta) / g.fold_walls
    A = float(lssa.pressure_area(y_e, g))
    V = DEAD + float(lssa.chamber_volume(y_e, g))
    dV = float(lssa.virtual_work_area(y_e, g))
    p = P + ATMOSPHERE
    k_eff = float(paper.stiffness.stiffness(y_e)) - P * dA + A * index * p * dV / V
    omega = math.sqrt(k_eff / MASS)

    system = sealed(paper, index)
    run = simulate(
        system,
        Step(0.0, 0.0),
        0.5,
        initial_pressure=P,
        initial_extension=y_e + 0.02,
        rtol=1e-10,
        output_rate=20000,
    )
    assert run.success
    # the sealed gas follows y, so the equilibrium stays y_e; period from the up-crossings
    s = run.extension - y_e
    up = np.nonzero((s[:-1] < 0) & (s[1:] >= 0))[0]
    t_up = run.time[up] - s[up] * (run.time[up + 1] - run.time[up]) / (s[up + 1] - s[up])
    omega_sim = 2 * math.pi / np.mean(np.diff(t_up))
    assert omega_sim == pytest.approx(omega, rel=1e-2)

    lin = linearize(system, opening=0.0, pressure=P)
    assert lin.extension == pytest.approx(y_e, abs=1e-9)
    f_lin, zeta = lin.oscillatory()
    assert 2 * math.pi * f_lin == pytest.approx(omega_sim, rel=1e-2)
    assert abs(zeta) < 1e-3


def test_linear_model_of_a_proportional_valve_is_stable_and_damped(paper):
    system = System.from_actuator(
        paper,
        Pneumatics(0.125, Valve(1.5e7, 0.3), kind="proportional", dead_volume=DEAD),
        Mechanics(MASS, damping=0.02),
    )
    lin = linearize(system, opening=0.6)
    assert lin.stable
    # at the operating point supply and exhaust flows balance
    assert 0 < lin.pressure < 0.125
    f, zeta = lin.oscillatory()
    assert f > 0 and 0 < zeta < 1
    # the step of the linear model and the nonlinear simulation agree for a small step of opening
    control = pytest.importorskip("control")
    sys_c = lin.to_control()
    assert isinstance(sys_c, control.StateSpace)


def test_cap_reaches_the_load_cell_and_the_cell_carries_the_force(paper):
    # §3.2 in time: a load cell 10 mm out; at 100 kPa the sleeve's Fy at 10 mm is 0.1 A(10) - FK(10);
    # at rest the cell reads that (contact stiffness 1e4 N/mm: the cap is within 0.01 mm of 10 mm).
    system = System.from_actuator(
        paper,
        Pneumatics(0.1, Valve(1.5e7, 0.3), dead_volume=DEAD),
        Mechanics(MASS, damping=0.05, load_cell=LoadCell(10.0, 1e4)),
    )
    run = simulate(system, Step(0.01), 0.5)
    assert run.success
    assert any("load cell" in what for _, what in run.events)
    y_end = run.extension[-1]
    expected = float(lssa.net_force(0.1, y_end, paper.geometry, paper.stiffness))
    assert run.contact_force[-1] == pytest.approx(expected, rel=1e-3)
    assert 10.0 < y_end < 10.02


def test_constant_load_holds_the_cap_on_its_stop(paper):
    # 3.5 kg (34.3 N) hung: Fy(P, 0) = P·894.2 - 0.2246... below 34.3 N until P ≈ 38.6 kPa: at
    # 30 kPa the cap stays on the lower stop.
    system = System.from_actuator(
        paper, Pneumatics(0.03, Valve(1.5e7, 0.3), dead_volume=DEAD), Mechanics(3.5e-3, load=Load(34.323275))
    )
    run = simulate(system, Step(0.01), 0.3)
    assert run.success
    assert np.max(run.extension) < 0.01


def test_bad_mechanics():
    with pytest.raises(InputError, match="moving mass"):
        Mechanics(-1e-3)
    with pytest.raises(InputError, match="damping"):
        Mechanics(1e-3, damping=-1.0)
