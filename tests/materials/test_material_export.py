"""Export: ANSYS and Abaqus text, and the felupe material against the closed forms."""

from __future__ import annotations

import numpy as np
import pytest

from lssa.errors import InputError
from lssa.materials import (
    LOADCASES,
    MODELS,
    TPU85A_MR5,
    export,
    get_model,
    principal_stretches,
    to_abaqus,
    to_ansys,
)

OGDEN = {"mu1": 0.63, "alpha1": 1.3, "mu2": 0.0012, "alpha2": 5.0, "mu3": -0.01, "alpha3": -2.0}
CASES = {
    "mooney_rivlin_5": TPU85A_MR5,
    "neo_hookean": {"mu": 0.5706},
    "yeoh_3": {"C10": 0.19, "C20": -0.0017, "C30": 4.4e-5},
    "ogden_3": OGDEN,
    "arruda_boyce": {"mu": 0.33, "lambda_m": 5.3},
    "gent": {"mu": 0.34, "Jm": 112.0},
}


def _principal_F(loadcase, lam):
    """The principal stretches (3, n) of a load case and F = diag of them, shaped (3, 3, 1, n)."""
    l = np.stack(principal_stretches(loadcase, lam))
    F = np.zeros((3, 3, 1, lam.size))
    for a in range(3):
        F[a, a, 0] = l[a]
    return l, F


def _central_difference(umat, F, k, L, h):
    """∂P/∂F_kL of a felupe material by a central difference of its gradient, step h."""
    dF = np.zeros_like(F)
    dF[k, L] = h
    return (umat.gradient([F + dF, None])[0] - umat.gradient([F - dF, None])[0]) / (2 * h)


def test_ansys_table1():
    text = to_ansys("mooney_rivlin_5", TPU85A_MR5)
    assert "units mm, N, MPa" in text
    assert "TB,HYPER,1,1,5,MOONEY" in text
    assert "TBDATA,1,-3.1992,6.977,0.0281,-0.074972,0.92155,0" in text


def test_ansys_ogden_and_polynomial():
    text = to_ansys("ogden_3", OGDEN)
    assert "TB,HYPER,1,1,3,OGDEN" in text and "TBDATA,1,0.63,1.3,0.0012,5,-0.01,-2" in text
    assert "TBDATA,7,0,0,0" in text
    assert "TB,HYPER,1,1,3,POLY" in to_ansys(
        "polynomial_3", {k: 0.1 for k in get_model("polynomial_3").parameter_names}
    )
    assert "TB,HYPER,1,1,1,NEO\nTBDATA,1,0.5706,0" in to_ansys("neo_hookean", {"mu": 0.5706})
    assert "TB,HYPER,1,1,1,GENT" in to_ansys("gent", CASES["gent"])


def test_abaqus_blocks():
    assert "*HYPERELASTIC, POLYNOMIAL, N=2\n-3.1992, 6.977, 0.0281, -0.074972, 0.92155, 0., 0." in to_abaqus(
        "mooney_rivlin_5", TPU85A_MR5
    )
    # neo-Hooke in Abaqus: C10 = mu / 2
    assert "*HYPERELASTIC, NEO HOOKE\n0.2853, 0." in to_abaqus("neo_hookean", {"mu": 0.5706})
    # Ogden in Abaqus's convention: mu_abaqus = mu alpha / 2
    text = to_abaqus("ogden_3", OGDEN)
    assert "*HYPERELASTIC, OGDEN, N=3\n0.4095, 1.3, 0.003, 5., 0.01, -2., 0., 0.\n0." in text
    assert "*HYPERELASTIC, YEOH" in to_abaqus("yeoh_3", CASES["yeoh_3"])
    assert "MOONEY-RIVLIN" in to_abaqus("mooney_rivlin_2", {"C10": 0.2, "C01": 0.05})
    # MR3 as a full N = 2 polynomial with C20 = C02 = 0
    assert "0.2, 0.05, 0., 0.01, 0., 0., 0." in to_abaqus(
        "mooney_rivlin_3", {"C10": 0.2, "C01": 0.05, "C11": 0.01}
    )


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
        l, F = _principal_F(lc, lam)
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
            fd = _central_difference(umat, F, k, L, h)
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
    boundaries = fem.dof.uniaxial(
        field, clamped=False, move=stretch - 1, axis=axis, sym=True, return_loadcase=False
    )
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
    from lssa.materials.exporters import _axisymmetric

    umat = to_felupe(name, CASES[name])
    F = _axisymmetric_F(np.random.default_rng(2), 6)
    assert _axisymmetric(F)
    A = umat.hessian([F, None])[0]
    h = 1e-6
    pairs = [(0, 0), (0, 1), (1, 0), (1, 1), (2, 2)]
    for k, L in pairs:
        fd = _central_difference(umat, F, k, L, h)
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


