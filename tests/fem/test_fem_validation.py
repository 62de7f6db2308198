"""Validation of the FE path against closed forms (issue 5, item 5)."""

import math

import felupe as fem
import numpy as np
import pytest

from lssa.fem.material import felupe_material
from lssa.fem.pressure import AxisymmetricPressure
from lssa.fem.solid import AxisymmetricSolid
from lssa.materials import TPU85A_MR5, Material


def _tube(inner, outer, length, n_radial, umat, bulk, solid=fem.SolidBodyNearlyIncompressible):
    mesh = fem.Rectangle(a=(0.0, inner), b=(length, outer), n=(2, n_radial + 1))
    u = fem.FieldAxisymmetric(fem.RegionQuad(mesh), dim=2)
    field = fem.FieldContainer([u])
    solid = solid(umat, field, bulk=bulk)
    return mesh, u, field, solid


@pytest.mark.parametrize(
    "solid, load",
    [(fem.SolidBodyNearlyIncompressible, fem.SolidBodyPressure), (AxisymmetricSolid, AxisymmetricPressure)],
    ids=["felupe", "lssa five-component"],
)
def test_thick_walled_tube_plane_strain_internal_pressure(solid, load):
    # Closed form for an incompressible neo-Hookean tube in plane strain (e.g. Ogden, Non-linear
    # Elastic Deformations, §5.3): p = (μ/2)[ln(λa²/λb²) + λb⁻² - λa⁻²],
    # λb² = 1 + (A/B)²(λa² - 1). The limit pressure for B/A = 2 is μ ln 2 ≈ 0.69 μ; p = 0.5 μ
    # inflates the bore by ≈ 69 %. Tolerance 0.1 % (the issue's): compressibility with K = 5000 μ
    # and Q1/P0 discretisation with 8 radial elements are both below 2e-4 here.
    A, B, mu, p = 1.0, 2.0, 1.0, 0.5
    mesh, u, field, solid = _tube(A, B, 0.1, 8, fem.NeoHooke(mu=mu), 5000 * mu, solid)
    boundaries = {"plane_strain": fem.Boundary(u, mask=np.ones(mesh.npoints, bool), skip=(0, 1))}
    inner = fem.RegionQuadBoundary(mesh, mask=np.isclose(mesh.points[:, 1], A), ensure_3d=True)
    pressure = load(fem.FieldContainer([fem.FieldAxisymmetric(inner, dim=2)]))
    step = fem.Step(
        [solid, pressure], ramp={pressure: fem.math.linsteps([0, p], num=8)}, boundaries=boundaries
    )
    fem.Job([step], plugins=[fem.CutbackPlugin()]).evaluate(verbose=0)
    i = np.argmin(mesh.points[:, 1])
    la = (A + u.values[i, 1]) / A
    assert la > 1.5  # a large deformation, not a linear check
    lb2 = 1 + (A / B) ** 2 * (la**2 - 1)
    closed = mu / 2 * (math.log(la**2 / lb2) + 1 / lb2 - 1 / la**2)
    assert closed == pytest.approx(p, rel=1e-3)


def _uniaxial_closed_form(model, parameters, lam):
    """Nominal uniaxial stress of an incompressible invariant model. [MPa]"""
    if model == "neo_hooke":
        return parameters["mu"] * (lam - lam**-2)
    c = parameters
    I1, I2 = lam**2 + 2 / lam, 2 * lam + lam**-2
    W1 = c["C10"] + 2 * c["C20"] * (I1 - 3) + c["C11"] * (I2 - 3)
    W2 = c["C01"] + c["C11"] * (I1 - 3) + 2 * c["C02"] * (I2 - 3)
    return 2 * (lam - lam**-2) * (W1 + W2 / lam)


