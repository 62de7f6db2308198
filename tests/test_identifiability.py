"""lssa.identifiability: the one criterion, on hand-made covariances, and on every command that fits
(fit-material, fit-stiffness, calibrate, fem-calibrate, the report's calibration; fit-hysteresis is in
tests/dynamics/test_hysteresis_identifiability.py)."""

from __future__ import annotations

import json
import math
import warnings

import numpy as np
import pandas as pd
import pytest
from click.testing import CliRunner

from lssa.cli import cli
from lssa.errors import InputError
from lssa.identifiability import CORRELATION_LIMIT, RELATIVE_LIMIT, SCALE_LIMIT, assess, uncertainty

TRELOAR = (
    __import__("pathlib").Path(__file__).resolve().parents[1] / "src" / "lssa" / "data" / "treloar1944.csv"
)


def run(*args):
    return CliRunner().invoke(cli, [str(a) for a in args])


def _from_covariance(values: dict, cov) -> dict:
    """se and correlation of a hand-made covariance matrix, then the verdicts (scale 1)."""
    cov = np.asarray(cov, dtype=float)
    se = np.sqrt(np.diag(cov))
    with np.errstate(invalid="ignore"):
        corr = cov / np.outer(se, se)
    return assess(values, dict(zip(values, se)), scale=1.0, correlation=corr)


# -- the criterion, branch by branch -------------------------------------------------------------


def test_the_thresholds_are_the_documented_ones():
    assert (RELATIVE_LIMIT, SCALE_LIMIT, CORRELATION_LIMIT) == (10.0, 10.0, 0.99)


def test_a_huge_standard_error_is_not_identifiable():
    # cov = diag(1e4, 1e-4): se = 100 on a value 1 (100 x the value, 100 x the scale 1) and 0.01 on 2
    r = _from_covariance({"a": 1.0, "b": 2.0}, [[1e4, 0.0], [0.0, 1e-4]])
    assert r.verdicts == {"a": "not identifiable", "b": "identified"}
    assert (
        r["a"].large
        and r["a"].reason
        == "1 ± 100: the standard error is 100 times the value and 100 times the fit's scale (1)"
    )
    assert not r.identifiable and r.not_identifiable == ("a",)


def test_both_conditions_of_a_are_needed():
    # 15 x the value but only 1.5 x the scale: merely not significant; 15 x the scale but only 5 x
    # the value: not significant either (the value is not small beside its error by (a)'s margin)
    r = assess({"a": 0.1, "b": 3.0}, {"a": 1.5, "b": 15.0}, scale=1.0)
    assert r.verdicts == {"a": "not significant", "b": "not significant"}
    # the comparisons are strict: exactly 10 x the value and 10 x the scale is not (a)
    assert assess({"a": 1.0}, {"a": 10.0}, scale=1.0).verdicts == {"a": "not significant"}
    assert assess({"a": 1.0}, {"a": 10.0 * (1 + 1e-12)}, scale=1.0).verdicts == {"a": "not identifiable"}


def test_a_standard_error_that_is_not_finite_is_not_identifiable():
    for bad in (math.inf, math.nan):
        r = assess({"a": 1.0, "b": 2.0}, {"a": bad, "b": 0.1}, scale=1.0, correlation=np.full((2, 2), np.nan))
        assert r.verdicts == {"a": "not identifiable", "b": "identified"}
        assert r["a"].reason == "no finite standard error: the data do not determine it"
        assert r.describe() == "a: no finite standard error"


def test_a_correlation_above_099_is_not_identifiable():
    # cov = 0.01 [[1, 0.995], [0.995, 1]]: se 0.1 on values 5 and 3 (small: only (c) flags them)
    r = _from_covariance(
        {"a": 5.0, "b": 3.0, "c": 1.0}, [[0.01, 0.00995, 0.0], [0.00995, 0.01, 0.0], [0.0, 0.0, 0.01]]
    )
    assert r.verdicts == {"a": "not identifiable", "b": "not identifiable", "c": "identified"}
    assert r["a"].correlated == (("b", pytest.approx(0.995)),)
    assert r.describe() == "correlated beyond 0.99: a and b (+0.9950): the data determine only a combination"
    # 0.99 itself is not beyond the limit, nor is -0.99
    for rho in (0.99, -0.99):
        assert _from_covariance({"a": 5.0, "b": 3.0}, [[0.01, rho * 0.01], [rho * 0.01, 0.01]]).identifiable
    assert not _from_covariance({"a": 5.0, "b": 3.0}, [[0.01, -0.9901e-2], [-0.9901e-2, 0.01]]).identifiable


