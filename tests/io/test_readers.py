"""Files as instruments write them, made by the tests with known answers (issue 11)."""

from __future__ import annotations

import math

import makers
import numpy as np
import pytest
from click.testing import CliRunner

import lssa
from lssa import InputError
from lssa.cli import cli
from lssa.io.experiments import read_experiment
from lssa.io.reader import read_test
from lssa.io.sniff import sniff


def run(*args):
    return CliRunner().invoke(cli, [str(a) for a in args])


# -- layout ----------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "text, delimiter, decimal",
    [
        ("a [mm],b [N]\n1.5,2\n3,4\n", ",", "."),
        ("a (mm);b (N)\n1.5;2\n3;4\n", ";", "."),
        ("a (mm);b (N)\n1,5;2\n3;4,25\n", ";", ","),
        ("a (mm)\tb (N)\n1,5\t2\n3\t4,25\n", "\t", ","),
        ("a (mm)\tb (N)\n1.5\t2\n3\t4.25\n", "\t", "."),
    ],
)
def test_delimiter_and_decimal_mark(text, delimiter, decimal):
    layout = sniff(text)
    assert (layout.delimiter, layout.decimal) == (delimiter, decimal)
    assert layout.blocks[0].rows[0][0] == "1.5" and layout.blocks[0].rows[1][1] in {"4", "4.25"}


def test_metadata_block_keeps_units_and_values():
    layout = sniff(
        "Specimen Thickness (mm);3;;\nStandard;ASTM D412;;\nSpeed (mm/min);450;;\n;;;\n"
        "Time (s);Load (N)\n0;0\n1;2\n"
    )
    assert layout.metadata == {"specimen thickness": "3 mm", "standard": "ASTM D412", "speed": "450 mm/min"}
    assert layout.blocks[0].header_line == 5


# -- the Bluehill-style file: two specimens side by side, a units row ---------------------------------


def test_bluehill_two_specimens_give_nominal_stress_and_stretch_exactly(tmp_path):
    path = makers.bluehill(tmp_path / "bluehill.csv")
    test = lssa.read_test(path, "tensile")
    assert test.specimens == ("Specimen 1", "Specimen 2")
    assert test.metadata["specimen width"] == "6 mm" and test.metadata["gauge length"] == "33 mm"
    for (label, frame), mu, n in zip(test.data.groupby("specimen", sort=False), (0.10, 0.12), (40, 32)):
        stretch = np.linspace(1.0, 4.0, n)
        # λ = 1 + u / L0 and P = F / A0 undo how the file was made (u = (λ - 1) L0, F = P A0): to rounding
        assert frame["stretch"].to_numpy() == pytest.approx(stretch, rel=1e-14)
        assert frame["nominal stress"].to_numpy() == pytest.approx(
            makers.neo_hookean(mu, stretch), rel=1e-13, abs=1e-15
        )


def test_bluehill_fit_material_fits_each_specimen_and_the_mean(tmp_path):
    path = makers.bluehill(tmp_path / "bluehill.csv")
    figure = tmp_path / "fits.png"
    result = run("fit-material", path, "--model", "neo_hookean", "--plot", figure, "--format", "json")
    assert result.exit_code == 0, result.output
    import json

    fits = json.loads(result.stdout)["neo_hookean"]
    # each specimen is exactly neo-Hookean: μ recovered to the optimiser's precision
    assert fits["specimens"]["Specimen 1"]["parameters"]["mu"] == pytest.approx(0.10, rel=1e-9)
    assert fits["specimens"]["Specimen 2"]["parameters"]["mu"] == pytest.approx(0.12, rel=1e-9)
    # the mean of two neo-Hookean curves is neo-Hookean with the mean μ (P is linear in μ), up to the linear
    # interpolation of each specimen onto the common grid: spacing 3/31 in λ, error ≤ h²/8 |P''| ≈ 1e-3 P near λ = 1
    assert fits["parameters"]["mu"] == pytest.approx(0.11, rel=2e-3)
    assert "2 specimens: their mean uniaxial curve is fitted" in result.stderr
    assert "nominal stress = 'Load' / 18 mm²" in result.stderr
    assert figure.stat().st_size > 10_000


