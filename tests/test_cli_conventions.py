"""Every command follows the README's command-line conventions (issue 9): walked through --help."""

from __future__ import annotations

import json

import click
import pytest
from click.testing import CliRunner

from conftest import ROOT, TRELOAR, run_cli
from lssa.cli import COMMANDS, cli

#: Commands that print a table, hence take --format table|csv|json.
TABLES = {
    "force",
    "pressure",
    "limits",
    "fit-stiffness",
    "fit-material",
    "compare",
    "calibrate",
    "fem",
    "reproduce",
    "report",
}
#: One meaning per short option, everywhere.
SHORT = {
    "-o": "--output",
    "-p": "--pressure",
    "-y": "--extension",
    "-L": "--load",
    "-F": "--target",
    "-d": "--degree",
    "-h": "--help",
}
#: Spellings that the conventions replaced.
RETIRED = {"--force", "--out", "--kind", "--what", "--loadcase", "--test", "--data", "--export-format"}


def commands():
    ctx = click.Context(cli)
    return {name: cli.get_command(ctx, name) for name in COMMANDS}


def options(command):
    return [p for p in command.params if isinstance(p, click.Option)]


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_help_shows_the_conventions(name):
    command = commands()[name]
    result = CliRunner().invoke(cli, [name, "--help"])
    assert result.exit_code == 0, result.output
    visible = [p for p in options(command) if not p.hidden]
    for p in visible:
        for opt in p.opts:
            assert opt not in RETIRED, f"{name}: {opt}"
        for opt in p.opts:
            if opt in SHORT:
                assert SHORT[opt] in p.opts, f"{name}: {opt} is {p.opts}"
            if opt.startswith("--") and opt != "--help":
                assert opt in result.output, f"{name}: {opt} missing from --help"
    names = {opt for p in visible for opt in p.opts}
    if "--output" in names:
        assert "--overwrite" in names and "-o" in names, name
    if name in TABLES:
        fmt = next(p for p in visible if "--format" in p.opts)
        assert list(fmt.type.choices) == ["table", "csv", "json"], name
    if "--pressure" in names:
        assert "-p" in names and "kPa" in next(p for p in visible if "--pressure" in p.opts).help
    if "--extension" in names:
        assert "-y" in names and "mm" in next(p for p in visible if "--extension" in p.opts).help
    if "--load" in names:
        assert "-L" in names and "N" in next(p for p in visible if "--load" in p.opts).help
    # data files are positional: no option takes them
    assert not any("data" in opt.lower() and opt.startswith("--") for opt in names), name
    # a hidden --force says that it is now --overwrite
    if "--overwrite" in names:
        assert any("--force" in p.opts and p.hidden for p in options(command)), name


def test_top_level_help_through_the_real_script():
    result = run_cli("--help")
    assert result.returncode == 0 and all(name in result.stdout for name in COMMANDS)


@pytest.mark.parametrize(
    "args",
    [
        ["force", "paper", "-p", "125kPa", "--force"],
        ["reproduce", "-o", "out/r", "--force"],
        ["fit-material", str(TRELOAR), "--force"],
    ],
)
def test_force_is_refused_with_one_line(args, tmp_path):
    result = CliRunner().invoke(cli, args)
    assert result.exit_code == 2
    assert result.output.strip().splitlines() == [
        f"lssa: error: --force is now --overwrite: pass --overwrite to replace an existing output (see 'lssa {args[0]} --help')"
    ]


def test_bare_numbers_get_a_note_on_stderr_and_the_same_table():
    with_units = run_cli("force", "paper", "-p", "125 kPa", "-y", "0:40:10 mm")
    bare = run_cli("force", "paper", "-p", "125", "-y", "0:40:10")
    assert with_units.returncode == bare.returncode == 0
    assert bare.stdout == with_units.stdout and with_units.stderr == ""
    assert bare.stderr.splitlines() == [
        "lssa: note: --pressure: read 125 as 125 kPa (give a unit to say otherwise)",
        "lssa: note: --extension: read 0:40:10 as 0:40:10 mm (give a unit to say otherwise)",
    ]


