"""One kind guesser (issue 26, item 2): every reader and every command classifies a file alike.

:func:`lssa.io.kinds.guess_kind` is the one guesser behind :func:`lssa.read_test`,
:func:`lssa.io.experiments.read_experiment` (and so compare, calibrate, plot, report), the stiffness
reader (fit-stiffness, fem-calibrate) and the tensile reader (fit-material). Each case below is a file
on which the two guessers there were disagreed (``experiments._guess_kind`` and ``reader._guess_kind``),
written in lssa's own CSV (the table reader) and as an instrument's semicolon export (read_test);
every reader and command must take it for the same kind. Then the edge cases where the two CSV paths
differed: a ``time`` column without a unit, ``force [-]``, a coupon without its specimen's size.
"""

from __future__ import annotations

import json
import warnings

import numpy as np
import pytest
from click.testing import CliRunner

import lssa
from lssa.cli import cli
from lssa.io import kinds
from lssa.io.experiments import read_experiment, read_stiffness
from lssa.io.tensile import read_tensile_data

#: name -> (metadata, header (quantity, unit) pairs, rows, the kind every reader must see).
CASES = {
    # extension, pressure and a mass column: a static-load test (it was prescribed_extension in read_experiment)
    "a hung mass": (
        {},
        [("extension", "mm"), ("pressure", "kPa"), ("mass", "kg"), ("force", "N")],
        [(5, 100, 1, 20), (10, 150, 1, 45), (15, 200, 1, 70)],
        "static_load",
    ),
    # extension and force with a coupon's size in the metadata: a tensile test (it was stiffness)
    "a sized coupon": (
        {"gauge length": "25 mm", "cross section": "24 mm^2"},
        [("extension", "mm"), ("force", "N")],
        [(0, 0), (5, 10), (10, 18), (15, 25), (20, 31)],
        "tensile",
    ),
    # the pressure only in the metadata, with a load line: the extensions are prescribed (it was static_load
    # in read_test, which then wanted a pressure column)
    "a pressure line": (
        {"pressure": "125 kPa", "load": "1 kg"},
        [("extension", "mm"), ("force", "N")],
        [(0, 112), (10, 72), (20, 41), (30, 19)],
        "prescribed_extension",
    ),
    # examples/coupon.csv's '# test: uniaxial': tensile (compare said "unknown kind of test 'uniaxial'")
    "test: uniaxial": (
        {"test": "uniaxial"},
        [("strain", "%"), ("nominal stress", "MPa")],
        [(0, 0), (10, 1.7148), (20, 2.7694), (30, 3.3967), (40, 3.8321)],
        "tensile",
    ),
}

#: Instrument spellings of the quantities (the semicolon export).
_EXPORT = {
    "time": "Time",
    "extension": "Extension",
    "pressure": "Pressure",
    "mass": "Mass",
    "force": "Load",
    "strain": "Strain",
    "nominal stress": "Stress",
}


def write(folder, layout, metadata, header, rows):
    """The file in lssa's own CSV ('lssa') or as a semicolon export with a metadata block ('export')."""
    folder.mkdir(parents=True, exist_ok=True)
    if layout == "lssa":
        lines = [f"# {k}: {v}" for k, v in metadata.items()]
        lines += [",".join(f"{q} [{u}]" for q, u in header)]
        lines += [",".join(str(x) for x in row) for row in rows]
    else:
        lines = ["Machine;Instron 5569"] + [f"{k.capitalize()};{v}" for k, v in metadata.items()] + [""]
        lines += [";".join(f"{_EXPORT[q]} ({u})" for q, u in header)]
        lines += [";".join(str(x) for x in row) for row in rows]
    path = folder / "test.csv"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def run(*args):
    return CliRunner().invoke(cli, [str(a) for a in args])