def test_a_small_insignificant_term_is_said_so_and_not_flagged():
    # Mooney-Rivlin 3's C01 on Treloar: -0.000846 ± 0.00506 MPa against an initial shear modulus of
    # 0.378 MPa: 6 x the value, 0.013 x the scale
    r = assess(
        {"C01": -0.000846},
        {"C01": 0.00506},
        scale=0.378,
        scale_text="the initial shear modulus",
        units={"C01": "MPa"},
    )
    assert r.verdicts == {"C01": "not significant"} and r.identifiable and r.not_significant == ("C01",)
    assert r["C01"].reason == (
        "-0.000846 ± 0.00506 MPa: the standard error exceeds the value (indistinguishable from zero), "
        "but only 0.013 times the initial shear modulus (0.378 MPa)"
    )
    assert r.summary() == "not significant (indistinguishable from zero): C01"


def test_a_scale_that_is_not_positive_leaves_the_relative_test():
    assert assess({"a": 1.0}, {"a": 20.0}, scale=0.0).verdicts == {"a": "not identifiable"}
    assert assess({"a": 1.0}, {"a": 5.0}, scale=math.nan).verdicts == {"a": "not significant"}


def test_the_inputs_must_name_the_same_parameters():
    with pytest.raises(ValueError, match="name different parameters"):
        assess({"a": 1.0}, {"b": 1.0}, scale=1.0)
    with pytest.raises(ValueError, match="correlation of shape"):
        assess({"a": 1.0}, {"a": 1.0}, scale=1.0, correlation=np.eye(2))


def test_uncertainty_by_hand_and_rank_deficient():
    # J = [1, x] at x = 0..3: (JᵀJ)⁻¹ = [[0.7, -0.3], [-0.3, 0.2]], s² = 2 / (4 - 2) = 1
    J = np.array([[1.0, 0.0], [1.0, 1.0], [1.0, 2.0], [1.0, 3.0]])
    se, corr, rank, null = uncertainty(J, 2.0, 4, 2)
    np.testing.assert_allclose(se, [math.sqrt(0.7), math.sqrt(0.2)], rtol=1e-12)
    assert corr[0, 1] == pytest.approx(-0.3 / math.sqrt(0.14), rel=1e-12) and rank == 2
    # two equal columns: rank 1, no finite standard errors (case (b))
    se, corr, rank, null = uncertainty(np.c_[J[:, 1], J[:, 1]], 2.0, 4, 2)
    assert rank == 1 and np.all(np.isinf(se)) and np.isnan(corr).all()
    assert not assess({"a": 1.0, "b": 1.0}, dict(zip("ab", se)), scale=1.0, correlation=corr).identifiable


# -- fit-material ---------------------------------------------------------------------------------


def test_fit_material_flags_ogden_2_on_treloar_in_the_table_and_json():
    # Ogden-2 on Treloar's three load cases: mu2 = -76 ± 944 MPa on a rubber of 0.40 MPa
    # (½ Σ mu alpha), and mu2, alpha2 correlated at -1.0000
    table = run(
        "fit-material", TRELOAR, "--model", "ogden_2", "--model", "neo_hookean", "--model", "mooney_rivlin_2"
    )
    assert table.exit_code == 0, table.output
    rows = {line.split()[1]: line.split()[2:4] for line in table.stdout.splitlines()[1:4]}
    assert (
        rows["ogden_2"] == ["not", "identifiable"]
        and rows["neo_hookean"][0] == "ok"
        and rows["mooney_rivlin_2"][0] == "ok"
    )
    mu2 = next(line for line in table.stdout.splitlines() if line.strip().startswith("mu2"))
    assert mu2.endswith("NOT IDENTIFIABLE") and "(standard error 944)" in mu2
    assert (
        "ogden_2: not identifiable from these data: " in table.stderr
        and "mu2 and alpha2 (-1.0000)" in table.stderr
    )
    js = json.loads(
        run(
            "fit-material",
            TRELOAR,
            "--model",
            "ogden_2",
            "--model",
            "neo_hookean",
            "--model",
            "mooney_rivlin_2",
            "--format",
            "json",
        ).stdout
    )
    assert js["ogden_2"]["status"] == "not identifiable" and js["ogden_2"]["identifiable"] is False
    assert js["ogden_2"]["identifiability"]["mu2"]["verdict"] == "not identifiable"
    assert js["ogden_2"]["identifiability"]["mu2"]["scale"] == pytest.approx(0.4028, abs=1e-4)
    for name in ("neo_hookean", "mooney_rivlin_2"):  # well identified: not flagged
        assert js[name]["status"] == "ok" and {
            v["verdict"] for v in js[name]["identifiability"].values()
        } == {"identified"}
    csv = run("fit-material", TRELOAR, "--model", "ogden_2", "--format", "csv").stdout.splitlines()
    assert csv[0].endswith(",identifiability") and all(line.endswith(",not identifiable") for line in csv[1:])