def test_bluehill_table_lists_each_specimen(tmp_path):
    result = run("fit-material", makers.bluehill(tmp_path / "b.csv"), "--model", "neo_hookean")
    assert result.exit_code == 0
    assert result.stdout.startswith("the mean curve of 2 specimens (Specimen 1, Specimen 2):")
    assert "Specimen 2" in result.stdout.split("each specimen:")[1]


def test_missing_specimen_size_names_the_option(tmp_path):
    path = makers.bluehill(tmp_path / "nosize.csv", width=False)
    out = tmp_path / "fits.png"
    result = run("fit-material", path, "--plot", out)
    assert result.exit_code == 2 and not out.exists()
    line = result.output.strip()
    assert "\n" not in line and line.startswith(f"lssa: error: {path}: ")
    assert (
        "gauge length and cross-section" in line
        and '--specimen "width=6 mm, thickness=3 mm, gauge=33 mm"' in line
    )
    # and --specimen resolves it
    ok = run(
        "fit-material",
        path,
        "--model",
        "neo_hookean",
        "--specimen",
        "width=6 mm, thickness=3 mm, gauge=33 mm",
    )
    assert ok.exit_code == 0, ok.output


def test_units_row_that_disagrees_with_the_header(tmp_path):
    path = tmp_path / "units.csv"
    path.write_text(
        "Width (mm),6\nThickness (mm),3\nGauge length (mm),33\n\nTime,Extension,Load (N)\ns,mm,kN\n0,0,0\n1,1,1\n"
    )
    result = run("fit-material", path)
    assert result.exit_code == 2
    assert result.output.strip() == (
        f"lssa: error: {path}: line 6, column 'Load (N)': the units row says 'kN', the header (line 5) says 'N'; "
        "correct the file, or take the column with --column and its unit in the header"
    )


# -- testXpert-style: blocks, semicolons, decimal comma, 'Strain' in mm --------------------------------


def test_testxpert_blocks_with_decimal_comma(tmp_path):
    test = read_test(makers.testxpert(tmp_path / "zwick.txt"))
    assert test.kind == "tensile"  # guessed: load and extension with a specimen size
    assert test.specimens == ("Specimen 1", "Specimen 2")
    first = test.data[test.data["specimen"] == "Specimen 1"]
    # 'Strain' in mm is the extension: λ = 1 + 5.5 / 25 = 1.22; P = 1.5 N / (6 mm × 2 mm) = 0.125 MPa
    assert first["stretch"].tolist() == pytest.approx([1.0, 1.22, 1.44], rel=1e-15)
    assert first["nominal stress"].tolist() == pytest.approx([0.0, 0.125, 3.25 / 12], rel=1e-15)


# -- true stress and strain only: converted as incompressible -----------------------------------------


def test_true_only_is_converted_exactly(tmp_path):
    # ε_true = ln λ, σ_true = λ P: the reader must give back λ and P (λ = exp(ε), P = σ / λ)
    stretch = np.array([1.0, 1.5, 2.0, 3.0])
    nominal = np.array([0.0, 0.2, 0.5, 1.25])
    path = tmp_path / "true.csv"
    rows = "\n".join(f"{math.log(l)!r};{float(l * p)!r}" for l, p in zip(stretch, nominal))
    path.write_text("True Strain;True Stress (MPa)\n" + rows + "\n")
    test = read_test(path)
    assert test.data["stretch"].tolist() == pytest.approx(stretch.tolist(), rel=1e-15)
    assert test.data["nominal stress"].tolist() == pytest.approx(nominal.tolist(), rel=1e-15)
    assert "P = σ_true / λ" in test.notes[0]


def test_xlsx_with_metadata_and_true_columns(tmp_path):
    pd = pytest.importorskip("pandas")
    pytest.importorskip("openpyxl")
    stretch = np.array([1.0, 1.25, 2.0, 4.0])
    nominal = np.array([0.0, 0.1, 0.3, 0.9])
    rows = [
        ["Material", "Silicone C", None],
        ["Specimen width (mm)", 6, None],
        [None, None, None],
        ["Time (s)", "True Strain (%)", "True Stress (kPa)"],
    ]
    rows += [[float(i), 100 * math.log(l), 1000 * l * p] for i, (l, p) in enumerate(zip(stretch, nominal))]
    path = tmp_path / "sheet.xlsx"
    pd.DataFrame(rows).to_excel(path, header=False, index=False)
    test = read_test(path)
    assert test.metadata == {"material": "Silicone C", "specimen width": "6 mm"}
    assert test.data["stretch"].tolist() == pytest.approx(stretch.tolist(), rel=1e-14)  # % and kPa converted
    assert test.data["nominal stress"].tolist() == pytest.approx(nominal.tolist(), rel=1e-14)
    assert run("fit-material", path, "--model", "neo_hookean").exit_code == 0


