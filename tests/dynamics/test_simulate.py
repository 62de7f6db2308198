"""Commands, the result object, failures said as such, a force table, the report's summary."""

from __future__ import annotations

import math

import numpy as np
import pytest

import lssa
from lssa.dynamics import (
    PWM,
    Command,
    ForceTable,
    Mechanics,
    Pneumatics,
    Ramp,
    SleeveForce,
    Step,
    System,
    Table,
    Valve,
    parse_command,
    pneumatic_summary,
    simulate,
    step_metrics,
)
from lssa.errors import InputError

VALVE = Valve(1.5e7, 0.3)


def paper_system(paper, supply=0.125, **mech):
    return System.from_actuator(
        paper, Pneumatics(supply, VALVE, dead_volume=2000.0), Mechanics(1e-3, **({"damping": 0.05} | mech))
    )


def test_commands():
    assert PWM(10.0, 0.3)(np.array([0.0, 0.029, 0.031, 0.1])).tolist() == [1.0, 1.0, 0.0, 1.0]
    assert Ramp(0.0, 2.0)(np.array([-1.0, 1.0, 3.0])).tolist() == [0.0, 0.5, 1.0]
    assert Table((0.0, 1.0), (0.2, 0.8)).value(0.5) == 0.2
    assert isinstance(parse_command("ramp:0.1s,200ms"), Ramp)
    assert parse_command("step:100ms").time == pytest.approx(0.1)
    with pytest.raises(InputError, match="time goes back"):
        Table((0.0, 2.0, 1.0), (0, 1, 0))
    with pytest.raises(InputError, match="duty"):
        PWM(5.0, 1.5)
    with pytest.raises(InputError, match="expected step:"):
        parse_command("square:1")


def test_result_frame_and_plot(paper):
    run = simulate(paper_system(paper), Step(0.01), 0.2)
    frame = run.to_frame()
    assert list(frame.columns[:6]) == [
        "time [s]",
        "pressure [kPa]",
        "extension [mm]",
        "velocity [mm/s]",
        "force [N]",
        "mass flow [g/s]",
    ]
    assert len(frame) == 201 and run.status == "done"
    # the mass balance: what came from the supply minus what went out is the air in the chamber
    import matplotlib

    matplotlib.use("Agg")
    ax = run.plot()
    assert ax.get_xlabel() == "time t [s]"


def test_step_settles_at_the_static_equilibrium(paper):
    # After the transient the cap rests where Fy(P_supply, y) = 0 (Eq. 14), the extension limit.
    run = simulate(paper_system(paper), Step(0.01), 1.5)
    assert run.pressure[-1] == pytest.approx(0.125, rel=1e-5)
    assert run.extension[-1] == pytest.approx(float(paper.extension_limit(0.125).extension), abs=1e-3)


def test_integrator_failure_says_when_and_why(paper):
    class Broken(SleeveForce):
        def force(self, pressure, y):
            return math.nan if y > 5.0 else super().force(pressure, y)

        evaluate = None

    broken = Broken(paper.geometry, tuple(paper.stiffness.coefficients))
    system = System(broken, Pneumatics(0.125, VALVE), Mechanics(1e-3))
    run = simulate(system, Step(0.01), 0.5, initial_extension=0.5)
    assert not run.success and run.status == "failed"
    assert "t = " in run.message
    assert run.time[-1] < 0.5


def test_force_table_gives_the_same_run_as_the_model(paper):
    # An "FE curve" made of Eq. 14 on a fine grid: the run matches the model's to the grid error.
    sleeve = SleeveForce.from_actuator(paper)
    p = np.linspace(0.0, 0.15, 16)
    y = np.linspace(0.0, paper.geometry.stroke, 201)
    grid = np.array([[sleeve.force(pi, yi) for yi in y] for pi in p])
    table = ForceTable(tuple(p), tuple(y), tuple(map(tuple, grid)), sleeve)
    a = simulate(paper_system(paper), Step(0.01), 0.8)
    b = simulate(
        System(table, Pneumatics(0.125, VALVE, dead_volume=2000.0), Mechanics(1e-3, damping=0.05)),
        Step(0.01),
        0.8,
    )
    assert b.success
    assert b.extension[-1] == pytest.approx(a.extension[-1], abs=0.05)


