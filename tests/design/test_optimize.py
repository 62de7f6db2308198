"""lssa.design.optimize and ``lssa optimize`` on problems whose optimum is known by hand."""

import json
import math

import numpy as np
import pytest
from click.testing import CliRunner

from lssa.cli import cli
from lssa.design.optimize import OBJECTIVES, choose, optimize, parse_objective
from lssa.design.spec import read_spec
from lssa.errors import InputError
from lssa.io.design import load_actuator

# A base design with numbers easy to take by hand: R3i = R1i = 20 mm, S = 4 mm, θ0 = 30°, n = 16,
# FK = 2 N/mm y (FK(0) = 0), wall 0.5 mm. With R1o = R2i (linked) the envelope radius is
# R2i + S cos θ0 + t/2 (lssa.design.spec.outer_radius).
BASE = """
[metadata]
name = "base"
identified_from = { fold_length = "not any more" }

[geometry]
cap_outer_radius = "25 mm"
cap_inner_radius = "20 mm"
outer_wall_radius = "25 mm"
inner_wall_radius = "20 mm"
fold_length = "4 mm"
fold_angle = "30 deg"
fold_walls = 16

[stiffness]
coefficients = [2.0, 0.0]

[fem]
wall_thickness = "0.5 mm"
"""
S, T, THETA = 4.0, 0.5, math.radians(30.0)
P = 0.1  # 100 kPa [MPa]


def spec(tmp_path, vary: str, constraints: str = "", operating: str = "", name: str = "spec.toml") -> str:
    (tmp_path / "base.toml").write_text(BASE, encoding="utf-8")
    text = f"""
[space]
base = "base.toml"
stiffness = "fixed"
seed = 2

[vary]
{vary}

[link]
"geometry.cap_outer_radius" = "geometry.outer_wall_radius"

[constraints]
{constraints}

[operating]
pressure = "100 kPa"
{operating}
"""
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return str(path)


RADIUS = '"geometry.outer_wall_radius" = { min = "22 mm", max = "30 mm" }'


def blocked(r2i: float) -> float:
    """Eq. 14 at y = 0 with R1o = R2i: P [π (R2i² - R3i²) + 2π S cos θ0 (R2i - R3i)] - FK(0), FK(0) = 0. [N]"""
    return P * (math.pi * (r2i**2 - 20.0**2) + 2 * math.pi * S * math.cos(THETA) * (r2i - 20.0))


def test_a_single_objective_optimum_on_a_constraint(tmp_path):
    # the blocked force grows with R2i, so the optimum is where the envelope meets the 28 mm limit:
    # R2i* = 28 - S cos θ0 - t/2 = 28 - 3.4641 - 0.25 = 24.2859 mm
    space = read_spec(spec(tmp_path, RADIUS, 'max_outer_radius = "28 mm"'))
    result = optimize(space, ["max blocked_force"], population=20, generations=30)
    best = 28.0 - S * math.cos(THETA) - T / 2
    assert result.feasible and len(result) == 1
    # a GA approaches a constraint's boundary from the feasible side, not exactly: 0.02 mm is 0.25 %
    # of the 8 mm range; the margin must never be negative (the constraint is met)
    assert result.x[0, 0] == pytest.approx(best, abs=0.02)
    assert 0.0 <= result.margins["max_outer_radius"][0] <= 0.02
    assert result.outputs["blocked_force [N]"][0] == pytest.approx(
        blocked(best), abs=0.02 * 12.0
    )  # dF/dR2i ≈ 12 N/mm
    assert result.outputs["outer_radius [mm]"][0] <= 28.0
    assert "no design was checked by the FE model" in result.notes[0]


def test_without_the_constraint_the_optimum_is_the_bound(tmp_path):
    space = read_spec(spec(tmp_path, RADIUS))
    result = optimize(space, ["max blocked_force"], population=20, generations=30)
    assert result.x[0, 0] == pytest.approx(30.0, abs=0.02)  # the upper bound, to 0.25 % of the range
    # minimising the same output goes to the lower bound
    low = optimize(space, ["min blocked_force"], population=20, generations=30)
    assert low.x[0, 0] == pytest.approx(22.0, abs=0.02)


def test_whole_numbers_and_an_angle_at_their_bounds(tmp_path):
    # the geometric stroke n S (1 - sin θ0) is largest at the most fold walls and the flattest fold:
    # n = 20, θ0 = 15° -> 20 x 4 mm x (1 - sin 15°) = 59.2945 mm
    vary = (
        '"geometry.fold_walls" = { min = 10, max = 20 }\n'
        '"geometry.fold_angle" = { min = "15 deg", max = "40 deg" }'
    )
    space = read_spec(spec(tmp_path, vary))
    result = optimize(space, ["max geometric_stroke"], population=20, generations=30)
    n, theta = result.x[0]
    assert n == 20.0  # a whole number, exactly
    assert math.degrees(theta) == pytest.approx(15.0, abs=0.1)  # 0.4 % of the 25° range
    assert result.outputs["geometric_stroke [mm]"][0] == pytest.approx(
        20 * S * (1 - math.sin(math.radians(15.0))),
        abs=20 * S * math.cos(math.radians(15)) * math.radians(0.1),
    )