# ---------------------------------------------------------------------------------------------
# exact text against the solvers' documented formats (mutation tests, issue 13)
# ---------------------------------------------------------------------------------------------
import warnings  # noqa: E402

from lssa.materials.exporters import (  # noqa: E402
    _abq,
    _felupe_class,
    check_material_name,
    felupe_source,
    material_name_from_path,
)

# the module itself: lssa.materials re-exports the function export under the same name
export_module = __import__("lssa.materials.exporters", fromlist=["_CLASS"])
UNITS = "units mm, N, MPa (N/mm^2), s"
ANSYS_D0 = "! incompressible: d = 0 (use mixed u-P elements)"
ABAQUS_D0 = (
    "** incompressible: D = 0 (Abaqus/Standard: use hybrid elements; Abaqus/Explicit needs a finite D)"
)
MR9 = {
    "C10": 0.11,
    "C01": 0.12,
    "C20": 0.13,
    "C11": 0.14,
    "C02": 0.15,
    "C30": 0.16,
    "C21": 0.17,
    "C12": 0.18,
    "C03": 0.19,
}
POLY2 = {"C10": 0.21, "C01": 0.22, "C20": 0.23, "C11": 0.24, "C02": 0.25}


@pytest.fixture(autouse=True)
def _fresh_felupe_class(monkeypatch):
    # to_felupe caches its class in _CLASS: build it anew for every test, so that each test
    # exercises the class body as the code defines it now
    monkeypatch.setattr(export_module, "_CLASS", None)


def test_ansys_exact_text_mooney_and_poly():
    # ANSYS MAPDL Material Reference, TB,HYPER: TB,HYPER,MAT,NTEMP,NPTS,TBOPT, then TBDATA,STLOC,C1..C6
    # (six constants a command, STLOC = 1, 7, ...). MOONEY with NPTS = 2, 3, 5 or 9 takes
    # c10, c01, c20, c11, c02, c30, c21, c12, c03 (as many as NPTS) and then d; here d = 0.
    text = to_ansys("mooney_rivlin_9", MR9, material=4, name="TPU_95A")
    assert text == "\n".join(
        [
            f"! lssa: mooney_rivlin_9 hyperelastic constants of TPU_95A; {UNITS}",
            ANSYS_D0,
            "TB,HYPER,4,1,9,MOONEY",
            "TBDATA,1,0.11,0.12,0.13,0.14,0.15,0.16",
            "TBDATA,7,0.17,0.18,0.19,0",
        ]
    )
    # three-parameter Mooney-Rivlin: c10, c01, c11, d
    assert to_ansys("mooney_rivlin_3", {"C10": 0.2, "C01": 0.05, "C11": 0.01}).splitlines()[2:] == [
        "TB,HYPER,1,1,3,MOONEY",
        "TBDATA,1,0.2,0.05,0.01,0",
    ]
    # two-parameter: c10, c01, d; 10 significant digits (1/3 -> 0.3333333333)
    assert to_ansys("mooney_rivlin_2", {"C10": 1 / 3, "C01": 0.05}).splitlines()[2:] == [
        "TB,HYPER,1,1,2,MOONEY",
        "TBDATA,1,0.3333333333,0.05,0",
    ]
    # POLY, NPTS = N: c10, c01, c20, c11, c02 (N = 2), then d1, d2
    assert to_ansys("polynomial_2", POLY2).splitlines()[2:] == [
        "TB,HYPER,1,1,2,POLY",
        "TBDATA,1,0.21,0.22,0.23,0.24,0.25,0",
        "TBDATA,7,0",
    ]
    # NEO: mu, d
    assert to_ansys("neo_hookean", {"mu": 0.5706}).splitlines() == [
        f"! lssa: neo_hookean hyperelastic constants; {UNITS}",
        ANSYS_D0,
        "TB,HYPER,1,1,1,NEO",
        "TBDATA,1,0.5706,0",
    ]