@pytest.mark.parametrize(
    "model, parameters",
    [("neo_hooke", {"mu": 1.5}), ("mooney_rivlin_5", TPU85A_MR5)],
    ids=["neo_hooke", "mooney_rivlin_5"],
)
def test_homogeneous_uniaxial_through_fe_and_full_ring_force(model, parameters):
    # A short tube (radii 2..3 mm, 1 mm long) stretched axially, free radially: homogeneous
    # uniaxial tension. felupe's axisymmetric reaction is the full-ring force (2π included), so it
    # equals the nominal stress times the annulus area π(B² - A²). The closed form is the model's
    # incompressible nominal stress; MR5 is Table 1 of the paper with the corrected Eq. 1.
    # Tolerance 0.2 %: compressibility (K = 5000 μ0) and the finite-difference MR5 tangent.
    A, B, L, lam = 2.0, 3.0, 1.0, 1.8
    umat = felupe_material(model, parameters)
    mesh, u, field, solid = _tube(
        A, B, L, 2, umat, 5000 * Material(model, parameters).initial_shear_modulus()
    )
    x = mesh.points[:, 0]
    boundaries = {
        "fixed": fem.Boundary(u, mask=np.isclose(x, 0), skip=(0, 1)),
        "move": fem.Boundary(u, mask=np.isclose(x, L), skip=(0, 1)),
    }
    step = fem.Step(
        [solid],
        ramp={boundaries["move"]: fem.math.linsteps([0, (lam - 1) * L], num=6)},
        boundaries=boundaries,
    )
    job = fem.CharacteristicCurve(
        steps=[step], boundary=boundaries["move"], plugins=[fem.CutbackPlugin()]
    ).evaluate(verbose=0)
    force = job.y[-1][0]
    expected = _uniaxial_closed_form(model, parameters, lam) * math.pi * (B**2 - A**2)
    assert force == pytest.approx(expected, rel=2e-3)
    # without the 2π (a per-radian force) it would be off by 6.28: make sure it is not
    assert abs(force / expected - 1) < 0.01 and abs(force / expected - 1 / (2 * math.pi)) > 0.5


def test_mr5_drucker_limits_of_table1():
    # The issue states Table 1's MR5 is Drucker-unstable in equibiaxial stretch above ≈ 1.275 and
    # in uniaxial compression below ≈ 0.615 (as Abaqus reports for these constants). Our check
    # works on any principal-stretch state; tolerance ±0.005 in stretch, the rounding.
    # The check is the material's own (analytic tangent), the one the FE model flags points with.
    tpu = Material("mooney_rivlin_5", TPU85A_MR5)
    lam = np.linspace(1.0, 1.4, 401)
    flags = ~tpu.drucker_stable_at(np.stack([lam, lam, lam**-2], axis=-1))
    assert lam[flags][0] == pytest.approx(1.275, abs=0.005)
    assert not flags[lam < 1.27].any()
    lam = np.linspace(1.0, 0.5, 501)
    flags = ~tpu.drucker_stable_at(np.stack([lam, lam**-0.5, lam**-0.5], axis=-1))
    assert lam[flags][0] == pytest.approx(0.615, abs=0.005)
    # neo-Hooke is stable everywhere
    nh = Material("neo_hooke", mu=1.0)
    lam = np.linspace(0.3, 5, 50)
    assert nh.drucker_stable_at(np.stack([lam, lam**-0.5, lam**-0.5], axis=-1)).all()
    # a non-isochoric state is made isochoric first: scaling all stretches changes nothing
    lam3 = np.stack([lam, lam**-0.5, lam**-0.5], axis=-1)
    assert (tpu.drucker_stable_at(1.1 * lam3) == tpu.drucker_stable_at(lam3)).all()


def test_initial_shear_modulus_of_mr5_is_2_c10_plus_c01():
    # small-strain limit of any Mooney-Rivlin energy: μ0 = 2 (C10 + C01)
    # and felupe's stress at a small uniaxial stretch agrees: nominal ≈ 3 μ0 ε (ε = 1e-6)
    umat = felupe_material(Material("mooney_rivlin_5", TPU85A_MR5))
    mu0 = Material("mooney_rivlin_5", TPU85A_MR5).initial_shear_modulus()
    assert mu0 == pytest.approx(2 * (TPU85A_MR5["C10"] + TPU85A_MR5["C01"]), rel=1e-12)
    eps = 1e-6
    F = np.zeros((3, 3, 1, 1))
    F[0, 0], F[1, 1], F[2, 2] = 1 + eps, (1 + eps) ** -0.5, (1 + eps) ** -0.5
    P = np.asarray(umat.gradient([F, None])[0])
    nominal = P[0, 0] - P[1, 1] * F[1, 1] / F[0, 0]  # the lateral direction is stress-free
    assert float(nominal.ravel()[0]) / (3 * eps) == pytest.approx(mu0, rel=1e-4)


