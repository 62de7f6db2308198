"""`lssa fem` through click's runner and one real subprocess."""

import os
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
from click.testing import CliRunner

from lssa.cli import cli

SRC = str(Path(__file__).resolve().parents[2] / "src")


@pytest.fixture()
def coarse_design(tmp_path):
    # the paper design as shipped before issue 25 (frozen, tests/data): these CLI cases (its 40 mm
    # stroke, its 0.4 mm fillet, its nesting radii) were worked out on it
    text = (Path(__file__).resolve().parents[1] / "data" / "paper_before_25.toml").read_text(encoding="utf-8")
    coarse = text.replace('element_size = "0.25 mm"', 'element_size = "1 mm"').replace(
        "elements_through_wall = 4", "elements_through_wall = 2"
    )
    assert (
        coarse.count('element_size = "1 mm"') == 1 and "elements_through_wall = 2" in coarse
    )  # the mesh really is coarsened
    text = coarse
    path = tmp_path / "coarse.toml"
    path.write_text(text, encoding="utf-8")
    return path


def test_stiffness_csv_and_png(tmp_path, coarse_design):
    out, png = tmp_path / "fk.csv", tmp_path / "fk.png"
    args = [
        "fem",
        str(coarse_design),
        "--case",
        "stiffness",
        "--extension",
        "10,20 mm",
        "-o",
        str(out),
        "--plot",
        str(png),
    ]
    result = CliRunner().invoke(cli, args)
    assert result.exit_code == 0, result.output
    frame = pd.read_csv(out, comment="#")
    assert list(frame.columns)[:3] == ["extension [mm]", "pressure [kPa]", "force [N]"]
    assert {"stable", "min eigenvalue [N/mm]", "penetration [mm]", "chamber volume [mm^3]"} <= set(
        frame.columns
    )
    assert frame["stable"].all()
    assert frame["extension [mm]"].tolist() == [0.0, 10.0, 20.0]
    assert (frame["force [N]"].iloc[1:] < 0).all()
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # an existing file is not overwritten without --overwrite
    again = CliRunner().invoke(cli, args)
    assert again.exit_code == 2 and "--overwrite" in again.output  # the hint names the option (io.files)
    assert CliRunner().invoke(cli, args + ["--overwrite"]).exit_code == 0


def test_table_on_the_terminal_without_output(coarse_design):
    result = CliRunner().invoke(cli, ["fem", str(coarse_design), "-y", "10 mm"])
    assert result.exit_code == 0, result.output
    assert "min eigenvalue [N/mm]" in result.output and "penetration [mm]" in result.output


def test_blocked_case_of_a_design_with_a_short_stroke(tmp_path, coarse_design):
    # issue 8: a design whose stroke is under 40 mm was refused by an unused default extension
    short = tmp_path / "short.toml"
    short.write_text(coarse_design.read_text().replace("fold_walls = 16", "fold_walls = 8"))
    result = CliRunner().invoke(
        cli, ["fem", str(short), "--case", "blocked", "-p", "20 kPa", "--format", "json"]
    )
    assert result.exit_code == 0, result.output
    assert '"stable": true' in result.output


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--case", "prescribed_extension", "--pressure", "3 mm"], "expected a pressure"),
        (["--pressure", "50 kPa"], "the stiffness case is solved at zero pressure"),
        (["--extension", "10:60:10 mm"], "--extension: 50 mm is outside the geometric stroke"),
        (["--case", "blocked", "--pressure", "0 kPa"], "needs a positive pressure"),
        (["--case", "blocked", "--extension", "10 mm"], "the blocked case holds the cap at y = 0"),
        (["--follow"], "volume control follows the pressure ramp of the blocked case only"),
        (["--pressure-step", "5 kPa"], "--pressure-step applies to blocked and prescribed_extension"),
        (
            ["--case", "blocked", "--pressure-step", "0 kPa"],
            "the step must be positive and at most the end pressure",
        ),
        (
            ["--case", "blocked", "-p", "50 kPa", "--pressure-step", "60 kPa"],
            "the step must be positive and at most the end pressure",
        ),
    ],
)
def test_bad_input_one_line_exit_2_nothing_written(tmp_path, coarse_design, extra, message):
    out = tmp_path / "x.csv"
    result = CliRunner().invoke(cli, ["fem", str(coarse_design), "-o", str(out), *extra])
    assert result.exit_code == 2
    lines = [line for line in result.output.splitlines() if line.startswith("lssa: error")]
    assert len(lines) == 1 and message in lines[0] and "Traceback" not in result.output
    assert not out.exists()