def test_ansys_exact_text_yeoh_ogden_boyce_gent():
    # YEOH, NPTS = N: c10, c20, c30, ..., then d1..dN (the reduced polynomial)
    assert to_ansys("yeoh_3", CASES["yeoh_3"]).splitlines()[2:] == [
        "TB,HYPER,1,1,3,YEOH",
        "TBDATA,1,0.19,-0.0017,4.4e-05,0,0,0",
    ]
    assert to_ansys("reduced_polynomial_2", {"C10": 0.3, "C20": -0.02}).splitlines()[2:] == [
        "TB,HYPER,1,1,2,YEOH",
        "TBDATA,1,0.3,-0.02,0,0",
    ]
    # OGDEN: mu1, a1, mu2, a2, ..., d1..dN in Ogden's convention W = sum mu_p/a_p (sum l^a_p - 3).
    # From Abaqus's convention W = sum 2 mu_p/a_p^2 (...): equal W term by term needs
    # mu_ogden/a = 2 mu_abaqus/a^2, mu_ogden = 2 mu_abaqus/a: 2 * 0.4095/1.3 = 0.63, 2 * 0.003/5 = 0.0012
    text = to_ansys("ogden_2_abaqus", {"mu1": 0.4095, "alpha1": 1.3, "mu2": 0.003, "alpha2": 5.0})
    assert text.splitlines()[2:] == ["TB,HYPER,1,1,2,OGDEN", "TBDATA,1,0.63,1.3,0.0012,5,0,0"]
    # BOYCE: mu, lambda_L, d; GENT: mu, Jm, d (ANSYS's W = -mu Jm/2 ln(1 - (I1 - 3)/Jm), lssa's Gent)
    assert to_ansys("arruda_boyce", {"mu": 0.33, "lambda_m": 5.3}, material=2).splitlines()[2:] == [
        "TB,HYPER,2,1,1,BOYCE",
        "TBDATA,1,0.33,5.3,0",
    ]
    assert to_ansys("gent", {"mu": 0.34, "Jm": 112.0}, name="G").splitlines() == [
        f"! lssa: gent hyperelastic constants of G; {UNITS}",
        ANSYS_D0,
        "TB,HYPER,1,1,1,GENT",
        "TBDATA,1,0.34,112,0",
    ]


def test_ansys_checks_the_name():
    with pytest.raises(InputError) as err:
        to_ansys("neo_hookean", {"mu": 1.0}, name="9 lives")
    assert err.value.where == "export ansys"
    assert str(err.value) == (
        "export ansys: material name '9 lives' must be 1-80 characters, a letter first, then letters, digits, _ or -"
    )
    # no name: no "of ..." in the comment
    assert to_ansys("neo_hookean", {"mu": 1.0}).startswith(
        "! lssa: neo_hookean hyperelastic constants; units"
    )


def test_abaqus_exact_text_polynomials():
    # Abaqus Keywords Reference, *HYPERELASTIC, POLYNOMIAL, N=3: data lines of at most 8 values,
    # C10, C01, C20, C11, C02, C30, C21, C12 / C03, D1, D2, D3 (here D = 0); floats with a point
    text = to_abaqus("mooney_rivlin_9", MR9, name="TPU_95A")
    assert text == "\n".join(
        [
            f"** lssa: mooney_rivlin_9 hyperelastic constants; {UNITS}",
            ABAQUS_D0,
            "*MATERIAL, NAME=TPU_95A",
            "*HYPERELASTIC, POLYNOMIAL, N=3",
            "0.11, 0.12, 0.13, 0.14, 0.15, 0.16, 0.17, 0.18",
            "0.19, 0., 0., 0.",
        ]
    )
    # N = 2: C10, C01, C20, C11, C02, D1, D2; MR3 has no C20, C02 (0)
    assert to_abaqus("polynomial_2", POLY2).splitlines()[2:] == [
        "*MATERIAL, NAME=MATERIAL",
        "*HYPERELASTIC, POLYNOMIAL, N=2",
        "0.21, 0.22, 0.23, 0.24, 0.25, 0., 0.",
    ]
    assert to_abaqus("mooney_rivlin_3", {"C10": 0.2, "C01": 0.05, "C11": 0.01}).splitlines()[3:] == [
        "*HYPERELASTIC, POLYNOMIAL, N=2",
        "0.2, 0.05, 0., 0.01, 0., 0., 0.",
    ]
    # MOONEY-RIVLIN: C10, C01, D1
    assert to_abaqus("mooney_rivlin_2", {"C10": 0.2, "C01": 0.05}).splitlines()[3:] == [
        "*HYPERELASTIC, MOONEY-RIVLIN",
        "0.2, 0.05, 0.",
    ]
    # YEOH: C10, C20, C30, D1, D2, D3; REDUCED POLYNOMIAL, N: Ci0 then D1..DN
    assert to_abaqus("yeoh_3", CASES["yeoh_3"]).splitlines()[3:] == [
        "*HYPERELASTIC, YEOH",
        "0.19, -0.0017, 4.4e-05, 0., 0., 0.",
    ]
    assert to_abaqus("yeoh_2", {"C10": 0.3, "C20": -0.02}).splitlines()[3:] == [
        "*HYPERELASTIC, REDUCED POLYNOMIAL, N=2",
        "0.3, -0.02, 0., 0.",
    ]
    assert to_abaqus("reduced_polynomial_6", {f"C{i}0": 0.1 * i for i in range(1, 7)}).splitlines()[3:] == [
        "*HYPERELASTIC, REDUCED POLYNOMIAL, N=6",
        "0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0., 0.",
        "0., 0., 0., 0.",
    ]
    # polynomial_6 (27 constants + 6 D): accepted, N=6
    six = to_abaqus("polynomial_6", {k: 0.0 for k in get_model("polynomial_6").parameter_names})
    assert "*HYPERELASTIC, POLYNOMIAL, N=6" in six and len(six.splitlines()) == 4 + 5  # 33 values: 8+8+8+8+1