def test_srmd_through_the_cli_without_a_loadcase(tmp_path):
    from test_srmd_peers import DATA

    result = run("fit-material", DATA / "Psycho Paint.csv", "--model", "yeoh_3", "--strain-range", "0:3")
    assert result.exit_code == 0, result.output
    assert "not used: 'True Strain', 'True Stress (MPa)' (nominal values preferred)" in result.stderr


# -- ambiguity and overrides ----------------------------------------------------------------------------


def test_two_stress_columns_of_one_kind_and_the_override(tmp_path):
    path = tmp_path / "two.csv"
    path.write_text(
        "Strain (%);Engineering Stress (MPa);Tensile stress (kPa)\n0;0;0\n50;0,1;100\n100;0,2;200\n"
    )
    result = run("fit-material", path)
    assert result.exit_code == 2
    assert result.output.strip() == (
        f"lssa: error: {path}: line 1: two nominal stress columns, 'Engineering Stress (MPa)' and "
        "'Tensile stress (kPa)'; say which with --column stress=\"Engineering Stress (MPa)\""
    )
    ok = run("fit-material", path, "--model", "neo_hookean", "--column", "stress=Tensile stress (kPa)")
    assert ok.exit_code == 0, ok.output


def test_an_override_naming_no_column(tmp_path):
    path = tmp_path / "t.csv"
    path.write_text("Strain (%);Stress (MPa)\n0;0\n50;0,1\n")
    with pytest.raises(InputError, match="--column: stress='Nope': no such column"):
        read_test(path, columns={"stress": "Nope"})


def test_not_a_table(tmp_path):
    path = tmp_path / "notes.txt"
    path.write_text("These are my notes about the test.\nIt went well; the sample broke at the end.\n")
    for command in (["fit-material", path], ["compare", "paper", path]):
        result = run(*command)
        assert result.exit_code == 2
        line = result.output.strip()
        assert "\n" not in line and line.startswith(f"lssa: error: {path}: is not a table of numbers")
        assert "--delimiter" in line


def test_failure_is_cut_and_said(tmp_path):
    stretch = np.linspace(1.0, 5.0, 41)
    stress = makers.neo_hookean(0.1, stretch)
    rows = [f"{float(l - 1.0)!r};{float(p)!r}" for l, p in zip(stretch, stress)]
    rows += ["4.1;0.02", "4.2;0.001"]  # the break: the stress falls to nothing
    path = tmp_path / "break.csv"
    path.write_text("Eng. strain;Eng. stress (MPa)\n" + "\n".join(rows) + "\n")
    test = read_test(path)
    assert len(test.data) == 41
    assert "failure: cut after line 42 (stretch 5" in test.notes[0] and "2 points dropped" in test.notes[0]
    result = run("fit-material", path, "--model", "neo_hookean", "--strain-range", "0:2")
    assert result.exit_code == 0 and "failure: cut after line 42" in result.stderr


# -- actuator logs ---------------------------------------------------------------------------------------


def test_log_plateaus_within_the_noise(tmp_path):
    test = read_test(makers.daq_log(tmp_path / "log.tsv"), "prescribed_extension")
    assert len(test.plateaus) == 5
    forces = test.data["force"].to_numpy()
    # the means of ~250 samples of noise 0.5 N: within the noise of the values used to make them
    error = np.abs(forces - np.array(makers.LOG_FORCES))
    assert error.max() < makers.LOG_NOISE["force"]
    assert (
        np.abs(test.data["extension"] - np.array(makers.LOG_EXTENSIONS)).max() < makers.LOG_NOISE["extension"]
    )
    assert np.abs(test.data["pressure"] * 1000 - makers.LOG_PRESSURE).max() < makers.LOG_NOISE["pressure"]
    # each point's std is the noise (sample std of ~250 normal values: within 15 %)
    assert test.data["force std"].to_numpy() == pytest.approx(makers.LOG_NOISE["force"], rel=0.15)


