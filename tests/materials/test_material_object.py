"""Materials as objects holding their constants (lssa.materials.Material)."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

import lssa
from lssa.materials import TPU85A, TPU85A_MR5, Material, get_model, stable_ranges, to_abaqus, to_ansys


def test_stress_of_table1_at_660_percent():
    # Table 1's MR5 with the corrected Eq. 1 (DESIGN.md): ≈ 35 MPa nominal at 660 % strain,
    # hand-checked from W1, W2 of the five terms at λ = 7.6 (35.11 MPa, 4 digits).
    assert float(TPU85A.stress("uniaxial", 7.6)) == pytest.approx(35.11, abs=0.005)
    assert TPU85A.initial_shear_modulus() == pytest.approx(2 * (-3.1992 + 6.977), rel=1e-12)


def test_methods_equal_the_function_style_api():
    lam = np.linspace(0.7, 3.0, 7)
    np.testing.assert_array_equal(
        TPU85A.stress("planar", lam), get_model("mooney_rivlin_5").stress("planar", lam, **TPU85A_MR5)
    )
    assert TPU85A.stable_ranges("uniaxial") == stable_ranges("mooney_rivlin_5", TPU85A_MR5, "uniaxial")
    assert TPU85A.to_ansys() == to_ansys("mooney_rivlin_5", TPU85A_MR5)
    assert TPU85A.to_abaqus(name="TPU") == to_abaqus("mooney_rivlin_5", TPU85A_MR5, name="TPU")
    assert TPU85A.export("abaqus", name="TPU") == TPU85A.to_abaqus(name="TPU")


def test_stable_ranges_of_table1():
    # Drucker limits of Table 1's MR5 as the issue and Abaqus report them: equibiaxial up to ≈ 1.275,
    # uniaxial compression down to ≈ 0.615 (±0.005, their rounding).
    report = TPU85A.stable_ranges()
    assert report.ranges["equibiaxial"][0][1] == pytest.approx(1.275, abs=0.005)
    assert TPU85A.stable_ranges("uniaxial")[0][0] == pytest.approx(0.615, abs=0.005)


def test_fit_returns_a_fitted_copy_and_the_result():
    # data generated from a neo-Hookean with μ = 0.8 MPa: the fit recovers it exactly (linear model)
    lam = np.linspace(1.0, 3.0, 20)
    truth = Material("neo_hookean", mu=0.8)
    start = Material("neo_hookean", mu=2.0)
    fitted, result = start.fit({"uniaxial": (lam, truth.stress("uniaxial", lam))})
    assert result.success and result.converged and result.status == "ok"
    assert fitted is not start and start.parameters["mu"] == 2.0 and fitted == Material.from_fit(result)
    assert fitted.parameters["mu"] == pytest.approx(0.8, rel=1e-12)


def test_nonlinear_fit_starts_from_the_constants():
    # Ogden-1 data (μ = 0.5 MPa, α = 2.5), start near: recovered to 1e-6
    lam = np.linspace(1.05, 2.5, 25)
    truth = Material("ogden_1", mu1=0.5, alpha1=2.5)
    fitted, result = Material("ogden_1", mu1=0.6, alpha1=2.0).fit(
        {"uniaxial": (lam, truth.stress("uniaxial", lam))}
    )
    assert result.converged and result.starts == 1
    assert fitted.parameters["alpha1"] == pytest.approx(2.5, rel=1e-6)


def test_immutable_hashable_and_equal_by_value():
    a = Material("neo_hookean", mu=1.0)
    b = Material("neo_hookean", {"mu": 1.0}, source="elsewhere")
    assert a == b and hash(a) == hash(b) and {a: 1}[b] == 1
    assert a.replace(mu=2.0) != a
    with pytest.raises(AttributeError):
        a.mu = 3.0  # type: ignore[attr-defined]
    with pytest.raises(TypeError):
        a.parameters["mu"] = 3.0  # type: ignore[index]
    assert pickle.loads(pickle.dumps(TPU85A)) == TPU85A


def test_bad_constants_named():
    with pytest.raises(lssa.InputError, match="missing C02"):
        Material("mooney_rivlin_5", C10=1.0, C01=1.0, C20=0.0, C11=0.0)
    with pytest.raises(lssa.InputError, match="must be finite"):
        Material("neo_hookean", mu=float("nan"))
    with pytest.raises(lssa.InputError, match="given twice"):
        Material("neo_hookean", {"mu": 1.0}, mu=2.0)


def test_design_file_holds_a_material_object_and_round_trips(tmp_path):
    paper = lssa.load_actuator("paper")
    assert isinstance(paper.material, Material) and paper.material == TPU85A
    path = tmp_path / "again.toml"
    path.write_text(lssa.design_toml(paper), encoding="utf-8")
    again = lssa.load_actuator(path)
    assert again.material == paper.material and again == paper and hash(again) == hash(paper)


def test_plot_returns_axes():
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.axes import Axes

    assert isinstance(TPU85A.plot(), Axes)