def test_abaqus_exact_text_neo_ogden_boyce_and_numbers():
    # NEO HOOKE: C10, D1 with W = C10 (I1 - 3) = mu/2 (I1 - 3): C10 = mu/2; an integral value gets
    # a point (2 -> "2."), an exponent form keeps none ("1e-05", a valid Fortran-style real)
    assert to_abaqus("neo_hookean", {"mu": 4.0}).splitlines()[3:] == ["*HYPERELASTIC, NEO HOOKE", "2., 0."]
    assert to_abaqus("neo_hookean", {"mu": 2e-5}).splitlines()[4] == "1e-05, 0."
    assert (_abq(-3.0), _abq(0.0), _abq(1e-5), _abq(2.5e20), _abq(0.5)) == (
        "-3.",
        "0.",
        "1e-05",
        "2.5e+20",
        "0.5",
    )
    # OGDEN, N: mu1, alpha1, ..., D1..DN in Abaqus's 2 mu/alpha^2 convention: from Ogden's,
    # mu_abaqus = mu_ogden alpha/2: 0.63 * 1.3/2 = 0.4095, 0.0012 * 5/2 = 0.003
    assert to_abaqus("ogden_2", {"mu1": 0.63, "alpha1": 1.3, "mu2": 0.0012, "alpha2": 5.0}).splitlines()[
        3:
    ] == ["*HYPERELASTIC, OGDEN, N=2", "0.4095, 1.3, 0.003, 5., 0., 0."]
    # already in Abaqus's convention: unchanged
    assert to_abaqus(
        "ogden_2_abaqus", {"mu1": 0.4095, "alpha1": 1.3, "mu2": 0.003, "alpha2": 5.0}
    ).splitlines()[4] == ("0.4095, 1.3, 0.003, 5., 0., 0.")
    six = to_abaqus("ogden_6", {f"{k}{i}": 1.0 for i in range(1, 7) for k in ("mu", "alpha")})
    assert six.splitlines()[3:] == [
        "*HYPERELASTIC, OGDEN, N=6",
        "0.5, 1., 0.5, 1., 0.5, 1., 0.5, 1.",
        "0.5, 1., 0.5, 1., 0., 0., 0., 0.",
        "0., 0.",
    ]
    # ARRUDA-BOYCE: mu, lambda_m, D (the five-term series of both solvers)
    assert to_abaqus("arruda_boyce", {"mu": 0.33, "lambda_m": 5.3}).splitlines()[3:] == [
        "*HYPERELASTIC, ARRUDA-BOYCE",
        "0.33, 5.3, 0.",
    ]


