"""The CLI commands of the experiments: reproduce, report, compare, calibrate, plot; bad input."""

import os
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

from lssa.cli import cli

SRC = str(Path(__file__).resolve().parents[1] / "src")


def run(*args):
    return CliRunner().invoke(cli, [str(a) for a in args])


@pytest.fixture
def fig5(tmp_path):
    path = tmp_path / "fig5.csv"
    path.write_text(
        "# pressure: 125 kPa\n# specimen: LSSA-1\nDisplacement (mm),Load (N)\n0,112\n10,72\n20,41\n30,19\n40,0\n"
    )
    return path


def test_readme_main_job_as_a_subprocess(tmp_path):
    # the README's `lssa reproduce`, as CI runs it (make demo), in a real process
    env = {**os.environ, "PYTHONPATH": SRC + os.pathsep + os.environ.get("PYTHONPATH", "")}
    out = tmp_path / "report"
    done = subprocess.run(
        [sys.executable, "-m", "lssa.cli", "reproduce", "--output", str(out), "--overwrite", "--no-fem"],
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    assert "paper, Fig. 5 (§3.1): model RMSE" in done.stdout
    assert (out / "report.html").exists() and (out / "results.json").exists()
    # the second run without --overwrite: one line, exit code 2, no traceback, nothing changed
    again = subprocess.run(
        [sys.executable, "-m", "lssa.cli", "reproduce", "--output", str(out)],
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
    )
    assert again.returncode == 2
    assert again.stderr.strip().count("\n") == 0 and "Traceback" not in again.stderr
    assert "exists; pass --overwrite" in again.stderr


def test_compare(fig5, tmp_path):
    result = run("compare", "paper", fig5, "--residuals", tmp_path / "res.csv")
    assert result.exit_code == 0, result.output
    # RMSE of Fig. 5 against the shipped design, from Eq. 14 typed by hand (test_compare.py):
    # Fy = 0.125 (π (24.8017² - 20²) + 2π 4.5 cos θ · 4.8017) - FK(y), sin θ = sin 25° + y / 117
    # (paper.toml after issue 25: n S = 26 · 4.5 = 117 mm)
    import math

    def fy(y):
        cos = math.sqrt(1 - (math.sin(math.radians(25)) + y / 117.0) ** 2)
        return 0.125 * (math.pi * (24.8017**2 - 400) + 2 * math.pi * 4.5 * cos * 4.8017) - (
            4.1481e-4 * y**3 + 1.2865e-2 * y**2 + 2.0789 * y - 0.2246
        )

    rmse = math.sqrt(sum((fy(y) - f) ** 2 for y, f in zip((0, 10, 20, 30, 40), (112, 72, 41, 19, 0))) / 5)
    assert "LSSA-1" in result.output and f"{rmse:.2f}" in result.output
    assert "residual [N]" in (tmp_path / "res.csv").read_text()


def test_compare_flag_overrides_metadata(tmp_path):
    path = tmp_path / "s.csv"
    path.write_text("Pressure_kPa,Force (N)\n200,160\n")
    result = run("compare", "paper", path, "--load", "0 kg", "--case", "static_load")
    assert result.exit_code == 0, result.output


def test_calibrate_writes_a_design_with_standard_errors(fig5, tmp_path):
    out = tmp_path / "new.toml"
    result = run(
        "calibrate",
        "paper",
        fig5,
        "--free",
        "cap_outer_radius,stiffness_scale",
        "--bounds",
        "cap_outer_radius=21mm:30mm",
        "-o",
        out,
    )
    assert result.exit_code == 0, result.output
    text = out.read_text()
    assert "(1 s.e.)" in text and "cap_outer_radius" in text
    again = run("calibrate", "paper", fig5, "--free", "cap_outer_radius", "-o", out)
    assert again.exit_code == 2 and "exists" in again.output


def test_report_for_own_data(fig5, tmp_path):
    result = run("report", "paper", fig5, "--free", "stiffness_scale", "-o", tmp_path / "r", "--no-fem")
    assert result.exit_code == 0, result.output
    assert "LSSA-1" in (tmp_path / "r" / "report.html").read_text()


@pytest.mark.parametrize("what", [None, "stiffness", "maps", "static_load"])
def test_plot(fig5, tmp_path, what):
    out = tmp_path / f"{what}.png"
    case = ["--case", what] if what else []
    result = run("plot", "paper", *([fig5] if what in (None, "maps") else []), *case, "-o", out)
    assert result.exit_code == 0, result.output
    assert out.read_bytes()[:4] == b"\x89PNG"


@pytest.mark.parametrize(
    "content, args, message",
    [
        (
            "extension [mm],force [N]\n0,x\n",
            ["compare", "paper"],
            "line 2, column 'force [N]': 'x' is not a number",
        ),
        (
            "extension [mm],force [N],pressure [kPa]\n0,1,0\n",
            ["compare", "paper", "--case", "stiffness"],
            "unexpected column",
        ),
        (
            "extension [mm],force [N]\n0,1\n",
            ["compare", "paper", "--case", "prescribed_extension"],
            "no pressure",
        ),
        (
            "extension [mm],force [N]\n0,1\n",
            ["calibrate", "paper", "--free", "wrong", "-o", "{tmp}/o.toml"],
            "unknown parameter 'wrong'",
        ),
        (
            "extension [mm],force [N]\n0,1\n",
            [
                "calibrate",
                "paper",
                "--free",
                "fold_length",
                "--bounds",
                "fold_length=a:b",
                "-o",
                "{tmp}/o.toml",
            ],
            "--bounds fold_length",
        ),
        (
            "extension [bananas],force [N]\n0,1\n",
            ["compare", "paper", "--pressure", "1 kPa"],
            "column 'extension [bananas]'",
        ),
        ("", ["compare", "paper", "--case", "stiffness"], "is empty"),
    ],
)
def test_bad_input_one_line_exit_2_nothing_written(tmp_path, content, args, message):
    path = tmp_path / "bad.csv"
    path.write_text(content)
    args = [a.replace("{tmp}", str(tmp_path)) for a in args]
    before = set(tmp_path.iterdir())
    result = run(*args[:2], path, *args[2:])
    assert result.exit_code == 2, result.output
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("lssa: error:") and message in lines[0]
    assert set(tmp_path.iterdir()) == before


def test_reproduce_refuses_a_file_as_output(tmp_path):
    target = tmp_path / "report"
    target.write_text("not a directory")
    result = run("reproduce", "-o", target, "--overwrite")
    assert result.exit_code == 2 and "not a directory" in result.output


def test_review_messages_name_the_right_place(tmp_path):
    # duplicated metadata, a negative hung load in metadata, a bad --meta value, a wrong header unit
    dup = tmp_path / "dup.csv"
    dup.write_text(
        "# test: prescribed_extension\n# pressure: 125 kPa\n# pressure: 200 kPa\nextension [mm],force [N]\n0,112\n"
    )
    result = run("compare", "paper", dup)
    assert result.exit_code == 2 and "line 3: '# pressure:' is given twice" in result.output
    neg = tmp_path / "neg.csv"
    neg.write_text("# test: static_load\n# load: -3.5 kg\npressure [kPa],force [N]\n0,0\n200,130\n")
    result = run("compare", "paper", neg)
    assert (
        result.exit_code == 2 and f"{neg}: metadata 'load': '-3.5 kg': the load is negative" in result.output
    )
    from conftest import ROOT

    result = run("compare", "paper", ROOT / "examples" / "static-3.5kg.csv", "--meta", "load=abc")
    assert result.exit_code == 2 and "--meta load: cannot read 'abc'" in result.output
    unit = tmp_path / "unit.csv"
    unit.write_text("# test: prescribed_extension\n# pressure: 125 kPa\nextension [mm],force [kPa]\n0,112\n")
    result = run("compare", "paper", unit)
    assert (
        result.exit_code == 2
        and "column 'force [kPa]': 'kPa' is not a unit of force (e.g. N)" in result.output
    )


def test_negative_load_on_the_command_line():
    result = run("limits", "paper", "--pressure", "1.25bar", "--load", "-3.5kg")
    assert result.exit_code == 2 and "a hung load opposes extension and is not negative" in result.output


@pytest.mark.parametrize("name", ["fig5.csv", "static-3.5kg.csv"])
def test_plot_draws_the_model_as_a_smooth_curve(name):
    """lssa plot's model line is the model sampled finely (201 points over the data's range), not
    straight lines between the 5 (or 3) measured points: each of its points is the model at that x."""
    import matplotlib

    matplotlib.use("Agg")
    import numpy as np

    import lssa
    from lssa.identify.compare import predict
    from lssa.io.experiments import read_experiment
    from lssa.report.figures import experiments_figure

    examples = Path(__file__).resolve().parents[1] / "examples"
    tests = [read_experiment(examples / "fig5.csv"), read_experiment(examples / "static-3.5kg.csv")]
    paper = lssa.load_actuator("paper")
    fig = experiments_figure(tests, paper)  # one panel per kind, in the order given
    test = tests[0 if name == "fig5.csv" else 1]
    ax = fig.axes[0 if name == "fig5.csv" else 1]
    (line,) = [ln for ln in ax.lines if ln.get_label().startswith("model")]
    x, f = np.asarray(line.get_xdata()), np.asarray(line.get_ydata())
    assert len(x) == 201 and len(x) > 10 * len(test.data)
    # spot-check three x against the model directly: Eq. 14 at 125 kPa (prescribed extension), the
    # static-load equilibrium at 3.5 kg (static load), computed on one-point tests
    d = test.data
    for i in (0, 77, 200):
        if test.kind == "prescribed_extension":
            one = d.iloc[:1].assign(extension=x[i])
        else:
            one = d.iloc[:1].assign(pressure=x[i] / 1000.0)
        import dataclasses

        expected = predict(dataclasses.replace(test, data=one, lines=()), paper)[0]
        assert f[i] == pytest.approx(expected, rel=1e-12, abs=1e-9)
