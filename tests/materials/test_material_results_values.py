"""material_identifiability: the scale each parameter is judged against (mutation tests, issue 26).

The criterion (lssa.identifiability) flags a parameter as not identifiable when its standard error is
more than 10 times its value and 10 times its scale; the scale of a modulus is the fit's initial
shear modulus (Ogden, Ogden's convention: mu0 = 1/2 sum mu_p alpha_p), that of an exponent is 1.
"""

from __future__ import annotations

import warnings

from lssa.materials.results import material_identifiability


def test_scales_of_a_modulus_and_an_exponent():
    # ogden_1 with mu1 = 0.6, alpha1 = 0.5: mu0 = 0.5 * 0.6 * 0.5 = 0.15 MPa is mu1's scale; alpha1's
    # is 1. alpha1 = 0.5 +- 4: 4 < 10 * 0.5, not large; 4 > 0.5, so "not significant", and its
    # reason names 4 / 1 = 4 times the order of an exponent (1). mu1 = 0.6 +- 0.01: identified.
    r = material_identifiability("ogden_1", {"mu1": 0.6, "alpha1": 0.5}, {"mu1": 0.01, "alpha1": 4.0})
    assert r["mu1"].scale == 0.15 and r["alpha1"].scale == 1.0
    assert r.verdicts == {"mu1": "identified", "alpha1": "not significant"}
    assert r["alpha1"].reason == (
        "0.5 ± 4: the standard error exceeds the value (indistinguishable from zero), "
        "but only 4 times the order of an exponent (1)"
    )
    # alpha1 = 0.5 +- 12: 12 > 10 * 0.5 and 12 > 10 * 1: not identifiable (against a scale of 2, or
    # of mu0 = 0.15 for 4, the verdicts above and here would differ)
    r = material_identifiability("ogden_1", {"mu1": 0.6, "alpha1": 0.5}, {"mu1": 0.01, "alpha1": 12.0})
    assert r.verdicts["alpha1"] == "not identifiable"
    # mu1 = 0.6 +- 7 MPa: 7 > 10 * 0.6 and 7 > 10 * 0.15: not identifiable; the reason in the
    # modulus' unit and against its scale: 7 / 0.6 = 11.7 times the value, 7 / 0.15 = 46.7 times mu0
    r = material_identifiability("ogden_1", {"mu1": 0.6, "alpha1": 0.5}, {"mu1": 7.0, "alpha1": 0.01})
    assert r["mu1"].reason == (
        "0.6 ± 7 MPa: the standard error is 11.7 times the value and 46.7 times "
        "the fit's initial shear modulus (0.15 MPa)"
    )


def test_a_modulus_without_a_finite_initial_shear_modulus():
    # a fit that ended at a non-finite constant: its initial shear modulus cannot be formed (the
    # model refuses NaN), so the moduli have no scale (NaN) and only the relative test applies:
    # mu1 = NaN +- 1 is not large (1 > 10 * NaN is false), alpha1 = 10 +- 1 is identified
    r = material_identifiability(
        "ogden_1", {"mu1": float("nan"), "alpha1": 10.0}, {"mu1": 1.0, "alpha1": 1.0}
    )
    assert r["mu1"].scale != r["mu1"].scale  # NaN
    assert r["alpha1"].scale == 1.0 and r.verdicts["alpha1"] == "identified"


def test_an_overflowing_initial_shear_modulus_warns_nothing():
    # mu1 = 1e308, alpha1 = 10: 1/2 mu1 alpha1 = 5e308 overflows to inf, silently (no RuntimeWarning);
    # an infinite scale is not a positive finite number, so again only the relative test applies
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        r = material_identifiability("ogden_1", {"mu1": 1e308, "alpha1": 10.0}, {"mu1": 1.0, "alpha1": 1.0})
    assert r["mu1"].scale == float("inf")
    assert r.verdicts == {"mu1": "identified", "alpha1": "identified"}


def test_the_correlation_is_passed_on():
    # mu1 = 0.6 +- 0.01 and alpha1 = 0.5 +- 0.01 are each well determined, but correlated at 0.995
    # (above the criterion's 0.99): the data fix only a combination, both not identifiable
    r = material_identifiability(
        "ogden_1",
        {"mu1": 0.6, "alpha1": 0.5},
        {"mu1": 0.01, "alpha1": 0.01},
        correlation=[[1.0, 0.995], [0.995, 1.0]],
    )
    assert r.verdicts == {"mu1": "not identifiable", "alpha1": "not identifiable"}
    assert r["mu1"].reason == "correlated with alpha1 at +0.9950: the data determine only a combination"