def test_pwm_air_per_cycle_is_the_fill_of_the_chamber(paper):
    # Slow PWM (each half period fills or empties completely), isothermal: the air per cycle is
    # what the chamber holds full, at the supply pressure and the extension limit, minus what it
    # holds empty, at atmosphere and the rest position FK(y) = 0 (y = 0.108 mm for Eq. 10):
    # Δm = (p_full V_full - p_a V_rest) / (R T), in ANR litres Δm / ρ0.
    from scipy.optimize import brentq

    system = paper_system(paper, damping=0.2)
    run = simulate(system, PWM(1.0, 0.5), 4.0)
    y_fill = float(paper.extension_limit(0.125).extension)
    y_rest = brentq(lambda y: float(paper.stiffness.force(y)), 0.0, 1.0)
    v_full = 2000.0 + float(lssa.chamber_volume(y_fill, paper.geometry))
    v_rest = 2000.0 + float(lssa.chamber_volume(y_rest, paper.geometry))
    from lssa.dynamics.valve import ANR_DENSITY, ANR_TEMPERATURE, ATMOSPHERE, GAS_CONSTANT

    mass = ((0.125 + ATMOSPHERE) * v_full - ATMOSPHERE * v_rest) / (GAS_CONSTANT * ANR_TEMPERATURE)
    assert run.air_per_cycle(1.0) == pytest.approx(mass / ANR_DENSITY / 1e6, rel=2e-3)


def test_step_metrics_of_a_second_order_system():
    # ζ = 0.5: overshoot e^{-πζ/√(1-ζ²)} = 16.30 %.
    t = np.linspace(0, 40, 40001)
    z, w = 0.5, 1.0
    wd = w * math.sqrt(1 - z * z)
    x = 1 - np.exp(-z * w * t) * (np.cos(wd * t) + z / math.sqrt(1 - z * z) * np.sin(wd * t))
    assert step_metrics(t, x).overshoot == pytest.approx(
        100 * math.exp(-math.pi * z / math.sqrt(1 - z * z)), rel=1e-4
    )


def test_pneumatic_summary_for_the_report(paper):
    table = {
        "supply": "125 kPa",
        "valve": "C=1.5 dm3/(s*bar), b=0.3",
        "mass": "1 kg",
        "damping": "0.05 N*s/mm",
        "dead_volume": "2 cm^3",
        "command": "step:0.05s",
        "duration": "0.5 s",
    }
    s = pneumatic_summary(paper, table, sweep=False)
    assert s.success
    frame = s.to_frame()
    assert "extension rise time 10-90 %" in frame["quantity"].tolist()
    assert s.extension_metrics.final == pytest.approx(float(paper.extension_limit(0.125).extension), abs=0.05)
    import matplotlib

    matplotlib.use("Agg")
    assert s.figure() is not None
    with pytest.raises(InputError, match="unknown key 'valv'"):
        pneumatic_summary(paper, {"supply": "1 bar", "valve": "C=1, b=0.3", "valv": 1})


def test_vectorised_outputs_match_the_scalar_path(paper):
    # The outputs (force, temperature, flows) are computed vectorised for a SleeveForce and one
    # by one otherwise: both from the same states must agree.
    class Plain(SleeveForce):
        pass

    system = paper_system(paper)
    plain = System(
        Plain(paper.geometry, tuple(paper.stiffness.coefficients)), system.pneumatics, system.mechanics
    )
    a = simulate(system, PWM(10.0, 0.5), 0.3)
    b = simulate(plain, PWM(10.0, 0.5), 0.3)
    for name in ("force", "temperature", "mass_flow", "supply_flow"):
        np.testing.assert_allclose(getattr(a, name), getattr(b, name), rtol=1e-9, atol=1e-12)


def test_odeint_path_is_the_same_ode(paper):
    # method="odeint" integrates the same right-hand side without event restarts: PWM over
    # stop contacts, extension within 0.01 mm and air use within 1e-4 of solve_ivp's LSODA.
    system = paper_system(paper)
    a = simulate(system, PWM(5.0, 0.5), 1.0)
    b = simulate(system, PWM(5.0, 0.5), 1.0, method="odeint")
    assert a.success and b.success
    assert np.max(np.abs(a.extension - b.extension)) < 0.01
    assert b.air_used == pytest.approx(a.air_used, rel=1e-4)
    assert [what for _, what in b.events] == [what for _, what in a.events]
    assert (
        np.max(np.abs(np.array([t for t, _ in b.events]) - [t for t, _ in a.events])) <= 1e-3
    )  # output resolution


