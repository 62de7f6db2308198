"""Calibration: round trip, identifiability warnings, and the area diagnostic (the Fig. 5 finding)."""

import warnings

import numpy as np
import pandas as pd
import pytest

from conftest import earlier_paper, paper_before_25
from lssa import InputError
from lssa.identify.calibrate import CalibrationWarning, calibrate, parameter_names
from lssa.identify.compare import compare
from lssa.identify.diagnostics import area_diagnostic, hypotheses, isotonic_decreasing
from lssa.io.design import load_actuator as load
from lssa.io.experiments import Experiment
from lssa.io.paper import paper_experiments
from lssa.model.static_load import static_load_force

# the paper design as shipped before issue 25 (a frozen fixture): these tests' hand-worked numbers and
# bounds are on its geometry (R2i 25.35, S 4.33, n 16), the calibration's arithmetic, not the shipped design
PAPER = paper_before_25()
G = 9.80665


def synthetic(truth, noise, seed=1, y_c=0.0):
    rng = np.random.default_rng(seed)
    y, p = np.meshgrid([0.0, 5, 10, 15, 20, 25, 30], [0.05, 0.1, 0.15, 0.2])
    f = truth.force(p, y).force.ravel() + rng.normal(0, noise, y.size)
    prescribed = Experiment(
        "prescribed_extension", pd.DataFrame({"extension": y.ravel(), "pressure": p.ravel(), "force": f})
    )
    pp, mm = np.meshgrid(np.linspace(0.08, 0.2, 7), [0.0, 1.0, 3.5])
    fs = static_load_force(pp.ravel(), mm.ravel() * G, truth, contact_extension=y_c) + rng.normal(
        0, noise, pp.size
    )
    static = Experiment(
        "static_load", pd.DataFrame({"pressure": pp.ravel(), "load": mm.ravel() * G, "force": fs})
    )
    return prescribed, static


def test_round_trip_recovers_parameters_within_standard_errors():
    truth = PAPER.replace(fold_length=8.6, cap_outer_radius=25.2)
    scale = 0.8
    truth = truth.replace(
        stiffness=type(PAPER.stiffness)(tuple(scale * c for c in PAPER.stiffness.coefficients))
    )
    data = synthetic(truth, noise=1.0, y_c=4.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error", CalibrationWarning)  # well identified: no warning expected
        fit = calibrate(
            PAPER.replace(cap_outer_radius=25.2),
            data,
            ["fold_length", "stiffness_scale", "contact_extension"],
        )
    expected = {"fold_length": 8.6, "stiffness_scale": 0.8, "contact_extension": 4.0}
    for name, value in expected.items():
        se = fit.standard_errors[name]
        assert 0 < se < 0.2 * abs(value)
        assert abs(fit.values[name] - value) < 3 * se, name  # 3 s.e.: fails about 1 in 370 seeds
    assert fit.rmse == pytest.approx(1.0, rel=0.25)  # the noise level
    assert fit.correlation.shape == (3, 3) and np.allclose(np.diag(fit.correlation), 1)
    # the design file round-trips and carries the standard errors as comments
    text = fit.design_toml()
    assert "± " in text and "(1 s.e.)" in text


def test_design_file_round_trip(tmp_path):
    truth = PAPER.replace(fold_length=8.6)
    fit = calibrate(PAPER, synthetic(truth, noise=0.5)[0], ["fold_length"])
    path = tmp_path / "new.toml"
    path.write_text(fit.design_toml())
    assert load(path).geometry.fold_length == pytest.approx(fit.values["fold_length"], rel=1e-9)


def test_stiffness_coefficients_can_be_free():
    y = np.linspace(0, 40, 9)
    data = Experiment("stiffness", pd.DataFrame({"extension": y, "force": 2.5 * y + 1.0}))
    start = PAPER.replace(stiffness=type(PAPER.stiffness)((0.0, 0.0, 2.0, 0.0)))
    fit = calibrate(start, data, ["k1", "k0"])
    assert fit.values["k1"] == pytest.approx(2.5) and fit.values["k0"] == pytest.approx(1.0)


def test_unidentifiable_parameters_warn():
    # at zero extension only the rest area A1 + 2π S cos θ0 (R2i - R3i) counts: R1o and S trade off
    data = Experiment(
        "prescribed_extension",
        pd.DataFrame(
            {"extension": [0.0, 0.0, 0.0], "pressure": [0.1, 0.15, 0.2], "force": [89.0, 135.0, 179.0]}
        ),
    )
    with pytest.warns(CalibrationWarning, match="not identifiable|correlated at"):
        fit = calibrate(PAPER, data, ["cap_outer_radius", "fold_length"])
    assert fit.warnings


def test_too_few_points_warn():
    data = Experiment(
        "prescribed_extension", pd.DataFrame({"extension": [0.0], "pressure": [0.125], "force": [112.0]})
    )
    with pytest.warns(CalibrationWarning, match="no degrees of freedom"):
        calibrate(PAPER, data, ["cap_outer_radius"])


@pytest.mark.parametrize(
    "free, match",
    [
        (["nonsense"], "unknown parameter"),
        ([], "no free parameters"),
        (["fold_length", "fold_length"], "named twice"),
    ],
)
def test_bad_free_names(free, match):
    with pytest.raises(InputError, match=match):
        calibrate(PAPER, paper_experiments()["fig5"], free)


def test_isotonic_is_the_least_squares_non_increasing_fit():
    values = np.array([3.0, 1.0, 2.0, 5.0, 0.0])
    fit = isotonic_decreasing(values)
    assert np.all(np.diff(fit) <= 0)
    # brute force over a grid of non-increasing sequences cannot beat it
    rng = np.random.default_rng(0)
    best = np.sum((fit - values) ** 2)
    for _ in range(2000):
        trial = np.sort(rng.uniform(-1, 6, 5))[::-1]
        assert np.sum((trial - values) ** 2) >= best - 1e-12


def test_fig5_area_finding():
    # DESIGN.md / issue 3: Fig. 5 with Eq. 10 implies ≈ 894, 754, 727, 831, 1041 mm², and the best
    # non-increasing area misses by ≈ 14 N RMS (hand check: PAV pools 754..1041 to 838.1 mm²).
    d = area_diagnostic(paper_experiments()["fig5"], PAPER)
    assert d.effective_area.round(0).tolist() == [894, 754, 727, 831, 1041]
    residual = 0.125 * (np.array([894.2032, 838.1352, 838.1352, 838.1352, 838.1352]) - d.effective_area)
    assert d.monotone_rms == pytest.approx(np.sqrt(np.mean(residual**2)), rel=1e-6)
    assert d.monotone_rms == pytest.approx(13.75, abs=0.01)
    assert d.increasing
    # exact fit needs FK scaled by at most 19 N / (FK(40) - FK(30)) (the 30 -> 40 mm step)
    exact = area_diagnostic(paper_experiments()["fig5"], PAPER, tolerance=1e-9)
    fk = PAPER.stiffness.force
    assert exact.max_consistent_scale == pytest.approx(19.0 / (fk(40.0) - fk(30.0)), rel=1e-6)


def test_hypotheses_table_orders_the_explanations():
    table = hypotheses(paper_experiments()["fig5"], PAPER)
    rmse = table["RMSE [N]"].to_numpy()
    assert rmse[0] == pytest.approx(18.75, abs=0.01)  # paper.toml of issue 8 (test_compare.py)
    assert rmse[1] >= rmse[2] - 1e-6  # no geometry beats the best non-increasing area
    assert rmse[3] < rmse[1]  # a lower stiffness under pressure helps
    assert rmse[4] <= 0.5 + 1e-9


def test_diagnostic_needs_prescribed_extension():
    with pytest.raises(InputError, match="prescribed-extension"):
        area_diagnostic(paper_experiments()["fig6"], PAPER)


def test_analytic_jacobian_matches_finite_differences():
    # Every free parameter, every kind of test: the analytic columns of calibrate's Jacobian
    # against central differences of the model (relative step 1e-6; agreement to 1e-5 relative
    # of each column's scale, the truncation error of the difference).
    import pandas as pd

    from lssa.identify.calibrate import _apply, _for_test, _jacobian, parameter_names
    from lssa.identify.compare import predict
    from lssa.io.experiments import Experiment

    paper = paper_before_25()  # frozen fixture (issue 25), see PAPER
    y, p = np.meshgrid([0.0, 7.0, 19.0, 33.0], [0.05, 0.125, 0.2])
    tests = [
        Experiment(
            "prescribed_extension",
            pd.DataFrame({"extension": y.ravel(), "pressure": p.ravel(), "force": 0.0}),
        ),
        # 0.042 MPa under 34.3 N: above the onset with the cap on the cell (0.0394 MPa) but below it
        # with y_c = 3 mm (0.0452 MPa): the Jacobian must use y_c to know the cell reads nothing
        Experiment(
            "static_load",
            pd.DataFrame(
                {"pressure": [0.02, 0.042, 0.1, 0.2, 0.2], "load": [34.3, 34.3, 34.3, 9.8, 0.0], "force": 0.0}
            ),
        ),
        Experiment("stiffness", pd.DataFrame({"extension": [0.0, 10.0, 30.0], "force": 0.0})),
    ]
    names = [n for n in parameter_names(paper)]
    values = {
        n: v for n, v in zip(names, [24.0, 19.5, 25.5, 20.5, 8.2, 0.2, -0.2, 2.0, 0.013, 4e-4, 0.8, 3.0])
    }

    def model(v):
        changed, y_c = _apply(paper, v)
        return np.concatenate(
            [predict(e, _for_test(changed, paper, v, e.kind), contact_extension=y_c) for e in tests]
        )

    changed, y_c = _apply(paper, values)
    # and a static point where the cell reads only 0.5 N (between 0 and 1 N: it reads, so its row
    # is not zero), its pressure found by bisection on the public static-load force
    lo, hi = 0.042, 0.1
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (
            (lo, mid) if static_load_force(mid, 34.3, changed, contact_extension=y_c) > 0.5 else (mid, hi)
        )
    assert 0.0 < static_load_force(hi, 34.3, changed, contact_extension=y_c) < 0.51
    tests.append(Experiment("static_load", pd.DataFrame({"pressure": [hi], "load": [34.3], "force": 0.0})))
    analytic = _jacobian(changed, paper, names, values, tests, y_c)
    assert np.abs(analytic[-1]).max() > 1.0  # that row is not zero
    for j, name in enumerate(names):
        h = 1e-6 * max(abs(values[name]), 1e-3)
        numeric = (model(values | {name: values[name] + h}) - model(values | {name: values[name] - h})) / (
            2 * h
        )
        scale = np.max(np.abs(numeric)) or 1.0
        np.testing.assert_allclose(analytic[:, j], numeric, rtol=0, atol=1e-5 * scale, err_msg=name)


def test_stiffness_scale_leaves_the_zero_pressure_stiffness_test_alone():
    # stiffness_scale is the stiffness *under pressure*; a stiffness test at 0 kPa generated from
    # Eq. 10 must not pull it towards 1 (review finding): with and without that test, the same s.
    paper = paper_before_25()  # frozen fixture (issue 25), see PAPER
    fig5 = paper_experiments()["fig5"]
    y = np.linspace(0.0, 40.0, 9)
    stiffness = Experiment("stiffness", pd.DataFrame({"extension": y, "force": paper.stiffness.force(y)}))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CalibrationWarning)
        alone = calibrate(paper, fig5, ["cap_outer_radius", "stiffness_scale"])
        joint = calibrate(paper, [fig5, stiffness], ["cap_outer_radius", "stiffness_scale"])
    assert joint.values["stiffness_scale"] == pytest.approx(alone.values["stiffness_scale"], rel=1e-6)
    # and the stiffness test is compared with the unscaled Eq. 10: zero residual
    assert joint.comparisons()[1].metrics["rmse"] == pytest.approx(0.0, abs=1e-9)


