"""Tensile exports as instruments really write them (issue 26), each made here in its layout with known
answers: numbers with thousands separators, testXpert II in German, Bluehill's channels and raw exports."""

from __future__ import annotations

import json

import makers
import numpy as np
import pytest
from click.testing import CliRunner

import lssa
from lssa import InputError
from lssa.cli import cli
from lssa.errors import InputWarning


def run(*args):
    return CliRunner().invoke(cli, [str(a) for a in args])


# -- thousands separators -----------------------------------------------------------------------------


@pytest.mark.parametrize(
    "delimiter, decimal", [(",", "."), (";", "."), ("\t", "."), (";", ",")], ids=["csv", "semi", "tab", "de"]
)
def test_thousands_separators(tmp_path, delimiter, decimal):
    path, stretch, stress = makers.grouped(tmp_path / "grouped.csv", delimiter=delimiter, decimal=decimal)
    text = path.read_text()
    assert ("1,500.000000" if decimal == "." else "1.500,000000") in text  # the layout is the one meant
    test = lssa.read_test(path, "tensile")
    assert test.metadata["specimen width"] == "20.000000 mm"
    # λ = 1 + u / 50 mm, P = F / 80 mm²; u and F are written to 1e-6 (half a unit: 5e-7), so λ to 1e-8
    # and P to 6.25e-9 MPa, far below what a misread '1,013.441' (1.013 or 1013441) would give
    assert test.data["stretch"].to_numpy() == pytest.approx(stretch, abs=1e-8)
    assert test.data["nominal stress"].to_numpy() == pytest.approx(stress, abs=1e-8)
    assert any("thousands separators" in n for n in test.notes)


def test_thousands_through_the_cli(tmp_path):
    path, _, _ = makers.grouped(tmp_path / "grouped.csv")
    result = run("fit-material", path, "--model", "neo_hookean", "--format", "json")
    assert result.exit_code == 0, result.output
    # the coupon is neo-Hookean with μ = 5 MPa; the data are rounded to 1e-6, so μ to ~1e-7 relative
    assert json.loads(result.stdout)["neo_hookean"]["parameters"]["mu"] == pytest.approx(5.0, rel=1e-6)


def test_a_decimal_comma_without_grouping_stays_a_decimal_comma(tmp_path):
    # '0,125' looks like a grouped 125 to a naive reader; with no '1,013.441'-like cell it is 0.125
    path = tmp_path / "comma.csv"
    path.write_text("Strain (%);Stress (MPa)\n0;0\n12,5;0,125\n25,0;0,250\n")
    test = lssa.read_test(path)
    assert test.data["nominal stress"].tolist() == [0.0, 0.125, 0.25]


# -- testXpert II, German ------------------------------------------------------------------------------


@pytest.mark.parametrize("sizes", [("b0", "a0", "S0", "L0"), ("S0", "L0"), ("b0", "a0", "L0")])
def test_testxpert_german_strain_and_force_with_the_size_in_the_header(tmp_path, sizes):
    path, stretch, stress = makers.testxpert_german(tmp_path / "zwick.txt", sizes=sizes)
    with pytest.warns(InputWarning, match="latin-1"):
        test = lssa.read_test(path)
    assert test.kind == "tensile"  # guessed: a strain column
    # λ = 1 + e / 100 from 'Dehnung' [%]; P = F / S0 with S0 = 8 mm² from the header (b0 a0 = 4 x 2 mm,
    # or 'Anfangsquerschnitt S0'): the maker's own λ and P back, to rounding
    assert test.data["stretch"].to_numpy() == pytest.approx(stretch, rel=1e-14)
    assert test.data["nominal stress"].to_numpy() == pytest.approx(stress, rel=1e-13, abs=1e-15)
    assert "nominal stress = 'Standardkraft' / 8 mm²" in test.notes[0]
    assert "stretch = 1 + strain from 'Dehnung'" in test.notes[0]


def test_testxpert_german_without_a_cross_section_names_the_option(tmp_path):
    path, _, _ = makers.testxpert_german(tmp_path / "zwick.txt", sizes=("L0",))
    result = run("fit-material", path)
    assert result.exit_code == 2
    line = result.output.strip()
    assert "\n" not in line and line.startswith(
        f"lssa: error: {path}: the force column 'Standardkraft' needs"
    )
    assert "cross-section" in line and "--specimen" in line
    ok = run("fit-material", path, "--model", "neo_hookean", "--specimen", "area=8 mm^2", "--format", "json")
    assert ok.exit_code == 0, ok.output
    # neo-Hookean μ = 0.4 MPa, exact data: recovered to the optimiser's precision
    assert json.loads(ok.stdout)["neo_hookean"]["parameters"]["mu"] == pytest.approx(0.4, rel=1e-9)


# -- Bluehill: channels in parentheses over a units row; a raw export with two extensions ------------------