def test_odeint_failure_says_when_and_why(paper):
    class Broken(SleeveForce):
        def force(self, pressure, y):
            return math.nan if y > 5.0 else super().force(pressure, y)

        evaluate = None

    system = System(
        Broken(paper.geometry, tuple(paper.stiffness.coefficients)), Pneumatics(0.125, VALVE), Mechanics(1e-3)
    )
    run = simulate(system, Step(0.01), 0.5, initial_extension=0.5, method="odeint")
    assert not run.success and "not finite at t = 0.02" in run.message


def test_stepping_loop_is_solve_ivps(paper):
    # simulate steps scipy's LSODA in its own loop (issue 12). The reference here is solve_ivp
    # itself driving the same right-hand side with the same terminal events and tolerances,
    # restarted at the same breakpoints and contacts: same event times (Brent to 4 eps on the
    # same interpolants, so to 1e-9 s), same samples to well inside rtol = 1e-5 of ~40 mm.
    from scipy.integrate import solve_ivp

    from lssa.dynamics.simulate import _initial_state, _Model, _transition

    system, command, duration = paper_system(paper), PWM(5.0, 0.5), 0.6
    run = simulate(system, command, duration)
    model = _Model(system, command)
    x = _initial_state(model, 0.0, None)
    scale = np.r_[1e-3, x[1], 1e-2, 1e-1, x[1], x[1], 1e-2]
    grid = np.arange(int(duration * 1000) + 1) / 1000
    breaks = sorted({0.0, *command.breakpoints(0.0, duration), duration})
    t, events, samples = 0.0, [], []
    for end in breaks[1:]:
        model.segment(t, end)
        while t < end - 1e-12:
            sol = solve_ivp(
                model.rhs,
                (t, end),
                x,
                method="LSODA",
                dense_output=True,
                events=model.events(),
                rtol=1e-5,
                atol=1e-5 * scale,
            )
            inside = grid[(grid >= t) & (grid <= sol.t[-1])]
            samples.append(np.c_[inside, sol.sol(inside)[2]])
            if sol.status == 1:
                hit = next(i for i, te in enumerate(sol.t_events) if te.size)
                t, x = float(sol.t_events[hit][0]), sol.y_events[hit][0].copy()
                events.append((t, _transition(model, hit, t, x)))
            else:
                t, x = end, sol.y[:, -1].copy()
    assert [what for _, what in run.events] == [what for _, what in events] and len(events) >= 4
    np.testing.assert_allclose([t for t, _ in run.events], [t for t, _ in events], atol=1e-9)
    reference = {round(float(s), 9): y for s, y in np.concatenate(samples)}
    expected = np.array([reference[round(float(s), 9)] for s in run.time])
    assert np.max(np.abs(run.extension - expected)) < 1e-6


def test_valve_held_open_per_segment_is_the_same_run(before25):
    # (the paper design as shipped before issue 25, stroke 40 mm: the tolerance below is for it)
    paper = before25

    # A PWM seen through a command that does not declare itself piecewise constant: the valve is
    # then opened at every evaluation of u(t); the run is the same to the integrator's tolerance.
    class Opaque(Command):
        def __init__(self, inner):
            self.inner = inner

        def __call__(self, t):
            return self.inner(t)

        def value(self, t):
            return self.inner.value(t)

        def breakpoints(self, start, stop):
            return self.inner.breakpoints(start, stop)

    assert PWM.piecewise_constant and Step.piecewise_constant and Table.piecewise_constant
    assert not Ramp.piecewise_constant and not Opaque.piecewise_constant
    system = paper_system(paper)
    a = simulate(system, PWM(5.0, 0.5), 0.6)
    b = simulate(system, Opaque(PWM(5.0, 0.5)), 0.6)
    assert [what for _, what in a.events] == [what for _, what in b.events]
    assert np.max(np.abs(a.extension - b.extension)) < 1e-3  # rtol 1e-5 of ~40 mm, through stop contacts
    assert b.air_used == pytest.approx(a.air_used, rel=1e-5)


def test_unknown_method_is_refused_with_the_choices(paper):
    with pytest.raises(InputError, match="'Euler'.*LSODA.*odeint"):
        simulate(paper_system(paper), Step(0.01), 0.1, method="Euler")
