"""The console script: force, limits, fit-stiffness, and every kind of bad input (exit 2, one line)."""

from __future__ import annotations

import json

import pytest
from click.testing import CliRunner

from conftest import run_cli
from lssa.cli import cli


def invoke(*args):
    return CliRunner().invoke(cli, list(args), catch_exceptions=False)


def test_force_table_through_the_real_console_script():
    result = run_cli("force", "paper", "--pressure", "125 kPa", "--extension", "0:40:10")
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    assert "force [N]" in lines[0] and len(lines) == 6
    # Eq. 14 at rest: 0.125 MPa · 798.877 mm² + 0.2246 N = 100.08 N, A(0) = (160 - 0.2246) / 0.2 set
    # from Fig. 6's 160 N at 200 kPa (issue 25; Fig. 5's ≈ 112 N is predicted, not fitted)
    assert lines[1].split()[:3] == ["125", "0", "100.1"]


def test_force_csv_units_in_headers(tmp_path):
    out = tmp_path / "f.csv"
    result = invoke(
        "force",
        "paper",
        "-p",
        "1.25 bar",
        "-p",
        "18 psi",
        "-y",
        "0:1.5:0.5 in",
        "--format",
        "csv",
        "-o",
        str(out),
    )
    assert result.exit_code == 0, result.output
    header, *rows = out.read_text().splitlines()
    assert header.split(",")[:7] == [
        "pressure [kPa]",
        "extension [mm]",
        "force [N]",
        "cap_force [N]",
        "outer_wall_force [N]",
        "inner_wall_force [N]",
        "stiffness_force [N]",
    ]
    assert len(rows) == 8  # 2 pressures × 4 extensions
    assert float(rows[1].split(",")[1]) == pytest.approx(12.7)  # 0.5 in


def test_force_json():
    result = invoke("force", "paper", "-p", "125", "-y", "0", "--format", "json")
    record = json.loads(result.stdout)[0]
    # 0.125 · 798.877 + 0.2246 = 100.08 N (A(0) from Fig. 6's 160 N at 200 kPa, issue 25)
    assert record["pressure [kPa]"] == 125.0 and record["force [N]"] == pytest.approx(100.08, abs=0.05)


def test_limits_with_load():
    result = invoke("limits", "paper", "-p", "50,125,200 kPa", "--load", "3.5 kg", "--format", "json")
    rows = json.loads(result.stdout)
    assert [r["load [N]"] for r in rows] == [pytest.approx(34.323275)] * 3
    assert all(r["limited_by"] == "balance" for r in rows)


def test_fit_stiffness_writes_a_stiffness_table(tmp_path):
    data = tmp_path / "stiff.csv"
    rows = [f"{y},{4.1481e-4 * y**3 + 1.2865e-2 * y**2 + 2.0789 * y - 0.2246}" for y in range(0, 41, 2)]
    data.write_text("Extension (mm),Load (N)\n" + "\n".join(rows) + "\n")
    out = tmp_path / "stiffness.toml"
    result = invoke("fit-stiffness", str(data), "--degree", "3", "-o", str(out))
    assert result.exit_code == 0, result.output
    assert "R² = 1.000000" in result.output
    import tomllib

    table = tomllib.loads(out.read_text())["stiffness"]
    assert table["coefficients"] == pytest.approx([4.1481e-4, 1.2865e-2, 2.0789, -0.2246], rel=1e-6)


