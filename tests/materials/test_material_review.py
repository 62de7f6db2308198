"""Findings of the outside review of lssa.materials (identifiability, standard errors, degenerate
Ogden fits, Gent's domain, plots, exports); each test failed before its fix."""

import json

import numpy as np
import pytest

from lssa.errors import InputError
from lssa.io.tensile import read_tensile_data
from lssa.materials import fit, fit_models, get_model


@pytest.fixture(scope="module")
def treloar():
    from pathlib import Path

    path = Path(__file__).resolve().parents[2] / "src" / "lssa" / "data" / "treloar1944.csv"
    return {d.loadcase: d for d in read_tensile_data(str(path))}


# finding 1 -------------------------------------------------------------------------------------
def test_planar_only_mooney_rivlin_is_not_identifiable(treloar):
    # planar stress is 2 (lam - lam^-3)(C10 + C01): only the sum is determined
    r = fit("mooney_rivlin_2", treloar["planar"], error="absolute")
    assert not r.identifiable and r.rank == 1
    assert r.status == "not identifiable" and not r.trustworthy
    assert "C10 + 1·C01" in r.unidentified
    assert all(np.isinf(v) for v in r.standard_errors.values())
    d = r.to_dict()
    assert d["status"] == "not identifiable" and d["identifiable"] is False
    json.dumps(d)
    # ranked after the identifiable fits
    comp = fit_models(["mooney_rivlin_2", "neo_hookean"], treloar["planar"], error="absolute")
    assert comp.ranking() == ["neo_hookean", "mooney_rivlin_2"]


def test_all_zero_stress_is_bad_input():
    with pytest.raises(InputError, match="all 3 stresses fitted are zero"):
        fit("neo_hookean", {"uniaxial": ([1.0, 1.0, 1.0], [0.0, 0.0, 0.0])}, error="absolute")
    with pytest.raises(InputError, match="zero"):
        fit("neo_hookean", {"uniaxial": ([1.1, 1.2], [0.0, 0.0])}, error="absolute")


# finding 2 -------------------------------------------------------------------------------------
def test_mr9_standard_errors_finite_when_well_identified():
    m9 = get_model("mooney_rivlin_9")
    p9 = dict(zip(m9.parameter_names, [0.2, 0.05, -1e-3, 1e-4, 1e-4, 1e-5, 1e-6, 1e-6, 1e-6]))
    lam = np.linspace(1.05, 5.0, 34)
    rng = np.random.default_rng(0)
    P = m9.stress("uniaxial", lam, **p9) * (1 + 0.01 * rng.standard_normal(34))
    r = fit("mooney_rivlin_9", {"uniaxial": (lam, P)})
    J = m9.stress_jacobian("uniaxial", lam, **r.parameters) / np.abs(P)[:, None]
    assert np.linalg.cond(J / np.linalg.norm(J, axis=0)) < 1e8  # well posed once scaled
    assert r.rank == 9
    assert all(np.isfinite(v) and v > 0 for v in r.standard_errors.values())
    # finite, and honest: nine terms on one uniaxial curve are determined only in combinations
    # (correlations above 0.99, lssa.identifiability (c)), so the fit is not identifiable
    corr = np.abs(r.correlation - np.eye(9)).max()
    assert corr > 0.99 and r.status == "not identifiable" and "correlated beyond 0.99" in r.unidentified
    # the SVD route equals (J^T J)^-1 s^2 where the latter is accurate (a small model)
    nh = fit("mooney_rivlin_2", {"uniaxial": (lam, P)})
    J = get_model("mooney_rivlin_2").stress_jacobian("uniaxial", lam, **nh.parameters) / np.abs(P)[:, None]
    se = np.sqrt(np.diag(np.linalg.inv(J.T @ J)) * nh.objective / (34 - 2))
    np.testing.assert_allclose(list(nh.standard_errors.values()), se, rtol=1e-8)


# finding 4 -------------------------------------------------------------------------------------
def test_degenerate_ogden_is_not_ok(treloar):
    r = fit("ogden_3", treloar["uniaxial"], error="absolute")
    assert r.rms["uniaxial"] == pytest.approx(0.037114, abs=2e-6)
    # degenerate and, first in the status, not identifiable (term 1's mu and alpha correlated at -1)
    assert r.status == "not identifiable" and not r.trustworthy
    assert any("term 1" in w and "negligible" in w for w in r.degenerate)
    assert any("degenerate: term 1" in w for w in r.warnings)
    assert any("unstable beyond the data" in w and "equibiaxial" in w for w in r.warnings)
    assert r.to_dict()["status"] == "not identifiable" and r.to_dict()["degenerate"] == r.degenerate


