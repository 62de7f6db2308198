"""The five-component axisymmetric solid and pressure against felupe's own items."""

import felupe as fem
import numpy as np
import pytest

from lssa.fem.pressure import AxisymmetricPressure
from lssa.fem.solid import AxisymmetricSolid
from lssa.materials import TPU85A


def _ring(order):
    """A ring section (z 0..2 mm, r 5..7 mm), Q1 or Q2 cells, slightly distorted."""
    mesh = fem.Rectangle(a=(0.0, 5.0), b=(2.0, 7.0), n=(5, 4))
    mesh.points[:, 0] += 0.05 * np.sin(3.0 * mesh.points[:, 1])  # not a grid of rectangles
    if order == 2:
        mesh = fem.mesh.convert(mesh, order=2, calc_midfaces=True)
        return mesh, fem.RegionBiQuadraticQuad(mesh)
    return mesh, fem.RegionQuad(mesh)


MATERIALS = {
    "lssa MR5 (its own five components)": lambda: TPU85A.to_felupe(),
    "felupe NeoHooke (sliced full response)": lambda: fem.NeoHooke(mu=1.5),
}


@pytest.mark.parametrize("order", [1, 2], ids=["Q1", "Q2"])
@pytest.mark.parametrize("material", list(MATERIALS), ids=["lssa", "felupe"])
def test_same_state_vector_and_matrix_as_felupe(order, material):
    # The same equations as felupe's SolidBodyNearlyIncompressible, integrated on five components:
    # after the same two displacement updates (the volume ratio is linearized about the last
    # evaluated state) the condensed J and p, the residual and the tangent agree to round-off.
    # 1e-12 relative: the sums run in another order; a wrong term (the hoop N/R, a missing
    # p ∂²J/∂F∂F entry, a swapped component) is off by far more than 1e-3.
    mesh, region = _ring(order)
    rng = np.random.default_rng(7)
    solids = []
    for make in (fem.SolidBodyNearlyIncompressible, AxisymmetricSolid):
        field = fem.FieldContainer([fem.FieldAxisymmetric(region, dim=2)])
        solids.append((make(MATERIALS[material](), field, bulk=400.0), field))
    for step in range(2):
        du = 0.02 * rng.standard_normal(solids[0][1][0].values.shape)
        results = []
        for solid, field in solids:
            field[0].values += du
            r = solid.assemble.vector(field).toarray().ravel()
            K = solid.assemble.matrix()
            results.append((solid.results.state.J.copy(), solid.results.state.p.copy(), r, K))
        (J1, p1, r1, K1), (J2, p2, r2, K2) = results
        assert np.abs(J1 - 1).max() > 1e-3  # a real volume change, not the identity
        np.testing.assert_allclose(J2, J1, rtol=1e-12)
        np.testing.assert_allclose(p2, p1, rtol=1e-10, atol=1e-12 * np.abs(p1).max())
        assert np.abs(r2 - r1).max() <= 1e-12 * np.abs(r1).max()
        assert abs(K2 - K1).max() <= 1e-12 * abs(K1).max()


def test_checkpoint_and_restore_are_felupes():
    # felupe's checkpoint/restore of the condensed state carry over (the relaxation relies on it)
    mesh, region = _ring(1)
    field = fem.FieldContainer([fem.FieldAxisymmetric(region, dim=2)])
    solid = AxisymmetricSolid(fem.NeoHooke(mu=1.0), field, bulk=100.0)
    saved = solid.checkpoint()
    r0 = solid.assemble.vector(field).toarray().ravel()
    field[0].values += 0.1
    solid.assemble.vector(field)
    solid.restore(saved)
    np.testing.assert_array_equal(field[0].values, 0.0)
    np.testing.assert_allclose(solid.assemble.vector(field).toarray().ravel(), r0, atol=1e-14)


