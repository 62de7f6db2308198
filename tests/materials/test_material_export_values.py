"""The felupe material's tangent against the closed-form neo-Hookean one (mutation tests, issue 26).

The isochoric neo-Hookean energy W = mu/2 (J^(-2/3) I1 - 3) has, for any F, the first Piola stress

    P = mu J^(-2/3) (F - I1/3 F^-T)

and, differentiating with dJ^(-2/3)/dF_kL = -2/3 J^(-2/3) F^-T_kL, dI1/dF_kL = 2 F_kL and
dF^-T_iJ/dF_kL = -F^-T_iL F^-T_kJ, the tangent

    A_iJkL = mu J^(-2/3) [d_ik d_JL - 2/3 (F_iJ G_kL + G_iJ F_kL) + 2/9 I1 G_iJ G_kL + 1/3 I1 G_iL G_kJ]

with G = F^-T. These are typed here from that derivation, not taken from lssa.
"""

from __future__ import annotations

import numpy as np
import pytest

from lssa.materials import to_felupe

export_module = __import__("lssa.materials.exporters", fromlist=["_CLASS"])
MU = 0.5706
AXI = [0, 1, 3, 4, 8]  # F's components 00, 01, 10, 11, 22 of an axisymmetric field, flat i*3 + J


@pytest.fixture(autouse=True)
def _fresh_felupe_class(monkeypatch):
    pytest.importorskip("felupe")
    monkeypatch.setattr(export_module, "_CLASS", None)  # the class body as the code defines it now


def _neo_hooke(F):
    """The closed forms above for one F (3, 3): P (3, 3) and A (3, 3, 3, 3)."""
    J = np.linalg.det(F)
    G = np.linalg.inv(F).T
    I1 = np.sum(F * F)
    s = MU * J ** (-2.0 / 3.0)
    P = s * (F - I1 / 3.0 * G)
    eye = np.eye(3)
    A = s * (
        np.einsum("ik,JL->iJkL", eye, eye)
        - 2.0 / 3.0 * (np.einsum("iJ,kL->iJkL", F, G) + np.einsum("iJ,kL->iJkL", G, F))
        + 2.0 / 9.0 * I1 * np.einsum("iJ,kL->iJkL", G, G)
        + 1.0 / 3.0 * I1 * np.einsum("iL,kJ->iJkL", G, G)
    )
    return P, A


def _rotated_axisymmetric_F():
    """An axisymmetric F whose in-plane block is a rotation times a stretch (the in-plane principal
    directions not the axes): R(0.4) diag(1.3, 0.8) R(0.4)^T, hoop stretch 1.1, J = 1.144."""
    c, s = np.cos(0.4), np.sin(0.4)
    R = np.array([[c, -s], [s, c]])
    F = np.eye(3)
    F[:2, :2] = R @ np.diag([1.3, 0.8]) @ R.T
    F[2, 2] = 1.1
    return F


def test_axisymmetric_stress_then_tangent_at_the_same_f():
    # umat.axisymmetric(f) keeps the principal state of f; the tangent asked next at the same f
    # reuses it (its Hessian h not yet computed: formed then from the kept stretches). Both
    # against the closed forms; 1e-12 relative: a few hundred round-offs of O(1) numbers.
    F = _rotated_axisymmetric_F()
    P_ref, A_ref = _neo_hooke(F)
    f = F.reshape(9)[AXI]
    umat = to_felupe("neo_hookean", {"mu": MU})
    P = umat.axisymmetric(f)
    np.testing.assert_allclose(P, P_ref.reshape(9)[AXI], rtol=1e-12, atol=1e-13)
    A = umat.axisymmetric(f, tangent=True)  # the kept state: its f, its stretches, no h yet
    a_ref = A_ref.reshape(9, 9)[np.ix_(AXI, AXI)]
    np.testing.assert_allclose(A, a_ref, rtol=1e-12, atol=1e-13)
    # once more at the same f (the state now found again), and at a second point with f (5, 2)
    np.testing.assert_allclose(umat.axisymmetric(f, tangent=True), a_ref, rtol=1e-12, atol=1e-13)
    two = np.stack([f, np.array([1.2, 0.0, 0.0, 1.0, 1 / 1.2])], axis=-1)
    P2 = umat.axisymmetric(two)
    P_diag, _ = _neo_hooke(np.diag([1.2, 1.0, 1 / 1.2]))
    np.testing.assert_allclose(P2[:, 0], P_ref.reshape(9)[AXI], rtol=1e-12, atol=1e-13)
    np.testing.assert_allclose(P2[:, 1], P_diag.reshape(9)[AXI], rtol=1e-12, atol=1e-13)


