"""Model against measurement: metrics and the Comparison result, against hand arithmetic."""

import math

import numpy as np
import pandas as pd
import pytest

from lssa import Actuator, InputError, SleeveGeometry, StiffnessPolynomial, load_actuator
from lssa.identify.compare import compare, metrics, predict
from lssa.io.experiments import Experiment
from lssa.io.paper import paper_experiments

PAPER = load_actuator("paper")
G = 9.80665


def _paper_force_by_hand(pressure, y):
    """Eqs 6-8, 10, 14 for paper.toml's geometry, typed independently of lssa (issue 25: R2i from
    Fig. 6, S assumed 4.5 mm, n = 26 from Eq. 10)."""
    r1o, r1i, r2i, r3i, s, theta0, n = 24.8017, 20.0, 24.8017, 20.0, 4.5, math.radians(25), 26
    sin_theta = math.sin(theta0) + y / (n * s)
    cos_theta = math.sqrt(1.0 - sin_theta**2)
    area = math.pi * (r1o**2 - r1i**2) + 2 * math.pi * s * cos_theta * (r2i - r3i)
    return pressure * area - (4.1481e-4 * y**3 + 1.2865e-2 * y**2 + 2.0789 * y - 0.2246)


def test_metrics_by_hand():
    # measured 2, 5, 11; predicted 3, 4, 14: residuals 1, -1, 3; Σr² = 11; mean(m) = 6,
    # Σ(m - 6)² = 16 + 1 + 25 = 42; range 11 - 2 = 9 (not 0: max + min would be 13).
    m = metrics([2.0, 5.0, 11.0], [3.0, 4.0, 14.0])
    assert m["n"] == 3 and type(m["n"]) is int
    assert m["rmse"] == pytest.approx(math.sqrt(11 / 3), rel=1e-12)
    assert m["mae"] == pytest.approx(5 / 3, rel=1e-12)
    assert m["max_error"] == 3.0
    assert m["bias"] == pytest.approx(1.0, rel=1e-12)
    assert m["r2"] == pytest.approx(1 - 11 / 42, rel=1e-12)
    assert m["nrmse"] == pytest.approx(math.sqrt(11 / 3) / 9, rel=1e-12)
    # the largest error is the largest |r|, here a negative residual: r = -4, 1
    assert metrics([10.0, 0.0], [6.0, 1.0])["max_error"] == 4.0
    assert metrics([10.0, 0.0], [6.0, 1.0])["bias"] == pytest.approx(-1.5)


def test_metrics_of_flat_data_and_of_a_perfect_prediction():
    flat = metrics([5.0, 5.0], [5.0, 6.0])
    assert math.isnan(flat["r2"]) and math.isnan(flat["nrmse"])
    assert flat["rmse"] == pytest.approx(math.sqrt(0.5))
    m = metrics([[1.0, 2.0]], [1.0, 2.0])  # shapes are flattened
    assert m["rmse"] == 0 and m["r2"] == 1 and m["nrmse"] == 0


def test_metrics_bad_input():
    with pytest.raises(InputError) as info:
        metrics([1.0, 2.0, 3.0], [1.0, 2.0])
    assert str(info.value) == "3 measured values but 2 predicted"
    with pytest.raises(InputError) as info:
        metrics([], [])
    assert str(info.value) == "no data points to compare"