# -- standard errors against a Monte Carlo of refits; what the solver is given ------------------------


def _truth_and_data(rng, noise=1.0):
    truth = PAPER.replace(fold_length=8.6, cap_outer_radius=25.2)
    truth = truth.replace(
        stiffness=type(PAPER.stiffness)(tuple(0.8 * c for c in PAPER.stiffness.coefficients))
    )
    y, p = np.meshgrid([0.0, 5, 10, 15, 20, 25, 30], [0.05, 0.1, 0.15, 0.2])
    clean = truth.force(p, y).force.ravel()
    pp, mm = np.meshgrid(np.linspace(0.08, 0.2, 7), [0.0, 1.0, 3.5])
    cell = static_load_force(pp.ravel(), mm.ravel() * G, truth, contact_extension=4.0)
    prescribed = Experiment(
        "prescribed_extension",
        pd.DataFrame(
            {"extension": y.ravel(), "pressure": p.ravel(), "force": clean + rng.normal(0, noise, clean.size)}
        ),
    )
    static = Experiment(
        "static_load",
        pd.DataFrame(
            {"pressure": pp.ravel(), "load": mm.ravel() * G, "force": cell + rng.normal(0, noise, cell.size)}
        ),
    )
    return prescribed, static


def test_standard_errors_match_a_monte_carlo_of_refits():
    # 150 refits of the round-trip problem (3 well-identified parameters, 1 N noise): the spread
    # of each identified value must be within 15 % of the median reported standard error. With
    # 150 refits the spread itself is known to 1/√300 = 6 %, so 15 % is 2.5 of its own errors;
    # a covariance off by a factor (×9 → s.e. ×3) fails by far.
    rng = np.random.default_rng(11)
    start = PAPER.replace(cap_outer_radius=25.2)
    free = ["fold_length", "stiffness_scale", "contact_extension"]
    values, errors = [], []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CalibrationWarning)
        for _ in range(150):
            fit = calibrate(start, list(_truth_and_data(rng)), free)
            values.append([fit.values[n] for n in free])
            errors.append([fit.standard_errors[n] for n in free])
    spread = np.std(values, axis=0, ddof=1)
    reported = np.median(errors, axis=0)
    np.testing.assert_allclose(reported, spread, rtol=0.15)
    # and unbiased: the mean of the refits within 3 of its own standard errors of the truth
    assert (np.abs(np.mean(values, axis=0) - [8.6, 0.8, 4.0]) < 3 * spread / np.sqrt(150)).all()


def test_the_solver_uses_the_analytic_jacobian(monkeypatch):
    import lssa.identify.calibrate as module

    calls = []
    original = module._jacobian

    def counting(*args, **kwargs):
        calls.append(1)
        return original(*args, **kwargs)

    monkeypatch.setattr(module, "_jacobian", counting)
    fit = calibrate(PAPER, synthetic(PAPER.replace(fold_length=8.6), noise=0.5)[0], ["fold_length"])
    assert len(calls) == fit.result.njev >= 1
    # and the solver's tolerances are tight: the fold length is found to 1e-6 mm of the optimum
    # that a 1-D golden-section search of the same residuals gives
    from scipy.optimize import minimize_scalar

    from lssa.identify.compare import predict

    data = synthetic(PAPER.replace(fold_length=8.6), noise=0.5)[0]

    def cost(s):
        return float(
            np.sum((predict(data, PAPER.replace(fold_length=s)) - data.data["force"].to_numpy()) ** 2)
        )

    best = minimize_scalar(cost, bounds=(8.2, 9.0), method="bounded", options={"xatol": 1e-9}).x
    assert fit.values["fold_length"] == pytest.approx(best, abs=1e-6)


def test_user_bounds_and_start_values_are_used():
    # the earlier paper geometry (conftest): S = 8.068 mm, so the default bounds of S are
    # 30 / (6 (1 - sin 10°)) = 6.05069 mm (30 mm inside the stroke) to 4 × 8.068 = 32.272 mm
    PAPER = earlier_paper()
    data = synthetic(PAPER.replace(fold_length=8.6), noise=0.5)[0]
    with pytest.warns(CalibrationWarning) as caught:
        fit = calibrate(PAPER, data, ["fold_length"], bounds={"fold_length": (8.0, 8.3)})
    assert fit.lower == {"fold_length": 8.0} and fit.upper == {"fold_length": 8.3}
    assert fit.values["fold_length"] == pytest.approx(8.3, abs=1e-9)
    assert [str(w.message) for w in caught] == [
        "fold_length = 8.3 mm is on its bound; its standard error is not meaningful"
    ]
    assert fit.bounded == ("fold_length",)  # the same finding, structured (the report's † reads it)
    fit = calibrate(PAPER, data, ["fold_length"], initial={"fold_length": 9.5, "cap_inner_radius": 3.0})
    assert fit.initial_values == {"fold_length": 9.5}  # a start value of a parameter not free is ignored
    assert fit.bounded == ()  # 8.6 mm from 9.5 mm, well inside the default bounds 6.05-32.3 mm
    # a start outside the bounds is refused, naming the value and the bounds
    with pytest.raises(InputError) as info:
        calibrate(PAPER, data, ["fold_length"], initial={"fold_length": 50.0})
    assert str(info.value).startswith(
        "fold_length = 50 mm (given starting value) is outside its bounds [6.05069, 32.272] mm"
    )


def test_bad_bounds_and_data_messages():
    fig5 = paper_experiments()["fig5"]
    cases = [
        (
            lambda: calibrate(PAPER, fig5, ["fold_length"], bounds={"cap_outer_radius": (20.0, 30.0)}),
            "bounds given for 'cap_outer_radius', which is not free (free: fold_length)",
        ),
        (
            lambda: calibrate(PAPER, fig5, ["fold_length"], bounds={"fold_length": (9.0, 9.0)}),
            "bounds of fold_length: lower 9 must be below upper 9",
        ),
        (lambda: calibrate(PAPER, [], ["fold_length"]), "no test data to calibrate on"),
        (
            lambda: calibrate(PAPER, fig5, "nonsense"),
            "unknown parameter 'nonsense'; choose from " + ", ".join(parameter_names(PAPER)),
        ),
        (
            lambda: calibrate(PAPER, fig5, " , "),
            "no free parameters; choose from " + ", ".join(parameter_names(PAPER)),
        ),
        (
            lambda: calibrate(PAPER, fig5, "fold_length, fold_length"),
            "a parameter is named twice in fold_length, fold_length",
        ),
    ]
    for call, message in cases:
        with pytest.raises(InputError) as info:
            call()
        assert str(info.value) == message
    tensile = Experiment(
        "tensile", pd.DataFrame({"stretch": [1.0, 2.0], "nominal stress": [0.0, 1.0]}), source="coupon.csv"
    )
    with pytest.raises(InputError) as info:
        calibrate(PAPER, [fig5, tensile], ["fold_length"])
    assert (
        str(info.value)
        == "coupon.csv: a tensile test identifies material constants (lssa.materials), not the actuator"
    )
    beyond = Experiment(
        "prescribed_extension", pd.DataFrame({"extension": [0.0, 45.0], "pressure": 0.1, "force": 1.0})
    )
    with pytest.raises(InputError) as info:
        calibrate(PAPER, beyond, ["cap_outer_radius"])
    assert (
        str(info.value)
        == "the starting design cannot predict the data (an extension beyond its stroke, or an invalid geometry)"
    )


def test_free_names_as_a_string_and_the_parameter_list():
    assert parameter_names(PAPER) == [
        "cap_outer_radius",
        "cap_inner_radius",
        "outer_wall_radius",
        "inner_wall_radius",
        "fold_length",
        "fold_angle",
        "k0",
        "k1",
        "k2",
        "k3",
        "stiffness_scale",
        "contact_extension",
    ]
    fit = calibrate(PAPER, paper_experiments()["fig5"], " cap_outer_radius ,")
    assert fit.names == ("cap_outer_radius",)