@pytest.mark.parametrize("general", [False, True])
def test_tangent_at_small_distinct_in_plane_stretches(general):
    # in-plane stretches 0.01 and 0.0101 (c = 1e-4 and 1.0201e-4: dc = 2.01e-6, 1 % of c) and a
    # hoop stretch of 2 (c = 4): the in-plane pair is far from equal (the equal-stretch limit is
    # for |dc| < 1e-6 (c0 + c1) = 2e-10), so its spin term is the difference quotient. The
    # closed form above holds for any F; 1e-9 relative to the largest entry: the entries span
    # 1e-1 to 1e4 (G ~ 1/stretch), and the quotient divides round-off of w ~ 1e4 by dc ~ 2e-6.
    F = np.diag([0.01, 0.0101, 2.0])
    P_ref, A_ref = _neo_hooke(F)
    umat = to_felupe("neo_hookean", {"mu": MU})
    x = F[:, :, None, None].copy()
    if general:
        x[0, 2] = 1e-300  # not exactly zero: the general spectral path
    P = umat.gradient([x, None])[0][..., 0, 0]
    A = umat.hessian([x, None])[0][..., 0, 0]
    np.testing.assert_allclose(P, P_ref, rtol=1e-10, atol=1e-10 * np.abs(P_ref).max())
    if not general:  # the in-plane-hoop shear entries are not an axisymmetric field's
        A_ref = A_ref.reshape(9, 9)[np.ix_(AXI, AXI)]
        A = A.reshape(9, 9)[np.ix_(AXI, AXI)]
    np.testing.assert_allclose(A, A_ref, rtol=0, atol=1e-9 * np.abs(A_ref).max())


def test_felupe_source_without_felupe(monkeypatch):
    # felupe not installed (felupe_version() is None, so its tensortrax models cannot import): the
    # first line says so in words, as the documented fallback; the code then builds lssa's material
    from lssa.materials.exporters import felupe_source

    monkeypatch.setattr("lssa.felupe_compat.tensortrax_models_work", lambda: False)
    monkeypatch.setattr("lssa.felupe_compat.felupe_version", lambda: None)
    lines = felupe_source("yeoh_3", {"C10": 0.19, "C20": -0.0017, "C30": 4.4e-5}).splitlines()
    assert lines[0] == (
        "# felupe (not installed)'s own yeoh_3 (its tensortrax models) does not import here: "
        "this code needs lssa (lssa.materials.to_felupe)"
    )
    assert lines[-1] == "umat = to_felupe('yeoh_3', dict(C10=0.19, C20=-0.0017, C30=4.4e-05))"


@pytest.mark.parametrize("tangent", [False, True])
def test_axisymmetric_degenerate_f_gives_nan_without_warnings(tangent):
    # umat.axisymmetric on a collapsed element (a zero stretch: log 0 = -inf, then inf - inf) and
    # a huge one (C = 1e400 overflows): NaN there, no RuntimeWarning from numpy (the solver sees
    # the NaN and cuts its step), as the material's gradient and hessian do; the undeformed point
    # beside them is untouched: P = 0 (neo-Hooke at F = I), A its closed form at I
    import warnings

    f = np.array([[0.0, 1e200, 1.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [1.0, 1.0, 1.0], [1.0, 1.0, 1.0]])
    umat = to_felupe("neo_hookean", {"mu": MU})
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        out = umat.axisymmetric(f, tangent=tangent)
    assert np.isnan(out[..., 0]).any() and np.isnan(out[..., 1]).any()
    _, A_ref = _neo_hooke(np.eye(3))
    ref = A_ref.reshape(9, 9)[np.ix_(AXI, AXI)] if tangent else np.zeros(5)
    np.testing.assert_allclose(out[..., 2], ref, rtol=1e-12, atol=1e-14)
