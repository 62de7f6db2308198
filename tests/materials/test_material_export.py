"""Export: ANSYS and Abaqus text, and the felupe material against the closed forms."""

from __future__ import annotations

import numpy as np
import pytest

from lssa.errors import InputError
from lssa.materials import LOADCASES, MODELS, TPU85A_MR5, export, get_model, principal_stretches, to_abaqus, to_ansys

OGDEN = {"mu1": 0.63, "alpha1": 1.3, "mu2": 0.0012, "alpha2": 5.0, "mu3": -0.01, "alpha3": -2.0}
CASES = {
    "mooney_rivlin_5": TPU85A_MR5,
    "neo_hookean": {"mu": 0.5706},
    "yeoh_3": {"C10": 0.19, "C20": -0.0017, "C30": 4.4e-5},
    "ogden_3": OGDEN,
    "arruda_boyce": {"mu": 0.33, "lambda_m": 5.3},
    "gent": {"mu": 0.34, "Jm": 112.0},
}


def test_ansys_table1():
    text = to_ansys("mooney_rivlin_5", TPU85A_MR5)
    assert "units mm, N, MPa" in text
    assert "TB,HYPER,1,1,5,MOONEY" in text
    assert "TBDATA,1,-3.1992,6.977,0.0281,-0.074972,0.92155,0" in text


def test_ansys_ogden_and_polynomial():
    text = to_ansys("ogden_3", OGDEN)
    assert "TB,HYPER,1,1,3,OGDEN" in text and "TBDATA,1,0.63,1.3,0.0012,5,-0.01,-2" in text
    assert "TBDATA,7,0,0,0" in text
    assert "TB,HYPER,1,1,3,POLY" in to_ansys("polynomial_3", {k: 0.1 for k in get_model("polynomial_3").parameter_names})
    assert "TB,HYPER,1,1,1,NEO\nTBDATA,1,0.5706,0" in to_ansys("neo_hookean", {"mu": 0.5706})
    assert "TB,HYPER,1,1,1,GENT" in to_ansys("gent", CASES["gent"])


def test_abaqus_blocks():
    assert "*HYPERELASTIC, POLYNOMIAL, N=2\n-3.1992, 6.977, 0.0281, -0.074972, 0.92155, 0., 0." in to_abaqus("mooney_rivlin_5", TPU85A_MR5)
    # neo-Hooke in Abaqus: C10 = mu / 2
    assert "*HYPERELASTIC, NEO HOOKE\n0.2853, 0." in to_abaqus("neo_hookean", {"mu": 0.5706})
    # Ogden in Abaqus's convention: mu_abaqus = mu alpha / 2
    text = to_abaqus("ogden_3", OGDEN)
    assert "*HYPERELASTIC, OGDEN, N=3\n0.4095, 1.3, 0.003, 5., 0.01, -2., 0., 0.\n0." in text
    assert "*HYPERELASTIC, YEOH" in to_abaqus("yeoh_3", CASES["yeoh_3"])
    assert "MOONEY-RIVLIN" in to_abaqus("mooney_rivlin_2", {"C10": 0.2, "C01": 0.05})
    # MR3 as a full N = 2 polynomial with C20 = C02 = 0
    assert "0.2, 0.05, 0., 0.01, 0., 0., 0." in to_abaqus("mooney_rivlin_3", {"C10": 0.2, "C01": 0.05, "C11": 0.01})


def test_solver_lacks_model():
    with pytest.raises(InputError, match="Abaqus has no built-in gent model"):
        to_abaqus("gent", CASES["gent"])
    with pytest.raises(InputError, match="N <= 6"):
        to_abaqus("polynomial_7", {k: 0.0 for k in get_model("polynomial_7").parameter_names})
    with pytest.raises(InputError, match="unknown solver 'comsol'"):
        export("neo_hookean", {"mu": 1.0}, "comsol")


