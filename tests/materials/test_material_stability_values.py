"""Drucker stability at a hand-built state whose tangent is exactly singular (mutation tests, issue 26).

For an Ogden model in Ogden's convention, W = sum mu_p/alpha_p (l1^a_p + l2^a_p + l3^a_p - 3), the
Hessian in log strains is diagonal, h_aa = sum mu_p alpha_p l_a^alpha_p, and the 2 x 2 tangent of
the isochoric energy (direction 3 eliminated) is

    D11 = h11 + h33,  D22 = h22 + h33,  D12 = h33.

Two terms, mu1 = 4.25 with alpha1 = 1 and mu2 = 1.25 with alpha2 = -1, at the stretches (2, 2, 1/4)
(J = 1 exactly, so they are already isochoric):

    h11 = h22 = 4.25 * 2 - 1.25 / 2 = 7.875,   h33 = 4.25 / 4 - 1.25 * 4 = -3.9375,
    D11 = D22 = 3.9375,  D12 = -3.9375:  trace 7.875 > 0,  det = 3.9375^2 - 3.9375^2 = 0.

Every number is a short binary fraction, so the floating-point arithmetic is exact: D is positive
semi-definite but singular (its smaller eigenvalue is 0), which is not Drucker-stable (stability
needs D positive definite, a margin > 0).
"""

from __future__ import annotations

import numpy as np

from lssa.materials import drucker_stable_at

OGDEN = {"mu1": 4.25, "alpha1": 1.0, "mu2": 1.25, "alpha2": -1.0}


def test_drucker_stable_at_a_singular_tangent_is_false():
    lam = np.array([[2.0, 2.0, 0.25], [1.0, 1.0, 1.0]])
    # at (1, 1, 1): h_aa = 4.25 - 1.25 = 3 for each a, D11 = D22 = 6, D12 = 3: det 27 > 0, stable
    assert drucker_stable_at("ogden_2", OGDEN, lam).tolist() == [False, True]
