"""The static-load scenario (§2.3, Fig. 2b; §3.2, Fig. 6)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import lssa
from conftest import earlier_paper
from lssa import Actuator, SleeveGeometry, StiffnessPolynomial, load_actuator
from lssa.model.static_load import PAPER_LOADS, onset_pressure, static_load_force, static_load_response

PAPER = load_actuator("paper")
EARLIER = earlier_paper()
G = 9.80665


def test_no_force_below_onset_and_w_less_above():
    # Blocked at y_c = 0, the earlier paper geometry (conftest) typed here: A(0) = 205.16 π + 2π 8.068 cos 10° 5
    # = 894.142 mm², FK(0) = -0.2246 N: P_onset = (34.3233 - 0.2246) / 894.142 = 0.0381356 MPa;
    # at 200 kPa the cell reads 0.2 · 894.142 + 0.2246 - 34.3233 = 144.730 N.
    w = 3.5 * G
    area = 205.16 * math.pi + 2 * math.pi * 8.068 * math.cos(math.radians(10)) * 5
    onset = float(onset_pressure(w, EARLIER))
    assert onset == pytest.approx((w - 0.2246) / area, rel=1e-12)
    assert onset == pytest.approx(0.0381356, abs=1e-7)
    p = np.array([0.5 * onset, 0.99 * onset, 1.5 * onset, 0.2])
    f = static_load_force(p, w, EARLIER)
    assert f[0] == f[1] == 0.0
    assert f[2] == pytest.approx(1.5 * onset * area + 0.2246 - w, rel=1e-12)
    assert f[3] == pytest.approx(144.730, abs=1e-3)


def test_curves_parallel_w_apart_above_onset():
    r = static_load_response(np.linspace(0, 0.2, 41), [0, 1, 2, 3.5], PAPER)
    above = r.pressure > r.onset.max()
    for i, m in enumerate([1, 2, 3.5]):
        assert np.allclose(r.force[0, above] - r.force[i + 1, above], m * G)
    assert np.all(np.diff(r.onset) > 0)  # heavier loads start later


def test_contact_extension_delays_onset():
    w = 3.5 * G
    assert onset_pressure(w, PAPER, contact_extension=10.0) > onset_pressure(w, PAPER)


@settings(max_examples=30, deadline=None)
@given(st.floats(0, 0.3), st.floats(0, 60), st.floats(0, 30))
def test_cell_never_reads_negative_and_never_more_than_unloaded(p, w, y_c):
    loaded = float(static_load_force(p, w, PAPER, contact_extension=y_c))
    free = float(static_load_force(p, 0.0, PAPER, contact_extension=y_c))
    assert 0.0 <= loaded <= free + 1e-9


def _simple(stiffness):
    # θ0 = 0, n S = 40 mm: A(y) = 225 π + 80 π cos θ, sin θ = y / 40.
    return Actuator(SleeveGeometry(25.0, 20.0, 25.0, 20.0, 8.0, 0.0, 5), StiffnessPolynomial(stiffness))


def _area(y):
    return (225 + 80 * math.sqrt(1 - (y / 40) ** 2)) * math.pi


def test_contact_extension_by_hand():
    # FK = 2 y + 1 N; W = 1 kg; y_c = 20 mm. Needed pressure (W + FK(y)) / A(y) grows with y (FK
    # up, A down) so the onset is at y_c: (9.80665 + 41) / 924.5143 = 0.0549550 MPa; at 0.1 MPa
    # the cell reads 0.1 · 924.5143 - 41 - 9.80665 = 41.64478 N; blocked (y_c = 0): onset
    # (9.80665 + 1) / 305 π = 0.0112782 MPa.
    actuator = _simple((2.0, 1.0))
    assert float(onset_pressure(G, actuator, contact_extension=20.0)) == pytest.approx(
        (G + 41) / _area(20), rel=1e-12
    )
    assert float(onset_pressure(G, actuator)) == pytest.approx((G + 1) / (305 * math.pi), rel=1e-12)
    f = static_load_force([0.05, 0.1], G, actuator, contact_extension=20.0)
    assert f[0] == 0.0
    assert f[1] == pytest.approx(0.1 * _area(20) - 41 - G, rel=1e-12)
    assert f[1] == pytest.approx(41.64478, abs=1e-5)


def test_onset_is_the_maximum_on_the_way_not_the_value_at_contact():
    # FK = 0.5 y (40 - y), a hump of 200 N at 20 mm; y_c = 30 mm, no load. The pressure needed
    # is 200 / 924.51 = 0.21633 MPa at 20 mm but only 150 / 873.09 = 0.17180 MPa at 30 mm: the
    # actuator must pass the hump. Expected: the maximum of the hand formula on the same 129
    # samples, and within 1e-4 of its maximum on a fine grid.
    actuator = _simple((-0.5, 20.0, 0.0))
    y = np.linspace(0.0, 30.0, 129)
    needed = [(0.5 * v * (40 - v)) / _area(v) for v in y]
    fine = np.linspace(0.0, 30.0, 30001)
    fine_max = max((0.5 * v * (40 - v)) / _area(v) for v in fine)
    onset = float(onset_pressure(0.0, actuator, contact_extension=30.0))
    assert onset == pytest.approx(max(needed), rel=1e-12)
    assert onset == pytest.approx(fine_max, rel=1e-4) and onset > 0.2
    assert float(onset_pressure(0.0, actuator, contact_extension=30.0, samples=3)) == pytest.approx(
        187.5 / _area(15), rel=1e-12
    )
    # at exactly the onset the cap reaches the cell and reads Fy(P, 30) = P A(30) - 150 N > 0
    f = float(static_load_force(onset, 0.0, actuator, contact_extension=30.0))
    assert f == pytest.approx(onset * _area(30) - 150.0, rel=1e-12) and f > 30.0
    assert float(static_load_force(onset * 0.999, 0.0, actuator, contact_extension=30.0)) == 0.0
    # `samples` reaches onset_pressure from static_load_force: with 3 samples (0, 15, 30 mm) the
    # onset is 0.5 · 15 · 25 / A(15) = 187.5 / 939.84 = 0.1995 MPa, so 0.21 MPa already reads
    f3 = float(static_load_force(0.21, 0.0, actuator, contact_extension=30.0, samples=3))
    assert f3 == pytest.approx(0.21 * _area(30) - 150.0, rel=1e-12)
    assert float(static_load_force(0.21, 0.0, actuator, contact_extension=30.0)) == 0.0


def test_onset_is_zero_when_no_pressure_is_needed():
    # Eq. 10's FK(0) = -0.2246 N: with no load the paper's actuator pushes at P = 0 already.
    assert float(onset_pressure(0.0, PAPER)) == 0.0
    assert float(static_load_force(0.0, 0.0, PAPER)) == pytest.approx(0.2246, rel=1e-12)


def test_contact_extension_limits():
    stroke = PAPER.geometry.stroke
    assert float(onset_pressure(0.0, _simple((2.0, 1.0)), contact_extension=40.0)) == pytest.approx(
        81 / (225 * math.pi), rel=1e-9
    )
    for bad in (-1.0, 68.0):
        with pytest.raises(lssa.InputError) as info:
            onset_pressure(0.0, PAPER, contact_extension=bad)
        assert str(info.value) == f"contact_extension = {bad:g} mm: must be in [0, stroke = {stroke:.4g} mm]"
    # the stroke n S (1 - sin θ0) = 26 · 4.5 · 0.57738 = 67.55 mm of the shipped design (issue 25)
    assert str(info.value) == "contact_extension = 68 mm: must be in [0, stroke = 67.55 mm]"


def test_response_frame_and_mass():
    r = static_load_response([0, 200e-3], [0, 3.5], EARLIER, contact_extension=0)
    assert r.pressure.dtype == float and r.contact_extension == 0.0 and type(r.contact_extension) is float
    np.testing.assert_allclose(r.load, [0.0, 3.5 * G], rtol=1e-15)
    np.testing.assert_allclose(r.mass, [0.0, 3.5], rtol=1e-15)
    area = 205.16 * math.pi + 2 * math.pi * 8.068 * math.cos(math.radians(10)) * 5
    expected = [[0.2246, 0.2 * area + 0.2246], [0.0, 0.2 * area + 0.2246 - 3.5 * G]]
    np.testing.assert_allclose(r.force, expected, rtol=1e-12)
    np.testing.assert_allclose(r.onset, [0.0, (3.5 * G - 0.2246) / area], rtol=1e-12)
    frame = r.to_frame()
    assert list(frame.columns) == ["mass [kg]", "load [N]", "pressure [kPa]", "force [N]"]
    assert frame["mass [kg]"].tolist() == pytest.approx([0.0, 0.0, 3.5, 3.5])
    assert frame["load [N]"].tolist() == pytest.approx([0.0, 0.0, 3.5 * G, 3.5 * G])
    assert frame["pressure [kPa]"].tolist() == pytest.approx([0.0, 200.0, 0.0, 200.0])
    np.testing.assert_allclose(frame["force [N]"], np.ravel(expected), rtol=1e-12)
    delayed = static_load_response([0.2], [3.5], PAPER, contact_extension=10.0)
    assert delayed.contact_extension == 10.0
    assert float(delayed.onset[0]) == pytest.approx(
        float(onset_pressure(3.5 * G, PAPER, contact_extension=10.0)), rel=1e-12
    )
    assert float(delayed.force[0, 0]) == pytest.approx(
        float(static_load_force(0.2, 3.5 * G, PAPER, contact_extension=10.0)), rel=1e-12
    )
    assert float(delayed.force[0, 0]) < float(r.force[1, 1]) - 1.0  # FK(10) = 22 N more, area less
    assert PAPER_LOADS == (0.0, 1.0, 2.0, 3.5)  # §3.2: no load, 1, 2 and 3.5 kg


def test_plot_draws_model_and_data():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import pandas as pd

    from lssa.io.experiments import Experiment

    r = static_load_response([0.0, 0.2], [0, 3.5], PAPER)
    data = Experiment(
        "static_load",
        pd.DataFrame(
            {"pressure": [0.1, 0.2, 0.2], "force": [50.0, 140.0, 170.0], "load": [3.5 * G, 3.5 * G, 0.0]}
        ),
        label="bench",
    )
    ax = r.plot(data=data)
    assert tuple(ax.figure.get_size_inches()) == (6.0, 4.0)
    labels = [line.get_label() for line in ax.get_lines()]
    assert labels == [
        "model, 0 kg (onset 0 kPa)",
        "model, 3.5 kg (onset 43 kPa)",  # W / A(0) = 34.32 N / 798.88 mm² (issue 25: A(0) from Fig. 6)
        "bench, 0 kg",
        "bench, 3.5 kg",
    ]
    lines = ax.get_lines()
    np.testing.assert_allclose(lines[1].get_xdata(), [0.0, 200.0])
    np.testing.assert_allclose(lines[1].get_ydata(), r.force[1])
    assert lines[0].get_color() == "C0" and lines[1].get_color() == "C1"
    np.testing.assert_allclose(lines[3].get_xdata(), [100.0, 200.0])
    np.testing.assert_allclose(lines[3].get_ydata(), [50.0, 140.0])
    np.testing.assert_allclose(lines[2].get_ydata(), [170.0])
    assert (
        lines[3].get_marker() == "o"
        and lines[3].get_color() == "C1"
        and lines[3].get_markeredgecolor() == "k"
    )
    assert lines[2].get_color() == "C0"
    assert ax.get_xlabel() == "pressure P [kPa]" and ax.get_ylabel() == "load-cell force [N]"
    legend = ax.get_legend()
    assert legend.get_texts()[0].get_fontsize() == 7
    plt.close(ax.figure)
    fig, given_ax = plt.subplots()
    assert r.plot(ax=given_ax) is given_ax and len(given_ax.get_lines()) == 2
    plt.close(fig)


def test_a_short_contact_extension_is_a_path_not_a_point():
    # y_c = 0.5 mm (below 1 mm) with FK = 2 y + 1: the onset is at y_c, (W + 2) / A(0.5), not the
    # value at rest (W + 1) / A(0).
    actuator = _simple((2.0, 1.0))
    assert float(onset_pressure(G, actuator, contact_extension=0.5)) == pytest.approx(
        (G + 2.0) / _area(0.5), rel=1e-12
    )


def test_real_number_inputs_are_read_as_floats():
    from fractions import Fraction

    actuator = _simple((2.0, 1.0))
    onset = onset_pressure([Fraction(10)], actuator)
    assert onset.dtype == float and float(onset[0]) == pytest.approx(11 / (305 * math.pi), rel=1e-12)
    f = static_load_force([Fraction(1, 10)], [Fraction(10)], actuator)
    assert f.dtype == float and float(f[0]) == pytest.approx(0.1 * 305 * math.pi - 11, rel=1e-12)
    f = static_load_force([0.1], [Fraction(10)], actuator)
    assert f.dtype == float
    f = static_load_force([Fraction(1, 10)], [10.0], actuator)
    assert f.dtype == float
    r = static_load_response([0, 1], [Fraction(1)], actuator)
    assert r.pressure.dtype == float and r.load.dtype == float
    r = static_load_response([Fraction(1, 10)], [1], actuator)
    assert r.pressure.dtype == float and r.load.dtype == float


def test_plot_label_rounds_the_onset_in_kpa():
    # FK = 2 y + 1 on the simple sleeve: onset (W + 1) / 305 π. W chosen for an onset of
    # 20.4995 kPa: the label says 20 kPa (rounded from kPa, not from 1.001 x kPa = 20.52).
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    actuator = _simple((2.0, 1.0))
    w = 0.0204995 * 305 * math.pi - 1
    r = static_load_response([0.0, 0.1], [w / G], actuator)
    ax = r.plot()
    assert ax.get_lines()[0].get_label() == f"model, {w / G:g} kg (onset 20 kPa)"
    plt.close(ax.figure)
