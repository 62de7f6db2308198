"""ISO 6358 flow: choked and subsonic values by hand, smoothness, catalogue conversions."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lssa.dynamics import Valve, conductance, flow_function, mass_flow
from lssa.dynamics.valve import ANR_DENSITY, KV_PER_CV, LAMINAR_RATIO, _laminar_coefficients, flow_scalar
from lssa.errors import InputError


def test_choked_flow_by_hand():
    # ISO 6358-1 Eq. (1): qm = C ρ0 p1 √(T0/T1). C = 1.5 dm3/(s bar) at p1 = 6 bar abs, T1 = T0:
    # 1.5 × 6 = 9 ANR litres/s × 1.185 g/l = 10.665 g/s. At T1 = 60 °C: × √(293.15/333.15).
    v = Valve(conductance("1.5 dm3/(s*bar)"), 0.3)
    assert v.mass_flow(0.6, 0.1) * 1e6 == pytest.approx(10.665, rel=1e-12)
    assert v.mass_flow(0.6, 0.1, temperature=333.15) * 1e6 == pytest.approx(
        10.665 * math.sqrt(293.15 / 333.15), rel=1e-12
    )


def test_subsonic_flow_by_hand():
    # ISO 6358-1 Eq. (2) with b = 0.3, m = 0.5 at p2/p1 = 0.65: x = 0.35/0.7 = 0.5, ψ = √0.75.
    # m = 0.6 (a catalogue's index): ψ = 0.75^0.6.
    assert float(flow_function(0.65, 0.3)) == pytest.approx(math.sqrt(0.75), rel=1e-12)
    assert float(flow_function(0.65, 0.3, 0.6)) == pytest.approx(0.75**0.6, rel=1e-12)


def test_reverse_flow_is_the_mirror():
    q = mass_flow(0.2, 0.5, 1e7, 0.4)
    assert float(q) == pytest.approx(-float(mass_flow(0.5, 0.2, 1e7, 0.4)), rel=1e-14)


@settings(max_examples=60, deadline=None)
@given(b=st.floats(0.05, 0.9), m=st.floats(0.3, 1.0))
def test_flow_and_slope_are_continuous_at_b_and_at_the_laminar_join(b, m):
    # One-sided difference quotients on both sides of each join must agree: value to O(h) and
    # slope to O(h) relative to the slope's size (the branches are smooth on each side).
    h = 1e-7
    for r in (b, LAMINAR_RATIO):
        left, mid, right = (float(flow_function(x, b, m)) for x in (r - h, r, r + h))
        assert abs(right - left) < 1e-4 * max(1.0, abs(mid))  # continuous
        slope_left = (mid - left) / h
        slope_right = (right - mid) / h
        scale = max(1.0, abs(slope_left), abs(slope_right))
        assert abs(slope_left - slope_right) < 1e-3 * scale, (r, slope_left, slope_right)


@settings(max_examples=40, deadline=None)
@given(b=st.floats(0.05, 0.9), m=st.floats(0.3, 1.0), r=st.floats(0.0, 1.0))
def test_flow_function_bounds_and_monotone(b, m, r):
    psi = float(flow_function(r, b, m))
    assert 0.0 <= psi <= 1.0
    assert float(flow_function(min(r + 1e-3, 1.0), b, m)) <= psi + 1e-12


def test_laminar_branch_is_linear_in_the_pressure_drop_at_zero():
    # At Δp → 0 the flow is ∝ Δp: ψ(1 - s)/s tends to the laminar slope α.
    alpha, _ = _laminar_coefficients(0.3, 0.5, LAMINAR_RATIO)
    assert float(flow_function(1 - 1e-9, 0.3)) / 1e-9 == pytest.approx(alpha, rel=1e-6)


def test_scalar_path_matches_vector_path():
    a, b = _laminar_coefficients(0.3, 0.5, LAMINAR_RATIO)
    for p2 in (0.05, 0.25, 0.4, 0.4995, 0.5, 0.6):
        assert flow_scalar(0.5, p2, 1e7, 0.3, 0.5, 300.0, a, b, LAMINAR_RATIO) == pytest.approx(
            float(mass_flow(0.5, p2, 1e7, 0.3, 0.5, 300.0)), rel=1e-13, abs=1e-30
        )


def test_kv_per_cv_is_the_standard_factor():
    # IEC 60534-1: Kv = 0.865 Cv (from 1 US gal/min = 0.2271 m³/h and 1 psi = 0.06895 bar).
    assert KV_PER_CV == pytest.approx(0.865, abs=5e-4)
    # The same valve from its Cv or from its Kv gives the same C.
    assert Valve.from_kv(0.865).conductance == pytest.approx(Valve.from_cv(1.0).conductance, rel=1e-3)
    # Catalogue rule C ≈ 4 Cv [dm³/(s·bar)].
    assert Valve.from_cv(0.5).conductance_dm3_s_bar == pytest.approx(2.0)


def test_orifice_conductance_is_one_fifth_per_square_millimetre():
    # Choked nozzle: C = Cd A √γ (2/(γ+1))^3 / (ρ0 √(R T0)), γ = 1.4: 0.6847 / (1.185 × 290.08)
    # = 1.992e-9 m³/(s·Pa) per m² ... = 0.1992 dm³/(s·bar) per mm² of Cd A; JIS B 8390 quotes
    # S = 5.0 C (S the effective area in mm²), i.e. 0.200: agreement to 0.5 %.
    d = 2.0 * math.sqrt(1.0 / math.pi)  # 1 mm² of area
    assert Valve.from_orifice(d, 1.0).conductance_dm3_s_bar == pytest.approx(0.1992, rel=1e-3)
    assert Valve.from_orifice(d, 1.0).conductance_dm3_s_bar == pytest.approx(0.2, rel=5e-3)
    assert Valve.from_orifice(d, 1.0).critical_ratio == pytest.approx(0.5283, abs=1e-4)


def test_anr_density():
    # ISO 8778: ρ0 = 1.185 kg/m³ = 1.185e-12 t/mm³.
    assert ANR_DENSITY == pytest.approx(1.185e-12)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"conductance": -1.0, "critical_ratio": 0.3}, "must not be negative"),
        ({"conductance": 1e7, "critical_ratio": 1.0}, r"b = 1: must be in \(0, 1\)"),
        ({"conductance": 1e7, "critical_ratio": 0.0}, r"must be in \(0, 1\)"),
        ({"conductance": 1e7, "critical_ratio": 0.3, "subsonic_index": 0.0}, "subsonic index"),
    ],
)
def test_bad_valves_are_refused(kwargs, match):
    with pytest.raises(InputError, match=match):
        Valve(**kwargs)


def test_conductance_units():
    assert conductance("1.5 l/(s*bar)") == pytest.approx(1.5e7)
    assert conductance("15 l/(s*MPa)") == pytest.approx(1.5e7)
    with pytest.raises(InputError, match="not a sonic conductance"):
        conductance("3 mm")
    with pytest.raises(InputError, match="must not be negative"):
        conductance("-1 dm3/(s*bar)")


def test_smc_catalogue_worked_example():
    # SMC's solenoid-valve catalogues ("Solenoid Valves Flow Characteristics", front matter, after
    # ISO 6358:1989 / JIS B 8390): C = 2 dm³/(s·bar), b = 0.3, P1 = 0.4 MPa and P2 = 0.3 MPa gauge
    # (absolute = gauge + 0.1 MPa there), 20 °C: maximum flow 600 dm³/min (ANR); at the pressure
    # ratio 0.8 the flow ratio read off their graph is 0.7, so 420 dm³/min (ANR). The graph is
    # read to about 1 %.
    v = Valve(conductance("2 dm3/(s*bar)"), 0.3)
    per_minute = 60.0 / ANR_DENSITY / 1e6  # t/s -> dm³/min ANR
    assert v.mass_flow(0.5, 0.0) * per_minute == pytest.approx(600.0, rel=1e-12)
    assert v.mass_flow(0.5, 0.4) * per_minute == pytest.approx(420.0, rel=1e-2)