def test_bad_fem_table_names_file_and_key(tmp_path, coarse_design):
    bad = tmp_path / "bad.toml"
    bad.write_text(coarse_design.read_text().replace('fold_fillet = "0.4 mm"', 'fold_fillet = "0.2 mm"'))
    result = CliRunner().invoke(cli, ["fem", str(bad), "-o", str(tmp_path / "x.csv")])
    assert (
        result.exit_code == 2
        and "must exceed half the wall thickness" in result.output
        and "[fem]" in result.output
    )
    bad.write_text(
        coarse_design.read_text().replace('wall_thickness = "0.4834 mm"', 'wall_thick = "0.4834 mm"')
    )
    result = CliRunner().invoke(cli, ["fem", str(bad), "-o", str(tmp_path / "x.csv")])
    assert result.exit_code == 2 and "unknown key 'wall_thick'" in result.output and "[fem]" in result.output


def test_real_subprocess(tmp_path, coarse_design):
    out = tmp_path / "blocked.csv"
    env = dict(os.environ, PYTHONPATH=SRC + os.pathsep + os.environ.get("PYTHONPATH", ""))
    cmd = [
        sys.executable,
        "-m",
        "lssa.cli",
        "fem",
        str(coarse_design),
        "--case",
        "blocked",
        "--pressure",
        "50 kPa",
        "-o",
        str(out),
    ]
    done = subprocess.run(cmd, capture_output=True, text=True, env=env)
    assert done.returncode == 0, done.stderr
    frame = pd.read_csv(out, comment="#")
    assert frame["pressure [kPa]"].iloc[-1] == pytest.approx(50.0)
    assert frame["force [N]"].iloc[-1] > 0


def test_nested_walls_are_noted_and_the_csv_says_which_points_are_results(tmp_path, coarse_design):
    # R3i 22 + S cos θ0 = 22 + 4.33 cos 25° = 25.92 mm reaches past R2i = 25.35 mm: the walls nest (allowed
    # where the gap exceeds a wall, docs/fem.md), which the terminal says; the CSV carries `trusted`
    nested = tmp_path / "nested.toml"
    text = coarse_design.read_text()
    for key in ("inner_wall_radius", "cap_inner_radius"):
        old = next(line for line in text.splitlines() if line.startswith(f"{key} ="))
        text = text.replace(old, f'{key} = "22 mm"')
    nested.write_text(text)
    out = tmp_path / "fk.csv"
    result = CliRunner().invoke(
        cli, ["fem", str(nested), "--case", "stiffness", "-y", "5 mm", "-o", str(out)]
    )
    assert result.exit_code == 0, result.output
    assert "the walls nest" in result.output and "25.92 mm" in result.output
    frame = pd.read_csv(out, comment="#")
    assert (
        frame["trusted"].tolist() == (frame["stable"] & (frame["penetration [mm]"] <= 0.02 * 0.4834)).tolist()
    )


def test_the_pressure_step_sets_the_ramp(tmp_path, coarse_design):
    # 25 kPa in 12.5 kPa steps: the points 0, 12.5 and 25 kPa (default: 10 steps of 2.5 kPa)
    out = tmp_path / "blocked.csv"
    result = CliRunner().invoke(
        cli,
        [
            "fem",
            str(coarse_design),
            "--case",
            "blocked",
            "-p",
            "25kPa",
            "--pressure-step",
            "12.5 kPa",
            "-o",
            str(out),
        ],
    )
    assert result.exit_code == 0, result.output
    frame = pd.read_csv(out, comment="#")
    assert frame["pressure [kPa]"].tolist() == pytest.approx([0.0, 12.5, 25.0])


def test_a_ramp_that_stops_says_the_pressure_step_may_help(tmp_path, coarse_design, monkeypatch):
    # a blocked ramp that ends early on its way up: the warning names the step it used
    from lssa.fem import solve_case as real

    def stopped(*args, **kwargs):  # the ramp to 20 kPa stops after its 10 kPa point
        curve = real(*args, **{**kwargs, "pressure": 0.01, "pressure_steps": 1})
        from dataclasses import replace

        return replace(
            curve, complete=False, message="step 3 of 3, to y = 0 mm at P = 20 kPa, did not converge"
        )

    monkeypatch.setattr("lssa.fem.solve_case", stopped)
    result = CliRunner().invoke(
        cli,
        [
            "fem",
            str(coarse_design),
            "--case",
            "blocked",
            "-p",
            "20kPa",
            "--pressure-step",
            "10kPa",
            "-o",
            str(tmp_path / "b.csv"),
        ],
    )
    assert result.exit_code == 0, result.output
    assert "smaller pressure steps may go further: --pressure-step, now 10 kPa" in result.output