def _balloon(R=10.0, t=0.2, mu=1.0, n_arc=24, n_thick=2):
    """A quarter meridian of a neo-Hookean spherical shell (pole on the axis, equator symmetric)."""
    from lssa.fem.checks import revolved_volume

    A, B = R - t / 2, R + t / 2
    mesh = fem.Rectangle(a=(A, 0.0), b=(B, math.pi / 2), n=(n_thick + 1, n_arc + 1))
    rad, th = mesh.points[:, 0].copy(), mesh.points[:, 1].copy()
    mesh.points[:, 0], mesh.points[:, 1] = rad * np.cos(th), rad * np.sin(th)  # x = z (axis), y = r
    u = fem.FieldAxisymmetric(fem.RegionQuad(mesh), dim=2)
    field = fem.FieldContainer([u])
    solid = fem.SolidBodyNearlyIncompressible(fem.NeoHooke(mu=mu), field, bulk=5000 * mu)
    inner = np.isclose(rad, A)
    face = fem.RegionQuadBoundary(mesh, mask=inner, ensure_3d=True)
    pressure = fem.SolidBodyPressure(fem.FieldContainer([fem.FieldAxisymmetric(face, dim=2)]))
    boundaries = {
        "pole": fem.Boundary(u, mask=np.isclose(th, 0.0), skip=(1, 0)),
        "equator": fem.Boundary(u, mask=np.isclose(th, math.pi / 2), skip=(0, 1)),
    }
    ids = np.flatnonzero(inner)[np.argsort(th[inner])]

    def volume():  # the half-sphere's cavity: inner surface closed by the axis and the equator
        return revolved_volume(np.vstack([[0.0, 0.0], mesh.points[ids] + u.values[ids]]))

    def inner_stretch():
        return float(np.linalg.norm(mesh.points[ids] + u.values[ids], axis=1).mean() / A)

    return field, solid, pressure, boundaries, volume, inner_stretch, (A, B, R, mu)


def test_thin_neo_hookean_balloon_limit_point_by_volume_control():
    # A spherical neo-Hookean balloon, R = 10 mm, t = 0.2 mm (t/R = 0.02), μ = 1 MPa.
    # Thin-shell closed form (membrane): p = 2μ (t/R)(1/λ - 1/λ⁷), limit point at
    # λ = 7^(1/6) = 1.38309, p_max = 2μ (t/R)(7^(-1/6) - 7^(-7/6)) = 0.024786 MPa.
    # Thick-walled closed form (incompressible, exact; from radial equilibrium with
    # σθ - σr = μ(λ² - λ⁻⁴)): p = 2μ [(1/λb + 1/(4λb⁴)) - (1/λa + 1/(4λa⁴))],
    # λb³ = 1 + (A/B)³(λa³ - 1). Its limit point in the mid-surface stretch
    # λm = (1 + (A/R)³(λa³ - 1))^(1/3) differs from the thin shell's by O((t/R)²) here (the
    # correction is 2e-5 in λm and 2e-5 in p at t/R = 0.02), so the FE must locate
    # 7^(1/6) within 1 % (the tolerance) and the thick-wall limit within 0.2 %.
    # Pressure control cannot pass this point: the chamber volume is prescribed instead
    # (lssa.fem.path), the pressure an unknown.
    from scipy.optimize import minimize_scalar

    from lssa.fem.path import follow_volume

    field, solid, pressure, boundaries, volume, inner_stretch, (A, B, R, mu) = _balloon()
    t = B - A
    V0 = volume()
    stretches, pressures = [], []

    def record(point, K, dof1):
        stretches.append(inner_stretch())
        pressures.append(point.pressure)

    lam = np.concatenate([np.linspace(1.05, 1.30, 6), np.linspace(1.32, 1.50, 10)])
    points, complete, message = follow_volume(
        field, [solid], pressure, boundaries, volume, V0 * lam**3, record=record
    )
    assert complete, message
    la = np.array(stretches)
    p = np.array(pressures)
    lm = (1 + (A / R) ** 3 * (la**3 - 1)) ** (1 / 3)

    def thick(la):
        lb = (1 + (A / B) ** 3 * (la**3 - 1)) ** (1 / 3)
        return 2 * mu * ((1 / lb + 1 / (4 * lb**4)) - (1 / la + 1 / (4 * la**4)))

    # every point on the thick-walled closed form within 0.1 %: Q1/P0 with 24 x 2 elements (the
    # faceted inner surface: its chords are 0.1 % inside the arc, 1 - cos(π/96)), K = 5000 μ
    assert np.allclose(p, thick(la), rtol=1e-3)
    # the pressure rises, passes a maximum and falls: a limit point, passed
    k = int(np.argmax(p))
    assert 0 < k < len(p) - 1 and p[-1] < p[k]
    # locate it: the vertex of the parabola through the three points around the maximum
    c = np.polyfit(lm[k - 1 : k + 2], p[k - 1 : k + 2], 2)
    lm_max, p_max = -c[1] / (2 * c[0]), np.polyval(c, -c[1] / (2 * c[0]))
    exact = minimize_scalar(
        lambda x: -thick(x), bounds=(1.2, 1.6), method="bounded", options={"xatol": 1e-10}
    ).x
    exact_m = (1 + (A / R) ** 3 * (exact**3 - 1)) ** (1 / 3)
    assert lm_max == pytest.approx(7 ** (1 / 6), rel=0.01)
    assert lm_max == pytest.approx(exact_m, rel=2e-3)
    assert p_max == pytest.approx(2 * mu * t / R * (7 ** (-1 / 6) - 7 ** (-7 / 6)), rel=2e-3)


