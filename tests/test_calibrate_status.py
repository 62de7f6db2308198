"""Calibration results say whether they converged and are identifiable; design files follow."""

import tomllib
import warnings

import numpy as np
import pandas as pd
import pytest

from conftest import PAPER_BEFORE_25, paper_before_25
from lssa import InputError
from lssa.identify.calibrate import CalibrationWarning, calibrate
from lssa.io.experiments import Experiment

# the paper design as shipped before issue 25 (a frozen fixture): these tests' hand-worked numbers and
# bounds are on its geometry (R2i 25.35, S 4.33, n 16), the calibration's arithmetic, not the shipped design
PAPER = paper_before_25()


def prescribed(truth):
    y, p = np.meshgrid([0.0, 10, 20, 30], [0.05, 0.1, 0.15])
    return Experiment(
        "prescribed_extension",
        pd.DataFrame(
            {"extension": y.ravel(), "pressure": p.ravel(), "force": truth.force(p, y).force.ravel()}
        ),
    )


def quiet(*args, **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CalibrationWarning)
        return calibrate(*args, **kwargs)


def test_converged_fit_says_so_and_writes_a_design_file():
    data = prescribed(PAPER.replace(fold_length=8.5, inner_wall_radius=19.0))
    fit = quiet(PAPER, data, ["fold_length", "inner_wall_radius"])
    assert fit.converged and fit.identifiable and fit.success and fit.status in (1, 2, 3, 4)
    assert fit.message
    text = fit.design_toml()
    assert tomllib.loads(text)["metadata"]["calibration_status"] == "converged"


def test_evaluation_limit_is_not_converged_and_no_design_file():
    # least_squares stops with status 0 at max_nfev: the fit must not pass for a result.
    data = prescribed(PAPER.replace(fold_length=8.5, inner_wall_radius=19.0))
    with pytest.warns(CalibrationWarning, match="NOT CONVERGED"):
        fit = calibrate(PAPER, data, ["fold_length", "inner_wall_radius"], max_nfev=1)
    assert not fit.converged and fit.status == 0 and not fit.success
    with pytest.raises(InputError, match="did not converge.*no design file written"):
        fit.design_toml()
    marked = tomllib.loads(fit.design_toml(accept_unconverged=True))
    assert marked["metadata"]["calibration_status"] == "NOT CONVERGED"
    assert "NOT CONVERGED" in marked["metadata"]["calibration"]
    assert "# NOT CONVERGED" in fit.design_toml(accept_unconverged=True)  # beside each identified value


def test_unidentifiable_fit_refuses_the_design_file():
    # Both points at y = 0, P = 0.1 MPa: the data fix one number, A(0) = π (R1o² - R1i²) +
    # 2π S cos θ0 (R2i - R3i), and two parameters move it (Jacobian columns 2π R1o P and 2π S P):
    # rank 1 of 2, whatever the values.
    data = Experiment(
        "prescribed_extension",
        pd.DataFrame({"extension": [0.0, 0.0], "pressure": [0.1, 0.1], "force": [90.0, 90.2]}),
    )
    fit = quiet(PAPER, data, ["cap_outer_radius", "outer_wall_radius"])
    assert not fit.identifiable and not fit.success
    with pytest.raises(InputError, match="not identifiable"):
        fit.design_toml()
    assert (
        tomllib.loads(fit.design_toml(accept_unconverged=True))["metadata"]["calibration_status"]
        == "NOT IDENTIFIABLE"
    )


def test_start_outside_bounds_is_refused_not_clamped():
    data = prescribed(PAPER)
    start = f"{PAPER.geometry.fold_length:.4g}"  # the shipped design's S, below the bounds given
    with pytest.raises(
        InputError,
        match=rf"fold_length = {start} mm \(the design's starting value\) is outside its bounds \[9, 12\] mm",
    ):
        calibrate(PAPER, data, ["fold_length"], bounds={"fold_length": (9.0, 12.0)})
    with pytest.raises(InputError, match=r"fold_length = 40 mm \(given starting value\)"):
        calibrate(PAPER, data, ["fold_length"], initial={"fold_length": 40.0})