def test_extract_writes_points_every_command_reads(tmp_path):
    log = makers.daq_log(tmp_path / "log.tsv")
    points, figure = tmp_path / "points.csv", tmp_path / "log.png"
    result = run("extract", log, "--case", "prescribed_extension", "-o", points, "--plot", figure)
    assert result.exit_code == 0, result.output
    assert "5 plateaus" in result.stderr and figure.stat().st_size > 10_000
    text = points.read_text()
    assert text.startswith("# test: prescribed_extension\n")
    back = read_experiment(points)
    assert back.data["force"].to_numpy() == pytest.approx(makers.LOG_FORCES, abs=makers.LOG_NOISE["force"])
    # the log itself, directly, to compare
    direct = run("compare", "paper", log, "--case", "prescribed_extension")
    via = run("compare", "paper", points)
    assert direct.exit_code == 0 and via.exit_code == 0, direct.output + via.output
    assert direct.stdout.split("\n")[1].split()[2:] == via.stdout.split("\n")[1].split()[2:]


def test_log_without_plateau(tmp_path):
    log = makers.daq_log(tmp_path / "ramp.tsv", plateau=False)
    out = tmp_path / "points.csv"
    result = run("extract", log, "--case", "prescribed_extension", "-o", out)
    assert result.exit_code == 2 and not out.exists()
    line = result.output.strip()
    assert (
        line.startswith(f"lssa: error: {log}: no plateau in the log")
        and "--tolerance" in line
        and "\n" not in line
    )


def test_extract_refuses_what_is_not_a_log(tmp_path):
    path = tmp_path / "points.csv"
    path.write_text("extension [mm],force [N]\n0,1\n1,2\n")
    result = run("extract", path, "--case", "prescribed_extension", "--pressure", "1")
    assert result.exit_code == 2


def test_a_cell_that_is_not_a_number_names_line_and_cell(tmp_path):
    path = tmp_path / "cell.csv"
    path.write_text("Strain (%);Stress (MPa)\n0;0\n50;abc\n100;0,2\n")
    result = run("fit-material", path)
    assert result.exit_code == 2
    assert result.output.strip() == f"lssa: error: {path}: line 3, cell 2: 'abc' is not a number"


def test_static_load_log_with_a_hung_load(tmp_path):
    # pressure held at 60 and then 200 kPa with 3.5 kg hung: two points, the load its weight
    rng = np.random.default_rng(7)
    t = np.arange(0.0, 12.0, 0.02)
    p = np.interp(t, [0, 1, 5, 6, 12], [0, 60, 60, 200, 200]) + rng.normal(0, 0.3, t.size)
    f = np.interp(t, [0, 1, 5, 6, 12], [0, 40, 40, 130, 130]) + rng.normal(0, 0.5, t.size)
    path = tmp_path / "static.tsv"
    path.write_text(
        "t [s]\tP [kPa]\tForce [N]\n" + "\n".join(f"{a:.2f}\t{b:.3f}\t{c:.3f}" for a, b, c in zip(t, p, f))
    )
    test = read_experiment(path, "static_load", load="3.5 kg")
    assert test.data["pressure"].to_numpy() * 1000 == pytest.approx([60, 200], abs=0.3)
    assert test.data["force"].to_numpy() == pytest.approx([40, 130], abs=0.5)
    assert test.data["load"].to_numpy() == pytest.approx(3.5 * 9.80665)  # W = m g


def test_xlsx_without_openpyxl_is_one_line(tmp_path, monkeypatch):
    import sys

    path = tmp_path / "book.xlsx"
    path.write_bytes(b"PK\x03\x04")
    monkeypatch.setitem(sys.modules, "openpyxl", None)  # import openpyxl raises ImportError
    result = run("fit-material", path)
    assert result.exit_code == 2
    assert result.output.strip() == (
        f"lssa: error: {path}: reading .xlsx needs openpyxl: pip install 'lssa[xlsx]' "
        "(or save the sheet as CSV)"
    )
