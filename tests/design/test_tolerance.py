"""lssa.design.tolerance and ``lssa tolerance``: Sobol indices on Ishigami, bands and indices by hand."""

from __future__ import annotations

import math
import textwrap

import numpy as np
import pytest
from scipy import stats

import lssa
from lssa.design.tolerance import read_tolerance, sobol, tolerance
from lssa.errors import InputError


def ishigami(x, a=7.0, b=0.1):
    return np.sin(x[0]) + a * np.sin(x[1]) ** 2 + b * x[2] ** 4 * np.sin(x[0])


def test_sobol_indices_of_the_ishigami_function():
    # Ishigami & Homma (1990), a = 7, b = 0.1, x_i ~ U(-π, π): the closed-form indices (Saltelli et
    # al., Global Sensitivity Analysis: The Primer, 2008, §4.8) S1 = 0.314, 0.442, 0.000 and
    # ST = 0.558, 0.442, 0.244. The tolerance 0.02; 2^12 base samples give errors of about
    # 0.005 (measured over seeds 0-2: at most 0.004), and the 95 % bootstrap intervals hold the values.
    r = sobol(ishigami, [stats.uniform(-math.pi, 2 * math.pi)] * 3, 2**12, seed=0)
    s1, st = np.array([0.314, 0.442, 0.000]), np.array([0.558, 0.442, 0.244])
    np.testing.assert_allclose(r.first[0], s1, atol=0.02)
    np.testing.assert_allclose(r.total[0], st, atol=0.02)
    assert np.all((r.first_interval[0, 0] <= s1) & (s1 <= r.first_interval[1, 0]))
    assert np.all((r.total_interval[0, 0] <= st) & (st <= r.total_interval[1, 0]))
    with pytest.raises(InputError, match="must be a power of 2"):
        sobol(ishigami, [stats.uniform(-math.pi, 2 * math.pi)] * 3, 1000)


# The hand sleeve of test_sweep: A(0) = π (225 + 100 cos 30°) = 978.93 mm², A(y) = π (225 + 100 cos θ)
# with sin θ = 0.5 + y/40, stroke 20 mm; FK = 2 y + 10 N.
HAND = """
[geometry]
cap_outer_radius = "25 mm"
cap_inner_radius = "20 mm"
outer_wall_radius = "25 mm"
inner_wall_radius = "20 mm"
fold_length = "10 mm"
fold_angle = "30 deg"
fold_walls = 4

[stiffness]
coefficients = [2.0, 10.0]
"""


@pytest.fixture
def hand(tmp_path):
    path = tmp_path / "hand.toml"
    path.write_text(textwrap.dedent(HAND), encoding="utf-8")
    return lssa.load_actuator(path)


def _spec(tmp_path, scatter: str, analysis: str = "", name="tol.toml"):
    text = f'[scatter]\n{scatter}\n[analysis]\npressure = "100 kPa"\nextension = "10 mm"\n{analysis}\n'
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def area(y):
    return math.pi * (225 + 100 * math.sqrt(1 - (0.5 + y / 40) ** 2))


def test_leakage_alone_shifts_the_curve_by_its_quantiles(hand, tmp_path):
    spec = read_tolerance(
        _spec(
            tmp_path,
            'leakage = { max = "10 kPa" }',
            'extensions = { min = "0 mm", max = "20 mm", points = 5 }\nsamples = 4096\nsobol_samples = 256',
        )
    )
    r = tolerance(hand, spec)
    # F = (P - L) A(y) - FK(y), falling in L ~ U(0, 0.01 MPa): its q-th percentile is where L is at its
    # (100 - q)-th, (1 - q/100) 0.01 MPa. The sample quantile of 4096 uniforms scatters by
    # sqrt(q (1 - q) / n) = 0.0034 of the range at q = 5 %: 4 of those, 0.014 × 0.01 MPa × A.
    for k, y in enumerate(spec.extensions):
        for i, q in enumerate(spec.percentiles):
            expected = (0.1 - (1 - q / 100) * 0.01) * area(y) - (2 * y + 10)
            assert r.band[i, k] == pytest.approx(expected, abs=0.014 * 0.01 * area(y))
        assert r.nominal[k] == pytest.approx(0.1 * area(y) - (2 * y + 10), rel=1e-12)
    assert np.all(r.reach == 1.0)  # all reach 20 mm, the stroke (no geometry scatters)
    # one input: it explains all of every output's variance
    np.testing.assert_allclose(r.sensitivity.first[:2, 0], 1.0, atol=0.02)
    np.testing.assert_allclose(r.sensitivity.total[:2, 0], 1.0, atol=0.02)


