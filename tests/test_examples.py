"""examples/: every file a command's help names ships there, and the synthetic tests are what they say.

cyclic.csv, log.tsv and coupon.csv are written by examples/make_examples.py from lssa's own models with
stated parameters and noise; the tests read them back through the commands a newcomer runs and
recover the stated parameters within what the noise allows.
"""

from __future__ import annotations

import importlib.util
import json
import re
import shlex
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from lssa.cli import COMMANDS, cli

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
OUTPUT_OPTIONS = {"-o", "--output", "--plot", "--residuals", "--export"}
SUFFIXES = (".csv", ".tsv", ".toml", ".xlsx", ".txt", ".json")


def _maker():
    spec = importlib.util.spec_from_file_location("make_examples", EXAMPLES / "make_examples.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _example_lines() -> list[tuple[str, list[str]]]:
    lines = []
    for name in COMMANDS:
        text = CliRunner().invoke(cli, [name, "--help"], terminal_width=200).output
        for line in text.splitlines():
            line = line.split("#", 1)[0].strip()
            if line.startswith("lssa "):
                lines.append((name, shlex.split(line)))
    return lines


def _files(words: list[str]) -> tuple[list[str], list[str]]:
    """(inputs, outputs) among the file names of one example line."""
    inputs, outputs = [], []
    for i, word in enumerate(words):
        if not word.endswith(SUFFIXES) or "=" in word:
            continue
        (outputs if i and words[i - 1] in OUTPUT_OPTIONS else inputs).append(word)
    return inputs, outputs


def test_the_help_texts_have_examples():
    lines = _example_lines()
    assert len(lines) >= 15 and {"extract", "fit-hysteresis", "fit-material"} <= {n for n, _ in lines}


def test_every_file_a_help_text_names_ships_in_examples():
    lines = _example_lines()
    written = {Path(out).name for _, words in lines for out in _files(words)[1]}
    # directories another example writes (lssa surrogate ... -o out/surrogate writes out/surrogate/model.json)
    folders = {
        Path(words[i + 1]) for _, words in lines for i, w in enumerate(words[:-1]) if w in OUTPUT_OPTIONS
    }
    missing = []
    for name, words in lines:
        for path in _files(words)[0]:
            if Path(path).name in written or (ROOT / path).is_file():  # another example's output; shipped
                continue
            if any(folder in Path(path).parents for folder in folders):  # inside another example's output
                continue
            if not (EXAMPLES / path.removeprefix("examples/")).is_file():
                missing.append(f"lssa {name}: {path}")
    assert not missing, missing


def test_the_synthetic_files_are_what_make_examples_writes(tmp_path):
    maker = _maker()
    maker.main(tmp_path)
    for name in maker.FILES:
        assert (tmp_path / name).read_bytes() == (EXAMPLES / name).read_bytes(), name


def _invoke(*args):
    result = CliRunner().invoke(cli, [str(a) for a in args])
    assert result.exit_code == 0, result.output
    return result


def test_the_log_gives_the_model_forces_back():
    """extract finds the 4 plateaus; each mean force is my-sleeve.toml's Eq. 14 at 125 kPa (what made the log)
    within 5 standard errors of a mean of ~250 samples of sd 0.5 N (0.16 N)."""
    import lssa

    maker = _maker()
    data = json.loads(
        _invoke("extract", EXAMPLES / "log.tsv", "--case", "prescribed_extension", "--format", "json").stdout
    )
    assert len(data) == len(maker.LOG_EXTENSIONS)
    model = lssa.load_actuator(EXAMPLES / "my-sleeve.toml").force(0.125, np.array(maker.LOG_EXTENSIONS)).force
    for row, y, f in zip(data, maker.LOG_EXTENSIONS, model):
        se = maker.LOG_NOISE["force"] / np.sqrt(row["samples"])
        assert row["extension [mm]"] == pytest.approx(y, abs=0.02)
        assert row["pressure [kPa]"] == pytest.approx(125.0, abs=0.3)
        assert abs(row["force [N]"] - f) < 5 * se, (row, f)


def test_the_cyclic_test_gives_its_bouc_wen_parameters_back():
    """fit-hysteresis recovers the stated Bouc-Wen parameters, each within 4 of its standard errors."""
    maker = _maker()
    data = json.loads(
        _invoke("fit-hysteresis", EXAMPLES / "cyclic.csv", "--model", "bouc_wen", "--format", "json").stdout
    )
    text = json.dumps(data)
    for key, true in maker.CYCLIC.items():
        value, se = _parameter(data, key)
        assert abs(value - true) < 4 * se, (key, value, se, true, text[:300])


def _parameter(data: dict, key: str) -> tuple[float, float]:
    for name, value in data.items():
        if name == key:
            number, _, err = str(value).partition("±")
            return float(number), float(err)
    raise AssertionError(f"{key} not in {list(data)}")


def test_the_coupon_reads_as_table_1s_curve():
    """The coupon's stress at 100 % and 600 % is Table 1's MR5 (hand: lssa.materials.TPU85A), within the
    noise (sd 1 % + 0.01 MPa, so 4 sd)."""
    import lssa

    lines = (EXAMPLES / "coupon.csv").read_text(encoding="utf-8").splitlines()
    rows = {float(a): float(b) for a, b in (line.split(",") for line in lines if re.match(r"^\d", line))}
    for strain in (100.0, 600.0):
        model = float(lssa.materials.TPU85A.stress("uniaxial", 1.0 + strain / 100.0))
        assert abs(rows[strain] - model) < 4 * (0.01 * model + 0.01), (strain, rows[strain], model)
    _invoke("fit-material", EXAMPLES / "coupon.csv", "--case", "uniaxial", "--model", "neo_hookean")


def test_my_sleeve_says_what_it_leaves_out():
    """examples/my-sleeve.toml is not the shipped paper design: its header names every table of
    paper.toml that it leaves out, and the values it claims. Hand check of the claim "R2i = 25.35 mm
    from Fig. 5's 112 N at 125 kPa": A1 + A2 - A3 = (112 - 0.2246) / 0.125 = 894.2 mm² at rest
    (0.01 mm² is R2i's rounding to 0.01 mm, times dA/dR2i of about 2 pi (2 R2i + 2 S cos 25 deg))."""
    import tomllib

    import lssa

    text = (EXAMPLES / "my-sleeve.toml").read_text(encoding="utf-8")
    header = "\n".join(line for line in text.splitlines() if line.startswith("#"))
    mine = tomllib.loads(text)
    paper = tomllib.loads((ROOT / "src" / "lssa" / "data" / "paper.toml").read_text(encoding="utf-8"))
    left_out = [t for t in paper if t not in mine]
    assert left_out and "leaves out" in header
    for table in left_out:
        if table in ("fem", "ties"):  # what changes a result (the FE); the metadata's extra keys do not
            assert f"[{table}]" in header, table
    design = lssa.load_actuator(EXAMPLES / "my-sleeve.toml")
    assert float(design.pressure_area(0.0)) == pytest.approx((112 - 0.2246) / 0.125, abs=0.5)
    assert design.geometry.fold_walls == 16 and design.geometry.fold_length == 4.33
    assert design.ties is None and not design.fem
