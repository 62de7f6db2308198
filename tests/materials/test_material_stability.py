"""Drucker stability: Table 1's MR5 ranges, checked against an independent finite-difference Hessian."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq

from lssa.materials import TPU85A_MR5, drucker_stable, drucker_tangent, stability_report, stable_ranges


def _mr5_energy(e1, e2, C=TPU85A_MR5):
    """W of the 5-parameter Mooney-Rivlin model as a function of two log strains (e3 = -e1 - e2)."""
    l1, l2, l3 = np.exp(e1), np.exp(e2), np.exp(-e1 - e2)
    x = l1**2 + l2**2 + l3**2 - 3
    y = (l1 * l2) ** 2 + (l2 * l3) ** 2 + (l3 * l1) ** 2 - 3
    return C["C10"] * x + C["C01"] * y + C["C20"] * x**2 + C["C11"] * x * y + C["C02"] * y**2


def _fd_min_eigenvalue(e1, e2, h=1e-4):
    """Smaller eigenvalue of the finite-difference Hessian of W(e1, e2) (Drucker: > 0 is stable)."""
    W = _mr5_energy
    H11 = (W(e1 + h, e2) - 2 * W(e1, e2) + W(e1 - h, e2)) / h**2
    H22 = (W(e1, e2 + h) - 2 * W(e1, e2) + W(e1, e2 - h)) / h**2
    H12 = (W(e1 + h, e2 + h) - W(e1 + h, e2 - h) - W(e1 - h, e2 + h) + W(e1 - h, e2 - h)) / (4 * h * h)
    return np.linalg.eigvalsh(np.array([[H11, H12], [H12, H22]]))[0]


def test_table1_equibiaxial_limit():
    # known fact (issue 4 brief): Table 1's MR5 is Drucker-unstable in equibiaxial stretch above ~1.275.
    # Independent: bisection of the smaller eigenvalue of a finite-difference Hessian of W.
    edge = brentq(lambda lam: _fd_min_eigenvalue(np.log(lam), np.log(lam)), 1.1, 1.5, xtol=1e-10)
    assert edge == pytest.approx(1.275, abs=5e-4)
    ((lo, hi),) = stable_ranges("mooney_rivlin_5", TPU85A_MR5, "equibiaxial")
    assert hi == pytest.approx(edge, abs=1e-5)  # FD Hessian error ~1e-7 relative, bisection 1e-10
    assert drucker_stable("mooney_rivlin_5", TPU85A_MR5, "equibiaxial", [1.27, 1.28]).tolist() == [
        True,
        False,
    ]


def test_table1_uniaxial_compression_limit():
    # known fact: unstable in uniaxial compression below ~0.615 (the same state as equibiaxial 1.275:
    # 0.615^-1/2 = 1.275)
    edge = brentq(lambda lam: _fd_min_eigenvalue(np.log(lam), -0.5 * np.log(lam)), 0.5, 0.8, xtol=1e-10)
    assert edge == pytest.approx(0.615, abs=5e-4)
    ((lo, hi),) = stable_ranges("mooney_rivlin_5", TPU85A_MR5, "uniaxial")
    assert lo == pytest.approx(edge, abs=1e-5) and hi == 10.0
    assert lo == pytest.approx(
        stable_ranges("mooney_rivlin_5", TPU85A_MR5, "equibiaxial")[0][1] ** -2, rel=1e-8
    )


def test_tangent_matches_finite_differences():
    for lc, (f1, f2) in {"uniaxial": (1, -0.5), "equibiaxial": (1, 1), "planar": (1, 0)}.items():
        for lam in (0.7, 1.0, 1.3, 3.0):
            e1, e2 = f1 * np.log(lam), f2 * np.log(lam)
            D = drucker_tangent("mooney_rivlin_5", TPU85A_MR5, lc, lam)
            # central second differences, h = 1e-4: truncation ~h^2 W'''' ~ 1e-4 relative at lambda = 3
            assert np.linalg.eigvalsh(D)[0] == pytest.approx(_fd_min_eigenvalue(e1, e2), rel=1e-4, abs=1e-5)


def test_report_of_table1():
    report = stability_report("mooney_rivlin_5", TPU85A_MR5)
    assert not report.stable_everywhere
    assert report.summary("uniaxial") == "0.6149-10"
    assert report.unstable_ranges("uniaxial") == [(0.1, pytest.approx(0.61485, abs=1e-4))]
    # planar (pure shear): stable only from about 0.577 to 1.734 (and beyond 6.6): symmetric in lambda <-> 1/lambda
    lo, hi = report.ranges["planar"][1]
    assert lo * hi == pytest.approx(1.0, rel=1e-8)
    assert "equibiaxial  stable 0.1419-1.275" in str(report)


def test_stable_models():
    assert stability_report("neo_hookean", {"mu": 0.5}).stable_everywhere
    # Gent beyond its locking limit is not stable (undefined)
    report = stability_report("gent", {"mu": 0.3, "Jm": 20.0})
    assert report.ranges["uniaxial"][0][1] < 10