def test_invalid_trial_designs_are_rejected_steps_not_a_flat_penalty():
    # R1i free up to 40 mm with R1o = 24.6 mm fixed: the bounds allow designs the geometry does
    # not (R1i >= R1o). The truth, R1i = 24 mm, lies next to that edge; a fit from 12 mm must
    # still reach it (a constant penalty with a zero Jacobian would stall or mislead it).
    truth = PAPER.replace(cap_inner_radius=24.0)
    fit = quiet(
        PAPER.replace(cap_inner_radius=12.0),
        prescribed(truth),
        ["cap_inner_radius"],
        bounds={"cap_inner_radius": (0.0, 40.0)},
    )
    assert fit.converged
    assert fit.values["cap_inner_radius"] == pytest.approx(24.0, abs=1e-6)


def test_starting_design_that_cannot_predict_is_an_error():
    data = Experiment(
        "prescribed_extension", pd.DataFrame({"extension": [60.0], "pressure": [0.1], "force": [1.0]})
    )
    with pytest.raises(InputError, match="cannot predict the data"):
        calibrate(PAPER, data, ["stiffness_scale"])


def test_cli_refuses_an_unidentifiable_design_file_unless_accepted(tmp_path):
    # The same rank-1 data (two points at y = 0, 100 kPa) through `lssa calibrate`: one line, exit 2,
    # nothing written; with --accept-unconverged the file is written and says NOT IDENTIFIABLE.
    from click.testing import CliRunner

    from lssa.cli import cli

    data = tmp_path / "rest.csv"
    data.write_text(
        "# test: prescribed_extension\n# pressure: 100 kPa\nextension [mm],force [N]\n0,90\n0,90.2\n"
    )
    out = tmp_path / "fitted.toml"
    args = [
        "calibrate",
        str(PAPER_BEFORE_25),
        str(data),
        "--free",
        "cap_outer_radius,outer_wall_radius",
        "-o",
        str(out),
    ]
    refused = CliRunner().invoke(cli, args)
    assert (
        refused.exit_code == 2
        and "not identifiable" in refused.output
        and "--accept-unconverged" in refused.output
    )
    assert not out.exists()
    accepted = CliRunner().invoke(cli, args + ["--accept-unconverged"])
    assert accepted.exit_code == 0, accepted.output
    assert tomllib.loads(out.read_text())["metadata"]["calibration_status"] == "NOT IDENTIFIABLE"


def test_the_not_converged_warning_reads_exactly():
    # max_nfev=1: least_squares evaluates the start only and stops (status 0) with its message
    data = prescribed(PAPER.replace(fold_length=8.5, inner_wall_radius=19.0))
    with pytest.warns(CalibrationWarning) as caught:
        fit = calibrate(PAPER, data, ["fold_length", "inner_wall_radius"], max_nfev=1)
    assert fit.result.nfev == 1 and fit.values == {
        "fold_length": PAPER.geometry.fold_length,
        "inner_wall_radius": PAPER.geometry.inner_wall_radius,
    }
    assert str(caught[0].message) == (
        "NOT CONVERGED after 1 evaluations: The maximum number of function evaluations is "
        "exceeded.; the values are the last point reached, not a result"
    )
    assert fit.message == "The maximum number of function evaluations is exceeded."


@pytest.mark.parametrize("degrees", [34.0, 34.45])  # next to the edge (34.5°): one rejected step, or two
def test_rejected_trial_steps_are_counted_in_a_warning(monkeypatch, degrees):
    # fold_angle free: the stroke n S (1 - sin θ0) must hold the 30 mm measured, which needs
    # sin θ0 <= 1 - 30 / (16 · 4.33) (θ0 <= 34.5°), an edge the default bounds (0, 89°) do not
    # know. The truth, 34°, lies next to it; the steps that cross it are rejected and counted,
    # here independently, by the InputErrors the prediction raises.
    import lssa.identify.compare as compare_module

    refused = []
    original = compare_module.predict

    def counting(*args, **kwargs):
        try:
            return original(*args, **kwargs)
        except InputError:
            refused.append(1)
            raise

    monkeypatch.setattr(compare_module, "predict", counting)
    with pytest.warns(CalibrationWarning) as caught:
        fit = calibrate(PAPER, prescribed(PAPER.replace(fold_angle=np.radians(degrees))), ["fold_angle"])
    assert (
        refused and fit.converged and fit.values["fold_angle"] == pytest.approx(np.radians(degrees), rel=1e-9)
    )
    assert [str(w.message) for w in caught] == [
        f"{len(refused)} trial step(s) reached designs the geometry does not allow and were rejected; "
        "the optimum may lie on that edge (check the geometry's order of radii and the stroke)"
    ]