def test_default_bounds_keep_the_geometry_valid():
    # R1o must stay above R1i = 20 mm; S must keep 30 mm inside the stroke: S >= 30 / (16 (1 - sin 25°))
    # = 30 / 9.238107 = 3.247418 mm; upper bounds are 4 times the start (paper.toml: R1o = 25.35, S = 4.33 mm).
    data = synthetic(PAPER, noise=0.5)[0]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CalibrationWarning)
        fit = calibrate(
            PAPER,
            data,
            [
                "cap_outer_radius",
                "fold_length",
                "inner_wall_radius",
                "stiffness_scale",
                "contact_extension",
                "k1",
            ],
        )
    assert fit.lower["cap_outer_radius"] == pytest.approx(20.0 * (1 + 1e-6), rel=1e-12)
    assert fit.upper["cap_outer_radius"] == pytest.approx(4 * 25.35, rel=1e-12)
    assert fit.lower["fold_length"] == pytest.approx(
        30 / (16 * (1 - np.sin(np.radians(25)))) * (1 + 1e-9), rel=1e-12
    )
    assert fit.lower["fold_length"] == pytest.approx(3.247418, abs=1e-6)
    assert fit.upper["fold_length"] == pytest.approx(4 * 4.33, rel=1e-12)
    assert fit.lower["inner_wall_radius"] == 1e-6  # positive; only R1i may be 0 (a solid cap)
    assert fit.upper["inner_wall_radius"] == pytest.approx(25.35 * (1 - 1e-6), rel=1e-12)
    assert (fit.lower["stiffness_scale"], fit.upper["stiffness_scale"]) == (0.0, float("inf"))
    assert fit.lower["contact_extension"] == 0.0 and fit.upper["contact_extension"] == pytest.approx(
        PAPER.geometry.stroke
    )
    assert (fit.lower["k1"], fit.upper["k1"]) == (-float("inf"), float("inf"))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CalibrationWarning)
        both = calibrate(PAPER, data, ["fold_angle", "fold_length", "cap_inner_radius", "outer_wall_radius"])
    assert (both.lower["fold_angle"], both.upper["fold_angle"]) == (0.0, pytest.approx(np.radians(89.0)))
    assert both.lower["fold_length"] == 1e-6  # with the angle free, the stroke is not fixed by S alone
    assert both.lower["cap_inner_radius"] == 0.0 and both.upper["cap_inner_radius"] == pytest.approx(
        25.35 * (1 - 1e-6)
    )
    assert both.lower["outer_wall_radius"] == pytest.approx(20.0 * (1 + 1e-6))
    # R1o with R1i free too: no partner to stay above, only positivity
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CalibrationWarning)
        pair = calibrate(PAPER, data, ["cap_outer_radius", "cap_inner_radius"])
    assert pair.lower == {"cap_outer_radius": 1e-6, "cap_inner_radius": 0.0}
    assert pair.upper == {
        "cap_outer_radius": pytest.approx(4 * 25.35),
        "cap_inner_radius": pytest.approx(4 * 20.0),
    }


def test_contact_extension_given_not_free():
    rng = np.random.default_rng(3)
    prescribed, static = _truth_and_data(rng, noise=0.2)
    start = PAPER.replace(cap_outer_radius=25.2)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CalibrationWarning)
        given = calibrate(
            start, [prescribed, static], ["fold_length", "stiffness_scale"], contact_extension=4.0
        )
        ignored = calibrate(start, [prescribed, static], ["fold_length", "stiffness_scale"])
    assert given.contact_extension == 4.0 and ignored.contact_extension == 0.0
    assert given.values["fold_length"] == pytest.approx(8.6, abs=0.05)
    assert given.rmse == pytest.approx(0.2, rel=0.3) and ignored.rmse > 2 * given.rmse
    assert given.comparisons()[1].rmse == pytest.approx(0.2, rel=0.4)


def test_result_tables_and_design_file_comments():
    y = np.linspace(0, 40, 9)
    data = Experiment(
        "stiffness", pd.DataFrame({"extension": y, "force": 2.5 * y + 1.0 + np.tile([0.1, -0.1], 5)[:9]})
    )
    start = PAPER.replace(stiffness=type(PAPER.stiffness)((0.0, 0.0, 2.0, 0.0)))
    fit = calibrate(start, data, "k1,k0")
    frame = fit.to_frame()
    assert list(frame.columns) == [
        "parameter",
        "unit",
        "initial",
        "value",
        "standard error",
        "lower",
        "upper",
        "identifiability",
    ]
    assert frame["identifiability"].tolist() == [
        "identified",
        "identified",
    ]  # lssa.identifiability: 0.1 N of scatter pins both
    assert frame["parameter"].tolist() == ["k1", "k0"] and frame["unit"].tolist() == ["N/mm", "N"]
    assert frame["initial"].tolist() == [2.0, 0.0]
    np.testing.assert_allclose(frame["value"], [fit.values["k1"], fit.values["k0"]])
    np.testing.assert_allclose(
        frame["standard error"], [fit.standard_errors["k1"], fit.standard_errors["k0"]]
    )
    assert frame["lower"].tolist() == [-np.inf, -np.inf] and frame["upper"].tolist() == [np.inf, np.inf]
    # the linear fit by hand (the ±0.1 N pattern is orthogonal to neither column exactly, so
    # compare with numpy's least squares on the same columns)
    slope, intercept = np.polyfit(y, data.data["force"], 1)
    assert fit.values["k1"] == pytest.approx(slope, rel=1e-9) and fit.values["k0"] == pytest.approx(
        intercept, rel=1e-9
    )
    assert fit.parameters == fit.values and fit.parameters is not fit.values
    corr = fit.correlation_frame()
    assert list(corr.index) == ["k1", "k0"] and list(corr.columns) == ["k1", "k0"]
    # correlation of slope and intercept on y = 0, 5, .. 40: -ȳ / √(mean(y²)) = -20 / √(5100/9) = -0.84017
    assert corr.loc["k1", "k0"] == pytest.approx(-20 / np.sqrt(5100 / 9), rel=1e-9)
    text = fit.design_toml()
    se1, se0 = fit.standard_errors["k1"], fit.standard_errors["k0"]
    assert f"# calibrated: k1 ± {se1:.3g} N/mm; k0 ± {se0:.3g} N;" in text
    assert f'calibration = "lssa calibrate: free k1, k0; RMSE {fit.rmse:.4g} N"' in text
    assert 'source = "calibrated, starting from the design"' in text
    assert fit.dof == 7 and fit.experiments == (data,)


def test_design_file_of_a_geometry_and_contact_extension_fit():
    rng = np.random.default_rng(4)
    prescribed, static = _truth_and_data(rng, noise=0.5)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CalibrationWarning)
        fit = calibrate(
            PAPER.replace(cap_outer_radius=25.2),
            [prescribed, static],
            ["fold_length", "stiffness_scale", "contact_extension", "fold_angle"],
        )
    text = fit.design_toml()
    se = fit.standard_errors
    n = 28 + 21
    assert f"# calibrated, ± {se['fold_length']:.3g} mm (1 s.e.), RMSE {fit.rmse:.3g} N on {n} points" in text
    assert (
        f"# calibrated, ± {np.degrees(se['fold_angle']):.3g} deg (1 s.e.), RMSE {fit.rmse:.3g} N on {n} points"
        in text
    )
    assert f"# calibrated: stiffness_scale ± {se['stiffness_scale']:.3g} -;" in text
    assert f"; static-load contact_extension {fit.contact_extension:.4g} mm" in text
    assert (
        fit.actuator.stiffness.source
        == f"{fit.values['stiffness_scale']:.6g} x ({PAPER.stiffness.source}) (calibrated)"
    )
    # the scale multiplies every coefficient of Eq. 10
    np.testing.assert_allclose(
        fit.actuator.stiffness.coefficients,
        np.array(PAPER.stiffness.coefficients) * fit.values["stiffness_scale"],
        rtol=1e-12,
    )


def test_warnings_are_exact_and_on_the_result():
    data = Experiment(
        "prescribed_extension", pd.DataFrame({"extension": [0.0], "pressure": [0.125], "force": [112.0]})
    )
    with pytest.warns(CalibrationWarning) as caught:
        fit = calibrate(PAPER, data, ["cap_outer_radius"])
    assert (
        str(caught[0].message)
        == "1 data points for 1 free parameters: no degrees of freedom left, no standard errors"
    )
    assert fit.warnings[0] == str(caught[0].message)
    assert np.isnan(fit.standard_errors["cap_outer_radius"]) and fit.dof == 0
    # forces at rest only: R1o and S change the force in fixed proportion, so the Jacobian is singular
    rest = Experiment(
        "prescribed_extension",
        pd.DataFrame(
            {"extension": [0.0, 0.0, 0.0], "pressure": [0.1, 0.15, 0.2], "force": [89.0, 135.0, 179.0]}
        ),
    )
    with pytest.warns(CalibrationWarning) as caught:
        fit = calibrate(PAPER, rest, ["cap_outer_radius", "fold_length"])
    text = [str(w.message) for w in caught]
    # the two columns are proportional (both ∝ P): one singular value is zero
    assert len(text) == 1 and text[0].startswith("not identifiable: the data do not change when moving ")
    assert text[0].endswith("*fold_length (relative units); fix one of them")
    # by hand: in units of the start values the columns are P 2π R1o · R1o and
    # P 2π (R2i - R3i) cos θ0 · S, in the ratio 25.35² : 5.35 cos 25° 4.33 = 1 : 0.0327, so the
    # null direction is (0.0327, -0.9995) up to its sign: R1o's part is below 0.1 and left out
    moving = "not identifiable: the data do not change when moving {}*fold_length (relative units); fix one of them"
    assert text[0] in (moving.format("1"), moving.format("-1"))
    assert fit.warnings == tuple(text)
    # the warning points at the caller of calibrate: this file, or under mutation testing
    # mutmut's trampoline, which then calls calibrate's body
    location, caller = _caller_of_calibrate(
        lambda: calibrate(PAPER, rest, ["cap_outer_radius", "fold_length"])
    )
    assert location == caller
    assert caught[0].filename == __file__ or caught[0].filename.endswith("trampoline.py")