def quiet(read, *args, **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the guessed-kind and reading notes are said elsewhere
        return read(*args, **kwargs)


def one_line_error(result, path):
    assert result.exit_code == 2, result.output
    line = result.output.strip().splitlines()[-1]
    assert line.startswith(f"lssa: error: {path}: "), line
    return line


@pytest.mark.parametrize("layout", ["lssa", "export"])
@pytest.mark.parametrize("case", list(CASES))
def test_every_reader_and_command_classifies_a_file_alike(tmp_path, case, layout):
    metadata, header, rows, kind = CASES[case]
    path = write(tmp_path / "data", layout, metadata, header, rows)
    assert lssa.io.reader.is_plain(path) is (layout == "lssa")  # the two reading paths are both taken
    # the readers
    assert quiet(lssa.read_test, path).kind == kind
    assert quiet(read_experiment, path).kind == kind
    assert kinds.guess_kind([q for q, _ in header], metadata) == kind
    # compare and calibrate: the same answer as with the kind given (or the same refusal of a tensile test)
    for command in (
        ["compare", "paper", path, "--format", "json"],
        [
            "calibrate",
            "paper",
            path,
            "--free",
            "cap_outer_radius",
            "--accept-unconverged",
            "-o",
            tmp_path / "fitted.toml",
            "--overwrite",
            "--format",
            "json",
        ],
    ):
        guessed, given = run(*command), run(*command, "--case", kind)
        assert (guessed.exit_code, guessed.stdout) == (given.exit_code, given.stdout), command[0]
        if kind == "tensile":
            assert "a tensile test" in one_line_error(guessed, path)
        else:
            assert guessed.exit_code == 0, guessed.output
            if command[0] == "compare":
                assert [row["case"] for row in json.loads(guessed.stdout)] == [kind]
    # fit-stiffness reads only a stiffness test; fit-material only a tensile one: each says what the file is
    line = one_line_error(run("fit-stiffness", path), path)
    assert (
        "a stiffness test is at zero pressure" if kind == "prescribed_extension" else f"a {kind} test"
    ) in line
    fitted = run("fit-material", path, "--case", "uniaxial", "--model", "neo_hookean", "--format", "json")
    if kind == "tensile":
        assert fitted.exit_code == 0, fitted.output
        assert json.loads(fitted.stdout)["neo_hookean"]["parameters"]["mu"] > 0
    else:
        assert f"a {kind} test" in one_line_error(fitted, path)


def test_examples_coupon_is_a_tensile_test_for_every_command():
    from pathlib import Path

    path = Path(__file__).parents[2] / "examples" / "coupon.csv"
    assert quiet(lssa.read_test, path).kind == quiet(read_experiment, path).kind == "tensile"
    compared = run("compare", "paper", path)
    assert compared.exit_code == 2 and "unknown kind" not in compared.output
    assert compared.output.strip() == (
        f"lssa: error: {path}: a tensile test is compared with a material model, not with an actuator "
        "(see lssa.materials)"
    )
    assert "a tensile test is fitted with lssa fit-material" in one_line_error(
        run("fit-stiffness", path), path
    )


def test_a_pressure_flag_tells_the_kind_of_an_export_as_of_lssas_csv(tmp_path):
    # extension and force, and the pressure from --pressure: prescribed_extension in both paths (read_test
    # was not given the caller's metadata, and took the export for a stiffness test)
    header, rows = [("extension", "mm"), ("force", "N")], [(0, 112), (10, 72), (20, 41), (30, 19)]
    answers = {}
    for layout in ("lssa", "export"):
        path = write(tmp_path / layout, layout, {}, header, rows)
        assert quiet(read_experiment, path, pressure="125 kPa").kind == "prescribed_extension"
        assert quiet(lssa.read_test, path, metadata={"pressure": "125 kPa"}).kind == "prescribed_extension"
        result = run("compare", "paper", path, "--pressure", "125 kPa", "--format", "json")
        assert result.exit_code == 0, result.output
        answers[layout] = json.loads(result.stdout)
        assert [row["case"] for row in answers[layout]] == ["prescribed_extension"]
    assert answers["lssa"] == answers["export"]


@pytest.mark.parametrize(
    "declared, says",
    [
        ("equibiaxial", "'# test: equibiaxial' is a load case, not a kind of test"),
        ("compression", "'# test: compression' is not a kind of test lssa reads"),
    ],
)
def test_a_declaration_of_no_kind_is_refused_alike(tmp_path, declared, says):
    # read_test passed over a declaration it did not know and guessed from the columns (tensile here);
    # read_experiment refused it: now both refuse, in one line naming the file and the line
    path = tmp_path / "t.csv"
    path.write_text(f"# test: {declared}\nstretch [-],nominal stress [MPa]\n1,0\n1.5,1\n2,1.8\n")
    for read in (lssa.read_test, read_experiment):
        with pytest.raises(lssa.InputError) as info:
            quiet(read, path)
        assert str(info.value).startswith(f"{path}: {says}") and "\n" not in str(info.value)
    assert one_line_error(run("compare", "paper", path), path) == f"lssa: error: {info.value}"
    # a kind given is a name, never a declaration's word
    with pytest.raises(lssa.InputError, match="kind 'tensile coupon' is not a kind of test"):
        lssa.read_test(path, "tensile coupon")


def test_aliases_are_kinds():
    assert set(kinds.KIND_ALIASES.values()) <= set(lssa.io.record.KINDS)
    assert kinds.resolve_kind("Uniaxial") == kinds.resolve_kind("Pull-to-failure") == "tensile"
    assert kinds.resolve_kind("Tensile ISO 527", key="type of test") == "tensile"
    assert kinds.declared_kind({"type of test": "Pull-to-failure"}) == "tensile"
    # a thickness alone (a sleeve's wall) does not make an actuator test a coupon
    assert kinds.guess_kind({"extension", "force"}, {"wall thickness": "1.2 mm"}) == "stiffness"
    assert kinds.guess_kind({"extension", "force"}, {"width": "6 mm", "thickness": "3 mm"}) == "tensile"
    # a cyclic test is never guessed
    assert kinds.guess_kind({"time", "extension", "force"}, {}) == "stiffness"


# -- the two CSV paths agree on the edge cases ---------------------------------------------------------


def test_a_time_column_without_a_unit_is_refused_by_both_readers(tmp_path):
    # read_test took a bare 'time' for seconds; lssa's own CSV reader refused it: no unit is assumed
    t = np.linspace(0.0, 50.0, 12)
    path = tmp_path / "cyclic.csv"
    path.write_text(
        "# test: cyclic\ntime,extension [mm],force [N]\n"
        + "".join(f"{a},{5 * np.sin(a / 5)},{np.sin(a / 5)}\n" for a in t)
    )
    for read, options in ((read_experiment, {}), (read_experiment, {"delimiter": ","}), (lssa.read_test, {})):
        with pytest.raises(lssa.InputError) as info:
            quiet(read, path, "cyclic", **options)
        assert str(info.value).startswith(f"{path}: line 2, column 'time': no unit; write it as 'time [s]'")
    assert "line 2, column 'time': no unit" in one_line_error(run("fit-hysteresis", path), path)


def test_a_force_in_dashes_is_refused_by_both_readers(tmp_path):
    # lssa's own CSV reader read '[-]' as a factor of 1 whatever the quantity: a force in N, silently
    path = tmp_path / "fk.csv"
    path.write_text("# test: stiffness\nextension [mm],force [-]\n0,0\n10,21\n20,44\n")
    for read, options in ((read_experiment, {}), (read_experiment, {"delimiter": ","}), (lssa.read_test, {})):
        with pytest.raises(lssa.InputError) as info:
            quiet(read, path, "stiffness", **options)
        assert str(info.value) == f"{path}: line 2, column 'force [-]': '-' is not a unit of force (e.g. N)"
    assert one_line_error(run("fit-stiffness", path), path) == f"lssa: error: {info.value}"
    # a strain or a stretch in '-' is what it always was
    ok = tmp_path / "t.csv"
    ok.write_text("stretch [-],strain [1],nominal stress [MPa]\n1,0,0\n1.5,0.5,1\n")
    assert quiet(read_experiment, ok, "tensile", columns={"stretch": "stretch [-]"}).data[
        "stretch"
    ].tolist() == [
        1.0,
        1.5,
    ]


def test_a_coupon_without_its_size_reads_alike_in_lssas_csv_and_is_refused_in_an_export(tmp_path):
    # lssa's own CSV documents the ASTM D638 type IV coupon (25 mm gauge, 6 mm x 3.2 mm) for load and
    # extension without a size: the tensile reader took it, read_test and read_experiment refused it.
    # Now every reader of lssa's CSV takes it and says so; an instrument's export has no default
    path = tmp_path / "raw.csv"
    path.write_text("# test: tensile\nextension [mm],force [N]\n0,0\n10,5\n20,8\n30,10\n40,12\n")
    stretch = 1.0 + np.array([0, 10, 20, 30, 40]) / 25.0
    stress = np.array([0, 5, 8, 10, 12]) / 19.2
    said = "ASTM D638 type IV values used: gauge length 25 mm, width 6 mm, thickness 3.2 mm"
    with pytest.warns(lssa.io.reader.SpecimenDefaultsWarning, match=said):
        (data,) = read_tensile_data(path, "uniaxial")
    test = lssa.read_test(path)
    assert any(said in note for note in test.notes)
    with pytest.warns(lssa.io.reader.ReadingNote, match=said):
        experiment = read_experiment(path)
    for got in (
        (data.stretch, data.stress),
        (test.data["stretch"], test.data["nominal stress"]),
        (experiment.data["stretch"], experiment.data["nominal stress"]),
    ):
        assert np.asarray(got[0]).tolist() == pytest.approx(stretch.tolist(), rel=1e-15)
        assert np.asarray(got[1]).tolist() == pytest.approx(stress.tolist(), rel=1e-15)
    # the same file with a size reads it, in every reader
    sized = tmp_path / "sized.csv"
    sized.write_text("# gauge length: 50 mm\n# area: 10 mm^2\n" + path.read_text())
    for got in (
        quiet(read_tensile_data, sized, "uniaxial")[0].stress,
        lssa.read_test(sized).data["nominal stress"],
        quiet(read_experiment, sized).data["nominal stress"],
    ):
        assert np.asarray(got).tolist() == pytest.approx((np.array([0, 5, 8, 10, 12]) / 10.0).tolist())
    # an export: refused by every reader, naming --specimen
    export = tmp_path / "export.csv"
    export.write_text("Test;tensile\n\nExtension (mm);Load (N)\n0;0\n10;5\n20;8\n30;10\n40;12\n")
    for read in (lssa.read_test, read_experiment):
        with pytest.raises(lssa.InputError, match="--specimen"):
            quiet(read, export)
    assert "--specimen" in one_line_error(run("fit-material", export, "--model", "neo_hookean"), export)


def test_fit_stiffness_reads_what_compare_reads_as_stiffness(tmp_path):
    path = tmp_path / "fk.csv"
    path.write_text(
        "# test: stiffness\n# wall thickness: 1.2 mm\nextension [mm],force [N]\n0,0\n10,21\n20,44\n"
    )
    assert quiet(read_stiffness, path).data["force"].tolist() == [0.0, 21.0, 44.0]
    assert quiet(read_experiment, path).kind == quiet(lssa.read_test, path).kind == "stiffness"


@pytest.mark.parametrize(
    "text, kind, says",
    [
        # a pressure column in a stiffness test: refused by lssa's CSV reader; read_test dropped it silently
        (
            "extension [mm],force [N],pressure [kPa]\n0,1,0\n1,2,0\n",
            "stiffness",
            "line 1: unexpected column 'pressure [kPa]' in this kind of test",
        ),
        # a last row without its force: read_test dropped it (as a shorter specimen side by side), the table
        # reader refused it; in lssa's own CSV both refuse it, and say it alike (the table said "'' is not a number")
        ("extension [mm],force [N]\n0,1\n1,2\n2,\n", "stiffness", "line 4, column 'force [N]': empty cell"),
        ("extension [mm],force [N]\n0,1\n1,\n2,3\n", "stiffness", "line 3, column 'force [N]': empty cell"),
        # two columns of a quantity the test does not read: read_test read the file, the table reader refused it
        ("extension [mm],force [N],time [s],time [min]\n0,1,0,0\n1,2,1,1\n", "stiffness", None),
        ("extension [mm],force [N],mass [kg],mass [g]\n0,1,0,0\n1,2,1,1\n", "stiffness", None),
    ],
)
def test_lssas_csv_and_read_test_accept_and_refuse_alike(tmp_path, text, kind, says):
    path = tmp_path / "f.csv"
    path.write_text(text)
    assert lssa.io.reader.is_plain(path)
    readings = []
    for options in ({}, {"delimiter": ","}):  # the table reader; read_test (any reader option sends it there)
        if says is None:
            readings.append(quiet(read_experiment, path, kind, **options).data.to_dict("list"))
        else:
            with pytest.raises(lssa.InputError) as info:
                quiet(read_experiment, path, kind, **options)
            assert str(info.value) == f"{path}: {says}"
    if says is None:
        assert readings[0] == readings[1] == {"extension": [0.0, 1.0], "force": [1.0, 2.0]}
    else:
        with pytest.raises(lssa.InputError) as info:
            lssa.read_test(path, kind)
        assert str(info.value) == f"{path}: {says}"


@pytest.mark.parametrize("layout", ["lssa", "export"])
def test_fit_hysteresis_refuses_a_file_that_says_it_is_another_test(tmp_path, layout):
    t = np.linspace(0.0, 100.0, 21)
    header = [("time", "s"), ("extension", "mm"), ("force", "N")]
    rows = [(a, 10 * np.sin(a / 10) ** 2, 2 * np.sin(a / 10) ** 2) for a in t]
    path = write(tmp_path / "said", layout, {"test": "stiffness"}, header, rows)
    line = one_line_error(run("fit-hysteresis", path), path)
    assert "'# test: stiffness' makes it a stiffness test, and a hysteresis fit reads a cyclic test" in line
    # undeclared, or declared cyclic: read (a cyclic test is never guessed, so it is not refused as a guess)
    for metadata in ({}, {"test": "cyclic"}):
        path = write(tmp_path / str(len(metadata)), layout, metadata, header, rows)
        assert run("fit-hysteresis", path, "--format", "json").exit_code == 0