def test_fig5_against_shipped_design_by_hand():
    # Eq. 14 by hand at the Fig. 5 points (125 kPa; 0, 10, 20, 30, 40 mm) against 112, 72, 41,
    # 19, 0 N. None of them was used to identify the design (issue 25: R2i from Fig. 6).
    c = compare(paper_experiments()["fig5"], PAPER)
    y = [0.0, 10.0, 20.0, 30.0, 40.0]
    by_hand = [_paper_force_by_hand(0.125, v) for v in y]
    np.testing.assert_allclose(c.predicted, by_hand, rtol=1e-12)
    np.testing.assert_allclose(c.measured, [112.0, 72.0, 41.0, 19.0, 0.0])
    residuals = np.array(by_hand) - [112.0, 72.0, 41.0, 19.0, 0.0]
    np.testing.assert_allclose(c.residuals, residuals, rtol=1e-12)
    assert c.rmse == pytest.approx(math.sqrt(np.mean(residuals**2)), rel=1e-12)
    assert c.mae == pytest.approx(np.mean(np.abs(residuals)), rel=1e-12)
    assert c.max_error == pytest.approx(np.max(np.abs(residuals)), rel=1e-12)
    assert c.r2 == pytest.approx(
        1 - np.sum(residuals**2) / np.sum((np.array([112, 72, 41, 19, 0]) - 48.8) ** 2), rel=1e-12
    )
    assert c.nrmse == pytest.approx(c.rmse / 112.0, rel=1e-12)
    assert c.metrics["n"] == 5
    assert c.model == "paper"
    frame = c.to_frame()
    assert list(frame.columns) == [
        "extension [mm]",
        "pressure [kPa]",
        "measured [N]",
        "predicted [N]",
        "residual [N]",
    ]
    np.testing.assert_allclose(frame["extension [mm]"], y)
    np.testing.assert_allclose(frame["pressure [kPa]"], 125.0)
    np.testing.assert_allclose(frame["measured [N]"], [112.0, 72.0, 41.0, 19.0, 0.0])
    np.testing.assert_allclose(frame["predicted [N]"], by_hand, rtol=1e-12)
    np.testing.assert_allclose(frame["residual [N]"], residuals, rtol=1e-12)
    assert c.x[0] == "extension [mm]"
    np.testing.assert_allclose(c.x[1], y)


def test_stiffness_test_compares_with_fk():
    # FK by hand (Eq. 10) at 0, 10, 20 mm: -0.2246, 22.26571, 49.81788 N; measured 1 N above.
    y = np.array([0.0, 10.0, 20.0])
    fk = np.array([-0.2246, 0.41481 + 1.2865 + 20.789 - 0.2246, 49.81788])
    data = Experiment("stiffness", pd.DataFrame({"extension": y, "force": fk + 1.0}))
    c = compare(data, PAPER)
    np.testing.assert_allclose(c.predicted, fk, rtol=1e-12, atol=1e-15)
    assert c.rmse == pytest.approx(1.0, rel=1e-12) and c.metrics["bias"] == pytest.approx(-1.0)


def test_static_load_predicts_the_cell_with_contact_extension():
    # simple geometry, FK = 2 y + 1 N, y_c = 20 mm: A(20) = 225 π + 40√3 π = 924.5143 mm²;
    # at 0.1 MPa and W = 1 kg the cell reads 0.1 · 924.5143 - 41 - 9.80665 = 41.64478 N; at
    # 0.02 MPa, below the onset 0.05496 MPa, 0 N. With y_c = 0: 0.1 · 305 π - 1 - 9.80665 = 85.01193 N.
    actuator = Actuator(SleeveGeometry(25.0, 20.0, 25.0, 20.0, 8.0, 0.0, 5), StiffnessPolynomial((2.0, 1.0)))
    data = Experiment(
        "static_load",
        pd.DataFrame({"pressure": [0.02, 0.1], "force": [0.0, 40.0], "load": [G, G]}),
        label="bench",
    )
    area = (225 + 40 * math.sqrt(3)) * math.pi
    np.testing.assert_allclose(
        predict(data, actuator, contact_extension=20.0), [0.0, 0.1 * area - 41 - G], rtol=1e-12
    )
    c = compare(data, actuator, contact_extension=20.0, model="hand")
    np.testing.assert_allclose(c.predicted, [0.0, 41.64478], atol=1e-5)
    assert c.model == "hand"
    # y_c = 0: the onset is (1 + 9.80665) / 305 π = 0.0113 MPa, so 0.02 MPa reads 8.35706 N
    np.testing.assert_allclose(
        compare(data, actuator).predicted,
        [0.02 * 305 * math.pi - 1 - G, 0.1 * 305 * math.pi - 1 - G],
        rtol=1e-12,
    )
    assert compare(data, actuator).model == "model"  # an actuator without a name
    name, x = c.x
    assert name == "pressure [kPa]"
    np.testing.assert_allclose(x, [20.0, 100.0])
    frame = c.to_frame()
    assert list(frame.columns) == [
        "pressure [kPa]",
        "load [N]",
        "measured [N]",
        "predicted [N]",
        "residual [N]",
    ]
    np.testing.assert_allclose(frame["load [N]"], [G, G])
    np.testing.assert_allclose(frame["pressure [kPa]"], [20.0, 100.0])


def test_extension_beyond_stroke_names_the_row():
    data = Experiment(
        "prescribed_extension",
        pd.DataFrame({"extension": [0.0, 70.0], "pressure": 0.1, "force": 1.0}),
        source="f.csv",
    )
    with pytest.raises(InputError) as info:
        compare(data, PAPER)
    assert (
        str(info.value)
        == "f.csv, row 2, column 'extension': extension 70 mm is beyond the design's stroke (67.55 mm)"
    )