def test_a_misspelt_unit_gets_a_suggestion():
    result = CliRunner().invoke(cli, ["force", "paper", "-p", "125 kpa"])
    assert result.exit_code == 2
    assert result.output.strip() == (
        "lssa: error: --pressure: cannot read '125 kpa' as a quantity "
        "('kpa' is not defined in the unit registry; kpa: did you mean kPa?)"
    )


def test_load_beyond_the_blocked_force_is_a_warning_not_a_silent_zero():
    quiet = run_cli("limits", "paper", "-p", "125kPa", "-L", "3.5kg")
    heavy = run_cli("limits", "paper", "-p", "125kPa", "-L", "50kg")
    assert quiet.stderr == "" and heavy.returncode == 0
    # 50 kg x 9.80665 m/s² = 490.3 N > the 100.1 N blocked force at 125 kPa (0.125 · 798.877 + 0.2246,
    # A(0) from Fig. 6's 160 N at 200 kPa, issue 25)
    assert (
        "lssa: warning: at 125 kPa the load 490.3 N exceeds the blocked force 100.1 N: no equilibrium"
        in heavy.stderr
    )
    row = heavy.stdout.splitlines()[1].split()
    assert row[:2] == ["125", "490.3"] and row[3] == "0"  # the table itself is unchanged by the warning


def test_answer_beyond_the_tested_pressures_is_a_warning():
    result = run_cli("pressure", "paper", "--target", "500N", "-y", "30mm")
    # Eq. 14 solved for P by hand: P = (F + FK(y)) / (A1 + A2 - A3)(y), far above the 200 kPa tested
    import lssa

    paper = lssa.load_actuator("paper")
    expected = (500.0 + float(paper.stiffness.force(30.0))) / float(paper.pressure_area(30.0)) * 1000.0
    assert expected > 200.0 and result.returncode == 0 and f"{expected:.4g}" in result.stdout
    assert (
        f"lssa: warning: the answer {expected:.4g} kPa is beyond the 0-200 kPa of the paper's tests"
        in result.stderr
    )
    inside = run_cli("pressure", "paper", "--target", "50N", "-y", "10mm")
    assert inside.stderr == ""


def test_several_loads_as_list_and_range():
    result = CliRunner().invoke(
        cli, ["limits", "paper", "-p", "125kPa", "-L", "0,1 kg", "-L", "0:20:10 N", "--format", "json"]
    )
    loads = [row["load [N]"] for row in json.loads(result.stdout)]
    assert loads == pytest.approx([0.0, 9.80665, 0.0, 10.0, 20.0])  # 1 kg x g = 9.80665 N (CGPM 1901)


def test_output_format_follows_the_suffix(tmp_path):
    out = tmp_path / "f.json"
    assert (
        CliRunner().invoke(cli, ["force", "paper", "-p", "125kPa", "-y", "0mm", "-o", str(out)]).exit_code
        == 0
    )
    # 0.125 · 798.877 + 0.2246 = 100.08 N (issue 25: A(0) from Fig. 6)
    assert json.loads(out.read_text())[0]["force [N]"] == pytest.approx(100.08, abs=0.05)


def test_json_spells_out_nan_and_inf():
    from lssa.cli._common import to_json

    assert json.loads(to_json({"a": float("nan"), "b": [float("inf"), -float("inf"), 1.5]})) == {
        "a": "NaN",
        "b": ["inf", "-inf", 1.5],
    }


def test_tables_are_the_library_frames():
    # the pandas-free columns of `lssa force` are ForceResult.to_frame(), column for column
    import numpy as np

    import lssa
    from lssa.cli.core import force_columns

    result = lssa.load_actuator("paper").force(
        np.array([0.05, 0.125])[:, None], np.linspace(0, 40, 5)[None, :]
    )
    frame, columns = result.to_frame(), force_columns(result)
    assert list(frame.columns) == list(columns)
    for name in columns:
        np.testing.assert_array_equal(frame[name].to_numpy(), columns[name])


def test_a_file_that_is_not_utf8_is_read_with_a_warning(tmp_path):
    path = tmp_path / "latin.csv"
    path.write_bytes(
        "# test: prescribed_extension\n# pressure: 125 kPa\n# specimen: Probe \xe9\nextension [mm],force [N]\n0,112\n10,72\n".encode(
            "latin-1"
        )
    )
    result = run_cli("compare", "paper", str(path))
    assert result.returncode == 0 and "Probe é" in result.stdout
    assert (
        f"lssa: warning: {path}: line 3: byte 0xe9 is not UTF-8; the file is read as latin-1" in result.stderr
    )