def test_indices_of_an_additive_blocked_force(hand, tmp_path):
    # blocked force (P - L) A(0) - s FK(0), additive in L ~ U(0, 0.01 MPa) and s ~ N(1, 0.3): each
    # index is its share of the variance, V_L = A(0)² (0.01)²/12 = 7.986 N², V_s = FK(0)² 0.3² = 9 N²,
    # so S_L = ST_L = 0.470, S_s = ST_s = 0.530. Tolerance 0.03: 2^11 base samples (the Ishigami test's
    # errors at 2^12 were <= 0.005; half the samples, and the indices' own scatter, ~0.01)
    spec = read_tolerance(
        _spec(
            tmp_path,
            '"stiffness.scale" = { sd = 0.3 }\nleakage = { max = "10 kPa" }',
            "sobol_samples = 2048\nsamples = 100",
        )
    )
    r = tolerance(hand, spec)
    v_l, v_s = area(0) ** 2 * 1e-4 / 12, 100 * 0.09
    assert v_l == pytest.approx(7.986, abs=1e-3)
    expected = np.array([v_s, v_l]) / (v_s + v_l)  # the inputs in the spec's order: scale, leakage
    assert r.sensitivity.inputs == ("stiffness.scale", "leakage")
    np.testing.assert_allclose(r.sensitivity.first[0], expected, atol=0.03)
    np.testing.assert_allclose(r.sensitivity.total[0], expected, atol=0.03)


def test_the_paper_example_reads_and_says_its_assumption():
    root = lssa.__file__.rsplit("/src/", 1)[0]
    spec = read_tolerance(root + "/examples/tolerance.toml")
    assert spec.names[-1] == "leakage" and spec.stiffness_exponent == 3.0
    assert spec.scatter[0].width == pytest.approx(0.03)  # "0.03 mm"
    assert spec.scatter[3].width == pytest.approx(math.radians(1))  # "1 deg"
    assert spec.extensions.size == 39 and spec.pressure == pytest.approx(0.125)


@pytest.mark.parametrize(
    "scatter, analysis, message",
    [
        ('"fem.wall_thickness" = { sd = "0.03 mm" }', "", "give [analysis] stiffness_exponent"),
        ('"geometry.fold_angle" = { sd = "1" }', "", "geometry.fold_angle.sd: '1' has no unit"),
        ('"geometry.fold_walls" = { sd = 1 }', "", "a whole number does not scatter"),
        ('"geometry.fold_angle" = { width = "1 deg" }', "", "must be { sd = ... } (normal)"),
        ('leakage = { max = "5 mm" }', "", "leakage.max: expected a pressure"),
        ('leakage = { max = "5 kPa" }', "sobol_samples = 1000", "sobol_samples = 1000: must be a power of 2"),
        ('leakage = { max = "5 kPa" }', "percentiles = [95, 5]", "percentiles = [95, 5]: must be"),
        ('"geometry.fold_angel" = { sd = "1 deg" }', "", "unknown key 'geometry.fold_angel'"),
    ],
)
def test_bad_tolerance_specs_are_one_line(tmp_path, scatter, analysis, message):
    path = _spec(tmp_path, scatter, analysis)
    with pytest.raises(InputError) as info:
        read_tolerance(path)
    assert message in str(info.value) and str(path) in str(info.value) and "\n" not in str(info.value)


def test_cli_tolerance(tmp_path):
    from click.testing import CliRunner

    from lssa.cli import cli

    root = lssa.__file__.rsplit("/src/", 1)[0]
    text = (tmp_path / "x").parent.joinpath("t.toml")
    example = open(root + "/examples/tolerance.toml", encoding="utf-8").read()
    text.write_text(
        example.replace("samples = 4096", "samples = 256").replace(
            "sobol_samples = 1024", "sobol_samples = 128"
        )
    )
    runner = CliRunner()
    bands, indices, figure = tmp_path / "b.csv", tmp_path / "s.csv", tmp_path / "f.png"
    result = runner.invoke(
        cli,
        [
            "tolerance",
            "paper",
            str(text),
            "-o",
            str(bands),
            "--sensitivity",
            str(indices),
            "--plot",
            str(figure),
        ],
    )
    assert result.exit_code == 0, result.stderr
    assert "(t/t0)^3" in result.stdout and "lssa: warning: FK(y) held fixed" in result.stderr
    assert bands.read_text().splitlines()[0].startswith("extension [mm],nominal force [N],P5 force [N]")
    assert "fem.wall_thickness" in indices.read_text() and figure.stat().st_size > 1000
    again = runner.invoke(cli, ["tolerance", "paper", str(text), "-o", str(bands)])
    assert again.exit_code == 2 and "pass --overwrite" in again.stderr
    bad = runner.invoke(cli, ["tolerance", "nosuch", str(text)])
    assert bad.exit_code == 2 and "Traceback" not in bad.stderr
