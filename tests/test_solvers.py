"""Blocked force, extension limit, pressure for a force, equilibrium under a load."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import lssa
import lssa.model.solvers
from conftest import earlier_paper
from lssa import PAPER_EQ10, Actuator, StiffnessPolynomial

PAPER = lssa.load_actuator("paper")


def test_extension_limit_is_a_root(paper):
    limit = paper.extension_limit(np.array([0.05, 0.1, 0.125, 0.15]))
    assert (limit.limited_by == "balance").all()
    force = paper.force(limit.pressure, limit.extension).force
    np.testing.assert_allclose(force, 0.0, atol=1e-8)


def test_extension_limit_hand_computed(simple):
    # Linear stiffness FK = 2 y and θ0 = 0, n S = 40: Fy = P (225 π + 80 π cos θ) - 2 y.
    # At y = 20 (cos θ = √3/2): Fy = 0 when P = 40 / (225 π + 40√3 π) = 0.043266 MPa.
    actuator = Actuator(simple, StiffnessPolynomial((2.0, 0.0)))
    p = 40 / (225 * np.pi + 40 * np.sqrt(3) * np.pi)
    assert float(actuator.extension_limit(p).extension) == pytest.approx(20.0, abs=1e-9)


def test_no_root_is_reported_not_hidden(simple):
    weak = Actuator(simple, StiffnessPolynomial((0.1, 0.0)))  # too soft to stop within the stroke
    limit = weak.extension_limit([0.0, 0.2])
    assert limit.limited_by.tolist() == ["rest", "stroke"]
    assert limit.extension.tolist() == [0.0, pytest.approx(simple.stroke)]


def test_equilibrium_under_load_is_where_force_equals_load(paper):
    load = lssa.units.parse_load("3.5 kg")
    eq = paper.equilibrium_extension(np.linspace(0.05, 0.2, 7), load)
    moving = eq.limited_by == "balance"
    np.testing.assert_allclose(paper.force(eq.pressure[moving], eq.extension[moving]).force, load, atol=1e-8)


def test_load_above_blocked_force_keeps_it_at_rest(paper):
    # 3.5 kg = 34.3 N exceeds the blocked force 0.125 × 894 - ... at 30 kPa (≈ 27 N): no motion.
    eq = paper.equilibrium_extension(0.03, lssa.units.parse_load("3.5 kg"))
    assert str(eq.limited_by) == "rest" and float(eq.extension) == 0.0


def test_pressure_for_force_inverts_net_force(paper):
    y = np.array([0.0, 10.0, 20.0, 30.0])
    p = paper.pressure_for_force(50.0, y).pressure
    np.testing.assert_allclose(paper.force(p, y).force, 50.0, rtol=1e-12)


def test_identification_reproduces_its_own_target_200_kPa_for_160_N():
    # Circular: R1o = R2i was set so that 200 kPa gives Fig. 6's 160 N at rest (issue 25; it was
    # Fig. 5's 112 N at 125 kPa); inverting gives 200 kPa back.
    assert float(PAPER.pressure_for_force(160.0, 0.0).pressure) == pytest.approx(0.2, abs=5e-5)


def test_pressure_for_force_by_hand(simple):
    # simple with FK = 2 y: at y = 20 mm the area is 225 π + 40√3 π = 924.5230 mm², FK = 40 N:
    # P = (50 + 40) / 924.5143 = 0.0973487 MPa; at y = 0, P = 50 / 305 π = 0.0521822 MPa.
    actuator = Actuator(simple, StiffnessPolynomial((2.0, 0.0)))
    p = actuator.pressure_for_force(50.0, np.array([0.0, 20.0])).pressure
    np.testing.assert_allclose(p, [50 / (305 * np.pi), 90 / ((225 + 40 * np.sqrt(3)) * np.pi)], rtol=1e-12)
    from fractions import Fraction

    q = lssa.model.solvers.pressure_for_force(50.0, [Fraction(20)], actuator).pressure
    assert q.dtype == float and float(q[0]) == pytest.approx(
        90 / ((225 + 40 * np.sqrt(3)) * np.pi), rel=1e-12
    )
    assert np.isnan(actuator.pressure_for_force(50.0, 41.0).pressure)


@settings(max_examples=30, deadline=None)
@given(st.lists(st.floats(0.0, 0.3), min_size=2, max_size=8))
def test_extension_limit_non_decreasing_in_pressure(pressures):
    # Fy is increasing in P at every y, so its first zero cannot move back as P grows.
    p = np.sort(np.array(pressures))
    limit = PAPER.extension_limit(p).extension
    assert (np.diff(limit) >= -1e-9).all()


def test_blocked_force_linear_in_pressure_by_hand():
    # Fy(P, 0) = P (A1 + A2 - A3) - FK(0), with the earlier paper geometry (conftest) typed here:
    # A1 = 205.16 π = 644.529, A2 - A3 = 2π · 8.068 · cos 10° · 5 = 249.613 -> 894.142 mm²;
    # FK(0) = -0.2246 N (Eq. 10).
    area = np.pi * (24.6**2 - 20.0**2) + 2 * np.pi * 8.068 * np.cos(np.radians(10)) * 5.0
    assert area == pytest.approx(894.142, abs=1e-3)
    np.testing.assert_allclose(
        earlier_paper().blocked_force([0.0, 0.1, 0.2]).force,
        np.array([0.0, 0.1, 0.2]) * area + 0.2246,
        rtol=1e-12,
    )


def test_nan_pressure_or_load_is_an_error(paper):
    with pytest.raises(lssa.InputError) as info:
        paper.equilibrium_extension([0.1, np.nan], 0.0)
    assert str(info.value) == "pressure = nan: must be a finite number"
    with pytest.raises(lssa.InputError) as info:
        paper.equilibrium_extension(0.1, [1.0, np.inf])
    assert str(info.value) == "load = inf: must be a finite number"


def test_zero_pressure_follows_eq10_offset(paper):
    # FK(0) = -0.2246 N in Eq. 10: Eq. 14 taken literally gives +0.2246 N at rest with no pressure,
    # and the free actuator settles at the root of FK (0.108 mm); documented, not hidden.
    assert float(paper.blocked_force(0.0).force) == pytest.approx(0.2246)
    limit = paper.extension_limit(0.0)
    # the real root of Eq. 10's cubic, by numpy.roots (a peer method): 0.2246 / 2.0789 = 0.10804
    # to first order, less 1.2865e-2 · 0.108² / 2.0789 = 7e-5 from the quadratic term.
    roots = np.roots(PAPER_EQ10.coefficients)
    real = float(roots[np.abs(roots.imag) < 1e-12].real.max())
    assert real == pytest.approx(0.10797, abs=2e-5)
    assert float(limit.extension) == pytest.approx(real, abs=1e-9)
    assert str(limit.limited_by) == "balance"


def _hump(simple):
    # FK = 0.5 y (40 - y): 0 at both ends, 200 N at 20 mm. At 0.1 MPa, P A is 95.8 N at rest and
    # 0.1 (225 + 80 cos θ) π at y, so Fy = 0 twice: first near 5.6 mm, again near 36 mm.
    return Actuator(simple, StiffnessPolynomial((-0.5, 20.0, 0.0)))


def _first_root_by_bisection(f, lo, hi):
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if f(mid) > 0 else (lo, mid)
    return 0.5 * (lo + hi)


def test_equilibrium_stops_at_the_first_root(simple):
    import math

    actuator = _hump(simple)

    def fy(y):  # Eq. 14 for simple, typed here: sin θ = y / 40
        cos = math.sqrt(1 - (y / 40) ** 2)
        return 0.1 * (225 + 80 * cos) * math.pi - (-0.5 * y**2 + 20 * y)

    first = _first_root_by_bisection(fy, 0.0, 20.0)
    assert 5.0 < first < 6.5
    limit = actuator.extension_limit(0.1)
    assert str(limit.limited_by) == "balance"
    assert float(limit.extension) == pytest.approx(first, abs=1e-8)
    # with 2 samples (the two ends, both Fy > 0) the crossing is not bracketed: the folds open
    # fully; `samples` reaches the solver
    coarse = lssa.model.solvers.extension_limit(0.1, actuator, samples=2)
    assert str(coarse.limited_by) == "stroke" and float(coarse.extension) == pytest.approx(40.0)
    coarse = lssa.model.solvers.equilibrium_extension(0.1, 0.0, actuator, samples=2)
    assert str(coarse.limited_by) == "stroke"


def test_equilibrium_result_and_frame(simple):
    actuator = Actuator(simple, StiffnessPolynomial((2.0, 0.0)))
    # integer inputs are read as floats; pressure (3,) against load (2, 1) gives a 2 x 3 grid
    eq = actuator.equilibrium_extension([0, 1, 0], [[0], [1000]])
    assert eq.pressure.dtype == float and eq.load.dtype == float
    assert eq.extension.shape == (2, 3)
    np.testing.assert_array_equal(eq.load, [[0.0] * 3, [1000.0] * 3])
    # FK = 2 y: at 1 MPa, Fy = 1 · A(y) - 2 y > 0 over the stroke (A >= 225 π) -> stroke; with
    # 1000 N > 305 π N at rest -> rest; at P = 0, Fy = -2 y <= 0 from the start -> rest.
    assert eq.limited_by.tolist() == [["rest", "stroke", "rest"], ["rest", "rest", "rest"]]
    frame = eq.to_frame()
    assert list(frame.columns) == ["pressure [kPa]", "load [N]", "extension [mm]", "limited by", "success"]
    assert frame["pressure [kPa]"].tolist() == [0.0, 1000.0, 0.0, 0.0, 1000.0, 0.0]
    assert frame["load [N]"].tolist() == [0.0, 0.0, 0.0, 1000.0, 1000.0, 1000.0]
    assert frame["extension [mm]"].tolist() == [0.0, pytest.approx(40.0), 0.0, 0.0, 0.0, 0.0]
    assert frame["limited by"].tolist() == ["rest", "stroke", "rest", "rest", "rest", "rest"]


# --- the result objects: values, success/status/message, frames, plots (issue 13) ---


def _linear(simple):
    # simple sleeve (θ0 = 0, n S = 40 mm: A(y) = 225 π + 80 π cos θ, sin θ = y / 40) with FK = 2 y
    return Actuator(simple, StiffnessPolynomial((2.0, 0.0)))


def test_message_names_every_failure_and_how_many():
    from lssa.model.solvers import _message

    # texts of scipy.optimize.elementwise's status codes, typed from its documentation
    assert _message(np.array(0), "x") == "x: converged"
    assert _message(np.array([0]), "x") == "x: converged"
    assert _message(np.array([0, 0, 0]), "x") == "x: all 3 converged"
    assert _message(np.array([0, 0]), "x") == "x: all 2 converged"
    # codes in ascending order, each with its count; an unknown code by its number
    status = np.array([0, -1, -3, -3, -2, -4, -7, 0])
    assert _message(status, "x") == (
        "x: 6 of 8 did not converge (1 status -7, 1 stopped by a callback, 2 a non-finite value was encountered, "
        "1 the maximum number of iterations was reached, 1 the initial bracket was invalid); their values are NaN"
    )
    assert _message(np.array([1]), "x") == "x: 1 of 1 did not converge (1 status 1); their values are NaN"


def test_blocked_force_result_by_hand(simple):
    from fractions import Fraction

    # Fy(P, 0) = P · 305 π - FK(0) = 305 π P (FK = 2 y); a NaN pressure gives a NaN force, status -3
    r = lssa.model.solvers.blocked_force([Fraction(1, 10), 0.2, np.nan], _linear(simple))
    assert r.pressure.dtype == float and r.pressure[:2].tolist() == [0.1, 0.2] and np.isnan(r.pressure[2])
    assert r.extension.tolist() == [0.0, 0.0, 0.0]
    np.testing.assert_allclose(r.force[:2], [30.5 * np.pi, 61 * np.pi], rtol=1e-12)
    assert r.success.tolist() == [True, True, False] and r.status.tolist() == [0, 0, -3]
    assert (
        r.message
        == "blocked force: 1 of 3 did not converge (1 a non-finite value was encountered); their values are NaN"
    )
    assert not r.converged
    # pressure (2, 1) against two designs (S = 7, 8 mm: A(0) = 295 π, 305 π) gives a 2 x 2 grid
    two = Actuator(
        dataclasses.replace(simple, fold_length=np.array([7.0, 8.0])), StiffnessPolynomial((2.0, 0.0))
    )
    grid = lssa.model.solvers.blocked_force(np.array([[0.1], [0.2]]), two)
    assert grid.pressure.tolist() == [[0.1, 0.1], [0.2, 0.2]] and grid.extension.shape == (2, 2)
    np.testing.assert_allclose(
        grid.force, [[29.5 * np.pi, 30.5 * np.pi], [59 * np.pi, 61 * np.pi]], rtol=1e-12
    )
    assert grid.message == "blocked force: all 4 converged" and grid.converged
    assert lssa.model.solvers.blocked_force(0.1, _linear(simple)).message == "blocked force: converged"


def test_blocked_force_frame_and_plot(simple):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    r = lssa.model.solvers.blocked_force([0.1, 0.2], _linear(simple))
    frame = r.to_frame()
    assert list(frame.columns) == ["pressure [kPa]", "extension [mm]", "force [N]", "success"]
    assert frame["pressure [kPa]"].tolist() == pytest.approx([100.0, 200.0])
    assert frame["extension [mm]"].tolist() == [0.0, 0.0] and frame["success"].tolist() == [True, True]
    np.testing.assert_allclose(frame["force [N]"], [30.5 * np.pi, 61 * np.pi], rtol=1e-12)
    ax = r.plot()
    assert tuple(ax.figure.get_size_inches()) == (6.0, 4.0)
    (line,) = ax.get_lines()
    np.testing.assert_allclose(line.get_xdata(), [100.0, 200.0])
    np.testing.assert_allclose(line.get_ydata(), [30.5 * np.pi, 61 * np.pi], rtol=1e-12)
    assert line.get_marker() == "o" and line.get_linestyle() == "-"
    assert line.get_label() == "blocked force (Eq. 14, y = 0)"
    assert ax.get_xlabel() == "pressure P [kPa]" and ax.get_ylabel() == "blocked force [N]"
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["blocked force (Eq. 14, y = 0)"]
    plt.close(ax.figure)
    fig, given_ax = plt.subplots()
    assert r.plot(ax=given_ax) is given_ax and len(given_ax.get_lines()) == 1
    plt.close(fig)


def test_pressure_for_force_result_by_hand(simple):
    from fractions import Fraction

    # P = (Fy + FK(y)) / A(y): at y = 0, 50 / 305 π; at y = 20 mm, 90 / ((225 + 40√3) π); at 41 mm
    # (beyond the 40 mm stroke) NaN, status -3
    r = lssa.model.solvers.pressure_for_force([Fraction(50)], np.array([0.0, 20.0, 41.0]), _linear(simple))
    assert r.force.dtype == float and r.force.tolist() == [50.0, 50.0, 50.0]
    assert r.extension.tolist() == [0.0, 20.0, 41.0]
    np.testing.assert_allclose(
        r.pressure[:2], [50 / (305 * np.pi), 90 / ((225 + 40 * np.sqrt(3)) * np.pi)], rtol=1e-12
    )
    assert np.isnan(r.pressure[2])
    assert r.success.tolist() == [True, True, False] and r.status.tolist() == [0, 0, -3]
    assert r.message == (
        "pressure for force: 1 of 3 did not converge (1 a non-finite value was encountered); their "
        "values are NaN (the extension lies outside the stroke)"
    )
    ok = lssa.model.solvers.pressure_for_force(50.0, np.array([0.0, 20.0]), _linear(simple))
    assert ok.message == "pressure for force: all 2 converged" and ok.status.tolist() == [0, 0]


def test_pressure_for_force_frame_and_plot(simple):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    # forces (2, 1) against extensions (2,): 100 N and 50 N at y = 0 and 20 mm
    r = lssa.model.solvers.pressure_for_force(
        np.array([[100.0], [50.0]]), np.array([0.0, 20.0]), _linear(simple)
    )
    need = lambda f, y: (f + 2 * y) / ((225 + 80 * np.sqrt(1 - (y / 40) ** 2)) * np.pi)  # noqa: E731  [MPa]
    frame = r.to_frame()
    assert list(frame.columns) == ["force [N]", "extension [mm]", "pressure [kPa]", "success"]
    assert frame["force [N]"].tolist() == [100.0, 100.0, 50.0, 50.0]
    assert frame["extension [mm]"].tolist() == [0.0, 20.0, 0.0, 20.0]
    np.testing.assert_allclose(
        frame["pressure [kPa]"], [1000 * need(f, y) for f in (100, 50) for y in (0, 20)], rtol=1e-12
    )
    assert frame["success"].tolist() == [True] * 4
    ax = r.plot()
    assert tuple(ax.figure.get_size_inches()) == (6.0, 4.0)
    lines = ax.get_lines()
    assert [line.get_label() for line in lines] == ["50 N", "100 N"]  # sorted by force
    np.testing.assert_allclose(lines[0].get_xdata(), [0.0, 20.0])
    np.testing.assert_allclose(lines[0].get_ydata(), [1000 * need(50, 0), 1000 * need(50, 20)], rtol=1e-12)
    np.testing.assert_allclose(lines[1].get_ydata(), [1000 * need(100, 0), 1000 * need(100, 20)], rtol=1e-12)
    assert lines[0].get_marker() == "o" and lines[0].get_linestyle() == "-"
    assert ax.get_xlabel() == "extension y [mm]" and ax.get_ylabel() == "pressure needed P [kPa]"
    assert ax.get_legend().get_title().get_text() == "force"
    plt.close(ax.figure)
    fig, given_ax = plt.subplots()
    assert r.plot(ax=given_ax) is given_ax
    plt.close(fig)


def test_equilibrium_plot_one_line_per_load(simple):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    # FK = 2 y: at P = 40 / ((225 + 40√3) π) the free actuator balances at 20 mm
    # (test_extension_limit_hand_computed); with a 1000 N load it stays at rest.
    p = 40 / (225 * np.pi + 40 * np.sqrt(3) * np.pi)
    eq = _linear(simple).equilibrium_extension([0.0, p], np.array([[1000.0], [0.0]]))
    ax = eq.plot()
    assert tuple(ax.figure.get_size_inches()) == (6.0, 4.0)
    lines = ax.get_lines()
    assert [line.get_label() for line in lines] == ["0 N", "1000 N"]
    np.testing.assert_allclose(lines[0].get_xdata(), [0.0, 1000 * p], rtol=1e-12)
    np.testing.assert_allclose(lines[0].get_ydata(), [0.0, 20.0], atol=1e-9)
    np.testing.assert_allclose(lines[1].get_ydata(), [0.0, 0.0])
    assert lines[0].get_marker() == "o" and lines[0].get_linestyle() == "-"
    assert ax.get_xlabel() == "pressure P [kPa]" and ax.get_ylabel() == "equilibrium extension y [mm]"
    assert ax.get_legend().get_title().get_text() == "load"
    plt.close(ax.figure)
    fig, given_ax = plt.subplots()
    assert eq.plot(ax=given_ax) is given_ax
    plt.close(fig)
    assert eq.to_frame()["success"].tolist() == [True] * 4


def test_equilibrium_success_status_and_message(simple):
    p = 40 / (225 * np.pi + 40 * np.sqrt(3) * np.pi)
    eq = _linear(simple).equilibrium_extension([0.0, p, 1.0], 0.0)
    assert eq.limited_by.tolist() == ["rest", "balance", "stroke"]
    assert eq.success.tolist() == [True, True, True] and eq.status.tolist() == [0, 0, 0]
    assert eq.status.dtype.kind == "i"  # scipy's codes are integers
    assert eq.message == "equilibrium extension: all 3 converged"
    assert _linear(simple).extension_limit(p).message == "equilibrium extension: converged"


def test_a_failed_root_is_reported_nan_and_failed(simple, monkeypatch):
    # Force the bracketing solver to report a failure (scipy's status -2, the iteration limit):
    # the solver must not quote its x, and must say so in limited_by, success, status and message.
    import lssa.model.roots as roots

    real = roots.find_root

    def failing(f, init, **kw):
        r = real(f, init, **kw)
        return roots.RootResult(
            r.x,
            r.f_x,
            np.zeros_like(r.success),
            np.full(r.status.shape, -2),
            r.nit,
            r.nfev,
            r.bracket,
            r.f_bracket,
        )

    monkeypatch.setattr(roots, "find_root", failing)
    p = 40 / (225 * np.pi + 40 * np.sqrt(3) * np.pi)
    eq = _linear(simple).equilibrium_extension([0.0, p], 0.0)
    assert eq.limited_by.tolist() == ["rest", "failed"]
    assert eq.extension[0] == 0.0 and np.isnan(eq.extension[1])
    assert eq.success.tolist() == [True, False] and eq.status.tolist() == [0, -2]
    assert eq.message == (
        "equilibrium extension: 1 of 2 did not converge (1 the maximum number of iterations was "
        "reached); their values are NaN"
    )


def test_samples_must_be_a_whole_number_of_at_least_two(simple):
    actuator = _linear(simple)
    for bad in (True, 2.5, 1, 0):
        with pytest.raises(lssa.InputError) as info:
            lssa.model.solvers.equilibrium_extension(0.1, 0.0, actuator, samples=bad)
        assert str(info.value) == f"samples = {bad!r}: must be a whole number >= 2"
    # 3.0 is whole; at 1 MPa Fy = A(y) - 2 y > 225 π - 80 > 0 over the stroke
    assert str(lssa.model.solvers.extension_limit(1.0, actuator, samples=3.0).limited_by) == "stroke"


def test_extension_limit_of_two_designs_by_hand(simple):
    # FK = 2 y and P = 40 / ((225 + 40√3) π): the simple sleeve balances at 20 mm (above). A second
    # design with a smaller cap balances at 10 mm when P (A1' + 80 π cos θ(10)) = 2 · 10, i.e.
    # A1' = 20 / P - 80 π √(15/16), R1o = √(400 + A1' / π). Fy falls with y in both, so each root is the only one.
    p = 40 / (225 * np.pi + 40 * np.sqrt(3) * np.pi)
    r1o = np.sqrt(400 + (20 / p - 80 * np.pi * np.sqrt(15 / 16)) / np.pi)
    two = Actuator(
        dataclasses.replace(simple, cap_outer_radius=np.array([25.0, r1o])), StiffnessPolynomial((2.0, 0.0))
    )
    limit = two.extension_limit(p)
    assert limit.extension.shape == (2,)
    np.testing.assert_allclose(limit.extension, [20.0, 10.0], atol=1e-9)
    assert limit.limited_by.tolist() == ["balance", "balance"]


def test_results_as_arrays_and_by_index(simple):
    r = lssa.model.solvers.blocked_force([0.1, 0.2], _linear(simple))
    np.testing.assert_allclose(np.asarray(r), [30.5 * np.pi, 61 * np.pi], rtol=1e-12)
    assert float(r[1]) == pytest.approx(61 * np.pi, rel=1e-12)
    one = r[1]
    assert type(one) is lssa.model.solvers.BlockedForce
    assert (
        float(one.pressure) == 0.2
        and float(one.extension) == 0.0
        and bool(one.success)
        and int(one.status) == 0
    )
    assert one.message == r.message
    need = lssa.model.solvers.pressure_for_force(50.0, np.array([0.0, 41.0]), _linear(simple))
    assert float(need[0]) == pytest.approx(50 / (305 * np.pi), rel=1e-12)
    assert need[1].success.tolist() is False and int(need[1].status) == -3
    p = 40 / (225 * np.pi + 40 * np.sqrt(3) * np.pi)
    eq = _linear(simple).equilibrium_extension(np.array([[0.0, p]]), 0.0)
    row = eq[0]
    assert row.extension.shape == (2,) and row.limited_by.tolist() == ["rest", "balance"]
    with pytest.raises(TypeError) as info:
        np.asarray(eq)
    assert str(info.value) == "Equilibrium has no single value; use its attributes"


def test_equilibrium_refuses_the_pressures_the_api_refuses(simple):
    # lssa.model.limits: a gauge pressure below 0 or above 10 MPa (125 meant as kPa, read as MPa)
    # is refused with one line, as in every other solver; a NaN pressure is refused here as not finite
    actuator = _linear(simple)
    for bad in (-0.01, 125.0, [0.1, 125.0]):
        with pytest.raises(lssa.InputError) as info:
            lssa.model.solvers.equilibrium_extension(bad, 0.0, actuator)
        assert "pressure" in str(info.value) and (
            "negative" in str(info.value) or "10 MPa" in str(info.value)
        )
