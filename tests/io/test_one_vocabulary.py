"""One reader (issue 26, item 2): one column vocabulary and one header parser behind the table reader
(lssa's own CSV, :func:`lssa.io.tables.read_table`) and the instrument reader (:func:`lssa.read_test`).

Every name one accepts, the other recognises as the same quantity with the same kind of unit; a header
splits the same way in both; and a file in lssa's own CSV with an instrument's column names is read
alike by every command (fit-stiffness, fem-calibrate, compare) and by :func:`lssa.read_test`.
"""

from __future__ import annotations

import itertools
import json
import warnings
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

import lssa
from lssa.cli import cli
from lssa.io import columns, experiments, reader, tables
from lssa.io.columns import LSSA_NAMES, NAMES, OPTION_KEYS, QUANTITIES, UNIT_KINDS, recognise
from lssa.units import UNITS

SPELLINGS = [(key, spelling) for key, q in QUANTITIES.items() for spelling in q.spellings]


@pytest.mark.parametrize("spelling, name", list(tables.VARIABLE_MAP.items()))
def test_every_name_the_table_reader_accepts_is_recognised_as_the_same_quantity(spelling, name):
    key = recognise(spelling)
    assert key is not None and LSSA_NAMES[key] == name
    assert tables.parse_header(spelling)[0] == name  # ('stretch [-]' is its name and its unit)


@pytest.mark.parametrize("key", list(QUANTITIES))
def test_lssa_names_and_keys_are_one_quantity_in_both_readers(key):
    quantity = QUANTITIES[key]
    # lssa's own name ('nominal stress', 'true strain') is recognised by the instrument reader ...
    assert recognise(quantity.name) == key
    # ... and every spelling the instrument reader knows is the table reader's name of that quantity
    assert {tables.VARIABLE_MAP[s] for s in quantity.spellings} == {quantity.name}
    assert all(recognise(s) == key for s in quantity.spellings)
    # one kind of unit, whichever reader asks, by key or by name
    assert UNIT_KINDS[key] == UNIT_KINDS[quantity.name] == reader._KIND_OF[key] == quantity.kind
    assert quantity.kind in UNITS or quantity.kind == "text"
    assert all(OPTION_KEYS[option] == key for option in quantity.options)


def test_every_table_is_a_view_of_the_one_vocabulary():
    assert set(tables.VARIABLE_MAP) == {s for _, s in SPELLINGS}
    assert NAMES == {key: q.spellings for key, q in QUANTITIES.items()}
    assert set(OPTION_KEYS.values()) == set(QUANTITIES)
    assert "VARIABLE_MAP" in tables.__all__  # documented (docs/experiments.md): kept, as a view
    # no spelling means two quantities
    assert len({s for _, s in SPELLINGS}) == len(SPELLINGS)
    # the kinds lssa's CSV readers ask for are the vocabulary's
    for required, optional, forbidden in experiments._COLUMNS.values():
        for name, kind in {**required, **optional}.items():
            assert UNIT_KINDS[name] == kind, name
        assert all(name in UNIT_KINDS for name in forbidden)


HEADERS = [
    "Extension (mm)",
    "force [kN]",
    "Pressure_kPa",
    "Tensile strain (Extension)",
    "Tensile strain (Extension) (%)",
    "Strain [mm]",
    "Engineering Stress (MPa)",
    "True Strain",
    "True stress [psi]",
    "Standard force (N)",
    "Crosshead displacement [in]",
    "Eng. strain (%)",
    "Zeit [s]",
    "Dehnung [%]",
    "Temperature (C)",
    "Sample No.",
    "loadcase",
    "\ufeffTime (s)",
    "stretch [-]",
    "λ",
]


@pytest.mark.parametrize("header", HEADERS)
def test_one_header_parser(header):
    parsed = columns.parse_header(header)
    assert tables.parse_header(header) == (parsed.column, parsed.unit)
    assert recognise(header) == parsed.key
    if parsed.key is not None:
        assert tables.parse_header(header)[0] == LSSA_NAMES[parsed.key]


_UNIT = {"length": "in", "force": "kN", "pressure": "kPa", "time": "min", "stress": "psi", "mass": "g"}


@pytest.mark.parametrize("key, spelling", [(k, s) for k, s in SPELLINGS if QUANTITIES[k].kind != "text"])
def test_every_spelling_with_a_unit_splits_alike(key, spelling):
    unit = _UNIT.get(QUANTITIES[key].kind, "-")
    for header in (f"{spelling} [{unit}]", f"{spelling.title()} ({unit})"):
        parsed = columns.parse_header(header)
        assert (parsed.key, parsed.unit) == (key, unit), header
        assert tables.parse_header(header) == (QUANTITIES[key].name, unit), header


def _plain(path, extension_header, force_header, y, force):
    lines = [f"{extension_header},{force_header}"] + [f"{float(a)!r},{float(b)!r}" for a, b in zip(y, force)]
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


EXTENSIONS = NAMES["extension"]
FORCES = list(itertools.islice(itertools.cycle(NAMES["force"]), len(EXTENSIONS)))