def _caller_of_calibrate(call):
    """(the warning's location, the location of the frame that called calibrate's body).

    What stacklevel=2 means, found independently: a profile hook records the frame above the
    code object that runs calibrate's body (named calibrate, or x_calibrate__mutmut_* when
    mutmut's trampoline stands between the test and the body; then the caller is the
    trampoline, not this file).
    """
    import sys

    callers = []

    def hook(frame, event, arg):
        if event == "call" and (
            frame.f_code.co_name == "calibrate" or frame.f_code.co_name.startswith("x_calibrate__mutmut")
        ):
            if frame.f_code.co_filename.endswith("calibrate.py"):
                callers.append((frame.f_back.f_code.co_filename, frame.f_back.f_lineno))

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", CalibrationWarning)
        sys.setprofile(hook)
        try:
            call()
        finally:
            sys.setprofile(None)
    assert callers and caught
    return (caught[0].filename, caught[0].lineno), callers[-1]


def test_a_correlated_pair_after_the_first_parameter_is_flagged():
    # three free parameters; the correlated pair is the 2nd and 3rd (R1o and S trade off)
    y, p = np.meshgrid([0.0, 5, 10, 15, 20, 25, 30], [0.05, 0.1, 0.15, 0.2])
    truth = PAPER.replace(fold_length=8.6)
    force = truth.force(p, y).force.ravel() + np.random.default_rng(1).normal(0, 1, y.size)
    data = Experiment(
        "prescribed_extension", pd.DataFrame({"extension": y.ravel(), "pressure": p.ravel(), "force": force})
    )
    with pytest.warns(CalibrationWarning) as caught:
        fit = calibrate(PAPER, data, ["stiffness_scale", "fold_length", "cap_outer_radius"])
    r = fit.correlation[1, 2]
    assert abs(r) > 0.99 and abs(fit.correlation[0, 1]) < 0.99 and abs(fit.correlation[0, 2]) < 0.99
    assert [str(w.message) for w in caught] == [
        f"fold_length and cap_outer_radius are correlated at {r:+.4f}: the data identify only a combination"
    ]


def test_a_standard_error_above_the_value_is_flagged():
    # k0 of a line through points with 1 N scatter around an intercept of 0.01 N
    y = np.linspace(0, 40, 9)
    force = 2.5 * y + 0.01 + np.array([1, -1, 1, -1, 0, 1, -1, 1, -1])
    data = Experiment("stiffness", pd.DataFrame({"extension": y, "force": force}))
    start = PAPER.replace(stiffness=type(PAPER.stiffness)((0.0, 0.0, 2.0, 0.0)))
    with pytest.warns(CalibrationWarning) as caught:
        fit = calibrate(start, data, ["k1", "k0"])
    k0, se = fit.values["k0"], fit.standard_errors["k0"]
    assert abs(k0) < se
    # lssa.identifiability: above the value, but far below 10 times the scale of k0 (the force range,
    # 2.5 x 40 + 2 = 102 N less the scatter): not significant, not "not identifiable"
    scale = float(np.ptp(force))
    assert se < 10 * scale and fit.identifiability["k0"].verdict == "not significant" and fit.identifiable
    assert (
        f"not significant: k0 = {k0:.4g} ± {se:.3g} N: the standard error exceeds the value (indistinguishable from zero), "
        f"but only {se / scale:.2g} times the force range ({scale:.3g} N)"
    ) in [str(w.message) for w in caught]


def test_a_value_within_one_standard_error_of_its_bound_is_flagged():
    data = synthetic(PAPER.replace(fold_length=8.6), noise=3.0)[0]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", CalibrationWarning)
        free = calibrate(PAPER, data, ["fold_length"])
    se = free.standard_errors["fold_length"]
    value = free.values["fold_length"]
    with pytest.warns(CalibrationWarning) as caught:
        fit = calibrate(
            PAPER,
            data,
            ["fold_length"],
            bounds={"fold_length": (value - 0.5 * se, value + 10 * se)},
            initial={"fold_length": value},
        )
    assert fit.values["fold_length"] == pytest.approx(value, rel=1e-6)
    assert [str(w.message) for w in caught] == [
        f"fold_length = {value:.4g} mm is within one standard error ({se:.3g}) of its bound: the symmetric interval is not meaningful there"
    ]


def test_calibration_plot_shows_residuals_before_and_after():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig5 = paper_experiments()["fig5"]
    fit = calibrate(PAPER, fig5, ["stiffness_scale"])
    ax = fit.plot()
    assert tuple(ax.figure.get_size_inches()) == (6.0, 4.0)
    before, after = ax.containers
    # before: the shipped design's residuals (hand values of test_compare: 0, 15.6, 15.4, -4.1, -49.2)
    heights = [bar.get_height() for bar in before]
    np.testing.assert_allclose(heights, compare(fig5, PAPER).residuals, rtol=1e-12)
    np.testing.assert_allclose(
        [bar.get_height() for bar in after], fit.comparisons()[0].residuals, rtol=1e-12
    )
    np.testing.assert_allclose([bar.get_x() + bar.get_width() / 2 for bar in before], np.arange(5) - 0.2)
    np.testing.assert_allclose([bar.get_x() + bar.get_width() / 2 for bar in after], np.arange(5) + 0.2)
    assert before[0].get_width() == pytest.approx(0.4)
    assert (
        before.get_label() == "initial design" and after.get_label() == f"calibrated (RMSE {fit.rmse:.1f} N)"
    )
    (zero,) = ax.get_lines()
    assert list(zero.get_ydata()) == [0.0, 0.0] and zero.get_color() == "0.5" and zero.get_linewidth() == 0.8
    assert ax.get_xlabel() == "data point" and ax.get_ylabel() == "predicted - measured [N]"
    assert ax.get_legend().get_texts()[0].get_fontsize() == 8
    plt.close(ax.figure)
    fig, given = plt.subplots()
    assert fit.plot(ax=given) is given
    plt.close(fig)


def test_the_before_bars_use_the_initial_contact_extension():
    rng = np.random.default_rng(5)
    prescribed, static = _truth_and_data(rng, noise=0.5)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CalibrationWarning)
        fit = calibrate(PAPER, [static], ["contact_extension"], initial={"contact_extension": 3.0})
    ax = fit.plot()
    before = [bar.get_height() for bar in ax.containers[0]]
    np.testing.assert_allclose(before, compare(static, PAPER, contact_extension=3.0).residuals, rtol=1e-12)
    plt.close(ax.figure)
    # y_c given, not free: the design before calibration is compared at that y_c too (it was
    # compared at 0 mm, while the bars after used the y_c given)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CalibrationWarning)
        fit = calibrate(PAPER, [static], ["stiffness_scale"], contact_extension=4.0)
    ax = fit.plot()
    before, after = ([bar.get_height() for bar in c] for c in ax.containers)
    np.testing.assert_allclose(before, compare(static, PAPER, contact_extension=4.0).residuals, rtol=1e-12)
    assert not np.allclose(before, compare(static, PAPER, contact_extension=0.0).residuals)
    np.testing.assert_allclose(after, fit.comparisons()[0].residuals, rtol=1e-12)
    assert fit.comparisons()[0].model == "calibrated"
    assert [bar.get_width() for bar in ax.containers[1]] == pytest.approx([0.4] * len(after))
    plt.close(ax.figure)


# -- the area diagnostic, by hand ------------------------------------------------------------------


def test_isotonic_by_hand():
    # pool adjacent violators, non-increasing: 3 | 1, 2 -> 1.5, 1.5 | 5 pools with them:
    # (1 + 2 + 5) / 3 = 8/3 <= 3 | 0.
    np.testing.assert_allclose(
        isotonic_decreasing([3.0, 1.0, 2.0, 5.0, 0.0]), [3, 8 / 3, 8 / 3, 8 / 3, 0], rtol=1e-15
    )
    np.testing.assert_allclose(isotonic_decreasing([1.0, 2.0]), [1.5, 1.5])  # the first block merges too
    np.testing.assert_allclose(isotonic_decreasing([2.0, 1.0]), [2.0, 1.0])
    np.testing.assert_allclose(isotonic_decreasing([1.0, 1.0]), [1.0, 1.0])
    # weights: (0·3 + 4·1) / 4 = 1
    np.testing.assert_allclose(isotonic_decreasing([0.0, 4.0], [3.0, 1.0]), [1.0, 1.0])
    np.testing.assert_allclose(
        isotonic_decreasing([0.0, 4.0, 9.0], [1.0, 1.0, 2.0]), [5.5, 5.5, 5.5]
    )  # (0 + 4 + 18) / 4
    assert isotonic_decreasing([]).size == 0
    assert isotonic_decreasing([1, 2]).dtype == float


def _fig5_areas_by_hand():
    # A_eff = (F + FK(y)) / P at 125 kPa, FK of Eq. 10 by hand:
    fk = np.array([-0.2246, 22.26571, 49.81788, 11.19987 + 11.5785 + 62.367 - 0.2246, 130.06324])
    force = np.array([112.0, 72.0, 41.0, 19.0, 0.0])
    return fk, (force + fk) / 0.125  # 894.2032, 754.1257, 726.5430, 831.3662, 1040.5059


def test_fig5_area_diagnostic_by_hand():
    fk, area = _fig5_areas_by_hand()
    d = area_diagnostic(paper_experiments()["fig5"], PAPER)
    np.testing.assert_allclose(d.stiffness_force, fk, rtol=1e-12)
    np.testing.assert_allclose(d.effective_area, area, rtol=1e-12)
    np.testing.assert_allclose(
        d.effective_area, [894.2032, 754.1257, 726.5430, 831.3662, 1040.5059], atol=1e-4
    )
    pooled = np.mean(area[1:])  # PAV pools 754 .. 1041 into one block, below 894
    np.testing.assert_allclose(d.monotone_area, [area[0], pooled, pooled, pooled, pooled], rtol=1e-12)
    rms = np.sqrt(np.mean((0.125 * (d.monotone_area - area)) ** 2))
    assert d.monotone_rms == pytest.approx(rms, rel=1e-12)
    assert d.increasing and d.tolerance == 0.5
    np.testing.assert_allclose(
        d.model_area,
        [
            np.pi * 242.6225
            + 2 * np.pi * 4.33 * np.sqrt(1 - (np.sin(np.radians(25)) + v / 69.28) ** 2) * 5.35
            for v in [0, 10, 20, 30, 40]
        ],
        rtol=1e-12,
    )
    np.testing.assert_allclose(d.virtual_work_area, PAPER.virtual_work_area(d.extension), rtol=1e-12)
    np.testing.assert_allclose(d.scales, np.linspace(0, 1.5, 301))
    frame = d.to_frame()
    assert list(frame.columns) == [
        "extension [mm]",
        "pressure [kPa]",
        "force [N]",
        "FK [N]",
        "A_eff [mm^2]",
        "A1+A2-A3 [mm^2]",
        "dV/dy [mm^2]",
        "best non-increasing [mm^2]",
    ]
    np.testing.assert_allclose(frame["pressure [kPa]"], 125.0)
    np.testing.assert_allclose(frame["A_eff [mm^2]"], area, rtol=1e-12)
    np.testing.assert_allclose(frame["best non-increasing [mm^2]"], d.monotone_area)
    np.testing.assert_allclose(frame["FK [N]"], fk, rtol=1e-12)
    np.testing.assert_allclose(frame["dV/dy [mm^2]"], d.virtual_work_area)
    np.testing.assert_allclose(frame["A1+A2-A3 [mm^2]"], d.model_area)
    np.testing.assert_allclose(frame["force [N]"], [112, 72, 41, 19, 0])
    np.testing.assert_allclose(frame["extension [mm]"], [0, 10, 20, 30, 40])