BAD = [
    (
        ("force", "paper", "-p", "125 mm"),
        "--pressure: expected a pressure (like kPa), got '125 mm' (a length)",
    ),
    (
        ("force", "paper", "-p", "125", "-y", "0:70:10"),  # stroke 26 · 4.5 (1 - sin 25°) = 67.55 mm
        "--extension: 70 mm is outside the geometric stroke 0 to 67.55 mm of design 'paper'",
    ),
    (("force", "paper", "-p", "125", "-y", "0:40:0"), "--extension: '0:40:0': STEP must be positive"),
    (
        ("force", "paper", "-p", "125", "-y", "0:40"),
        "--extension: '0:40': expected START:STOP:STEP, e.g. '0:40:5 mm'",
    ),
    (
        ("force", "nonexistent.toml", "-p", "125"),
        "nonexistent.toml: no such design file, and no shipped design of that name (shipped: paper)",
    ),
    (
        ("limits", "paper", "-p", "125", "--load", "3 m"),
        "--load: expected a force (like N), got '3 m' (a length)",
    ),
    (("force", "paper", "-p", "nan"), "--pressure: 'nan' is not a finite number"),
    (("force", "paper", "-p", "125", "-y", "1:inf:1"), "--extension: 'inf' is not a finite number"),
    (("limits", "paper", "-p", "125", "--load", "nan N"), "--load: 'nan N' is not a finite number"),
    (
        ("force", "paper", "-p", "-50"),
        "--pressure: '-50': a gauge pressure must not be negative (the model is for inflation)",
    ),
    (("force", "paper", "-p", "50,,125"), "--pressure: '50,,125': an empty item in the list"),
    # click's own usage errors, in the same one-line form
    (("force", "paper"), "Missing option '-p' / '--pressure'. (see 'lssa force --help')"),
    (("bogus",), "No such command 'bogus'. (see 'lssa --help')"),
    (
        ("force", "paper", "-p", "1", "--format", "xml"),
        "Invalid value for '--format': 'xml' is not one of 'table', 'csv', 'json'. (see 'lssa force --help')",
    ),
]


@pytest.mark.parametrize("args, message", BAD)
def test_bad_arguments_one_line_exit_2(args, message):
    result = CliRunner().invoke(cli, list(args))
    assert result.exit_code == 2
    assert result.output.strip() == f"lssa: error: {message}"  # the whole line, exactly
    assert "Traceback" not in result.output
    assert len(result.output.strip().splitlines()) == 1


@pytest.mark.parametrize(
    "content, message",
    [
        ("extension [mm]\n0\n1\n", "missing column 'force'"),
        ("extension [mm],force [N]\n0,0\n1,abc\n", "line 3, column 'force [N]': 'abc' is not a number"),
        (
            "extension [mm],force [N]\n0,0\n1,nan\n",
            "line 3, column 'force [N]': 'nan' is not a finite number",
        ),
        ("extension [mm],force [N]\n0,0\n1,1\n2,2\n", "3 points: a degree-3 polynomial needs at least 4"),
        ("extension [mm],force [N],pressure [kPa]\n0,0,0\n", "unexpected column 'pressure [kPa]'"),
        ("extension [kPa],force [N]\n0,0\n", "'kPa' is not a unit of length (e.g. mm)"),
        ("", "is empty"),
    ],
)
def test_bad_stiffness_csv(tmp_path, content, message):
    data = tmp_path / "bad.csv"
    data.write_text(content)
    out = tmp_path / "out.toml"
    result = CliRunner().invoke(cli, ["fit-stiffness", str(data), "-o", str(out)])
    assert result.exit_code == 2, result.output
    assert message in result.output and str(data) in result.output
    assert len(result.output.strip().splitlines()) == 1
    assert not out.exists()  # nothing written


def test_output_to_a_directory_or_a_bad_figure_suffix_writes_nothing(tmp_path):
    (tmp_path / "d").mkdir()
    result = CliRunner().invoke(
        cli, ["force", "paper", "-p", "125", "-o", str(tmp_path / "d"), "--overwrite"]
    )
    assert result.exit_code == 2 and "is a directory; give a file name" in result.output
    out, plot = tmp_path / "out.csv", tmp_path / "p.txt"
    result = CliRunner().invoke(cli, ["force", "paper", "-p", "125", "-o", str(out), "--plot", str(plot)])
    assert result.exit_code == 2 and "a figure is written as .png, .pdf, .svg" in result.output
    assert not out.exists() and not plot.exists()  # checked before anything is written


def test_outputs_have_the_usual_permissions(tmp_path):
    import os
    import stat

    out = tmp_path / "f.csv"
    assert invoke("force", "paper", "-p", "125", "--format", "csv", "-o", str(out)).exit_code == 0
    umask = os.umask(0)
    os.umask(umask)
    assert stat.S_IMODE(out.stat().st_mode) == 0o666 & ~umask