def test_the_ranking_never_calls_a_flagged_fit_ok():
    from lssa.io.tensile import read_tensile_data
    from lssa.materials import fit_models

    comparison = fit_models("all", read_tensile_data(str(TRELOAR)))
    frame = comparison.to_frame()
    for name, f in comparison.fits.items():
        if f.identifiability.not_identifiable:
            assert frame.loc[name, "status"] == "not identifiable" and not f.trustworthy
    ok = [n for n in comparison.ranking() if comparison.fits[n].status == "ok"]
    flagged = [n for n in comparison.ranking() if comparison.fits[n].status == "not identifiable"]
    assert "ogden_2" in flagged and "neo_hookean" in ok and "mooney_rivlin_2" in ok
    assert max(comparison.ranking().index(n) for n in ok) < min(
        comparison.ranking().index(n) for n in flagged
    )


# -- fit-stiffness --------------------------------------------------------------------------------


def test_fit_stiffness_flags_and_hand_values(tmp_path):
    from lssa import fit_stiffness

    # F = 2.5 y + 0.1 + e, e = (1, -1, 0, -1, 1) at y = 0..40: e is orthogonal to 1 and to y - 20,
    # so k1 = 2.5 and k0 = 0.1 exactly, s² = 4/3, se(k0) = s √(1/5 + 20²/1000) = √0.8,
    # se(k1) = s / √1000: k0 = 0.1 ± 0.894 is not significant (8.9 x its value, < 10)
    y = np.array([0.0, 10.0, 20.0, 30.0, 40.0])
    f = 2.5 * y + 0.1 + np.array([1.0, -1.0, 0.0, -1.0, 1.0])
    fit = fit_stiffness(y, f, degree=1)
    np.testing.assert_allclose(fit.coefficients, [2.5, 0.1], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(fit.standard_errors, [math.sqrt(4 / 3 / 1000), math.sqrt(0.8)], rtol=1e-10)
    # corr(k1, k0) = -ȳ / √(ȳ² + Sxx/n) = -20 / √(400 + 200)
    assert fit.correlation[0, 1] == pytest.approx(-20 / math.sqrt(600), rel=1e-10)
    assert fit.identifiability.verdicts == {"k1": "identified", "k0": "not significant"}
    assert fit.to_frame()["identifiability"].tolist() == ["identified", "not significant"]
    # three points for a quadratic: no degrees of freedom, no standard errors: not identifiable (b)
    data = tmp_path / "three.csv"
    data.write_text("extension [mm],force [N]\n0,0\n10,22\n20,48\n", encoding="utf-8")
    table = run("fit-stiffness", data, "--degree", "2")
    assert table.exit_code == 0, table.output
    assert table.stdout.splitlines()[2].split()[-1] == "identifiability"
    assert all(line.endswith("not identifiable") for line in table.stdout.splitlines()[3:6])
    js = json.loads(run("fit-stiffness", data, "--degree", "2", "--format", "json").stdout)
    assert [c["identifiability"] for c in js["coefficients"]] == ["not identifiable"] * 3
    assert "null" not in run("fit-stiffness", data, "--degree", "2", "--format", "json").stdout


def test_fit_stiffness_of_the_example_is_identified():
    from conftest import ROOT

    js = json.loads(run("fit-stiffness", ROOT / "examples" / "stiffness.csv", "--format", "json").stdout)
    assert [c["identifiability"] for c in js["coefficients"]] == ["identified"] * 4


# -- calibrate ------------------------------------------------------------------------------------


def _correlated_pair(tmp_path):
    """Prescribed-extension data of S = 8.6, R1o = 25 mm with 1 N of noise (seed 1): S and R1o trade off."""
    from lssa import load_actuator

    truth = load_actuator("paper").replace(fold_length=8.6, cap_outer_radius=25.0)
    y, p = np.meshgrid([0.0, 5, 10, 15, 20, 25, 30], [0.05, 0.1, 0.15, 0.2])
    force = truth.force(p, y).force.ravel() + np.random.default_rng(1).normal(0, 1, y.size)
    path = tmp_path / "pe.csv"
    pd.DataFrame(
        {"extension [mm]": y.ravel(), "pressure [kPa]": 1000 * p.ravel(), "force [N]": force}
    ).to_csv(path, index=False)
    return path


def test_calibrate_flags_a_correlated_pair_in_the_table_and_json(tmp_path):
    data = _correlated_pair(tmp_path)
    free = "stiffness_scale,fold_length,cap_outer_radius"
    refused = run(
        "calibrate",
        "paper",
        data,
        "--case",
        "prescribed_extension",
        "--free",
        free,
        "-o",
        tmp_path / "a.toml",
    )
    assert (
        refused.exit_code == 2 and "not identifiable" in refused.output and not (tmp_path / "a.toml").exists()
    )
    table = run(
        "calibrate",
        "paper",
        data,
        "--case",
        "prescribed_extension",
        "--free",
        free,
        "-o",
        tmp_path / "b.toml",
        "--accept-unconverged",
    )
    assert table.exit_code == 0, table.output
    lines = table.stdout.splitlines()
    assert lines[0].split()[-1] == "identifiability"
    assert lines[1].split()[0] == "stiffness_scale" and lines[1].split()[-1] == "identified"
    assert [line.split()[0] for line in lines[2:4]] == ["fold_length", "cap_outer_radius"]
    assert all(line.endswith("not identifiable") for line in lines[2:4])
    assert "NOT IDENTIFIABLE: fold_length, cap_outer_radius" in table.stdout
    js = json.loads(
        run(
            "calibrate",
            "paper",
            data,
            "--case",
            "prescribed_extension",
            "--free",
            free,
            "-o",
            tmp_path / "c.toml",
            "--accept-unconverged",
            "--format",
            "json",
        ).stdout
    )
    assert js["identifiable"] is False and js["not identifiable"] == ["fold_length", "cap_outer_radius"]
    assert [p["identifiability"] for p in js["parameters"]] == [
        "identified",
        "not identifiable",
        "not identifiable",
    ]
    text = (tmp_path / "c.toml").read_text(encoding="utf-8")
    assert "# NOT IDENTIFIABLE: calibrated" in text and 'calibration_status = "NOT IDENTIFIABLE"' in text


def test_calibrate_of_the_readme_example_is_identified(tmp_path):
    from conftest import ROOT

    js = json.loads(
        run(
            "calibrate",
            ROOT / "examples" / "my-sleeve.toml",
            ROOT / "examples" / "fig5.csv",
            ROOT / "examples" / "static-3.5kg.csv",
            "--free",
            "fold_length,stiffness_scale",
            "-o",
            tmp_path / "f.toml",
            "--format",
            "json",
        ).stdout
    )
    assert js["identifiable"] is True and [p["identifiability"] for p in js["parameters"]] == [
        "identified",
        "identified",
    ]


# -- fem-calibrate (the FE replaced by a closed form: only the flagging is tested here) ---------------


class _Curve:
    def __init__(self, extension, force):
        self.extension, self.force = np.asarray(extension, float), np.asarray(force, float)


def _fake_fe(monkeypatch, law):
    import lssa.fem.model

    def solve_case(
        actuator, case, *, extension, settings, ties, **kwargs
    ):  # the curve from rest, as the FE's
        y = np.r_[0.0, np.asarray(extension, float)]
        return _Curve(y, -law(settings, y))

    monkeypatch.setattr(lssa.fem.model, "solve_case", solve_case)


def test_fem_calibrate_flags_what_the_stiffness_cannot_separate(monkeypatch):
    from lssa import load_actuator
    from lssa.fem.identify import fem_calibrate

    # FK = 10 (t + f) y: wall thickness t and fold fillet f only as their sum; the forward-difference
    # Jacobian has two equal columns: rank 1, no finite standard errors (b)
    _fake_fe(monkeypatch, lambda s, y: 10.0 * (s.wall_thickness + s.fold_fillet) * y)
    y = np.array([0.0, 5.0, 10.0, 20.0])
    fit = fem_calibrate(
        load_actuator("paper"),
        y,
        10.0 * 1.2 * y + np.array([0.0, 0.1, -0.1, 0.05]),
        free=("wall_thickness", "fold_fillet"),
    )
    assert fit.identifiability.not_identifiable == ("wall_thickness", "fold_fillet")
    assert not fit.success and "NOT IDENTIFIABLE from these data" in fit.message
    assert fit.to_frame()["identifiability"].tolist() == ["not identifiable", "not identifiable", ""]
    # issue 25: an unsuccessful FE fit writes no design file unless accepted, then marked
    with pytest.raises(InputError, match="no design file written"):
        fit.design_toml()
    assert "NOT IDENTIFIABLE, fitted by lssa fem-calibrate" in fit.design_toml(accept_unconverged=True)
    # FK = 20 t y: the thickness alone, identified
    _fake_fe(monkeypatch, lambda s, y: 20.0 * s.wall_thickness * y)
    one = fem_calibrate(
        load_actuator("paper"), y, 20.0 * 0.6 * y + np.array([0.0, 0.1, -0.1, 0.05]), free=("wall_thickness",)
    )
    assert one.success and one.identifiability.verdicts == {"wall_thickness": "identified"}
    assert one.parameters["wall_thickness"] == pytest.approx(0.6, abs=0.01)


def test_fem_calibrate_cli_shows_the_flag(monkeypatch, tmp_path):
    pytest.importorskip("felupe")
    _fake_fe(monkeypatch, lambda s, y: 10.0 * (s.wall_thickness + s.fold_fillet) * y)
    data = tmp_path / "fk.csv"
    data.write_text("extension [mm],force [N]\n0,0\n5,6.1\n10,11.9\n20,24.05\n", encoding="utf-8")
    result = run("fem-calibrate", "paper", data, "--free", "wall_thickness,fold_fillet")
    assert result.exit_code == 0, result.output
    lines = result.stdout.splitlines()
    assert lines[0].split()[-1] == "identifiability" and all(
        "not identifiable" in line for line in lines[1:3]
    )
    assert "lssa: warning: " in result.stderr and "NOT IDENTIFIABLE from these data" in result.stderr


# -- the report's calibration -----------------------------------------------------------------------


def test_the_report_says_not_identified_and_not_significant_apart(tmp_path):
    from lssa import load_actuator
    from lssa.io.experiments import Experiment
    from lssa.report import design_report

    data = _correlated_pair(tmp_path)
    frame = pd.read_csv(data)
    test = Experiment(
        "prescribed_extension",
        pd.DataFrame(
            {
                "extension": frame["extension [mm]"],
                "pressure": frame["pressure [kPa]"] / 1000,
                "force": frame["force [N]"],
            }
        ),
        source=str(data),
    )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        report = design_report(
            load_actuator("paper"),
            [test],
            free=["stiffness_scale", "fold_length", "cap_outer_radius"],
            fem=False,
        )
    record = report.results["calibration"]
    assert record["not identified"] == ["fold_length", "cap_outer_radius"] and record["not significant"] == []
    assert record["identifiability"]["stiffness_scale"]["verdict"] == "identified"
    section = next(s for s in report.sections if s.anchor == "calibration")
    table = next(t for t in section.tables if "identified" in t.frame.columns)
    assert table.frame["identified"].tolist() == ["yes", "no", "no"]
    assert any(p.startswith("Not identified by these data: $S$, $R_{1o}$") for p in section.paragraphs)