def test_failed_volume_step_leaves_the_last_converged_state():
    # A volume step that cannot converge (two Newton iterations, no cut-back) must leave the
    # model where it was: the displacement and the body's internal cell pressures and volume
    # ratios (which each evaluation updates). Before, only the displacement went back, and a
    # diverged attempt's NaN pressures made every cut-back after it fail as well.
    from lssa.fem.path import follow_volume

    field, solid, pressure, boundaries, volume, inner_stretch, _ = _balloon()
    V0 = volume()
    u0 = field[0].values.copy()
    state0 = solid.checkpoint()
    points, complete, message = follow_volume(
        field, [solid], pressure, boundaries, volume, [1.3**3 * V0], maxiter=2, max_cutbacks=0
    )
    assert not complete and points == [] and "did not converge" in message
    assert np.array_equal(field[0].values, u0)
    for key in ("results.state.p", "results.state.J", "results.state.u"):
        assert np.array_equal(solid.checkpoint()[key], state0[key]), key
    # and from there the same volume is reached as from a fresh model (the balloon's pressure
    # at that volume, to the solver's tolerance)
    again, complete, message = follow_volume(field, [solid], pressure, boundaries, volume, [1.1**3 * V0])
    fresh = _balloon()
    reference, _, _ = follow_volume(fresh[0], [fresh[1]], fresh[2], fresh[3], fresh[4], [1.1**3 * V0])
    assert complete, message
    assert again[-1].pressure == pytest.approx(reference[-1].pressure, rel=1e-9)


def test_a_non_finite_tangent_fails_the_volume_step_before_superlu_sees_it(monkeypatch):
    # A trial state past an overshoot gives NaN stresses: the attempt fails like any other, before
    # SuperLU factorizes the matrix (on such a matrix its BLAS calls printed "parameter number 6 had
    # an illegal value" to the terminal, measured on the paper sleeve under volume control from
    # 175 kPa)
    import scipy.sparse.linalg

    from lssa.fem.path import follow_volume

    field, solid, pressure, boundaries, volume, _, _ = _balloon()
    matrix, factorized = solid.assemble.matrix, []

    def poisoned(*args, **kwargs):
        K = matrix(*args, **kwargs).copy()
        K.data[0] = np.nan
        return K

    def spy(A, *args, **kwargs):
        factorized.append(bool(np.isfinite(A.data).all()))
        return splu(A, *args, **kwargs)

    splu = scipy.sparse.linalg.splu
    monkeypatch.setattr(scipy.sparse.linalg, "splu", spy)
    solid.assemble.matrix = poisoned
    points, complete, message = follow_volume(
        field, [solid], pressure, boundaries, volume, [1.1**3 * volume()], max_cutbacks=1
    )
    assert not complete and points == [] and "did not converge" in message
    assert factorized == []


@pytest.mark.parametrize("design", ["paper", "second"])
def test_reciprocity_blocked_force_per_pressure_is_dv_dy(design):
    # Maxwell-Betti in the linear range: the force at the blocked cap per unit chamber pressure
    # equals the chamber's volume change per unit cap displacement at zero pressure,
    # ∂F/∂P|y=0 = ∂V/∂y|P=0 (both are mixed second derivatives of the same energy). Blocked case
    # at 1 and 2 kPa, linearly extrapolated to P -> 0; dV/dy from the stiffness case at 0, 0.05,
    # 0.1 mm (one-sided second-order difference). Within 1 % (the issue's); the paper design's
    # ties are in both. The second design: n = 8, θ0 = 20°, R3i 15, R2i 24 mm, no ties.
    from lssa import load_actuator
    from lssa.fem import SectionSettings, TieSettings
    from lssa.fem.model import solve_case
    from lssa.model.actuator import Actuator
    from lssa.model.geometry import SleeveGeometry

    paper = load_actuator("paper")
    if design == "paper":
        actuator, ties = paper, None
    else:
        g = SleeveGeometry(24.0, 15.0, 24.0, 15.0, 6.0, math.radians(20), 8)
        actuator, ties = Actuator(g, paper.stiffness, paper.material, "second"), TieSettings(levels="none")
    s = SectionSettings(element_size=1.0)
    blocked = solve_case(actuator, "blocked", pressure=0.002, settings=s, ties=ties, pressure_steps=2)
    stiffness = solve_case(actuator, "stiffness", extension=[0.05, 0.1], settings=s, ties=ties)
    per_pressure = blocked.force[1:] / blocked.pressure[1:]
    dF_dP = 2 * per_pressure[0] - per_pressure[1]
    V = stiffness.chamber_volume
    dV_dy = (-3 * V[0] + 4 * V[1] - V[2]) / (2 * 0.05)
    assert dF_dP == pytest.approx(dV_dy, rel=0.01)
    assert blocked.trusted.all() and stiffness.trusted.all()