def test_felupe_source_runs():
    pytest.importorskip("felupe")
    namespace = {}
    exec(export("mooney_rivlin_5", TPU85A_MR5, "felupe"), namespace)
    assert namespace["umat"].kwargs == TPU85A_MR5


@pytest.mark.parametrize("name", sorted(CASES))
def test_felupe_homogeneous_stress_equals_closed_form(name):
    # felupe's material (isochoric part) on a homogeneous deformation gradient; the incompressible
    # nominal stress follows with the stress-free third direction: P = (P11 l1 - P33 l3) / l1
    pytest.importorskip("felupe")
    from lssa.materials import to_felupe

    umat = to_felupe(name, CASES[name])
    model = get_model(name)
    for lc in LOADCASES:
        lam = np.array([0.7, 1.5, 3.0])
        l = np.stack(principal_stretches(lc, lam))
        F = np.zeros((3, 3, 1, lam.size))
        for a in range(3):
            F[a, a, 0] = l[a]
        P = umat.gradient([F, None])[0][:, :, 0]
        nominal = (P[0, 0] * l[0] - P[2, 2] * l[2]) / l[0]
        np.testing.assert_allclose(nominal, model.stress(lc, lam, **CASES[name]), rtol=1e-10)


@pytest.mark.parametrize("name", ["mooney_rivlin_5", "ogden_3"])
def test_felupe_tangent_against_finite_differences(name):
    pytest.importorskip("felupe")
    from lssa.materials import to_felupe

    umat = to_felupe(name, CASES[name])
    rng = np.random.default_rng(1)
    F = np.eye(3)[:, :, None, None] + 0.2 * rng.standard_normal((3, 3, 1, 3))
    F[..., 2] = np.eye(3)[:, :, None]  # the undeformed state: equal stretches, the limit formula
    A = umat.hessian([F, None])[0]
    h = 1e-6
    for k in range(3):
        for L in range(3):
            dF = np.zeros_like(F)
            dF[k, L] = h
            fd = (umat.gradient([F + dF, None])[0] - umat.gradient([F - dF, None])[0]) / (2 * h)
            np.testing.assert_allclose(A[:, :, k, L], fd, rtol=1e-5, atol=1e-6 * np.abs(A).max())


@pytest.mark.parametrize("axisymmetric", [False, True])
def test_felupe_nearly_incompressible_solid(axisymmetric):
    # one element in uniaxial tension with felupe's nearly-incompressible formulation: the reaction
    # force per undeformed area is the closed-form uniaxial stress (bulk/mu = 5000: J - 1 ~ 1e-4)
    fem = pytest.importorskip("felupe")
    from lssa.materials import to_felupe

    umat = to_felupe("mooney_rivlin_5", TPU85A_MR5)
    if axisymmetric:
        mesh = fem.Rectangle(a=(0, 0), b=(1, 1), n=(2, 2))
        region = fem.RegionQuad(mesh)
        field = fem.FieldContainer([fem.FieldAxisymmetric(region, dim=2)])
    else:
        mesh = fem.Cube(n=2)
        region = fem.RegionHexahedron(mesh)
        field = fem.FieldContainer([fem.Field(region, dim=3)])
    solid = fem.SolidBodyNearlyIncompressible(umat, field, bulk=5000 * 7.5556)
    stretch = 1.3
    axis = 0  # felupe axisymmetric: x is the axis of revolution, y the radius
    boundaries = fem.dof.uniaxial(field, clamped=False, move=stretch - 1, axis=axis, sym=True, return_loadcase=False)
    fem.Job(steps=[fem.Step(items=[solid], boundaries=boundaries)]).evaluate(tol=1e-10, verbose=0)
    dim = field[0].dim
    internal = np.asarray(solid.assemble.vector().todense()).reshape(-1, dim)
    force = internal[boundaries["move"].points, axis].sum()
    expected = MODELS["mooney_rivlin_5"].stress("uniaxial", stretch, **TPU85A_MR5)
    # undeformed area of the loaded face: unit square (3D, quarter model with symmetry), or a disc
    # of radius 1 (axisymmetric; felupe integrates over the full circumference, 2 pi r dr)
    area = np.pi if axisymmetric else 1.0
    # 2e-3: the volumetric penalty (bulk / mu = 5000) lets J - 1 ~ 1e-4, the rest is exact
    assert force == pytest.approx(expected * area, rel=2e-3)