def test_existing_output_needs_force(tmp_path):
    out = tmp_path / "f.csv"
    out.write_text("keep me")
    result = CliRunner().invoke(cli, ["force", "paper", "-p", "125", "-o", str(out)])
    assert result.exit_code == 2 and "pass --overwrite to replace it" in result.output
    assert out.read_text() == "keep me"
    assert invoke("force", "paper", "-p", "125", "-o", str(out), "--overwrite").exit_code == 0
    header, row = out.read_text().splitlines()[:2]  # a .csv output is CSV
    assert header.split(",")[:4] == ["pressure [kPa]", "extension [mm]", "force [N]", "cap_force [N]"]
    values = [float(v) for v in row.split(",")]
    # 125 kPa at rest; F1 = 0.125 MPa · π (24.8017² - 20²) = 0.125 · 675.834 = 84.48 N (Eq. 3, by hand; paper.toml's R1o, R1i)
    assert (
        values[0] == 125
        and values[1] == 0
        and values[3] == pytest.approx(0.125 * 215.12432 * 3.141592653589793, abs=0.005)
    )


def test_bad_input_through_real_script_has_no_traceback():
    result = run_cli("force", "paper", "--pressure", "fast")
    assert result.returncode == 2
    assert result.stderr.startswith("lssa: error: --pressure: cannot read 'fast'")
    assert "Traceback" not in result.stderr and result.stdout == ""


def test_help_lists_commands():
    result = run_cli("--help")
    assert result.returncode == 0
    for command in ("force", "limits", "fit-stiffness"):
        assert command in result.stdout


def test_pressure_for_force_inverts_force():
    rows = json.loads(
        invoke("pressure", "paper", "--target", "50 N", "-y", "0:30:10", "--format", "json").stdout
    )
    assert len(rows) == 4
    for row in rows:
        check = json.loads(
            invoke(
                "force",
                "paper",
                "-p",
                f"{row['pressure [kPa]']} kPa",
                "-y",
                str(row["extension [mm]"]),
                "--format",
                "json",
            ).stdout
        )[0]
        assert check["force [N]"] == pytest.approx(50.0, rel=1e-9)


def test_force_plot_is_a_png(tmp_path):
    out = tmp_path / "force.png"
    result = invoke("force", "paper", "-p", "50,125,200", "--plot", str(out))
    assert result.exit_code == 0, result.output
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_default_extension_is_the_whole_stroke():
    rows = json.loads(invoke("force", "paper", "-p", "125", "--format", "json").stdout)
    # the stroke n S (1 - sin θ0) = 26 · 4.5 · 0.5773817 = 67.554 mm (issue 25: n from Eq. 10)
    assert rows[-1]["extension [mm]"] == pytest.approx(67.554, abs=0.01) and len(rows) == 9


def test_fit_stiffness_refuses_a_test_at_pressure(tmp_path):
    data = tmp_path / "fig5.csv"
    data.write_text(
        "# test: prescribed_extension\n# pressure: 125 kPa\nextension [mm],force [N]\n0,112\n10,72\n20,41\n30,19\n40,0\n"
    )
    result = CliRunner().invoke(cli, ["fit-stiffness", str(data)])
    assert result.exit_code == 2 and "a stiffness polynomial is fitted to a stiffness test" in result.output


def test_fit_stiffness_json_and_csv_keep_the_summary_apart(tmp_path):
    from conftest import ROOT

    data = str(ROOT / "examples" / "stiffness.csv")
    record = json.loads(invoke("fit-stiffness", data, "--format", "json").stdout)
    assert [c["power"] for c in record["coefficients"]] == [3, 2, 1, 0]
    assert record["r2 [-]"] == pytest.approx(1.0) and record["points"] == 21
    lines = invoke("fit-stiffness", data, "--format", "csv").stdout.splitlines()
    assert (
        lines[0].startswith("# r2 [-]: ")
        and lines[3] == "power,coefficient,standard error,unit,identifiability"
    )