def test_abaqus_errors():
    cases = [
        ("polynomial_7", "Abaqus's POLYNOMIAL model has N <= 6; polynomial_7 has N = 7"),
        (
            "reduced_polynomial_7",
            "Abaqus's REDUCED POLYNOMIAL model has N <= 6; reduced_polynomial_7 has N = 7",
        ),
        ("ogden_7", "Abaqus's OGDEN model has N <= 6; ogden_7 has N = 7"),
        ("gent", "Abaqus has no built-in gent model (a UHYPER subroutine would be needed)"),
    ]
    for name, message in cases:
        with pytest.raises(InputError) as err:
            to_abaqus(name, {k: 1.0 for k in get_model(name).parameter_names})
        assert str(err.value) == f"export abaqus: {message}" and err.value.where == "export abaqus"
    with pytest.raises(InputError) as err:
        to_abaqus("neo_hookean", {"mu": 1.0}, name="TPU 85A")
    assert str(err.value) == (
        "export abaqus: material name 'TPU 85A' must be 1-80 characters, a letter first, then letters, digits, _ or -"
    )


def test_polynomials_without_an_export():
    from lssa.materials.models import _PATTERNS, PolynomialModel, _Term

    odd = PolynomialModel("odd", [_Term("C02", 0, 2)], "", "")
    for f in (to_ansys, to_abaqus):
        with pytest.raises(InputError, match="^no export for the polynomial odd$"):
            f(odd, {"C02": 0.1})
    # a model with Mooney-Rivlin 3's terms under another name is still ANSYS's 3-parameter MOONEY
    # (c10, c01, c11, d) and Abaqus's POLYNOMIAL, N=2
    mr3 = PolynomialModel("my_mr3", [_Term("C10", 1, 0), _Term("C01", 0, 1), _Term("C11", 1, 1)], "", "")
    params = {"C10": 0.2, "C01": 0.05, "C11": 0.01}
    assert to_ansys(mr3, params).splitlines()[2:] == ["TB,HYPER,1,1,3,MOONEY", "TBDATA,1,0.2,0.05,0.01,0"]
    assert to_abaqus(mr3, params).splitlines()[3:] == [
        "*HYPERELASTIC, POLYNOMIAL, N=2",
        "0.2, 0.05, 0., 0.01, 0., 0., 0.",
    ]
    # a model that is none of ANSYS's kinds
    from lssa.materials.models import HyperelasticModel

    class Other(HyperelasticModel):
        name = "other"
        parameter_names = ("mu",)

    with pytest.raises(InputError) as err:
        to_ansys(Other(), {"mu": 1.0})
    assert (
        str(err.value) == "export ansys: ANSYS has no TB,HYPER option for other"
        and err.value.where == "export ansys"
    )
    # get_model's orders end at 9; an order-10 polynomial has no export either
    big = _PATTERNS["polynomial"](10)
    with pytest.raises(InputError, match="^no export for the polynomial polynomial_10$"):
        to_ansys(big, {k: 0.0 for k in big.parameter_names})


def test_check_material_name():
    for good in ("A", "a" * 80, "Tpu-85A_2", "z9"):
        assert check_material_name(good) == good
    for bad in ("", "1a", "_a", "-a", "a b", "a,b", "a.b", "a'b", 'a"b', "a" * 81, "a\n", "Ä"):
        with pytest.raises(InputError) as err:
            check_material_name(bad, "here")
        assert (
            str(err.value)
            == f"here: material name {bad!r} must be 1-80 characters, a letter first, then letters, digits, _ or -"
        )
    with pytest.raises(InputError, match="^material name: material name '1'"):
        check_material_name(1)


def test_material_name_from_path():
    assert material_name_from_path("85a tpu.csv") == "M_85a_tpu"
    assert material_name_from_path("/data/run 3/TPU-85A (2).csv") == "TPU-85A__2_"
    assert material_name_from_path("a.b.c.txt") == "a_b_c"
    assert material_name_from_path("") == "MATERIAL"
    assert material_name_from_path("Ab" * 50 + ".csv") == ("Ab" * 50)[:80]
    long = material_name_from_path("9" * 100 + ".csv")
    assert long == ("M_" + "9" * 100)[:80] and len(long) == 80
    for p in ("85a tpu.csv", "/data/run 3/TPU-85A (2).csv", "", "9" * 100, "_x.csv", "ü.csv"):
        assert check_material_name(material_name_from_path(p)) == material_name_from_path(p)
    assert material_name_from_path("_x.csv") == "M__x"


def test_export_dispatch():
    assert export("neo_hookean", {"mu": 1.0}, " ANSYS ", material=3, name="N") == to_ansys(
        "neo_hookean", {"mu": 1.0}, material=3, name="N"
    )
    assert export("neo_hookean", {"mu": 1.0}, "Abaqus", name="N") == to_abaqus(
        "neo_hookean", {"mu": 1.0}, name="N"
    )
    assert export("neo_hookean", {"mu": 1.0}, "felupe", name="N") == felupe_source("neo_hookean", {"mu": 1.0})
    with pytest.raises(InputError) as err:
        export("neo_hookean", {"mu": 1.0}, "comsol")
    assert str(err.value) == "export: unknown solver 'comsol'; expected one of ansys, abaqus, felupe"
    assert err.value.where == "export"


