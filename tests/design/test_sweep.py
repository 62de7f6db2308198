"""lssa.design.sweep and ``lssa sweep``: each output against a hand-computed value, the dataset, the command."""

from __future__ import annotations

import json
import math
import textwrap

import numpy as np
import pytest

import lssa
from lssa.design import read_spec
from lssa.design.sweep import ATMOSPHERE, evaluate, read_sweep, run_sweep

pytest.importorskip("pyarrow")

# A sleeve to work out by hand: R1o = R2i = 25, R1i = R3i = 20, S = 10 mm, θ0 = 30°, n = 4, so
# A1 = π (25² - 20²) = 225π mm², the ring 2π S (R2i - R3i) = 100π mm², sin θ = 0.5 + y/40, the
# stroke n S (1 - sin 30°) = 20 mm. FK = 2 y N (y in mm), times stiffness.scale. P = 100 kPa.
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
coefficients = [2.0, 0.0]
"""

SPEC = """
[space]
base = "hand.toml"
stiffness = "fixed"
samples = 300

[vary]
"stiffness.scale" = { min = 0.5, max = 3.0 }

[operating]
pressure = "100 kPa"
extension = "10 mm"
force = "50 N"
points = 50
"""


@pytest.fixture
def space(tmp_path):
    (tmp_path / "hand.toml").write_text(textwrap.dedent(HAND), encoding="utf-8")
    (tmp_path / "spec.toml").write_text(textwrap.dedent(SPEC), encoding="utf-8")
    return read_spec(tmp_path / "spec.toml")


def test_outputs_of_a_design_limited_by_its_stroke(space):
    out = evaluate(space.designs(np.array([[1.0]])))
    # blocked: 0.1 (225π + 100π cos 30°) = 0.1π (225 + 86.6025) = 97.8928 N
    assert out["blocked_force [N]"][0] == pytest.approx(
        0.1 * math.pi * (225 + 100 * math.sqrt(3) / 2), rel=1e-12
    )
    # at the stroke (y = 20, walls straight): 0.1 · 225π - 2·20 = 30.69 N > 0: the stroke stops it
    assert out["limited_by"][0] == 2 and out["extension_limit [mm]"][0] == pytest.approx(20.0, rel=1e-12)
    assert out["geometric_stroke [mm]"][0] == pytest.approx(20.0, rel=1e-12)
    # at 10 mm: sin θ = 0.75, cos θ = 0.661438; F = 0.1π (225 + 66.1438) - 20 = 71.466 N
    assert out["force_at_extension [N]"][0] == pytest.approx(
        0.1 * math.pi * (225 + 100 * math.sqrt(1 - 0.5625)) - 20
    )
    assert out["force_at_extension [N]"][0] == pytest.approx(71.466, abs=1e-3)
    # P for 50 N at 10 mm: (50 + 20) / (π (225 + 66.1438)) = 0.076532 MPa
    assert out["pressure_for_force [kPa]"][0] == pytest.approx(76.532, abs=1e-3)
    # work: 0.1·225π·20 + 0.1·100π·(40/2)[u sqrt(1-u²) + asin u] from 0.5 to 1 - 20² =
    # 450π + 200π (π/2 - 0.5·0.866025 - π/6) - 400 = 1413.717 + 385.903 - 400 = 1399.620 mJ
    g = math.pi / 2 - (0.5 * math.sqrt(0.75) + math.pi / 6)
    assert out["work [mJ]"][0] == pytest.approx(450 * math.pi + 200 * math.pi * g - 400, rel=1e-12)
    assert out["work [mJ]"][0] == pytest.approx(1399.620, abs=1e-3)
    # chamber: n S sin θ [π (25² - 20²) + π S cos θ (25 - 20)]; at rest 20 (225π + 50π·0.866025) =
    # 16857.7 mm³, at the stroke 40 · 225π = 28274.3 mm³
    v0 = 20 * math.pi * (225 + 50 * math.sqrt(0.75))
    v1 = 40 * 225 * math.pi
    assert out["chamber_volume_rest [mm^3]"][0] == pytest.approx(v0, rel=1e-12)
    assert out["chamber_volume_end [mm^3]"][0] == pytest.approx(v1, rel=1e-12)
    # free air: ((P + p_atm) V1 - p_atm V0) / p_atm with p_atm = 101.325 kPa
    assert out["air_per_stroke [mm^3]"][0] == pytest.approx(
        ((0.1 + 0.101325) * v1 - 0.101325 * v0) / 0.101325
    )
    assert ATMOSPHERE == 0.101325


def test_outputs_of_a_design_that_balances(space):
    from scipy.integrate import quad
    from scipy.optimize import brentq

    out = evaluate(space.designs(np.array([[2.5]])))  # FK = 5 y: F(20) = 22.5π - 100 < 0

    def force(y):  # Eq. 14 written out for this design
        return 0.1 * math.pi * (225 + 100 * math.sqrt(1 - (0.5 + y / 40) ** 2)) - 5 * y

    root = brentq(force, 0, 20, xtol=1e-13)
    assert out["limited_by"][0] == 0
    assert out["extension_limit [mm]"][0] == pytest.approx(root, abs=1e-8)  # XTOL = 1e-9 mm
    # the closed-form work against an adaptive quadrature of the force (quad's error ~1e-10)
    assert out["work [mJ]"][0] == pytest.approx(quad(force, 0, root, epsabs=1e-11)[0], abs=1e-7)


def test_a_design_that_does_not_move(tmp_path):
    (tmp_path / "hand.toml").write_text(
        textwrap.dedent(HAND).replace("[2.0, 0.0]", "[2.0, 200.0]"), encoding="utf-8"
    )
    (tmp_path / "spec.toml").write_text(textwrap.dedent(SPEC), encoding="utf-8")
    space = read_spec(tmp_path / "spec.toml")
    out = evaluate(space.designs(np.array([[1.0]])))  # FK(0) = 200 N > the 97.9 N of the pressure
    assert out["limited_by"][0] == 1 and out["extension_limit [mm]"][0] == 0.0
    assert out["blocked_force [N]"][0] == pytest.approx(97.8928 - 200, abs=1e-4)
    assert out["work [mJ]"][0] == 0.0
    # no stroke: the air is the chamber filled to P at rest, (P / p_atm) V0
    v0 = 20 * math.pi * (225 + 50 * math.sqrt(0.75))
    assert out["air_per_stroke [mm^3]"][0] == pytest.approx(0.1 / 0.101325 * v0)


EXAMPLE = lssa.__file__.rsplit("/src/", 1)[0] + "/examples/design-space.toml"


def test_outputs_agree_with_the_models_solvers():
    # the sweep's own bracketing and Illinois steps against lssa's solvers on 2000 designs
    space = read_spec(EXAMPLE)
    designs = space.designs(space.sample(2000))
    out = evaluate(designs)
    ok = designs.valid
    actuator = lssa.Actuator(designs.geometry(), space.base.stiffness)
    limit = actuator.extension_limit(0.125)
    np.testing.assert_allclose(out["extension_limit [mm]"][ok], limit.extension, atol=1e-8)
    names = np.array(["balance", "rest", "stroke", "failed"])
    assert (names[out["limited_by"][ok]] == limit.limited_by).all()
    np.testing.assert_allclose(out["blocked_force [N]"][ok], actuator.blocked_force(0.125).force, rtol=1e-12)
    need = actuator.pressure_for_force(50.0, 20.0).pressure * 1000
    np.testing.assert_allclose(out["pressure_for_force [kPa]"][ok], need, rtol=1e-12)
    np.testing.assert_allclose(
        out["chamber_volume_end [mm^3]"][ok],
        lssa.chamber_volume(limit.extension, designs.geometry()),
        rtol=1e-9,
    )


def test_the_dataset_streams_and_resumes(space, tmp_path):
    out = tmp_path / "sweep.parquet"
    result = run_sweep(space, out, chunk=64)
    assert (result.designs, result.chunks, result.computed) == (300, 5, 5)
    frame = read_sweep(out)
    assert list(frame.columns[:2]) == ["design", "stiffness.scale [-]"]
    assert "work [mJ]" in frame.columns and "pressure_for_force [kPa]" in frame.columns
    assert frame["design"].tolist() == list(range(300))
    # the rows are the spec's sample, in order
    np.testing.assert_array_equal(frame["stiffness.scale [-]"], space.sample(300)[:, 0])
    manifest = json.loads((out / "_lssa_sweep.json").read_text())
    assert manifest["complete"] and "held fixed" in manifest["stiffness"]
    import pyarrow.parquet as pq

    # each part says it too, for whoever reads a part alone
    metadata = pq.read_schema(next(out.glob("part-*.parquet"))).metadata
    assert b"FK(y) held fixed" in metadata[b"lssa.stiffness"]
    # interrupted: one part lost, the manifest not complete -> only that chunk is computed again
    parts = sorted(out.glob("part-*.parquet"))
    times = {p.name: p.stat().st_mtime_ns for p in parts}
    parts[2].unlink()
    manifest["complete"] = False
    (out / "_lssa_sweep.json").write_text(json.dumps(manifest))
    with pytest.raises(lssa.InputError, match="an interrupted sweep"):
        read_sweep(out)
    again = run_sweep(space, out, chunk=64)
    assert (again.computed, again.reused) == (1, 4)
    for p in sorted(out.glob("part-*.parquet")):
        if p.name != parts[2].name:
            assert p.stat().st_mtime_ns == times[p.name]
    assert read_sweep(out).equals(frame)
    # a finished sweep is not replaced without overwrite
    with pytest.raises(lssa.InputError, match="give --overwrite"):
        run_sweep(space, out, chunk=64)


def test_a_sweep_needs_the_stiffness_held_fixed_by_the_spec(tmp_path):
    (tmp_path / "hand.toml").write_text(textwrap.dedent(HAND), encoding="utf-8")
    (tmp_path / "spec.toml").write_text(
        textwrap.dedent(SPEC).replace('stiffness = "fixed"\n', ""), encoding="utf-8"
    )
    space = read_spec(tmp_path / "spec.toml")
    with pytest.raises(lssa.InputError, match='set \\[space\\] stiffness = "fixed"'):
        run_sweep(space, tmp_path / "out.parquet")
    assert not (tmp_path / "out.parquet").exists()


def test_cli_sweep(space, tmp_path):
    from click.testing import CliRunner

    from lssa.cli import cli

    spec = str(tmp_path / "spec.toml")
    out = str(tmp_path / "out.parquet")
    runner = CliRunner()
    result = runner.invoke(cli, ["sweep", spec, "-o", out, "--plot", "stiffness.scale", "work"])
    assert result.exit_code == 0, result.output + result.stderr
    assert "300 designs" in result.stdout and "held fixed" in result.stdout
    assert "lssa: warning: FK(y) held fixed" in result.stderr
    assert (tmp_path / "out-stiffness_scale-work.png").stat().st_size > 1000
    again = runner.invoke(cli, ["sweep", spec, "-o", out])
    assert again.exit_code == 2 and "give --overwrite" in again.stderr and "Traceback" not in again.stderr
    assert runner.invoke(cli, ["sweep", spec, "-o", out, "--overwrite"]).exit_code == 0
    bad = runner.invoke(cli, ["sweep", spec, "-o", str(tmp_path / "b.parquet"), "--plot", "nosuch", "work"])
    assert bad.exit_code == 2 and "no column 'nosuch'" in bad.stderr
    (tmp_path / "bad.toml").write_text(SPEC.replace('"100 kPa"', '"100"'), encoding="utf-8")
    bad = runner.invoke(cli, ["sweep", str(tmp_path / "bad.toml"), "-o", str(tmp_path / "c.parquet")])
    assert bad.exit_code == 2 and bad.stderr.count("\n") == 1 and "pressure: '100' has no unit" in bad.stderr
    assert not (tmp_path / "c.parquet").exists()


def test_without_pyarrow_one_line_names_the_extra(space, tmp_path, monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "pyarrow", None)  # import pyarrow now raises ModuleNotFoundError
    with pytest.raises(lssa.InputError, match=r"needs pyarrow: pip install 'lssa\[design\]'"):
        run_sweep(space, tmp_path / "out.parquet")
    assert not (tmp_path / "out.parquet").exists()


def test_the_design_package_imports_no_heavy_dependency():
    # pyarrow and dask are imported when a sweep writes or a cluster is used, never on import
    import subprocess
    import sys

    code = (
        "import sys, lssa.design, lssa.design.sweep, lssa.design.distributed, lssa.design.tolerance, lssa.cli.design;"
        "print(sorted(m for m in ('pyarrow', 'dask', 'distributed', 'matplotlib') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_an_invalid_design_gets_nan_and_leaves_the_others_alone(tmp_path):
    (tmp_path / "hand.toml").write_text(textwrap.dedent(HAND), encoding="utf-8")
    spec = SPEC.replace(
        '"stiffness.scale" = { min = 0.5, max = 3.0 }',
        '"geometry.inner_wall_radius" = { min = "15 mm", max = "30 mm" }',
    )
    (tmp_path / "spec.toml").write_text(textwrap.dedent(spec), encoding="utf-8")
    space = read_spec(tmp_path / "spec.toml")
    both = evaluate(space.designs(np.array([[20.0], [26.0]])))  # R3i = 26 mm > R2i = 25 mm: no sleeve
    alone = evaluate(space.designs(np.array([[20.0]])))
    assert both["valid"].tolist() == [True, False] and both["feasible"].tolist()[1] is False
    for name, values in alone.items():
        if values.dtype.kind == "f":
            # the same value (or NaN for both: fold_strain needs a wall thickness this sleeve has not)
            assert np.array_equal(values[0], both[name][0], equal_nan=True) and np.isnan(both[name][1]), name
    assert both["limited_by"][1] == 3  # 'failed': nothing was solved