def test_ogden_on_all_three_load_cases(treloar):
    # Ogden-1 is identified on Treloar's three load cases; Ogden-3 fits better but its terms 1 and 3
    # are determined only as mu·alpha-like combinations (correlations -0.998 and -0.994)
    one = fit("ogden_1", list(treloar.values()))
    assert one.status == "ok" and not one.degenerate and one.identifiable
    r = fit("ogden_3", list(treloar.values()))
    assert not r.degenerate and r.rank == 6 and r.status == "not identifiable"
    assert r.identifiability.not_identifiable == ("mu1", "alpha1", "mu3", "alpha3")
    assert (
        abs(r.correlation[0, 1]) > 0.99
        and abs(r.correlation[4, 5]) > 0.99
        and abs(r.correlation[2, 3]) < 0.99
    )


# finding 6 -------------------------------------------------------------------------------------
def test_gent_locking_limit_is_a_domain_limit_not_instability(treloar):
    r = fit("gent", list(treloar.values()))
    Jm = r.parameters["Jm"]
    st = r.stability
    assert st.summary("uniaxial") == "0.1-10"  # I1 - 3 < Jm up to stretch 10
    low, high = st.outside_domain("equibiaxial")
    a = high[0]
    assert high[1] == pytest.approx(10.0) and low[0] == pytest.approx(0.1)
    for lam in (a, low[1]):
        assert 2 * lam**2 + lam**-4 - 3 == pytest.approx(Jm, rel=1e-6)  # I1 - 3 = Jm
    assert "outside the domain below 0.305, beyond 7.608" in st.summary("equibiaxial")
    assert st.unstable_ranges("equibiaxial") == []
    assert not any("unstable beyond" in w for w in r.warnings)
    assert r.to_dict()["stable"]["outside the model's domain"]["equibiaxial"][1][0] == pytest.approx(a)


# findings 1, 4, 7 through the CLI ---------------------------------------------------------------
def _cli(*args):
    from click.testing import CliRunner

    from lssa.cli import cli

    return CliRunner().invoke(cli, ["fit-material", *map(str, args)])


TRELOAR_CSV = (
    __import__("pathlib").Path(__file__).resolve().parents[2] / "src" / "lssa" / "data" / "treloar1944.csv"
)


def test_cli_planar_only_mr2_not_identifiable_and_export_warns(tmp_path):
    import pandas as pd

    df = pd.read_csv(TRELOAR_CSV, comment="#")
    planar = tmp_path / "planar.csv"
    df[df["loadcase"] == "planar"].to_csv(planar, index=False)
    r = _cli(planar, "--model", "mooney_rivlin_2", "--error", "absolute", "--export", "ansys")
    assert r.exit_code == 0, r.output
    assert "not identifiable" in r.stdout.splitlines()[1]
    assert "C10 + 1·C01" in r.stderr
    assert "WARNING: the mooney_rivlin_2 fit is not identifiable" in r.stdout
    assert "export of mooney_rivlin_2 is of a fit that is not identifiable" in r.stderr
    j = _cli(planar, "--model", "mooney_rivlin_2", "--error", "absolute", "--format", "json")
    d = json.loads(j.stdout)["mooney_rivlin_2"]
    assert d["status"] == "not identifiable" and d["identifiable"] is False


def test_cli_degenerate_ogden_export_warns_and_bound_flag(tmp_path):
    # Treloar's file has a loadcase column: the uniaxial rows alone, in a copy
    import pandas as pd

    df = pd.read_csv(TRELOAR_CSV, comment="#")
    ux = tmp_path / "ux.csv"
    df[df["loadcase"] == "uniaxial"].to_csv(ux, index=False)
    r = _cli(ux, "--model", "ogden_3", "--error", "absolute", "--export", "abaqus")
    assert r.exit_code == 0, r.output
    assert r.stdout.splitlines()[1].split()[2:4] == ["not", "identifiable"]
    assert "degenerate: term 1" in r.stderr and "export of ogden_3" in r.stderr
    assert "*MATERIAL, NAME=ux" in r.stdout
    b = _cli(ux, "--model", "ogden_3", "--error", "absolute", "--alpha-bound", "30", "--format", "json")
    d = json.loads(b.stdout)["ogden_3"]
    assert max(abs(d["parameters"][f"alpha{p}"]) for p in (1, 2, 3)) <= 30 + 1e-9
    assert d["rms [MPa]"]["uniaxial"] == pytest.approx(0.044608, abs=2e-6)


@pytest.mark.parametrize(
    "name, ok",
    [
        ("TPU_85A", True),
        ("m-1", True),
        ("85A", False),
        ("a b", False),
        ("x,y", False),
        ("", False),
        ("a" * 81, False),
    ],
)
def test_material_name_rules(name, ok):
    from lssa.materials.exporters import check_material_name, to_abaqus

    if ok:
        assert f"*MATERIAL, NAME={name}" in to_abaqus("neo_hookean", {"mu": 1.0}, name=name)
    else:
        with pytest.raises(InputError, match="material name"):
            check_material_name(name)