def test_a_two_objective_front_between_hand_ends(tmp_path):
    # max blocked force, min envelope radius over R2i in [22, 30] mm with the envelope <= 28 mm: both
    # grow with R2i, so every feasible R2i is on the front; its ends are R2i = 22 mm (radius 22 +
    # 3.4641 + 0.25 = 25.7141 mm) and R2i* = 24.2859 mm (radius 28 mm)
    space = read_spec(spec(tmp_path, RADIUS, 'max_outer_radius = "28 mm"'))
    result = optimize(space, ["max blocked_force", "min outer_radius"], population=24, generations=30)
    force = result.outputs["blocked_force [N]"]
    radius = result.outputs["outer_radius [mm]"]
    assert result.feasible and len(result) >= 10
    assert radius.max() == pytest.approx(28.0, abs=0.02) and radius.max() <= 28.0
    assert radius.min() == pytest.approx(22.0 + S * math.cos(THETA) + T / 2, abs=0.02)
    assert force.max() == pytest.approx(blocked(28.0 - S * math.cos(THETA) - T / 2), abs=0.25)
    # sorted by the first objective, best first; on this front the radius falls with the force:
    # no design dominates another
    assert np.all(np.diff(force) <= 0) and np.all(np.diff(radius) <= 1e-12)
    # three chosen: both ends of the front and one between
    picked = choose(result, 3)
    assert (
        len(picked) == 3
        and picked[0] == 0
        and picked[-1] == len(result) - 1
        and 0 < picked[1] < len(result) - 1
    )


def test_no_feasible_design_is_said_not_hidden(tmp_path):
    # the envelope is at least 22 + 3.4641 + 0.25 = 25.71 mm: a 20 mm limit cannot be met
    space = read_spec(spec(tmp_path, RADIUS, 'max_outer_radius = "20 mm"'))
    result = optimize(space, ["max blocked_force"], population=12, generations=5)
    assert not result.feasible
    assert result.message.startswith("NO design met every constraint")
    assert np.all(result.margins["max_outer_radius"] < 0)


@pytest.mark.parametrize(
    "objectives, message",
    [
        (["biggest force"], "--objective: 'biggest force': expected 'max NAME' or 'min NAME'"),
        (["max force"], "unknown output 'force' (one of blocked_force"),
        (["max blocked_force", "min blocked_force"], "an output given twice"),
        ([], "no objective"),
        (["max force_at_extension"], "objective max force_at_extension needs [operating] extension"),
    ],
)
def test_bad_objectives_are_one_line(tmp_path, objectives, message):
    space = read_spec(spec(tmp_path, RADIUS))
    with pytest.raises(InputError) as info:
        optimize(space, objectives, population=8, generations=1)
    assert message in str(info.value) and "\n" not in str(info.value)


def test_every_objective_is_an_output_of_the_sweep():
    from lssa.design.sweep import OUTPUTS

    assert set(OBJECTIVES.values()) <= set(OUTPUTS)
    assert parse_objective("min outer_radius").sign == 1.0 and parse_objective("max work").sign == -1.0


def run(*args):
    return CliRunner().invoke(cli, ["optimize", *args])


def test_the_command_writes_the_front_and_design_files(tmp_path):
    path = spec(tmp_path, RADIUS, 'max_outer_radius = "28 mm"', 'extension = "10 mm"')
    out = tmp_path / "result"
    args = [path, "--objective", "max force_at_extension", "--objective", "min outer_radius"]
    result = run(*args, "-o", str(out), "--population", "16", "--generations", "15", "--designs", "3")
    assert result.exit_code == 0, result.output
    assert (
        "non-dominated designs (the final population's Pareto front, at most its 16) of max force_at_extension, min outer_radius"
        in result.stdout
    )
    assert "no design was checked by the FE model" in result.stderr
    files = sorted(p.relative_to(out).as_posix() for p in out.rglob("*") if p.is_file())
    assert files == [
        "_lssa_optimize.json",
        "designs/design-01.toml",
        "designs/design-02.toml",
        "designs/design-03.toml",
        "front.csv",
        "front.parquet",
        "front.png",
    ]
    import pandas as pd

    front = pd.read_csv(out / "front.csv")
    assert list(front.columns[:3]) == ["design", "chosen", "geometry.outer_wall_radius [mm]"]
    first = front[front["chosen"] == "design-01.toml"].iloc[0]
    design = load_actuator(out / "designs" / "design-01.toml")
    # the design file is the front's row: R2i (and the linked R1o) as written, to 10 figures
    assert design.geometry.outer_wall_radius == pytest.approx(
        first["geometry.outer_wall_radius [mm]"], rel=1e-9
    )
    assert design.geometry.cap_outer_radius == design.geometry.outer_wall_radius
    # its force at 10 mm by Eq. 14 from the file itself: P A(10 mm) - FK(10 mm), FK = 2 N/mm y. The
    # file holds 10 significant figures (R2i = R1o to 5e-9 mm; the force's slope in R2i is about
    # 12 N/mm for each), so the two agree to ~1.2e-7 N: 1e-6 N allows for it
    force = float(design.force(P, 10.0).force)
    assert force == pytest.approx(first["force_at_extension [N]"], abs=1e-6)
    assert "identified_from" not in design.metadata  # the base's provenance does not hold for it
    assert "no design was checked by the FE model" in design.metadata["not_checked"]
    marker = json.loads((out / "_lssa_optimize.json").read_text(encoding="utf-8"))
    assert marker["feasible"] is True and marker["designs"][0] == "designs/design-01.toml"

    # an existing result is kept without --overwrite, replaced with it
    again = run(*args, "-o", str(out), "--population", "8", "--generations", "2")
    assert (
        again.exit_code == 2
        and again.output.strip() == f"lssa: error: {out}: exists; pass --overwrite to replace it"
    )
    replaced = run(
        *args, "-o", str(out), "--population", "8", "--generations", "2", "--designs", "1", "--overwrite"
    )
    assert replaced.exit_code == 0, replaced.output
    assert sorted(p.name for p in (out / "designs").iterdir()) == ["design-01.toml"]