FELUPE_HEAD = [
    f"# lssa: {{}} hyperelastic constants; {UNITS}",
    "# isochoric part; add the volumetric part with felupe.SolidBodyNearlyIncompressible(umat, field, bulk=...)",
]
TT = "umat = felupe.constitution.tensortrax.Hyperelastic(felupe.constitution.tensortrax.models.hyperelastic"
NEEDS_TT = "# felupe's built-in model; needs felupe and tensortrax (pip install felupe tensortrax)"


def test_felupe_source_exact_text(monkeypatch):
    # where felupe's tensortrax models import (felupe 11): the same text on every felupe that has them
    monkeypatch.setattr("lssa.felupe_compat.tensortrax_models_work", lambda: True)
    head = lambda name: [FELUPE_HEAD[0].format(name), FELUPE_HEAD[1]]  # noqa: E731
    assert felupe_source("neo_hookean", {"mu": 0.5706}).splitlines() == head("neo_hookean") + [
        "# felupe's built-in model; needs felupe only",
        "import felupe",
        "umat = felupe.NeoHooke(mu=0.5706)",
    ]
    assert felupe_source("mooney_rivlin_2", {"C10": 0.2, "C01": 0.05}).splitlines() == head(
        "mooney_rivlin_2"
    ) + [NEEDS_TT, "import felupe", f"{TT}.mooney_rivlin, C10=0.2, C01=0.05)"]
    assert felupe_source("yeoh_3", CASES["yeoh_3"]).splitlines()[2:] == [
        NEEDS_TT,
        "import felupe",
        f"{TT}.yeoh, C10=0.19, C20=-0.0017, C30=4.4e-05)",
    ]
    assert (
        felupe_source("arruda_boyce", CASES["arruda_boyce"]).splitlines()[4]
        == f"{TT}.arruda_boyce, C1=0.33, limit=5.3)"
    )
    # felupe's ogden: W = sum 2 mu_p/alpha_p^2 (...) (Abaqus's): 0.63 * 1.3/2 = 0.4095, 0.0012 * 5/2 = 0.003,
    # -0.01 * -2/2 = 0.01
    line = felupe_source("ogden_3", OGDEN).splitlines()[4]
    assert line.startswith(f"{TT}.ogden, mu=[") and line.endswith("], alpha=[1.3, 5.0, -2.0])")
    mu = [float(v) for v in line.split("mu=[")[1].split("]")[0].split(",")]  # written to the last bit
    assert mu == pytest.approx([0.4095, 0.003, 0.01], rel=1e-15)
    # already in Abaqus's (felupe's) convention: unchanged (alpha 3, where reading it as Ogden's would give 0.6)
    assert (
        felupe_source("ogden_1_abaqus", {"mu1": 0.4, "alpha1": 3.0}).splitlines()[4]
        == f"{TT}.ogden, mu=[0.4], alpha=[3.0])"
    )
    assert felupe_source("gent", CASES["gent"]).splitlines() == [
        "# felupe has no built-in gent model: this code needs lssa (lssa.materials.to_felupe)",
        *head("gent"),
        "from lssa.materials import to_felupe",
        "umat = to_felupe('gent', dict(mu=0.34, Jm=112.0))",
    ]
    assert (
        felupe_source("yeoh_2", {"C10": 0.3, "C20": -0.02}).splitlines()[-1]
        == "umat = to_felupe('yeoh_2', dict(C10=0.3, C20=-0.02))"
    )
    # where they do not (felupe 12.3): lssa's own material, and the first line says why
    monkeypatch.setattr("lssa.felupe_compat.tensortrax_models_work", lambda: False)
    monkeypatch.setattr("lssa.felupe_compat.felupe_version", lambda: "12.3.0")
    assert felupe_source("mooney_rivlin_2", {"C10": 0.2, "C01": 0.05}).splitlines() == [
        "# felupe 12.3.0's own mooney_rivlin_2 (its tensortrax models) does not import here: this code needs lssa "
        "(lssa.materials.to_felupe)",
        *head("mooney_rivlin_2"),
        "from lssa.materials import to_felupe",
        "umat = to_felupe('mooney_rivlin_2', dict(C10=0.2, C01=0.05))",
    ]
    assert (
        felupe_source("neo_hookean", {"mu": 0.5706}).splitlines()[-1] == "umat = felupe.NeoHooke(mu=0.5706)"
    )