def test_fit_stiffness_plot_draws_each_fit(tmp_path):
    """--plot, as the other commands have it: a figure file with one panel a DATA file, each the
    points and the fitted FK(y); an existing figure is kept without --overwrite (exit 2)."""
    from conftest import ROOT

    out = tmp_path / "fk.png"
    second = tmp_path / "half.csv"
    second.write_text("extension [mm],force [N]\n0,0\n10,20\n20,42\n30,66\n40,92\n", encoding="utf-8")
    result = invoke(
        "fit-stiffness", str(ROOT / "examples" / "stiffness.csv"), str(second), "--plot", str(out)
    )
    assert result.exit_code == 0, result.output
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    before = out.read_bytes()
    again = CliRunner().invoke(cli, ["fit-stiffness", str(second), "--plot", str(out)])
    assert again.exit_code == 2 and "--overwrite" in again.output and out.read_bytes() == before


def test_fit_stiffness_figure_has_the_fit_on_each_panel(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    import numpy as np

    from lssa.cli.core import _stiffness_figure
    from lssa.model.stiffness import fit_stiffness

    # FK = 2 y + 0.01 y^2 exactly (degree 2): the drawn fit at y = 40 mm is 80 + 16 = 96 N
    y = np.linspace(0.0, 40.0, 9)
    fits = [
        ("a.csv", fit_stiffness(y, 2 * y + 0.01 * y**2, degree=2)),
        ("b.csv", fit_stiffness(y, 3 * y, degree=1)),
    ]
    fig = _stiffness_figure(fits)
    panels = [ax for ax in fig.axes if ax.get_title()]
    assert [ax.get_title() for ax in panels] == ["a.csv", "b.csv"]
    fit_line = [ln for ln in panels[0].lines if ln.get_label().startswith("fit")][0]
    assert fit_line.get_ydata()[-1] == pytest.approx(96.0, rel=1e-9)


def test_the_0_kPa_intercept_is_explained():
    """At 0 kPa Eq. 10's constant -0.2246 N gives a 'blocked force' of 0.2246 N and an 'extension
    limit' at FK's root; the output says they are the fit's intercept (hand: the root of
    4.1481e-4 y^3 + 1.2865e-2 y^2 + 2.0789 y - 0.2246 is 0.1080 mm, one Newton step from 0.2246/2.0789)."""
    result = CliRunner().invoke(cli, ["limits", "paper", "-p", "0,125kPa", "--format", "json"])
    assert result.exit_code == 0, result.output
    rows = json.loads(result.stdout)
    assert rows[0]["blocked_force [N]"] == pytest.approx(0.2246, abs=1e-12)
    assert rows[0]["extension_limit [mm]"] == pytest.approx(0.1080, abs=5e-5)
    assert "at 0 kPa the 'blocked force' 0.2246 N is -FK(0)" in result.stderr
    assert "'extension limit' 0.108 mm is where FK = 0" in result.stderr
    # no zero pressure, no note; under a load the extension is not the root of FK, so not named
    assert "FK(0)" not in CliRunner().invoke(cli, ["limits", "paper", "-p", "125kPa"]).stderr
    loaded = CliRunner().invoke(cli, ["limits", "paper", "-p", "0kPa", "-L", "1kg"]).stderr
    assert "-FK(0)" in loaded and "extension limit" not in loaded
    forced = CliRunner().invoke(cli, ["force", "paper", "-p", "0kPa", "-y", "0:10:5mm"]).stderr
    assert "-FK(0)" in forced


def test_the_report_explains_the_0_kPa_intercept_too():
    """The report's stiffness section says what the numbers at 0 kPa are (Eq. 10's -0.2246 N)."""
    import lssa
    from lssa.report.context import Context
    from lssa.report.sections.stiffness import stiffness_section

    result = stiffness_section(Context(lssa.load_actuator("paper"), [], paper=True))
    (text,) = [p for p in result.section.paragraphs if "intercept" in str(p)]
    assert "blocked force of 0.2246 N" in text and "extension limit of 0.108 mm" in text
    assert result.results["stiffness"]["FK(0), the intercept [N]"] == -0.2246
    # a polynomial through 0 has nothing to explain
    zero = lssa.load_actuator("paper").replace(stiffness=lssa.StiffnessPolynomial((1e-3, 2.0, 0.0)))
    assert not [p for p in stiffness_section(Context(zero, [])).section.paragraphs if "intercept" in str(p)]