@pytest.mark.parametrize("extension, force", list(zip(EXTENSIONS, FORCES)))
def test_lssas_csv_with_any_spelling_is_read_alike_by_both_readers(tmp_path, extension, force):
    y = np.array([0.0, 0.5, 1.0, 1.5])
    fk = np.array([-0.0002246, 0.0008, 0.0021, 0.0035])
    path = _plain(tmp_path / "fk.csv", f"{extension.title()} (in)", f"{force} [kN]", y, fk)
    assert reader.is_plain(path)  # lssa's own CSV: read_experiment takes the table reader
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        table = lssa.io.experiments.read_stiffness(path)  # fit-stiffness, fem-calibrate
        compared = lssa.io.experiments.read_experiment(path, "stiffness")  # compare, calibrate
        test = lssa.read_test(path, "stiffness")  # the instrument reader, extract
    for frame in (table.data, compared.data, test.data):
        assert frame["extension"].tolist() == (y * 25.4).tolist()
        assert frame["force"].tolist() == (fk * 1000.0).tolist()


def run(*args):
    return CliRunner().invoke(cli, [str(a) for a in args])


@pytest.mark.parametrize(
    "extension, force",
    [("Crosshead (mm)", "Standard force (N)"), ("Stroke [mm]", "Load cell [N]"), ("y_mm", "Fy_N")],
)
def test_a_file_fit_stiffness_reads_fem_calibrate_and_compare_read_alike(
    tmp_path, monkeypatch, extension, force
):
    # Eq. 10 at 2 mm steps, in lssa's own CSV under an instrument's names and under lssa's: every
    # command gives the same answer for both, and fem-calibrate is given the points fit-stiffness fits
    y = np.arange(0.0, 41.0, 4.0)
    fk = np.round(4.1481e-4 * y**3 + 1.2865e-2 * y**2 + 2.0789 * y - 0.2246, 6)
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    named = _plain(tmp_path / "a" / "fk.csv", extension, force, y, fk)
    own = _plain(tmp_path / "b" / "fk.csv", "extension [mm]", "force [N]", y, fk)
    assert reader.is_plain(named) and reader.is_plain(own)

    def answer(*args):
        out = {}
        for path in (named, own):
            result = run(*[path if a == "FILE" else a for a in args])
            assert result.exit_code == 0, result.output
            out[path] = result.stdout.replace(str(path), "FILE")
        assert out[named] == out[own]
        return out[own]

    fit = json.loads(answer("fit-stiffness", "FILE", "--format", "json"))
    assert fit["points"] == y.size
    compared = json.loads(answer("compare", "paper", "FILE", "--case", "stiffness", "--format", "json"))
    assert compared
    import lssa.fem.identify

    given = []

    def record(actuator, extension, force, **kwargs):
        given.append((np.asarray(extension).tolist(), np.asarray(force).tolist()))
        raise SystemExit(0)

    monkeypatch.setattr(lssa.fem.identify, "fem_calibrate", record)
    monkeypatch.setattr("lssa.cli.fem._need_felupe", lambda: None)
    answer("fem-calibrate", "paper", "FILE")
    assert given == [(y.tolist(), fk.tolist())] * 2


EXAMPLES = sorted((Path(__file__).parents[2] / "examples").glob("*.csv"))


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
def test_the_shipped_csv_files_read_alike_through_either_reader(path):
    # lssa's own CSV goes to the table reader; any reader option sends it to read_test instead (as an
    # instrument export is read): the two readings are the same to the bit
    assert reader.is_plain(path)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        # (coupon.csv's '# test: uniaxial' is tensile: lssa.io.kinds.KIND_ALIASES)
        kind = lssa.read_test(path).kind
        plain = experiments.read_experiment(path, kind)
        instrument = experiments.read_experiment(path, kind, delimiter=",")
    assert plain.kind == instrument.kind == kind
    assert list(plain.data.columns) == list(instrument.data.columns)
    for column in plain.data.columns:
        assert plain.data[column].tolist() == instrument.data[column].tolist(), column
    assert plain.lines == instrument.lines
    # and one reading of the '# key: value' lines
    assert tables.read_preamble(path)[0] == dict(lssa.read_test(path).metadata)


def test_one_metadata_line(tmp_path):
    path = tmp_path / "fk.csv"
    path.write_text(
        "# Test: stiffness\n# specimen_ID: LSSA-1\n# Gauge   length: 25 mm\n# not metadata\n"
        "Crosshead (mm),Load (N)\n0,0\n1,2\n"
    )
    expected = {"test": "stiffness", "specimen id": "LSSA-1", "gauge length": "25 mm"}
    assert tables.read_preamble(path) == (expected, ["extension", "force"])
    assert dict(lssa.read_test(path).metadata) == expected
    assert columns.METADATA_LINE.match("# a: b") and not columns.METADATA_LINE.match("# 1a: b")
    twice = tmp_path / "twice.csv"
    twice.write_text("# pressure: 1 kPa\n# Pressure: 2 kPa\nextension [mm],force [N]\n0,0\n1,2\n")
    for read in (tables.read_preamble, lssa.read_test):
        with pytest.raises(lssa.InputError, match="line 2: '# Pressure:' is given twice"):
            read(twice)