@pytest.mark.parametrize(
    "name", ["neo_hookean", "mooney_rivlin_2", "yeoh_3", "arruda_boyce", "ogden_3", "gent"]
)
def test_felupe_source_material_gives_the_closed_form_stress(name):
    # the generated code run: felupe's own built-in model (a peer implementation) on an isochoric
    # homogeneous F gives lssa's closed-form nominal stress, P = (P11 l1 - P33 l3)/l1
    pytest.importorskip("felupe")
    if name != "neo_hookean" and name != "gent":
        pytest.importorskip("tensortrax")
    params = {"mooney_rivlin_2": {"C10": 0.2, "C01": 0.05}}.get(name, CASES.get(name))
    namespace = {}
    exec(felupe_source(name, params), namespace)
    umat = namespace["umat"]
    model = get_model(name)
    for lc in LOADCASES:
        lam = np.array([0.8, 1.4, 2.2])
        l, F = _principal_F(lc, lam)
        P = umat.gradient([F, np.zeros((0, 1, lam.size))])[0][:, :, 0]
        nominal = (P[0, 0] * l[0] - P[2, 2] * l[2]) / l[0]
        # felupe's ogden takes the eigenvalues of C through tensortrax, which perturbs equal ones
        # (uniaxial l2 = l3, equibiaxial l1 = l2) to keep its derivative finite: 3e-7 seen; the
        # invariant models are exact to round-off
        rtol = 1e-6 if name.startswith("ogden") else 1e-10
        np.testing.assert_allclose(nominal, model.stress(lc, lam, **params), rtol=rtol)


# ---------------------------------------------------------------------------------------------
# the felupe material object
# ---------------------------------------------------------------------------------------------
def test_felupe_material_object():
    pytest.importorskip("felupe")
    from lssa.materials import to_felupe

    umat = to_felupe("gent", CASES["gent"])
    assert umat.model is get_model("gent") and umat.kwargs == CASES["gent"]
    # no state variables: felupe sizes them from the last entry of x, an empty array
    assert len(umat.x) == 1 and umat.x[-1].shape == (0,)
    twin = umat.copy()
    assert (
        twin is not umat
        and type(twin) is type(umat)
        and twin.model is umat.model
        and twin.kwargs == umat.kwargs
    )
    # one class for every material (built once)
    assert type(to_felupe("neo_hookean", {"mu": 1.0})) is type(umat) is _felupe_class()
    # felupe's optimize and copy may hold the parameters as 1-element arrays
    F = np.diag([1.3, 0.9, 1 / 1.17])[:, :, None, None]
    arrays = umat.copy()
    arrays.kwargs = {k: np.array([v]) for k, v in CASES["gent"].items()}
    np.testing.assert_array_equal(arrays.gradient([F, None])[0], umat.gradient([F, None])[0])
    np.testing.assert_array_equal(arrays.hessian([F, None])[0], umat.hessian([F, None])[0])


@pytest.mark.parametrize("general", [False, True])
def test_felupe_gradient_returns_the_state_variables(general):
    pytest.importorskip("felupe")
    from lssa.materials import to_felupe

    umat = to_felupe("neo_hookean", {"mu": 0.6})
    F = np.diag([1.2, 1.0, 1 / 1.2])[:, :, None, None] * np.ones((1, 2))
    if general:
        F[0, 2] = 1e-300
    state = np.zeros((0, 1, 2))
    P, out = umat.gradient([F, state])
    assert out is state
    # isochoric neo-Hooke, J = 1: P = mu (F - I1/3 F^-T), I1 = 1.2^2 + 1 + 1/1.2^2
    assert P[0, 0] == pytest.approx(0.6 * (1.2 - (1.44 + 1 + 1 / 1.44) / 3 / 1.2), rel=1e-12)
    assert len(umat.hessian([F, state])) == 1