def test_scale_rms_by_hand_at_a_few_scales():
    # with s FK the areas are (F + s FK) / P; at s = 0 they are 8 F: 896, 576, 328, 152, 0 —
    # already non-increasing, so the RMS is 0; at s = 1 it is the 13.75 N of the finding.
    d = area_diagnostic(paper_experiments()["fig5"], PAPER)
    assert d.scale_rms[0] == pytest.approx(0.0, abs=1e-12)
    assert d.scale_rms[200] == pytest.approx(d.monotone_rms, rel=1e-12)  # s = 1.0
    fk, _ = _fig5_areas_by_hand()
    force = np.array([112.0, 72.0, 41.0, 19.0, 0.0])
    s = 0.5
    a = (force + s * fk) / 0.125
    fitted = isotonic_decreasing(a)
    assert d.scale_rms[100] == pytest.approx(np.sqrt(np.mean((0.125 * (fitted - a)) ** 2)), rel=1e-12)


def test_max_consistent_scale_edges():
    fig5 = paper_experiments()["fig5"]
    assert np.isnan(area_diagnostic(fig5, PAPER, tolerance=-1.0).max_consistent_scale)  # nothing fits
    assert area_diagnostic(fig5, PAPER, tolerance=1e6).max_consistent_scale == 1.5  # everything fits
    d = area_diagnostic(fig5, PAPER, tolerance=2.0)
    s = d.max_consistent_scale
    # the bisection's answer fits and a hair more does not (to the 1.5/300/2^40 of its steps)
    fk, _ = _fig5_areas_by_hand()
    force = np.array([112.0, 72.0, 41.0, 19.0, 0.0])

    def rms(scale):
        a = (force + scale * fk) / 0.125
        return np.sqrt(np.mean((0.125 * (isotonic_decreasing(a) - a)) ** 2))

    assert rms(s) <= 2.0 < rms(s + 1e-9)
    assert not area_diagnostic(fig5, PAPER, tolerance=20.0).increasing


def test_area_diagnostic_leaves_out_zero_pressure_and_groups_repeats():
    # repeated extensions are pooled by weight P² before PAV: two points at y = 10 mm (0.1 and 0.2
    # MPa) count as one area, their weighted mean.
    data = Experiment(
        "prescribed_extension",
        pd.DataFrame(
            {
                "extension": [0.0, 10.0, 10.0, 20.0, 5.0],
                "pressure": [0.1, 0.1, 0.2, 0.1, 0.0],
                "force": [80.0, 60.0, 150.0, 70.0, 3.0],
            }
        ),
    )
    d = area_diagnostic(data, PAPER)
    np.testing.assert_array_equal(d.extension, [0.0, 10.0, 10.0, 20.0])
    fk = np.array([-0.2246, 22.26571, 22.26571, 49.81788])
    area = (np.array([80.0, 60.0, 150.0, 70.0]) + fk) / np.array([0.1, 0.1, 0.2, 0.1])
    np.testing.assert_allclose(d.effective_area, area, rtol=1e-12)
    mean10 = (area[1] * 0.01 + area[2] * 0.04) / 0.05
    # 797.8 | 822.7 (y = 10, pooled) | 1198.2: all pool into one weighted block
    block = (area[0] * 0.01 + mean10 * 0.05 + area[3] * 0.01) / 0.07
    np.testing.assert_allclose(d.monotone_area, [block] * 4, rtol=1e-12)
    with pytest.raises(InputError) as info:
        area_diagnostic(
            Experiment(
                "prescribed_extension",
                pd.DataFrame({"extension": [0.0], "pressure": [0.0], "force": [1.0]}),
                source="z.csv",
            ),
            PAPER,
        )
    assert str(info.value) == "z.csv: no point with a pressure above zero"
    with pytest.raises(InputError) as info:
        area_diagnostic(paper_experiments()["fig6"], PAPER)
    assert str(info.value).endswith("the area diagnostic needs a prescribed-extension test, not static_load")


def test_area_diagnostic_plot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    d = area_diagnostic(paper_experiments()["fig5"], PAPER)
    ax = d.plot()
    assert tuple(ax.figure.get_size_inches()) == (6.0, 4.0)
    eff, model, vw, mono = ax.get_lines()
    assert (
        eff.get_label() == "A_eff = (F + FK)/P, from the data"
        and eff.get_marker() == "o"
        and eff.get_markeredgecolor() == "k"
    )
    np.testing.assert_allclose(eff.get_ydata(), d.effective_area)
    assert model.get_label() == "A1 + A2 - A3 (model, Eqs 6-8)" and model.get_linestyle() == "-"
    np.testing.assert_allclose(model.get_ydata(), d.model_area)
    assert vw.get_label() == "dV/dy (virtual work)" and vw.get_linestyle() == "--"
    finite = np.isfinite(d.virtual_work_area) & (d.virtual_work_area > 0)
    np.testing.assert_allclose(vw.get_xdata(), d.extension[finite])
    assert not finite.all()  # at 40 mm dV/dy is negative: left out
    assert mono.get_label() == f"best non-increasing area ({d.monotone_rms:.2f} N RMS)"
    assert mono.get_marker() == "s" and mono.get_color() == "C3" and mono.get_markersize() == 4
    np.testing.assert_allclose(mono.get_ydata(), d.monotone_area)
    assert ax.get_xlabel() == "extension y [mm]" and ax.get_ylabel() == "net pressure area [mm²]"
    assert ax.get_legend().get_texts()[0].get_fontsize() == 7
    plt.close(ax.figure)
    # points given out of order are drawn in order of extension
    data = Experiment(
        "prescribed_extension",
        pd.DataFrame({"extension": [20.0, 0.0, 10.0], "pressure": 0.125, "force": [41.0, 112.0, 72.0]}),
    )
    fig, given = plt.subplots()
    assert area_diagnostic(data, PAPER).plot(ax=given) is given
    np.testing.assert_allclose(given.get_lines()[0].get_xdata(), [0.0, 10.0, 20.0])
    plt.close(fig)


def test_hypotheses_rows():
    fig5 = paper_experiments()["fig5"]
    table = hypotheses(fig5, PAPER)
    assert list(table.columns) == ["hypothesis", "free parameters", "RMSE [N]", "max error [N]", "values"]
    assert table["free parameters"].tolist() == [
        "-",
        "cap_outer_radius, outer_wall_radius, fold_length",
        "A(y) at every y",
        "cap_outer_radius, outer_wall_radius, fold_length, stiffness_scale",
        "A(y), s",
    ]
    base = compare(fig5, PAPER)
    assert table["RMSE [N]"][0] == pytest.approx(base.rmse, rel=1e-12)
    assert table["max error [N]"][0] == pytest.approx(base.max_error, rel=1e-12)
    d = area_diagnostic(fig5, PAPER)
    assert table["RMSE [N]"][2] == pytest.approx(d.monotone_rms, rel=1e-12)
    assert table["max error [N]"][2] == pytest.approx(
        np.max(np.abs(0.125 * (d.monotone_area - d.effective_area))), rel=1e-12
    )
    assert (
        table["hypothesis"][4]
        == f"any non-increasing area, stiffness under pressure <= {d.max_consistent_scale:.3f} × FK"
    )
    assert table["values"][4] == f"s <= {d.max_consistent_scale:.3f} (largest s fitting within 0.5 N RMS)"
    assert table["RMSE [N]"][4] == pytest.approx(
        np.interp(d.max_consistent_scale, d.scales, d.scale_rms), rel=1e-12
    )
    assert np.isnan(table["max error [N]"][4])
    # the calibrated rows report their fit: values with ± and the warnings the fit raised
    assert table["values"][1].startswith("cap_outer_radius = ") and " ± " in table["values"][1]
    assert table["hypothesis"][1] == "geometry calibrated, FK as measured at 0 kPa"
    assert table["hypothesis"][3] == "geometry calibrated, stiffness under pressure = s × FK"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CalibrationWarning)
        fit = calibrate(PAPER, fig5, ["cap_outer_radius", "outer_wall_radius", "fold_length"])
    assert table["RMSE [N]"][1] == pytest.approx(fit.comparisons()[0].rmse, rel=1e-9)
    if fit.warnings:
        assert table["values"][1].endswith(" (warnings: " + " | ".join(fit.warnings) + ")")
    only = hypotheses(fig5, PAPER, geometry=("cap_outer_radius",))
    assert only["free parameters"][1] == "cap_outer_radius"