def test_a_directory_that_is_not_a_result_is_never_replaced(tmp_path):
    path = spec(tmp_path, RADIUS)
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("keep", encoding="utf-8")
    result = run(
        path, "--objective", "max blocked_force", "-o", str(mine), "--overwrite", "--generations", "2"
    )
    assert result.exit_code == 2
    assert "is not an lssa optimize result (no _lssa_optimize.json): not replaced" in result.output
    assert (mine / "notes.txt").read_text(encoding="utf-8") == "keep"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["base.toml", "mine", "spec.toml"]  # nothing left


def test_without_the_extra_one_line_names_the_pip_command(tmp_path, monkeypatch):
    import importlib.util

    path = spec(tmp_path, RADIUS)
    real = importlib.util.find_spec
    monkeypatch.setattr(
        importlib.util, "find_spec", lambda name, *a: None if name == "pymoo" else real(name, *a)
    )
    result = run(path, "--objective", "max blocked_force")
    assert result.exit_code == 2
    assert result.output.strip() == "lssa: error: lssa optimize needs pymoo: pip install 'lssa[optimize]'"


def test_the_example_runs():
    from pathlib import Path

    example = Path(__file__).resolve().parents[2] / "examples" / "optimize.toml"
    space = read_spec(example)
    assert space.stiffness == "fixed" and space.operating.extension == 20.0
    objectives = ["max force_at_extension", "max extension_limit", "min outer_radius"]
    result = optimize(space, objectives, population=8, generations=2)
    assert result.feasible and len(result) >= 1
    assert np.all(result.outputs["outer_radius [mm]"] <= 33.0)  # [constraints] max_outer_radius


def test_a_chosen_design_lssa_fem_cannot_mesh_is_flagged(tmp_path):
    # a 0.8 mm fold fillet on folds at θ0 = 5°: the pitch S sin θ0 = 4 x 0.0872 = 0.35 mm is less
    # than the rise 2 ρ cos θ ≈ 1.6 mm of a rounded fold (lssa.fem.section), so lssa fem refuses
    # the section, though the analytical constraints are met; 30° folds (pitch 2 mm) it builds
    from lssa.design.optimize import write_result

    path = spec(tmp_path, RADIUS)
    text = (tmp_path / "base.toml").read_text(encoding="utf-8")
    (tmp_path / "base.toml").write_text(
        text.replace('fold_angle = "30 deg"', 'fold_angle = "5 deg"').replace(
            'wall_thickness = "0.5 mm"', 'wall_thickness = "0.5 mm"\nfold_fillet = "0.8 mm"'
        ),
        encoding="utf-8",
    )
    result = optimize(read_spec(path), ["max blocked_force"], population=8, generations=3)
    written = write_result(result, tmp_path / "flat", count=1)
    problem = written["fem_problems"]["designs/design-01.toml"]
    assert "fold_fillet = 0.8 mm does not fit the fold pitch S sin θ0 = 0.3486 mm" in problem
    design = load_actuator(written["designs"][0])
    assert design.metadata["fem_section"].startswith("lssa fem cannot build this section: fold_fillet")
    marker = json.loads((tmp_path / "flat" / "_lssa_optimize.json").read_text(encoding="utf-8"))
    assert marker["fem_section"] == {"designs/design-01.toml": problem}
    # the base's own 30° folds: no flag
    (tmp_path / "base.toml").write_text(
        text.replace('wall_thickness = "0.5 mm"', 'wall_thickness = "0.5 mm"\nfold_fillet = "0.8 mm"'),
        encoding="utf-8",
    )
    result = optimize(read_spec(path), ["max blocked_force"], population=8, generations=3)
    assert write_result(result, tmp_path / "steep", count=1)["fem_problems"] == {}
