"""TOML design files: the shipped paper design, round trips, and every kind of mistake."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

import lssa
from lssa import design_toml, load_actuator

GOOD = """
[metadata]
name = "test"
[geometry]
cap_outer_radius = "25 mm"
cap_inner_radius = "2 cm"
outer_wall_radius = "25 mm"
inner_wall_radius = "20 mm"
fold_length = "8 mm"
fold_angle = "0.1745329 rad"
fold_walls = 5
[stiffness]
coefficients = [0.0, 2.0, 0.0]
extension_unit = "mm"
force_unit = "N"
"""


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "design.toml"
    path.write_text(text, encoding="utf-8")
    return path


def test_units_are_converted(tmp_path):
    a = load_actuator(write(tmp_path, GOOD))
    assert a.geometry.cap_inner_radius == 20.0  # 2 cm
    assert math.degrees(a.geometry.fold_angle) == pytest.approx(10.0, rel=1e-6)
    assert a.name == "test"


def test_stiffness_units_are_converted(tmp_path):
    # F = 1 lbf/in · y: the coefficient in N/mm is 4.4482216 / 25.4 = 0.17512683.
    text = GOOD.replace(
        'coefficients = [0.0, 2.0, 0.0]\nextension_unit = "mm"\nforce_unit = "N"',
        'coefficients = [1.0, 0.0]\nextension_unit = "in"\nforce_unit = "lbf"',
    )
    a = load_actuator(write(tmp_path, text))
    assert a.stiffness.coefficients[0] == pytest.approx(4.4482216152605 / 25.4, rel=1e-9)


def test_paper_design_has_material_and_says_what_is_assumed(paper):
    assert paper.material.model == "mooney_rivlin_5"
    assert paper.material.parameters["C10"] == -3.1992  # Table 1
    assert "assumed" in paper.metadata["geometry_status"]
    assert paper.stiffness.coefficients == lssa.PAPER_EQ10.coefficients


def test_round_trip(tmp_path, paper):
    path = tmp_path / "copy.toml"
    path.write_text(design_toml(paper, comments={"geometry.fold_length": "± 0.1 mm"}), encoding="utf-8")
    again = load_actuator(path)
    assert again == paper
    assert "# ± 0.1 mm" in path.read_text()


def test_shipped_designs():
    assert "paper" in lssa.shipped_designs()


@pytest.mark.parametrize(
    "old, new, message",
    [
        ("fold_walls = 5\n", "", "[geometry]: missing key 'fold_walls'"),
        ("fold_walls = 5\n", "fold_walls = 5\nwall_colour = 1\n", "[geometry]: unknown key 'wall_colour'"),
        (
            '"25 mm"\ncap_inner',
            '"25 kPa"\ncap_inner',
            "[geometry] cap_outer_radius: expected a length (like mm), got '25 kPa' (a pressure)",
        ),
        ('"8 mm"', '"eight mm"', "[geometry] fold_length: cannot read 'eight mm' as a quantity"),
        ('"8 mm"', '"-8 mm"', "[geometry]: fold_length = -8 mm: must be positive"),
        ('"0.1745329 rad"', '"95 deg"', "[geometry]: fold_angle = 95 deg: must be in [0, 90) deg"),
        (
            '"2 cm"',
            '"30 mm"',
            "[geometry]: cap_inner_radius = 30 mm: must be smaller than cap_outer_radius = 25 mm",
        ),
        ("fold_walls = 5", 'fold_walls = "five"', "[geometry]: fold_walls = 'five': must be a whole number"),
        ("[0.0, 2.0, 0.0]", '[0.0, "2", 0.0]', "[stiffness]: coefficients[1] = '2': must be a finite number"),
        ('extension_unit = "mm"', 'extension_unit = "kPa"', "[stiffness] extension_unit: expected a length"),
        ("[stiffness]", "[stifness]", "unknown table 'stifness'"),
        ("[metadata]", "[metadata\n", "not valid TOML"),
        (
            '"25 mm"\ncap_inner',
            "25\ncap_inner",
            "[geometry] cap_outer_radius: 25 has no unit; give one, e.g. '25 mm'",
        ),
    ],
)
def test_bad_design_files_name_file_key_and_value(tmp_path, old, new, message):
    assert old in GOOD
    path = write(tmp_path, GOOD.replace(old, new, 1))
    with pytest.raises(lssa.InputError) as info:
        load_actuator(path)
    text = str(info.value)
    assert text.startswith(str(path)), text
    assert message in text, text
    assert "\n" not in text


def test_missing_design():
    with pytest.raises(lssa.InputError, match="no such design file, and no shipped design of that name"):
        load_actuator("no-such-design")


MATERIAL = """
[material]
model = "ogden_1"
mu1 = "0.6 MPa"
alpha1 = 1.3
"""


def test_material_constants_with_their_units(tmp_path):
    # moduli carry a stress unit; Ogden's exponent has none
    a = load_actuator(write(tmp_path, GOOD + MATERIAL.replace('"0.6 MPa"', '"600 kPa"')))
    assert dict(a.material.parameters) == {"mu1": pytest.approx(0.6), "alpha1": 1.3}
    again = tmp_path / "again.toml"
    again.write_text(design_toml(a))
    assert load_actuator(again).material == a.material


@pytest.mark.parametrize(
    "old, new, message",
    [
        ('model = "ogden_1"', 'model = "moony"', "[material]: model: unknown model 'moony'"),
        (
            "alpha1 = 1.3",
            "alpha1 = 1.3\nC10 = '1 MPa'",
            "[material]: unknown constant 'C10' for ogden_1 (expected mu1, alpha1)",
        ),
        ("alpha1 = 1.3", "", "[material]: missing constant 'alpha1' of ogden_1"),
        ('"0.6 MPa"', '"0.6 mm"', "[material] mu1: expected a stress (like MPa), got '0.6 mm' (a length)"),
    ],
)
def test_bad_material_tables(tmp_path, old, new, message):
    with pytest.raises(lssa.InputError) as info:
        load_actuator(write(tmp_path, GOOD + MATERIAL.replace(old, new)))
    assert message in str(info.value)