def test_design_file_says_n_a_and_carries_the_warnings():
    data = Experiment(
        "prescribed_extension", pd.DataFrame({"extension": [0.0], "pressure": [0.125], "force": [112.0]})
    )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CalibrationWarning)
        fit = calibrate(PAPER, data, ["cap_outer_radius"])
    text = fit.design_toml(accept_unconverged=True)
    assert f"calibrated, ± n/a (1 s.e.), RMSE {fit.rmse:.3g} N on 1 points" in text
    assert f"; WARNINGS: {fit.warnings[0]}" in text and len(fit.warnings) == 1
    two = Experiment(
        "prescribed_extension",
        pd.DataFrame({"extension": [0.0, 0.0], "pressure": [0.1, 0.2], "force": [89.0, 179.0]}),
    )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CalibrationWarning)
        fit = calibrate(PAPER, two, ["cap_outer_radius", "fold_length"])
    assert len(fit.warnings) >= 2
    assert "; WARNINGS: " + " | ".join(fit.warnings) in fit.design_toml(accept_unconverged=True)


def test_contact_extension_has_no_comment_in_the_design_file():
    rng = np.random.default_rng(6)
    prescribed, static = _truth_and_data(rng, noise=0.5)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CalibrationWarning)
        fit = calibrate(
            PAPER.replace(cap_outer_radius=25.2), [prescribed, static], ["fold_length", "contact_extension"]
        )
    text = fit.design_toml()
    assert "contact_extension ±" not in text and "calibrated:" not in text  # no stiffness comment at all
    assert f"static-load contact_extension {fit.contact_extension:.4g} mm" in text


def test_area_diagnostic_plot_draws_against_extension_and_keeps_small_positive_areas():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    # a point where dV/dy is 0.5 mm² (small but positive: drawn), found by bisection on dV/dy
    lo, hi = 30.0, 39.99
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if float(PAPER.virtual_work_area(mid)) > 0.5 else (lo, mid)
    y_half = lo
    assert 0.0 < float(PAPER.virtual_work_area(y_half)) <= 1.0
    data = Experiment(
        "prescribed_extension",
        pd.DataFrame({"extension": [0.0, 10.0, y_half], "pressure": 0.125, "force": [112.0, 72.0, 5.0]}),
    )
    d = area_diagnostic(data, PAPER)
    ax = d.plot()
    eff, model, vw, mono = ax.get_lines()
    for line in (eff, model, mono):
        np.testing.assert_allclose(line.get_xdata(), [0.0, 10.0, y_half])
    np.testing.assert_allclose(vw.get_xdata(), [0.0, 10.0, y_half])
    plt.close(ax.figure)


def test_hypotheses_texts():
    fig5 = paper_experiments()["fig5"]
    table = hypotheses(fig5, PAPER)
    assert table["hypothesis"][0] == "the design as given (Eq. 14 with FK)" and table["values"][0] == ""
    assert (
        table["hypothesis"][2]
        == "any area non-increasing with y, FK as measured (lower bound of the two above)"
    )
    assert table["values"][2] == ""
    parts = table["values"][1].split(" (warnings: ")[0].split("; ")
    assert [p.split(" = ")[0] for p in parts] == ["cap_outer_radius", "outer_wall_radius", "fold_length"]
    assert all(" ± " in p and p.endswith(" mm") for p in parts)


def test_max_consistent_scale_at_zero_tolerance_and_when_only_s_0_fits():
    # tolerance 0: a non-increasing area fits exactly while 8 (F + s FK) does not increase, the
    # tightest step being 30 -> 40 mm: s <= 19 / (FK(40) - FK(30)) = 19 / 45.14247 = 0.420890.
    d = area_diagnostic(paper_experiments()["fig5"], PAPER, tolerance=0.0)
    assert d.max_consistent_scale == pytest.approx(19 / (130.06324 - 84.92077), rel=1e-9)
    # forces that give a constant area at s = 0: any s > 0 makes the area rise (FK grows), so only
    # the first grid point fits and the bisection starts from it
    y = np.array([0.0, 10.0, 20.0])
    flat = Experiment(
        "prescribed_extension", pd.DataFrame({"extension": y, "pressure": 0.1, "force": [80.0, 80.0, 80.0]})
    )
    s = area_diagnostic(flat, PAPER, tolerance=1e-9).max_consistent_scale
    assert 0.0 <= s < 1e-6


def test_isotonic_returns_floats_and_fold_length_bound_without_extension():
    assert isotonic_decreasing([2, 1]).dtype == float
    data = Experiment(
        "prescribed_extension",
        pd.DataFrame({"extension": [0.0, 0.0], "pressure": [0.1, 0.2], "force": [89.0, 179.0]}),
    )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CalibrationWarning)
        fit = calibrate(PAPER, data, ["fold_length"])
    assert fit.lower["fold_length"] == 1e-6  # nothing measured beyond rest: only positivity


def test_area_diagnostic_error_names_the_file():
    data = Experiment(
        "static_load", pd.DataFrame({"pressure": [0.1], "load": [0.0], "force": [80.0]}), source="s.csv"
    )
    with pytest.raises(InputError) as info:
        area_diagnostic(data, PAPER)
    assert str(info.value) == "s.csv: the area diagnostic needs a prescribed-extension test, not static_load"


# -- what the solver is given: the units of the optimisation, its settings ---------------------------


def _line_data():
    y = np.linspace(0, 40, 9)
    data = Experiment(
        "stiffness", pd.DataFrame({"extension": y, "force": 2.5 * y + 1.0 + np.tile([0.1, -0.1], 5)[:9]})
    )
    return data, PAPER.replace(
        stiffness=type(PAPER.stiffness)((0.0, 0.0, 2.0, 0.0))
    )  # k1 = 2, k0 = 0 to start


def test_parameters_are_optimised_in_units_of_their_start_values():
    # The module's notes: each parameter is optimised in units of its starting value (here k1 = 2
    # N/mm); one that starts at 0 in units of the width of its bounds where that is finite (k0 in
    # [-4, 4]: 8 N), else of 1. So the optimizer's own x is value / unit, and it starts at 1 (or 0).
    data, start = _line_data()
    for bounds, unit in [(None, [2.0, 1.0]), ({"k0": (-4.0, 4.0)}, [2.0, 8.0])]:
        fit = calibrate(start, data, ["k1", "k0"], bounds=bounds)
        np.testing.assert_allclose(fit.result.x * unit, [fit.values["k1"], fit.values["k0"]], rtol=1e-12)
    # the fold angle starts at 25° = 0.436332 rad (below 1: the unit is the start, not 1, nor the
    # 89° width of its default bounds)
    data = synthetic(PAPER.replace(fold_angle=np.radians(26.0)), noise=0.0)[0]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CalibrationWarning)
        fit = calibrate(PAPER, data, ["fold_angle"])
    assert fit.values["fold_angle"] == pytest.approx(np.radians(26.0), rel=1e-9)  # noise-free: the truth
    assert fit.result.x[0] == pytest.approx(26.0 / 25.0, rel=1e-9)


def test_the_first_step_is_one_unit_of_the_scaled_parameter():
    # k0 starts at 0 with no finite bound: its unit is 1 N and the solver's x_scale is 1, so scipy's
    # trust region starts with radius 1 (trf: Delta = ||x0 / x_scale||, and 1 where that is 0).
    # The data are FK = 2 y + 3 exactly, so the Gauss-Newton step is +3 N; the first step (two
    # evaluations: the start and one trial) stops on the trust region's edge, k0 = 1 N (a 1-D step
    # lands on the edge exactly), and the next one, in a region that then grows, reaches 3 N.
    y = np.linspace(0, 40, 9)
    data = Experiment("stiffness", pd.DataFrame({"extension": y, "force": 2.0 * y + 3.0}))
    start = PAPER.replace(stiffness=type(PAPER.stiffness)((0.0, 0.0, 2.0, 0.0)))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CalibrationWarning)
        one = calibrate(start, data, ["k0"], max_nfev=2)
    assert one.values["k0"] == pytest.approx(1.0, abs=1e-9) and one.status == 0 and one.result.nfev == 2
    fit = calibrate(start, data, ["k0"])
    assert fit.values["k0"] == pytest.approx(3.0, abs=1e-9) and fit.converged
    # the model is linear in k0, so that second (Gauss-Newton) step is exact; at the optimum the
    # gradient is zero to rounding, and the gradient tolerance is what stops the solver there:
    # status 1, after 3 evaluations (the start and two steps)
    assert (
        fit.status == 1
        and fit.result.nfev == 3
        and fit.message == "`gtol` termination condition is satisfied."
    )


def test_a_noise_free_fit_from_far_away_reaches_the_truth():
    # Data generated by S = 8.6 mm, R1o = 25.0 mm without noise: the optimum is the truth, with zero
    # residual. From the shipped design (S = 4.33 mm, twice too short, R1o = 25.35 mm) the fit must
    # reach it to 1e-9 mm: its tolerances (1e-12) stop it only at the optimum; a solver stopping on a
    # gradient below 1 (in units of the start values) stops 6e-3 mm short.
    truth = PAPER.replace(fold_length=8.6, cap_outer_radius=25.0)
    data = synthetic(truth, noise=0.0)[0]
    with pytest.warns(CalibrationWarning, match="correlated at -0.9999"):  # a long, narrow valley
        fit = calibrate(PAPER, data, ["fold_length", "cap_outer_radius"])
    assert fit.converged and fit.rmse == pytest.approx(0.0, abs=1e-9)
    assert fit.values["fold_length"] == pytest.approx(8.6, abs=1e-9)
    assert fit.values["cap_outer_radius"] == pytest.approx(25.0, abs=1e-9)


def test_units_of_higher_coefficients_and_sources_without_a_name():
    # FK = 0.01 y² + 2.5 y + 1 exactly (no source named): k2, k1, k0 recovered (a linear
    # problem), in N/mm^2, N/mm, N; the calibrated polynomial says where it started from
    y = np.linspace(0, 40, 9)
    data = Experiment("stiffness", pd.DataFrame({"extension": y, "force": 0.01 * y**2 + 2.5 * y + 1.0}))
    start = PAPER.replace(stiffness=type(PAPER.stiffness)((0.0, 0.0, 2.0, 0.5)))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CalibrationWarning)
        fit = calibrate(start, data, ["k2", "k1", "k0"])
    assert fit.to_frame()["unit"].tolist() == ["N/mm^2", "N/mm", "N"]
    np.testing.assert_allclose([fit.values[n] for n in ("k2", "k1", "k0")], [0.01, 2.5, 1.0], rtol=1e-9)
    assert fit.actuator.stiffness.source == "calibrated, starting from the design"
    cubic = calibrate(start, data, ["k3", "k0"]).to_frame()
    assert cubic["unit"].tolist() == ["N/mm^3", "N"]
    # a stiffness scale on a polynomial without a source: "s x (FK)". A prescribed-extension test
    # at P = 0 measures P A - s FK = -s FK; these forces are -0.5 FK (FK = 2 y + 0.5): s = 0.5
    data = Experiment(
        "prescribed_extension",
        pd.DataFrame({"extension": y, "pressure": 0.0, "force": -0.5 * (2.0 * y + 0.5)}),
    )
    scaled = calibrate(start, data, ["stiffness_scale"])
    assert scaled.values["stiffness_scale"] == pytest.approx(0.5, rel=1e-12)
    assert scaled.actuator.stiffness.source == "0.5 x (FK) (calibrated)"