def test_cli_material_name(tmp_path):
    r = _cli(TRELOAR_CSV, "--model", "neo_hookean", "--export", "abaqus")
    assert "*MATERIAL, NAME=treloar1944" in r.stdout
    assert "Abaqus/Explicit needs a finite D" in r.stdout
    r = _cli(TRELOAR_CSV, "--model", "neo_hookean", "--export", "abaqus", "--material-name", "TPU95A")
    assert "*MATERIAL, NAME=TPU95A" in r.stdout
    r = _cli(TRELOAR_CSV, "--model", "neo_hookean", "--export", "abaqus", "--material-name", "9 bad")
    assert r.exit_code == 2 and "--material-name" in r.stderr and len(r.stderr.strip().splitlines()) == 1


# finding 7: felupe-only code ------------------------------------------------------------------
FELUPE_CASES = {
    "neo_hookean": {"mu": 0.57},
    "mooney_rivlin_2": {"C10": 0.2, "C01": 0.05},
    "yeoh_3": {"C10": 0.2, "C20": -0.002, "C30": 4e-5},
    "ogden_3": {"mu1": 0.0012, "alpha1": 5.0, "mu2": 0.63, "alpha2": 1.3, "mu3": -0.01, "alpha3": -2.0},
    "ogden_2_abaqus": {"mu1": 0.4, "alpha1": 1.8, "mu2": 0.01, "alpha2": -2.0},
    "arruda_boyce": {"mu": 0.27, "lambda_m": 2.8},
}


@pytest.mark.parametrize("name", list(FELUPE_CASES))
def test_felupe_source_is_felupe_only_and_matches(name):
    pytest.importorskip("felupe")
    from lssa.felupe_compat import tensortrax_models_work
    from lssa.materials import felupe_source, to_felupe

    code = felupe_source(name, FELUPE_CASES[name])
    if name == "neo_hookean" or tensortrax_models_work():
        assert "lssa" not in code.split("\n", 2)[2]  # no lssa import after the two comment lines
    else:  # felupe 12.3: its tensortrax models do not import, the code is lssa's (and says so first)
        assert code.startswith("# felupe ") and "does not import here" in code.splitlines()[0]
    ns = {}
    exec(code, ns)  # noqa: S102 - our own generated code
    F = np.array([[1.4, 0.2, 0.0], [0.1, 0.8, 0.05], [0.0, 0.1, 0.95]])
    F = F / np.linalg.det(F) ** (1 / 3)  # isochoric: the volumetric part is not exported
    F = F.reshape(3, 3, 1, 1)
    P_felupe = ns["umat"].gradient([F, None])[0]
    P_lssa = to_felupe(name, FELUPE_CASES[name]).gradient([F, None])[0]

    # deviatoric parts agree (pressure is undetermined for an isochoric material: compare P F^T dev)
    def dev_tau(P):
        tau = np.einsum("iJ...,kJ...->ik...", P, F)
        return tau - np.trace(tau) / 3 * np.eye(3).reshape(3, 3, 1, 1)

    # tensortrax differentiates through eigvalsh (Ogden): agreement to ~1e-7 of the stress there
    ref = dev_tau(P_lssa)
    np.testing.assert_allclose(dev_tau(P_felupe), ref, rtol=0, atol=1e-6 * np.abs(ref).max())


def test_felupe_source_lssa_based_where_felupe_lacks_the_model():
    from lssa.materials import TPU85A_MR5, felupe_source

    code = felupe_source("mooney_rivlin_5", TPU85A_MR5)
    assert "felupe has no built-in mooney_rivlin_5 model: this code needs lssa" in code
    assert "from lssa.materials import to_felupe" in code


# finding 3 -------------------------------------------------------------------------------------
def test_plot_all_models_distinct_colours_legend_outside(treloar):
    import matplotlib

    matplotlib.use("Agg")
    from lssa.materials import MODELS

    names = [k for k in MODELS if k != "yeoh"]
    assert len(names) >= 13
    comp = fit_models("all", treloar["uniaxial"], error="absolute")
    axes = comp.plot_loadcases()
    ax = axes[-1]
    assert comp.plot() is not None  # one axes (test_results_shape)
    styles = {}
    for line in ax.get_lines():
        lab = line.get_label()
        if lab in comp.fits:
            styles[lab] = (tuple(matplotlib.colors.to_rgba(line.get_color())), str(line.get_linestyle()))
    assert len(styles) == len(comp.fits)
    assert len(set(styles.values())) == len(comp.fits)  # every model distinct
    legends = [a.get_legend() for a in axes if a.get_legend() is not None]
    assert len(legends) == 1
    fig = ax.figure
    fig.canvas.draw()
    box = legends[0].get_window_extent()
    assert box.x0 >= ax.get_window_extent().x1  # outside the axes: covers no curve
    matplotlib.pyplot.close(fig)