def _axisymmetric_F(rng, n):
    # in-plane (z, r) block and hoop stretch, no in-plane-hoop coupling: the F of an axisymmetric field
    F = np.zeros((3, 3, 1, n))
    F[:2, :2] = np.eye(2)[:, :, None, None] + 0.25 * rng.standard_normal((2, 2, 1, n))
    F[2, 2] = 1.0 + 0.2 * rng.standard_normal((1, n))
    F[:, :, 0, 0] = np.diag([1.1, 1.1, 0.9])  # equal in-plane stretches: the limit formula of θ
    F[:, :, 0, 1] = np.eye(3)  # undeformed: all stretches equal
    F[:, :, 0, 2] = np.array([[1.2, 0.0, 0], [0.0, 1.0, 0], [0, 0, 1.2]])  # in-plane and hoop equal
    return F


@pytest.mark.parametrize("name", ["mooney_rivlin_5", "ogden_3"])
def test_felupe_axisymmetric_tangent_against_finite_differences(name):
    # the axisymmetric fast path (closed-form 2x2 eigen-problem): its tangent is the central
    # difference of its own stress on every entry an axisymmetric field can excite (h = 1e-6:
    # truncation ~h² A''' ~ 1e-11, round-off ~1e-16/h ~ 1e-10 relative)
    pytest.importorskip("felupe")
    from lssa.materials import to_felupe
    from lssa.materials.export import _axisymmetric

    umat = to_felupe(name, CASES[name])
    F = _axisymmetric_F(np.random.default_rng(2), 6)
    assert _axisymmetric(F)
    A = umat.hessian([F, None])[0]
    h = 1e-6
    pairs = [(0, 0), (0, 1), (1, 0), (1, 1), (2, 2)]
    for k, L in pairs:
        dF = np.zeros_like(F)
        dF[k, L] = h
        fd = (umat.gradient([F + dF, None])[0] - umat.gradient([F - dF, None])[0]) / (2 * h)
        for i, J in pairs:
            np.testing.assert_allclose(A[i, J, k, L], fd[i, J], rtol=1e-5, atol=1e-6 * np.abs(A).max())


@pytest.mark.parametrize("name", ["mooney_rivlin_5", "ogden_3", "neo_hookean"])
def test_felupe_axisymmetric_path_equals_the_general_one(name):
    # the fast path must give the general spectral path's P and A (on the axisymmetric entries) to
    # round-off: two derivations of one formula; 1e-10 relative is ~1e6 x machine epsilon
    pytest.importorskip("felupe")
    from lssa.materials import to_felupe

    umat = to_felupe(name, CASES[name])
    F = _axisymmetric_F(np.random.default_rng(3), 40)
    general = F.copy()
    general[0, 2] = 1e-300  # not exactly zero: the general path
    P, A = umat.gradient([F, None])[0], umat.hessian([F, None])[0]
    Pg, Ag = umat.gradient([general, None])[0], umat.hessian([general, None])[0]
    np.testing.assert_allclose(P, Pg, rtol=0, atol=1e-10 * np.abs(Pg).max())
    idx = [0, 1, 3, 4, 8]
    a, ag = A.reshape(9, 9, -1)[np.ix_(idx, idx)], Ag.reshape(9, 9, -1)[np.ix_(idx, idx)]
    np.testing.assert_allclose(a, ag, rtol=0, atol=1e-10 * np.abs(ag).max())
    # the in-plane-hoop shear entries multiply zero test and trial gradients: left zero
    rest = [i for i in range(9) if i not in idx]
    assert not A.reshape(9, 9, -1)[np.ix_(rest, rest)].any()