@pytest.mark.parametrize(
    "name, truth, bounds",
    [
        ("k1", 2.5, (1.0, 2.5 * (1 + 5e-6))),  # 5e-6 relative below the upper bound (start 2)
        ("k1", 2.5, (2.5 * (1 - 5e-6), 10.0)),  # ... above the lower bound (start 2.5025: 2 is outside)
        ("k0", 5e-8, (0.0, 10.0)),  # 5e-8 N above a lower bound at 0
        ("k0", -5e-8, (-10.0, 0.0)),  # 5e-8 N below an upper bound at 0
    ],
)
def test_a_value_just_inside_its_bound_is_not_on_it(name, truth, bounds):
    # "on its bound" means within 1e-6 relative (1e-9 absolute) of it in the optimised units
    # (k1: units of its start, 2 N/mm; k0, starting at 0: the width of its bounds, 10 N).
    # Noise-free data FK = k1 y + k0 put the optimum 5e-6 relative (k1) or 5e-10 units (k0) inside
    # the bound: not on it, so no warning (numpy's default isclose, 1e-5 and 1e-8, would say it is).
    y = np.linspace(0, 40, 9)
    k1, k0 = (truth, 0.0) if name == "k1" else (2.0, truth)
    data = Experiment("stiffness", pd.DataFrame({"extension": y, "force": k1 * y + k0}))
    first = 2.0 if bounds[0] <= 2.0 <= bounds[1] else 2.5 * (1 + 1e-3)
    start = PAPER.replace(stiffness=type(PAPER.stiffness)((0.0, 0.0, first if name == "k1" else 2.0, 0.0)))
    with warnings.catch_warnings():
        warnings.simplefilter("error", CalibrationWarning)
        fit = calibrate(start, data, [name], bounds={name: bounds})
    assert fit.values[name] == pytest.approx(truth, rel=1e-7, abs=1e-12)
    assert fit.warnings == ()


def test_standard_errors_with_a_given_contact_extension_follow_from_a_finite_difference_jacobian():
    # cov = s² (JᵀJ)⁻¹ (the module's notes), with J here by central differences of the public
    # prediction (relative step 1e-6: J to ~1e-8, the standard errors to 1e-5) at the optimum, and
    # y_c = 4 mm as given (not free): the static-load rows are taken at y_c = 4 mm. At the optimum
    # the gradient Jᵀr of the cost is zero (to 1e-6 of |J||r|, the difference's accuracy).
    from lssa.identify.compare import predict
    from lssa.model.stiffness import StiffnessPolynomial

    rng = np.random.default_rng(3)
    tests = list(_truth_and_data(rng, noise=0.2))
    start = PAPER.replace(cap_outer_radius=25.2)
    free = ["fold_length", "stiffness_scale"]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CalibrationWarning)
        fit = calibrate(start, tests, free, contact_extension=4.0)
    measured = np.concatenate([e.data["force"].to_numpy() for e in tests])

    def residual(s_fold, scale):
        a = start.replace(
            fold_length=s_fold,
            stiffness=StiffnessPolynomial(tuple(scale * c for c in PAPER.stiffness.coefficients)),
        )
        return np.concatenate([predict(e, a, contact_extension=4.0) for e in tests]) - measured

    x = np.array([fit.values[n] for n in free])
    r = residual(*x)
    columns = []
    for j in range(2):
        h = np.zeros(2)
        h[j] = 1e-6 * x[j]
        columns.append((residual(*(x + h)) - residual(*(x - h))) / (2 * h[j]))
    J = np.column_stack(columns)
    assert np.abs(J.T @ r).max() < 1e-6 * np.linalg.norm(J, axis=0).max() * np.linalg.norm(r)
    s2 = r @ r / (r.size - 2)
    se = np.sqrt(np.diag(s2 * np.linalg.inv(J.T @ J)))
    np.testing.assert_allclose([fit.standard_errors[n] for n in free], se, rtol=1e-5)
    assert fit.rmse == pytest.approx(np.sqrt(np.mean(r**2)), rel=1e-9) and fit.dof == r.size - 2


def test_fold_length_bound_from_a_small_reach_and_without_extension_data():
    # measured up to 0.5 mm only: S >= 0.5 / (16 (1 - sin 25°)) = 0.5 / 9.238107 = 0.0541236 mm
    data = Experiment(
        "prescribed_extension",
        pd.DataFrame({"extension": [0.0, 0.5], "pressure": [0.1, 0.2], "force": [89.0, 179.0]}),
    )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CalibrationWarning)
        fit = calibrate(PAPER, data, ["fold_length"])
        assert fit.lower["fold_length"] == pytest.approx(
            0.5 / (16 * (1 - np.sin(np.radians(25)))) * (1 + 1e-9), rel=1e-12
        )
        assert fit.lower["fold_length"] == pytest.approx(0.0541236, abs=1e-7)
        # a static-load test has no extension column: only positivity
        static = synthetic(PAPER, noise=0.5)[1]
        fit = calibrate(PAPER, static, ["fold_length"])
    assert fit.lower["fold_length"] == 1e-6 and fit.upper["fold_length"] == pytest.approx(4 * 4.33, rel=1e-12)


def test_fewer_points_than_parameters_name_the_direction_the_data_do_not_see():
    # one point at rest for R1o and S: in units of the start values its row of the Jacobian is
    # P 2π (R1o², (R2i - R3i) cos θ0 S) ∝ (1, 0.0327) (test_warnings_are_exact_and_on_the_result),
    # so the direction that does not change it is (0.0327, -0.9995): S, not R1o (the row itself).
    # Before the fix the message named the row's own direction, 1*cap_outer_radius.
    data = Experiment(
        "prescribed_extension", pd.DataFrame({"extension": [0.0], "pressure": [0.1], "force": [89.0]})
    )
    with pytest.warns(CalibrationWarning) as caught:
        fit = calibrate(PAPER, data, ["cap_outer_radius", "fold_length"])
    moving = "not identifiable: the data do not change when moving {}*fold_length (relative units); fix one of them"
    assert [str(w.message) for w in caught][
        0
    ] == "1 data points for 2 free parameters: no degrees of freedom left, no standard errors"
    assert [str(w.message) for w in caught][1] in (moving.format("1"), moving.format("-1"))
    assert fit.identifiable is False and fit.dof == -1


def test_a_free_contact_extension_is_the_one_reported_and_compared():
    # y_c free: the result's contact_extension is the identified value, the comparisons use it
    # (their pooled RMS is the fit's), and its standard error follows s² (JᵀJ)⁻¹ with J by central
    # differences of the public prediction (relative step 1e-6; no static point within 1e-5 N of
    # the cell's onset, where the prediction jumps)
    from lssa.identify.compare import predict
    from lssa.model.stiffness import StiffnessPolynomial

    rng = np.random.default_rng(8)
    tests = list(_truth_and_data(rng, noise=0.3))
    start = PAPER.replace(cap_outer_radius=25.2)
    free = ["fold_length", "stiffness_scale", "contact_extension"]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CalibrationWarning)
        fit = calibrate(start, tests, free, initial={"contact_extension": 3.0})
    assert fit.contact_extension == fit.values["contact_extension"] and fit.contact_extension != 3.0
    pooled = np.concatenate([c.residuals for c in fit.comparisons()])
    assert np.sqrt(np.mean(pooled**2)) == pytest.approx(fit.rmse, rel=1e-12)
    measured = np.concatenate([e.data["force"].to_numpy() for e in tests])

    def residual(x):
        a = start.replace(
            fold_length=x[0],
            stiffness=StiffnessPolynomial(tuple(x[1] * c for c in PAPER.stiffness.coefficients)),
        )
        return np.concatenate([predict(e, a, contact_extension=x[2]) for e in tests]) - measured

    x = np.array([fit.values[n] for n in free])
    r = residual(x)
    J = np.column_stack([(residual(x + h) - residual(x - h)) / (2 * h.sum()) for h in np.diag(1e-6 * x)])
    se = np.sqrt(np.diag(r @ r / (r.size - 3) * np.linalg.inv(J.T @ J)))
    np.testing.assert_allclose([fit.standard_errors[n] for n in free], se, rtol=1e-5)


def test_data_matched_by_the_start_leave_it_alone():
    # FK = 2 y exactly, the start's: the residual is zero, so is the gradient, and the solver stops
    # at the start (status 1): the polynomial keeps its source, the start value of the scale is 1,
    # nothing warns (not even numpy: the correlation of zero standard errors is 0/0, NaN), and a
    # value of exactly 0 ± 0 is not "a standard error above the value"
    y = np.linspace(0, 40, 9)
    data = Experiment("stiffness", pd.DataFrame({"extension": y, "force": 2.0 * y}))
    start = PAPER.replace(stiffness=type(PAPER.stiffness)((0.0, 0.0, 2.0, 0.0), source="a line"))
    pressure = Experiment(
        "prescribed_extension", pd.DataFrame({"extension": y, "pressure": 0.0, "force": -2.0 * y})
    )
    with warnings.catch_warnings():
        warnings.simplefilter("error", CalibrationWarning)
        warnings.simplefilter("error", RuntimeWarning)  # numpy's 0/0
        fit = calibrate(start, data, ["k1", "k0"])
        scaled = calibrate(start, pressure, ["stiffness_scale"])
    assert fit.values == {"k1": 2.0, "k0": 0.0} and fit.status == 1 and fit.warnings == ()
    assert fit.actuator.stiffness.source == "a line" and scaled.actuator.stiffness.source == "a line"
    assert scaled.initial_values == {"stiffness_scale": 1.0} and scaled.values == {"stiffness_scale": 1.0}
    assert fit.standard_errors == {"k1": 0.0, "k0": 0.0} and np.isnan(fit.correlation).all()