@pytest.mark.parametrize("both", [False, True], ids=["channel", "raw"])
def test_bluehill_strain_and_stress_are_taken(tmp_path, both):
    path, stretch, stress = makers.bluehill_raw(tmp_path / "bluehill.csv", both_extensions=both)
    test = lssa.read_test(path)
    # the strain [%] and stress [MPa] the file has, not the offset load and extensions: exact to rounding
    assert test.data["stretch"].to_numpy() == pytest.approx(stretch, rel=1e-15)
    assert test.data["nominal stress"].to_numpy() == pytest.approx(stress, rel=1e-14, abs=1e-15)
    note = test.notes[0]
    if both:
        assert "not used: 'Load', 'Extension', 'Tensile extension' (nominal values preferred)" in note
    else:
        assert "stretch = 1 + strain from 'Tensile strain (Extension)'" in note
        assert "not used: 'Extension', 'Load'" in note


def test_two_extensions_are_refused_only_where_an_extension_is_used(tmp_path):
    path = tmp_path / "two.csv"
    path.write_text("Extension (mm),Tensile extension (mm),Load (N)\n0,0,0\n1,1.1,2\n")
    with pytest.raises(
        InputError, match=r"two extension columns, 'Extension \(mm\)' and 'Tensile extension \(mm\)'"
    ):
        lssa.read_test(path, "stiffness")
    test = lssa.read_test(path, "stiffness", columns={"extension": "Tensile extension"})
    assert test.data["extension"].tolist() == [0.0, 1.1]


# -- a cyclic test as an instrument writes it: fit-hysteresis reads it through the one reader -------------


def test_fit_hysteresis_reads_an_export_as_it_reads_its_own_csv(tmp_path):
    # a Bouc-Wen loop (k = 2, h = 3, beta = 0.15, gamma = 0.05, offset 1: in the model class), written as
    # lssa's CSV and as a semicolon export with decimal commas and the extension in cm: both fits give the
    # loop's energy and parameters back (exact data: to the optimiser's precision, 1e-9)
    from lssa.dynamics.hysteresis import bouc_wen

    t = np.linspace(0.0, 8.0, 401)
    x = 15.0 * (1.0 - np.cos(np.pi * t))
    f = bouc_wen(x, 2.0, 3.0, 0.15, 0.05, 1.0)
    rows = list(zip(t.tolist(), x.tolist(), f.tolist()))
    own = tmp_path / "own.csv"
    own.write_text(
        "time [s],extension [mm],force [N]\n" + "".join(f"{a!r},{b!r},{c!r}\n" for a, b, c in rows)
    )
    export = tmp_path / "export.txt"
    export.write_text(
        "Maschine;Zwick Z005\n\nZeit (s);Weg (cm);Kraft (N)\n"
        + "".join(f"{a!r};{b / 10!r};{c!r}\n".replace(".", ",") for a, b, c in rows)
    )
    fits = []
    for path in (own, export):
        result = run("fit-hysteresis", path, "--format", "json")
        assert result.exit_code == 0, result.output
        fits.append(json.loads(result.stdout))
    for fit in fits:
        values = {k: float(fit[k].split(" ± ")[0]) for k in ("k", "h", "beta", "gamma", "offset")}
        assert values == pytest.approx(
            {"k": 2.0, "h": 3.0, "beta": 0.15, "gamma": 0.05, "offset": 1.0}, rel=1e-9
        )
    energy = "energy per cycle, data, fitted cycles [N*mm]"
    assert fits[0][energy] == pytest.approx(fits[1][energy], rel=1e-12)  # the same samples, to rounding
    missing = tmp_path / "noforce.txt"
    missing.write_text(
        "Zeit (s);Weg (mm)\n" + "".join(f"{a!r};{b!r}\n".replace(".", ",") for a, b, _ in rows)
    )
    result = run("fit-hysteresis", missing)
    assert (
        result.exit_code == 2
        and "missing column 'force'" in result.output
        and "--column force=" in result.output
    )


# -- Shimadzu Trapezium: batches, a test-piece table and results before the data -----------------------------


def test_trapezium_batches_each_with_its_own_test_piece(tmp_path):
    path, curves = makers.trapezium(tmp_path / "trapezium.csv")
    test = lssa.read_test(path)  # was: "'batch1' is given twice in the metadata"
    assert test.kind == "tensile" and test.specimens == ("Batch1", "Batch2", "Batch3")
    assert test.metadata["test name"] == "Tensile ISO 37"
    for name, frame in test.data.groupby("specimen", sort=False):
        stretch, stress = curves[name]
        # λ = 1 + stroke / 25 mm, P = F / (thickness x width) with this batch's row of the test-piece
        # table (12, 12.6, 11.78 mm²): the maker's λ and P back to rounding
        assert frame["stretch"].to_numpy() == pytest.approx(stretch, rel=1e-15)
        assert frame["nominal stress"].to_numpy() == pytest.approx(stress, rel=1e-14, abs=1e-15)
    _, thickness, width = makers.TRAPEZIUM["Batch3"]
    assert (
        f"Batch3: stretch = 1 + 'Stroke' / 25 mm, nominal stress = 'Force' / {thickness * width:g} mm²"
        in test.notes
    )