def test_fit_material_and_fit_stiffness_take_several_files(tmp_path):
    result = CliRunner().invoke(cli, ["fit-material", str(TRELOAR), str(TRELOAR), "--model", "neo_hookean"])
    assert result.exit_code == 0, result.output
    lines = result.stdout.splitlines()
    assert (
        lines[0].split()[:3] == ["data", "rank", "model"]
        and len([x for x in lines[1:3] if "neo_hookean" in x]) == 2
    )
    many = json.loads(
        CliRunner()
        .invoke(
            cli, ["fit-material", str(TRELOAR), str(TRELOAR), "--model", "neo_hookean", "--format", "json"]
        )
        .stdout
    )
    assert list(many) == [str(TRELOAR)]  # the same path twice: one key (JSON keeps one entry per file name)
    stiffness = str(ROOT / "examples" / "stiffness.csv")
    result = CliRunner().invoke(cli, ["fit-stiffness", stiffness, stiffness, "--format", "csv"])
    assert result.exit_code == 0, result.output
    header, *rows = result.stdout.splitlines()
    assert (
        header.startswith("data,r2 [-],rms [N],points,power") and len(rows) == 8
    )  # 2 files x 4 coefficients
    refused = CliRunner().invoke(cli, ["fit-stiffness", stiffness, stiffness, "-o", str(tmp_path / "s.toml")])
    assert refused.exit_code == 2 and "give one DATA file, not 2" in refused.output


def test_report_takes_data_files_positionally(tmp_path):
    out = tmp_path / "r"
    result = CliRunner().invoke(
        cli, ["report", "paper", str(ROOT / "examples" / "fig5.csv"), "-o", str(out), "--no-fem"]
    )
    assert result.exit_code == 0, result.output
    assert (out / "report.html").exists()


def test_fem_without_output_prints_a_table(tmp_path):
    pytest.importorskip("felupe")
    from pathlib import Path

    from lssa.data import __file__ as data

    text = (
        (Path(data).parent / "paper.toml")
        .read_text(encoding="utf-8")
        .replace('element_size = "0.25 mm"', 'element_size = "1 mm"')
        .replace("elements_through_wall = 4", "elements_through_wall = 2")
    )
    design = tmp_path / "coarse.toml"
    design.write_text(text, encoding="utf-8")
    result = run_cli("fem", str(design), "--case", "blocked", "-p", "50kPa", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    header, *rows = result.stdout.splitlines()
    assert header.split()[:4] == ["extension", "[mm]", "pressure", "[kPa]"] and rows
    assert (
        float(rows[-1].split()[1]) == pytest.approx(50.0) and float(rows[-1].split()[2]) > 0
    )  # ramp to 50 kPa
    assert sorted(p.name for p in tmp_path.iterdir()) == ["coarse.toml"]  # nothing written


def test_json_of_an_unidentifiable_fit_says_nan(tmp_path):
    # two points, a two-parameter model: an exact fit with no residual degrees of freedom, so the
    # standard errors are not finite (s² = RSS / (n - p) with n = p)
    path = tmp_path / "two.csv"
    path.write_text("stretch [-],nominal stress [MPa]\n1.5,0.3\n2.0,0.5\n")
    result = CliRunner().invoke(
        cli, ["fit-material", str(path), "--case", "uniaxial", "--model", "mooney_rivlin", "--format", "json"]
    )
    assert result.exit_code == 0, result.output
    record = json.loads(result.stdout)["mooney_rivlin_2"]
    assert record["status"] == "not identifiable"
    assert set(record["standard errors"].values()) <= {"NaN", "inf"}  # spelt out, never null


def test_pressure_beyond_the_tests_warns_and_the_table_is_unchanged():
    inside = run_cli("force", "paper", "-p", "150kPa", "-y", "0mm")
    beyond = run_cli("force", "paper", "-p", "300kPa", "-y", "0mm")
    assert inside.stderr == "" and beyond.returncode == 0
    assert "lssa: warning: --pressure 300 kPa is beyond the 0-200 kPa of the paper's tests" in beyond.stderr
    assert beyond.stdout.splitlines()[0] == inside.stdout.splitlines()[0]