def test_a_fit_neither_converged_nor_identifiable_says_both():
    # the rank-1 data of above, stopped after the start (max_nfev=1)
    data = Experiment(
        "prescribed_extension",
        pd.DataFrame({"extension": [0.0, 0.0], "pressure": [0.1, 0.1], "force": [90.0, 90.2]}),
    )
    fit = quiet(PAPER, data, ["cap_outer_radius", "outer_wall_radius"], max_nfev=1)
    assert not fit.converged and not fit.identifiable
    assert (
        fit.message
        == "The maximum number of function evaluations is exceeded.; not identifiable from these data"
    )
    with pytest.raises(InputError) as info:
        fit.design_toml()
    assert str(info.value) == (
        "calibrate: the calibration did not converge (The maximum number of function evaluations is exceeded.; not "
        "identifiable from these data) and is not identifiable from these data; no design file written "
        "(accept_unconverged=True, or --accept-unconverged, writes it marked as such)"
    )
    text = fit.design_toml(accept_unconverged=True)
    metadata = tomllib.loads(text)["metadata"]
    assert metadata["calibration_status"] == "NOT CONVERGED and NOT IDENTIFIABLE"
    assert metadata["calibration"].startswith(
        "lssa calibrate: free cap_outer_radius, outer_wall_radius; RMSE "
    )
    assert metadata["calibration"].endswith("; NOT CONVERGED and NOT IDENTIFIABLE: " + fit.message)
    # beside each identified value: the verdict before its usual comment
    assert text.count("# NOT CONVERGED and NOT IDENTIFIABLE: calibrated, ± n/a (1 s.e.), RMSE ") == 2


def test_a_start_on_a_bound_is_inside_them():
    # the bounds are closed: S = 4.33 mm starting on the upper bound given, or on the lower one
    data = prescribed(PAPER.replace(fold_length=4.0))
    s = PAPER.geometry.fold_length
    fit = quiet(PAPER, data, ["fold_length"], bounds={"fold_length": (3.5, s)})
    assert fit.initial_values == {"fold_length": s} and fit.values["fold_length"] == pytest.approx(
        4.0, rel=1e-9
    )
    fit = quiet(PAPER, data, ["fold_length"], bounds={"fold_length": (s, 6.0)})
    assert fit.values["fold_length"] == pytest.approx(s, rel=1e-9)  # held on its bound, the truth is below


def test_an_unconverged_stiffness_and_contact_fit_marks_the_stiffness_comment_only():
    # k1 and y_c free, stopped after the start: the stiffness coefficients' comment carries the
    # verdict; y_c has no comment of its own and adds none to the stiffness
    static = Experiment(
        "static_load",
        pd.DataFrame({"pressure": [0.08, 0.12, 0.16, 0.2], "load": 9.8, "force": [1.0, 5.0, 9.0, 14.0]}),
    )
    fit = quiet(PAPER, [prescribed(PAPER), static], ["k1", "contact_extension"], max_nfev=1)
    text = fit.design_toml(accept_unconverged=True)
    se = fit.standard_errors["k1"]
    comment = [line for line in text.splitlines() if "calibrated:" in line]
    assert len(comment) == 1 and comment[0].endswith(f"# NOT CONVERGED: calibrated: k1 ± {se:.3g} N/mm;")
    assert sum("# NOT CONVERGED" in line for line in text.splitlines()) == 1
    # k1 alone (data of another design, so that the start is not the optimum): its comment is
    # marked; y_c alone: no stiffness comment appears at all
    other = prescribed(PAPER.replace(fold_length=8.5, inner_wall_radius=19.0))
    alone = quiet(PAPER, [other, static], ["k1"], max_nfev=1)
    assert not alone.converged
    marked = [
        line for line in alone.design_toml(accept_unconverged=True).splitlines() if "# NOT CONVERGED" in line
    ]
    assert len(marked) == 1 and marked[0].endswith(
        f"# NOT CONVERGED: calibrated: k1 ± {alone.standard_errors['k1']:.3g} N/mm;"
    )
    contact = quiet(PAPER, [other, static], ["contact_extension"], max_nfev=1)
    assert not contact.converged
    text = contact.design_toml(accept_unconverged=True)
    assert "# NOT CONVERGED" not in text and "calibrated:" not in text