def test_trapezium_through_fit_material(tmp_path):
    path, _ = makers.trapezium(tmp_path / "trapezium.csv")
    result = run("fit-material", path, "--model", "neo_hookean", "--format", "json")
    assert result.exit_code == 0, result.output
    specimens = json.loads(result.stdout)["neo_hookean"]["specimens"]
    # each batch is exactly neo-Hookean: its μ back to the optimiser's precision
    for name, (mu, _, _) in makers.TRAPEZIUM.items():
        assert specimens[name]["parameters"]["mu"] == pytest.approx(mu, rel=1e-9)


# -- a workbook whose data are not on its first sheet ------------------------------------------------------


def test_workbook_error_names_the_sheets_and_the_option(tmp_path):
    pytest.importorskip("openpyxl")
    path, stretch, stress = makers.workbook(tmp_path / "book.xlsx")
    result = run("fit-material", path)
    assert result.exit_code == 2
    assert result.output.strip() == (
        f"lssa: error: {path}: the first sheet, 'Summary', is not a table of numbers; the workbook's sheets: "
        "'Summary', 'Raw data', 'Notes'; a table of numbers is on 'Raw data': give --sheet 'Raw data'"
    )
    for sheet in ("Raw data", 1):  # by name, or 0-based number
        test = lssa.read_test(path, sheet=sheet)
        # 'Strain (%)' / 100 + 1 and the stress as written: the maker's values back to rounding
        assert test.data["stretch"].to_numpy() == pytest.approx(stretch, rel=1e-15)
        assert test.data["nominal stress"].to_numpy() == pytest.approx(stress, rel=1e-15)
    ok = run("fit-material", path, "--sheet", "Raw data", "--model", "neo_hookean", "--format", "json")
    assert ok.exit_code == 0, ok.output
    assert json.loads(ok.stdout)["neo_hookean"]["parameters"]["mu"] == pytest.approx(0.2, rel=1e-9)
    wrong = run("fit-material", path, "--sheet", "Rohdaten")
    assert wrong.exit_code == 2 and wrong.output.strip() == (
        f"lssa: error: {path}: --sheet 'Rohdaten': no such sheet (the workbook's sheets: 'Summary', 'Raw data', "
        "'Notes'; a number counts from 0)"
    )


def test_whole_numbers_with_thousands_separators_need_the_decimal_mark_said(tmp_path):
    # '1,013;2,500' alone reads as decimal commas (1.013, 2.5), as a German export would mean it; with
    # --decimal . the commas group thousands (1013, 2500)
    path = tmp_path / "whole.csv"
    path.write_text("Extension (mm);Load (N)\n0;0\n1,013;2,500\n2,026;5,000\n")
    assert lssa.read_test(path, "stiffness").data["force"].tolist() == [0.0, 2.5, 5.0]
    test = lssa.read_test(path, "stiffness", decimal=".")
    assert test.data["extension"].tolist() == [0.0, 1013.0, 2026.0]
    assert test.data["force"].tolist() == [0.0, 2500.0, 5000.0]
    result = run("fit-stiffness", path, "--decimal", ".", "--degree", "1", "--format", "json")
    assert result.exit_code == 0, result.output
    # F = 2500 / 1013 y exactly through three points: slope 2.4679..., intercept 0
    values = {row["power"]: row["coefficient"] for row in json.loads(result.stdout)["coefficients"]}
    assert values == pytest.approx({1: 2500.0 / 1013.0, 0: 0.0}, rel=1e-12, abs=1e-9)


def test_load_and_extension_beside_a_strain_are_read_as_before(tmp_path):
    # a strain column beside load and extension but no stress: stretch and stress both from the coupon,
    # λ = 1 + u / 33 mm and P = F / 18 mm², as lssa read such a file before issue 26 (the strain, 1 % off
    # here, is not what is used; only a strain beside a force without an extension gives P = F / A0)
    path = tmp_path / "sef.csv"
    path.write_text(
        "Gauge length (mm),33\nSpecimen width (mm),6\nSpecimen thickness (mm),3\n\n"
        "Time (s),Extension (mm),Load (N),Tensile strain (%)\n0,0,0,0\n1,3.3,1.8,11\n2,6.6,3.0,21\n3,9.9,4,31\n"
    )
    test = lssa.read_test(path)
    assert test.data["stretch"].tolist() == pytest.approx([1.0, 1.1, 1.2, 1.3], rel=1e-15)
    assert test.data["nominal stress"].tolist() == pytest.approx([0.0, 0.1, 3.0 / 18, 4.0 / 18], rel=1e-15)