@pytest.mark.parametrize("where", ["F02", "F20", "F12", "F21"])
def test_felupe_simple_shear_neo_hooke_closed_form(where):
    # simple shear out of the (z, r) plane is not axisymmetric: the general path. neo-Hooke,
    # W = mu/2 (I1bar - 3): P = mu J^(-2/3) (F - I1/3 F^-T), here J = 1 and I1 = 3 + gamma^2
    pytest.importorskip("felupe")
    from lssa.materials import to_felupe

    mu, gamma = 0.6, 0.4
    F = np.eye(3)
    F[int(where[1]), int(where[2])] = gamma
    expected = mu * (F - (3 + gamma**2) / 3 * np.linalg.inv(F).T)
    umat = to_felupe("neo_hookean", {"mu": mu})
    P = umat.gradient([F[:, :, None, None], None])[0][:, :, 0, 0]
    np.testing.assert_allclose(P, expected, rtol=0, atol=1e-14)


@pytest.mark.parametrize("shape", [(5,), (2, 3)])
def test_felupe_any_trailing_shape(shape):
    # felupe passes F as (3, 3, quadrature points, cells); any trailing shape gives each point's value
    pytest.importorskip("felupe")
    from lssa.materials import to_felupe

    umat = to_felupe("mooney_rivlin_5", TPU85A_MR5)
    rng = np.random.default_rng(7)
    for axisymmetric in (False, True):
        F = np.eye(3).reshape(3, 3, *(1,) * len(shape)) + 0.2 * rng.standard_normal((3, 3) + shape)
        if axisymmetric:
            F[:2, 2] = F[2, :2] = 0.0
        P, A = umat.gradient([F, None])[0], umat.hessian([F, None])[0]
        assert P.shape == (3, 3) + shape and A.shape == (3, 3, 3, 3) + shape
        for idx in np.ndindex(*shape):
            one = F[(slice(None), slice(None)) + idx][:, :, None, None]
            np.testing.assert_allclose(
                P[(Ellipsis,) + idx], umat.gradient([one, None])[0][:, :, 0, 0], rtol=1e-12, atol=1e-14
            )
            np.testing.assert_allclose(
                A[(Ellipsis,) + idx], umat.hessian([one, None])[0][..., 0, 0], rtol=1e-12, atol=1e-14
            )


@pytest.mark.parametrize("general", [False, True])
def test_felupe_degenerate_F_gives_nan_without_warnings(general):
    # a collapsed element (a zero stretch: log 0) or a huge one (C overflows): NaN, no
    # RuntimeWarning from numpy (the solver sees the NaN and cuts its step)
    pytest.importorskip("felupe")
    from lssa.materials import to_felupe

    umat = to_felupe("mooney_rivlin_5", TPU85A_MR5)
    F = np.stack(
        [np.diag([0.0, 1.0, 1.0]), np.diag([1e200 if not general else 1e120, 1.0, 1.0]), np.eye(3)], axis=-1
    )[:, :, None]
    if general:
        F[0, 2] = 1e-300
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        P, A = umat.gradient([F, None])[0], umat.hessian([F, None])[0]
    assert np.isnan(np.diag(P[..., 0, 0])).all() and np.isnan(A[..., 0, 0]).any()
    assert not np.isfinite(P[..., 0, 1]).all()
    np.testing.assert_allclose(P[..., 0, 2], 0.0, atol=1e-14)  # the undeformed point is untouched


@pytest.mark.parametrize("general", [False, True])
def test_felupe_tangent_nearly_equal_small_stretches(general):
    # two in-plane stretches 0.1 and 0.1 + 5e-6 (c = 0.01, dc = 1e-6 ~ 5e-5 of c0 + c1) with a
    # hoop stretch of 2: far outside the 1e-6 relative band of the equal-stretch limit, so the
    # spin term is the difference quotient; central differences of P (h = 1e-7: eigh's round-off
    # on C ~ 4e-16 * 4 moves P by ~1e-12, 1e-5 of the entries after dividing by 2h) check it
    pytest.importorskip("felupe")
    from lssa.materials import to_felupe

    umat = to_felupe("ogden_3", OGDEN)
    F = np.diag([0.1, 0.1 + 5e-6, 2.0])[:, :, None, None]
    if general:
        F = F.copy()
        F[0, 2] = 1e-300
    A = umat.hessian([F, None])[0]
    h = 1e-7
    for k in range(3):
        for L in range(3):
            fd = _central_difference(umat, F, k, L, h)
            if not general and (k == 2) != (L == 2):
                continue  # in-plane-hoop shear: not an axisymmetric field's entry
            np.testing.assert_allclose(
                A[:, :, k, L], fd, rtol=1e-5, atol=1e-6 * np.abs(A).max(), err_msg=f"{k}{L}"
            )