def test_degrees_of_freedom_and_closed_form_standard_errors():
    # one point, one parameter: no degrees of freedom, not identifiable
    one = Experiment("stiffness", pd.DataFrame({"extension": [10.0], "force": [23.0]}))
    start = PAPER.replace(stiffness=type(PAPER.stiffness)((0.0, 0.0, 2.0, 0.0)))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CalibrationWarning)
        fit = calibrate(start, one, ["k0"])
    assert fit.dof == 0 and fit.identifiable is False and np.isnan(fit.standard_errors["k0"])
    # two points (1 dof): k0 = mean(F - 2y) = 3.1, s² = Σr² / 1 = 2 · 0.1² , se = s / √2 = 0.1
    two = Experiment("stiffness", pd.DataFrame({"extension": [10.0, 20.0], "force": [23.0, 43.2]}))
    fit = calibrate(start, two, ["k0"])
    assert fit.dof == 1 and fit.identifiable
    assert fit.values["k0"] == pytest.approx(3.1, rel=1e-12) and fit.standard_errors["k0"] == pytest.approx(
        0.1, rel=1e-9
    )
    # a straight line through a prescribed-extension test at P = 0 (force = -FK), the stiffness
    # scale not free: se(k1) = s / √Sxx, se(k0) = s √(1/n + ȳ²/Sxx) (least squares by hand)
    y = np.linspace(0, 40, 9)
    noise = np.array([0.3, -0.2, 0.1, 0.0, -0.4, 0.2, 0.1, -0.3, 0.2])
    force = -(2.5 * y + 1.0) + noise
    data = Experiment("prescribed_extension", pd.DataFrame({"extension": y, "pressure": 0.0, "force": force}))
    fit = calibrate(start, data, ["k1", "k0"])
    slope, intercept = np.polyfit(y, -force, 1)
    s = np.sqrt(np.sum((-force - slope * y - intercept) ** 2) / 7)
    sxx = np.sum((y - y.mean()) ** 2)
    assert fit.values["k1"] == pytest.approx(slope, rel=1e-9) and fit.values["k0"] == pytest.approx(
        intercept, rel=1e-9
    )
    assert fit.standard_errors["k1"] == pytest.approx(s / np.sqrt(sxx), rel=1e-9)
    assert fit.standard_errors["k0"] == pytest.approx(s * np.sqrt(1 / 9 + y.mean() ** 2 / sxx), rel=1e-9)


def test_the_unidentified_direction_among_three_and_with_two_parts():
    # rest data and three parameters: s (column -FK(0) = 0.2246 N on every row) is seen, R1o and S
    # trade off as in test_warnings_are_exact_and_on_the_result: the null direction is
    # (0, 0.0327, -0.9995) up to its sign, the last of the three right singular vectors
    rest = Experiment(
        "prescribed_extension",
        pd.DataFrame(
            {"extension": 0.0, "pressure": [0.05, 0.1, 0.15, 0.2], "force": [45.0, 89.0, 135.0, 179.0]}
        ),
    )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CalibrationWarning)
        fit = calibrate(PAPER, rest, ["stiffness_scale", "cap_outer_radius", "fold_length"])
    moving = "not identifiable: the data do not change when moving {} (relative units); fix one of them"
    assert [w for w in fit.warnings if w.startswith("not identifiable")] in (
        [moving.format("1*fold_length")],
        [moving.format("-1*fold_length")],
    )
    # R2i and R3i enter only as R2i - R3i: in units of their starts (25.35, 20 mm) the columns are
    # 25.35 c and -20 c, so the data do not change along (20, 25.35) / 32.29 = (0.62, 0.79),
    # written largest part first
    data = synthetic(PAPER.replace(outer_wall_radius=25.0), noise=0.0)[0]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CalibrationWarning)
        fit = calibrate(PAPER, data, ["outer_wall_radius", "inner_wall_radius"])
    assert fit.identifiable is False
    assert [w for w in fit.warnings if w.startswith("not identifiable")] in (
        [moving.format("0.79*inner_wall_radius + 0.62*outer_wall_radius")],
        [moving.format("-0.79*inner_wall_radius + -0.62*outer_wall_radius")],
    )


def test_a_parameter_the_data_do_not_depend_on_is_not_identifiable():
    # y_c free with no static-load test: its column is zero, and so is the one singular value
    data = synthetic(PAPER, noise=0.5)[0]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CalibrationWarning)
        fit = calibrate(PAPER, data, ["contact_extension"])
    assert fit.identifiable is False and np.isnan(fit.standard_errors["contact_extension"])
    assert fit.warnings[0] in (
        "not identifiable: the data do not change when moving 1*contact_extension (relative units); fix one of them",
        "not identifiable: the data do not change when moving -1*contact_extension (relative units); fix one of them",
    )


def test_nearly_proportional_columns_are_not_identifiable():
    # a line through three extensions 1e-6 mm apart: in units of the starts (k1: 2 N/mm, k0: the
    # 1 N of unbounded) the columns are 2 y and 1; their smallest singular value over the largest
    # (of the hand-built matrix) is ~1e-9, under the 1e-8 limit, although the largest is ~35
    y = 10.0 + np.array([0.0, 1e-6, 2e-6])
    by_hand = np.linalg.svd(np.column_stack([2 * y, np.ones(3)]), compute_uv=False)
    assert by_hand[-1] / by_hand[0] < 1e-8 and by_hand[0] > 30
    data = Experiment(
        "stiffness", pd.DataFrame({"extension": y, "force": 2.5 * y + 1.0 + np.array([0.1, -0.1, 0.1])})
    )
    start = PAPER.replace(stiffness=type(PAPER.stiffness)((0.0, 0.0, 2.0, 0.0)))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CalibrationWarning)
        fit = calibrate(start, data, ["k1", "k0"])
    assert fit.identifiable is False


def test_within_one_standard_error_of_the_upper_bound_and_bounds_of_names_not_free():
    data = synthetic(PAPER.replace(fold_length=8.6), noise=3.0)[0]
    free = calibrate(PAPER, data, ["fold_length"])
    se, value = free.standard_errors["fold_length"], free.values["fold_length"]
    with pytest.warns(CalibrationWarning) as caught:
        calibrate(
            PAPER,
            data,
            ["fold_length"],
            bounds={"fold_length": (value - 10 * se, value + 0.5 * se)},
            initial={"fold_length": value},
        )
    assert [str(w.message) for w in caught] == [
        f"fold_length = {value:.4g} mm is within one standard error ({se:.3g}) of its bound: the symmetric interval is not meaningful there"
    ]
    with pytest.raises(InputError) as info:
        calibrate(PAPER, data, ["fold_length", "stiffness_scale"], bounds={"k1": (0.0, 1.0)})
    assert str(info.value) == "bounds given for 'k1', which is not free (free: fold_length, stiffness_scale)"


def test_fits_from_two_starts_meet_along_a_correlated_valley():
    # S and R1o trade off (correlation above 0.99, test_a_correlated_pair_after_the_first_parameter_is_flagged):
    # the cost is nearly flat along the valley, so where the solver stops there is set by its cost
    # tolerance. With ftol = 1e-12 fits from the design and from (12, 24) mm meet to 2e-8 relative
    # (measured); a tolerance of 1e-8 leaves them ~100 times further apart (√(1e-8/1e-12), the
    # distance along a quadratic valley for a given cost), 2e-7 lies between.
    y, p = np.meshgrid([0.0, 5, 10, 15, 20, 25, 30], [0.05, 0.1, 0.15, 0.2])
    force = PAPER.replace(fold_length=8.6).force(p, y).force.ravel() + np.random.default_rng(1).normal(
        0, 1, y.size
    )
    data = Experiment(
        "prescribed_extension", pd.DataFrame({"extension": y.ravel(), "pressure": p.ravel(), "force": force})
    )
    free = ["fold_length", "cap_outer_radius"]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CalibrationWarning)
        fits = [
            calibrate(PAPER, data, free, initial=start)
            for start in ({}, {"fold_length": 12.0, "cap_outer_radius": 24.0})
        ]
    assert all(f.converged for f in fits)
    for name in free:
        assert fits[0].values[name] == pytest.approx(fits[1].values[name], rel=2e-7)


def test_design_file_marks_a_value_not_significant_and_a_fit_without_verdicts():
    # The fit of test_a_standard_error_above_the_value_is_flagged: k0's standard error exceeds its
    # value but is far below ten times the force range, so k0 is "not significant" (not "not
    # identifiable"): the stiffness line of the design file says so before its values. A result
    # without the identifiability report (identifiability None) has no verdicts: an empty column
    # in the table, and its converged, identifiable fit carries no mark.
    import dataclasses

    y = np.linspace(0, 40, 9)
    force = 2.5 * y + 0.01 + np.array([1, -1, 1, -1, 0, 1, -1, 1, -1])
    data = Experiment("stiffness", pd.DataFrame({"extension": y, "force": force}))
    start = PAPER.replace(stiffness=type(PAPER.stiffness)((0.0, 0.0, 2.0, 0.0)))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CalibrationWarning)
        fit = calibrate(start, data, ["k1", "k0"])
    assert fit.identifiability["k0"].verdict == "not significant" and fit.identifiable and fit.converged
    (line,) = [li for li in fit.design_toml().splitlines() if li.startswith("coefficients = ")]
    assert "  # not significant: calibrated: k1 ± " in line
    bare = dataclasses.replace(fit, identifiability=None)
    assert bare.to_frame()["identifiability"].tolist() == ["", ""]
    (line,) = [li for li in bare.design_toml().splitlines() if li.startswith("coefficients = ")]
    assert "  # calibrated: k1 ± " in line and "NOT" not in line and "significant" not in line