def test_a_tensile_test_is_not_compared_with_an_actuator():
    data = Experiment(
        "tensile", pd.DataFrame({"stretch": [1.0, 2.0], "nominal stress": [0.0, 1.0]}), source="coupon.csv"
    )
    with pytest.raises(InputError) as info:
        compare(data, PAPER)
    assert (
        str(info.value)
        == "coupon.csv: a tensile test is compared with a material model, not with an actuator (see lssa.materials)"
    )


def test_plot_draws_measured_predicted_and_residual_bars():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    data = Experiment(
        "prescribed_extension",
        pd.DataFrame({"extension": [0.0, 10.0], "pressure": 0.125, "force": [110.0, 90.0]}),
        label="bench",
    )
    c = compare(data, PAPER)
    ax = c.plot()
    assert tuple(ax.figure.get_size_inches()) == (6.0, 4.0)
    measured, predicted = ax.get_lines()
    assert (
        measured.get_label() == "bench"
        and measured.get_marker() == "o"
        and measured.get_markeredgecolor() == "k"
    )
    assert measured.get_linestyle() == "None"
    np.testing.assert_allclose(measured.get_xdata(), [0.0, 10.0])
    np.testing.assert_allclose(measured.get_ydata(), [110.0, 90.0])
    # RMSE by hand: residuals Fy(0) - 110 and Fy(10 mm) - 90 (Eq. 14 typed above)
    rmse = math.sqrt(
        ((_paper_force_by_hand(0.125, 0.0) - 110) ** 2 + (_paper_force_by_hand(0.125, 10.0) - 90) ** 2) / 2
    )
    assert predicted.get_label() == f"paper (RMSE {rmse:.1f} N)" and predicted.get_marker() == "s"
    assert predicted.get_markerfacecolor() == "none" and predicted.get_linestyle() == "None"
    np.testing.assert_allclose(predicted.get_ydata(), c.predicted)
    (bars,) = ax.collections
    segments = bars.get_segments()
    np.testing.assert_allclose(segments[1], [[10.0, 90.0], [10.0, c.predicted[1]]])
    assert bars.get_linewidth()[0] == 0.8
    np.testing.assert_allclose(bars.get_color()[0][:3], [0.5, 0.5, 0.5])
    assert ax.get_xlabel() == "extension [mm]" and ax.get_ylabel() == "force [N]"
    assert ax.get_legend().get_texts()[0].get_fontsize() == 8
    plt.close(ax.figure)
    fig, given = plt.subplots()
    unnamed = Experiment("prescribed_extension", data.data)
    assert compare(unnamed, PAPER).plot(ax=given) is given
    assert given.get_lines()[0].get_label() == "measured"
    plt.close(fig)


def test_metrics_read_any_real_numbers_and_predict_defaults_to_contact_at_rest():
    from fractions import Fraction

    m = metrics([Fraction(2), Fraction(5), Fraction(11)], [Fraction(3), Fraction(4), Fraction(14)])
    assert m["rmse"] == pytest.approx(math.sqrt(11 / 3), rel=1e-12)
    assert metrics([2.0, 5.0, 11.0], [Fraction(3), Fraction(4), Fraction(14)])["nrmse"] == pytest.approx(
        math.sqrt(11 / 3) / 9, rel=1e-12
    )
    # predict's default y_c is 0 (the cap rests on the cell): 0.1 · 305 π - 1 - 9.80665 N
    actuator = Actuator(SleeveGeometry(25.0, 20.0, 25.0, 20.0, 8.0, 0.0, 5), StiffnessPolynomial((2.0, 1.0)))
    data = Experiment("static_load", pd.DataFrame({"pressure": [0.1], "force": [40.0], "load": [G]}))
    assert float(predict(data, actuator)[0]) == pytest.approx(0.1 * 305 * math.pi - 1 - G, rel=1e-12)


def test_plot_puts_predictions_at_the_measured_extensions():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    data = Experiment(
        "prescribed_extension",
        pd.DataFrame({"extension": [10.0, 20.0], "pressure": 0.125, "force": [70.0, 40.0]}),
    )
    ax = compare(data, PAPER).plot()
    np.testing.assert_allclose(ax.get_lines()[1].get_xdata(), [10.0, 20.0])
    plt.close(ax.figure)