@pytest.mark.parametrize("order", [1, 2], ids=["Q1", "Q2"])
def test_deformation_gradient_and_restore_are_felupes_to_the_bit(order):
    # The solid forms F itself (felupe's contractions without its padded copies) and restores a
    # checkpoint without felupe's full 3x3 evaluation of the material: F is felupe's bit for bit,
    # and after a restore the state, residual and tangent are those of felupe's own restore (the
    # cut-backs and the relaxation restore checkpoints; exact equality: the same operations).
    mesh, region = _ring(order)
    rng = np.random.default_rng(11)
    field = fem.FieldContainer([fem.FieldAxisymmetric(region, dim=2)])
    solid = AxisymmetricSolid(TPU85A.to_felupe(), field, bulk=400.0)
    field[0].values += 0.05 * rng.standard_normal(field[0].values.shape)
    np.testing.assert_array_equal(solid._deformation_gradient(field)[0], field.extract()[0])
    solid.assemble.vector(field)
    saved = solid.checkpoint()
    field[0].values += 0.03 * rng.standard_normal(field[0].values.shape)
    solid.assemble.vector(field)
    solid.assemble.matrix()
    after = []
    for restore in (solid.restore, lambda c: fem.SolidBodyNearlyIncompressible.restore(solid, c)):
        restore(saved)
        state = solid.results.state
        after.append(
            (
                state.F[0].copy(),
                state.J.copy(),
                state.p.copy(),
                solid.assemble.vector(field).toarray(),
                solid.assemble.matrix().toarray(),
            )
        )
    for mine, felupes in zip(*after):
        np.testing.assert_array_equal(mine, felupes)


def test_the_material_state_kept_between_stress_and_tangent_is_never_stale():
    # The umat keeps the principal state of the last F (the solid asks for the stress, then the
    # tangent, at the same F): each answer equals a fresh material's, whatever came before it
    rng = np.random.default_rng(5)
    umat = TPU85A.to_felupe()
    shape = (5, 4, 6)
    fs = [np.eye(3).reshape(9, 1, 1)[[0, 1, 3, 4, 8]] + 0.1 * rng.standard_normal(shape) for _ in range(2)]
    for f, tangent in (
        (fs[0], False),
        (fs[0], True),
        (fs[0], False),
        (fs[1], True),
        (fs[1], False),
        (fs[0], True),
    ):
        np.testing.assert_array_equal(
            umat.axisymmetric(f, tangent=tangent), TPU85A.to_felupe().axisymmetric(f, tangent=tangent)
        )


@pytest.mark.parametrize("order", [1, 2], ids=["Q1", "Q2"])
def test_same_follower_pressure_vector_and_matrix_as_felupe(order):
    # felupe's SolidBodyPressure (δW = -p ∫ δu · J F⁻ᵀ N dA on the revolved deformed surface) and
    # the five-component one, on two faces of a distorted ring moved at random: the same vector
    # and the same (unsymmetric) tangent to round-off (1e-12 relative; a wrong cofactor entry or a
    # missing hoop term is off by far more)
    mesh, _ = _ring(order)
    boundary = fem.RegionBiQuadraticQuadBoundary if order == 2 else fem.RegionQuadBoundary
    # the bore and the distorted end (z = 2 ± 0.05 mm; the cells before it end at 1.5 ± 0.05): both normals
    faces = np.isclose(mesh.points[:, 1], 5.0) | (mesh.points[:, 0] > 1.9)
    u = 0.05 * np.random.default_rng(2).standard_normal((mesh.npoints, 2))
    results = []
    for make in (fem.SolidBodyPressure, AxisymmetricPressure):
        field = fem.FieldContainer([fem.FieldAxisymmetric(boundary(mesh, mask=faces, ensure_3d=True), dim=2)])
        item = make(field)
        item.update(0.3)
        field[0].values[:] = u
        results.append(
            (
                item.assemble.vector(field).toarray().ravel(),
                item.assemble.matrix().toarray(),
                item.assemble.multiplier,
            )
        )
    (r1, K1, m1), (r2, K2, m2) = results
    assert m1 == m2 == -1.0
    assert np.count_nonzero(r1) > 2 * np.count_nonzero(
        np.isclose(mesh.points[:, 1], 5.0)
    )  # the end face is loaded too
    assert np.abs(K1 - K1.T).max() > 1e-3 * np.abs(K1).max()  # a follower load: not symmetric here
    assert np.abs(r2 - r1).max() <= 1e-12 * np.abs(r1).max()
    assert np.abs(K2 - K1).max() <= 1e-12 * np.abs(K1).max()
