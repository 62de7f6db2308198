"""Loaders of the four tests, the paper's embedded values, and bad input (one clear line)."""

import numpy as np
import pytest

from lssa import InputError
from lssa.io.experiments import read_experiment
from lssa.io.paper import paper_experiments, paper_values


def write(tmp_path, text, name="data.csv"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_prescribed_extension_in_other_units_and_instrument_headers(tmp_path):
    # 0.5 in = 12.7 mm, 0.112 kN = 112 N, 18.13 psi = 0.125 MPa (to 4 digits)
    path = write(
        tmp_path,
        "# pressure: 18.13 psi\n# temperature: 23 degC\nPosition (in),Load (kN)\n0,0.112\n0.5,0.060\n",
    )
    test = read_experiment(path)
    assert test.kind == "prescribed_extension"
    assert test.data["extension"].tolist() == pytest.approx([0.0, 12.7])
    assert test.data["force"].tolist() == pytest.approx([112.0, 60.0])
    assert test.data["pressure"].tolist() == pytest.approx([0.125, 0.125], rel=1e-3)
    assert test.metadata["temperature"] == "23 degC"


def test_pressure_column_with_suffix_header(tmp_path):
    path = write(tmp_path, "Extension_mm,Pressure_kPa,Fy [N]\n0,125,112\n10,100,60\n")
    test = read_experiment(path)
    assert test.data["pressure"].tolist() == pytest.approx([0.125, 0.1])


def test_cli_style_override_wins_over_file(tmp_path):
    path = write(tmp_path, "# pressure: 100 kPa\nextension [mm],force [N]\n0,1\n")
    test = read_experiment(path, "prescribed_extension", pressure="1.25 bar")
    assert test.data["pressure"].iloc[0] == pytest.approx(0.125)


def test_static_load_mass_column_and_metadata_load(tmp_path):
    a = read_experiment(write(tmp_path, "pressure [bar],mass [kg],force [lbf]\n2,3.5,29.2\n", "a.csv"))
    assert a.kind == "static_load"
    assert a.data["load"].iloc[0] == pytest.approx(3.5 * 9.80665)  # W = m g
    assert a.data["force"].iloc[0] == pytest.approx(29.2 * 4.4482216, rel=1e-6)
    b = read_experiment(
        write(tmp_path, "# load: 1 kg\n# test: static load\nP (kPa),Load (N)\n200,155\n", "b.csv")
    )
    assert b.kind == "static_load" and b.data["load"].iloc[0] == pytest.approx(9.80665)


def test_stiffness_and_tensile(tmp_path):
    s = read_experiment(write(tmp_path, "Displacement (mm),Force (N)\n0,0\n10,22.3\n", "s.csv"))
    assert s.kind == "stiffness" and s.data["force"].iloc[1] == 22.3
    t = read_experiment(write(tmp_path, "strain [%],stress [MPa]\n0,0\n100,5\n", "t.csv"))
    assert t.kind == "tensile" and t.data["stretch"].tolist() == pytest.approx([1.0, 2.0])
    # a coupon from force and extension: gauge length 25 mm, cross-section 4 mm x 6 mm
    c = read_experiment(
        write(
            tmp_path,
            "# gauge_length: 25 mm\n# cross_section: 24 mm^2\n# test: tensile\n"
            "extension [mm],force [N]\n0,0\n25,120\n",
            "c.csv",
        )
    )
    assert c.data["stretch"].tolist() == pytest.approx([1.0, 2.0])
    assert c.data["nominal stress"].tolist() == pytest.approx([0.0, 5.0])


@pytest.mark.parametrize(
    "text, kind, match",
    [
        ("extension [mm],force [N],pressure [kPa]\n0,1,0\n", "stiffness", "unexpected column 'pressure"),
        ("extension [mm],force [N]\n-1,1\n", "stiffness", "line 2, column 'extension \\[mm\\]'.*negative"),
        (
            "extension [mm],force [N]\n0,abc\n",
            "stiffness",
            "line 2, column 'force \\[N\\]': 'abc' is not a number",
        ),
        ("extension [mm],force [N]\n0,nan\n", "stiffness", "not a finite number"),
        ("extension [mm],force [N],force [kN]\n0,1,1\n", "stiffness", "duplicated column"),
        ("extension [furlong-ish],force [N]\n0,1\n", "stiffness", "column 'extension \\[furlong-ish\\]'"),
        ("extension [mm],force [N]\n0,1\n", "prescribed_extension", "no pressure"),
        ("pressure [kPa],force [N]\n0,1\n", "static_load", "no load"),
        ("stretch,stress [MPa]\n1,0\n1.5,1\n1.2,2\n", "tensile", "line 4, column 'stretch'.*decreases"),
        ("stretch,stress [MPa]\n-1,0\n", "tensile", "line 2, column 'stretch'.*not positive"),
        ("", "stiffness", "is empty"),
        ("force [N],time [s]\n1,0\n", "stiffness", "line 1: missing column 'extension'"),
    ],
)
def test_bad_input_is_one_line_naming_file_line_column(tmp_path, text, kind, match):
    path = write(tmp_path, text)
    with pytest.raises(InputError, match=match) as info:
        read_experiment(path, kind)
    assert "\n" not in str(info.value) and str(path) in str(info.value)


def test_binary_file_is_refused(tmp_path):
    path = tmp_path / "x.csv"
    path.write_bytes(b"\x89PNG\x00\x00\x01")
    with pytest.raises(InputError, match="not a text CSV"):
        read_experiment(path, "stiffness")


def test_paper_values_each_have_a_source():
    values = paper_values()
    assert values["source"].str.len().min() > 5
    assert set(values["kind"]) == {"constant", "measurement", "qualitative"}
    # Table 1 (the five constants and D1) and Eq. 10 are all there
    assert {"table1.C10", "table1.C01", "table1.C20", "table1.C11", "table1.C02", "eq10.a", "eq10.d"} <= set(
        values["id"]
    )


def test_paper_experiments_are_the_quoted_numbers():
    data = paper_experiments()
    # §3.1: 112, 72, 41, 19, ≈0 N at 0, 10, 20, 30, 40 mm, 125 kPa
    assert data["fig5"].data["force"].tolist() == [112, 72, 41, 19, 0]
    assert np.allclose(data["fig5"].data["pressure"], 0.125)
    # §3.2: 160 N (0 kg), 155 N (1 kg), 130 N (3.5 kg) at 200 kPa
    fig6 = data["fig6"].data
    at200 = fig6[np.isclose(fig6["pressure"], 0.2)]
    assert sorted(at200["force"]) == [130, 155, 160]


def test_one_record_for_every_reader(tmp_path):
    # read_test (the file as measured) and read_experiment (ready for the models) return one class,
    # with the units, the columns taken and the reader's notes; the paper's embedded data too
    import lssa
    from lssa.io.experiments import Experiment
    from lssa.io.record import TestData

    assert Experiment is TestData and lssa.TestData is TestData
    path = write(tmp_path, "Machine;Instron\n\nDisplacement (cm);Load (kN)\n0;0,5\n1;1,5\n", name="fk.txt")
    measured = lssa.read_test(path, "stiffness")
    with pytest.warns(UserWarning, match="columns taken"):
        ready = read_experiment(path, "stiffness")
    assert type(measured) is type(ready) is TestData
    for test in (measured, ready):
        # 1 cm = 10 mm, 0.5 kN = 500 N (exact decimal conversions)
        assert test.data["extension"].tolist() == [0.0, 10.0] and test.data["force"].tolist() == [
            500.0,
            1500.0,
        ]
        assert test.units == {"extension": "mm", "force": "N"} and test.lines == (4, 5)
        assert test.columns == {"extension": "Displacement (cm)", "force": "Load (kN)"}
        assert test.notes[0].startswith("columns taken") and test.path == str(path) and test.label == "fk"
    plain = write(tmp_path, "extension [mm],force [N]\n0,1\n2,3\n", name="own.csv")
    own = read_experiment(plain, "stiffness")
    assert own.units == {"extension": "mm", "force": "N"} and own.columns["force"] == "force [N]"
    assert all(type(t) is TestData for t in paper_experiments().values())
