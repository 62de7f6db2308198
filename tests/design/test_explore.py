"""lssa.design.explore without a browser: the sliders, the page's input checks, Eq. 14's numbers
against hand values, the written design file and where it may be written."""

import math

import numpy as np
import pytest

from lssa.design import explore
from lssa.errors import InputError
from lssa.io.design import load_actuator

# The sleeve of these tests (the paper design's values when this was written, held here so that a
# change to the shipped design does not move these hand values): R1o = R2i = 25.35 mm, R1i = R3i
# = 20 mm, S = 4.33 mm, θ0 = 25°, n = 16, Eq. 10's FK (FK(0) = -0.2246 N), wall 0.4834 mm, 8 ties.
SLEEVE_TOML = """
[metadata]
name = "sleeve"
source = "tests/design/test_explore.py"
identified_from = { fold_length = "fig5.limit" }

[geometry]
cap_outer_radius = "25.35 mm"
cap_inner_radius = "20 mm"
outer_wall_radius = "25.35 mm"
inner_wall_radius = "20 mm"
fold_length = "4.33 mm"
fold_angle = "25 deg"
fold_walls = 16

[stiffness]
coefficients = [4.1481e-4, 1.2865e-2, 2.0789, -0.2246]
source = "Eq. 10"

[fem]
wall_thickness = "0.4834 mm"
fold_fillet = "0.4 mm"

[ties]
levels = "all"
thickness = "0.5 mm"
width = "2 mm"
count = 8
"""
R1O, R1I, R2I, R3I, S, N, T = 25.35, 20.0, 25.35, 20.0, 4.33, 16, 0.4834
FK0 = -0.2246


def sleeve(directory) -> str:
    """The sleeve's design file in `directory`; its path."""
    path = directory / "sleeve.toml"
    path.write_text(SLEEVE_TOML, encoding="utf-8")
    return str(path)


@pytest.fixture(scope="module")
def base(tmp_path_factory):
    return load_actuator(sleeve(tmp_path_factory.mktemp("sleeve")))


def pressure_area(theta: float) -> float:
    """A1 + A2 - A3 by hand (Eqs 6-8): A2 - A3 = π[(R2i + S c)² - R2i²] - π[(R3i + S c)² - R3i²]
    = 2π S c (R2i - R3i) with c = cos θ. [mm²]"""
    return math.pi * (R1O**2 - R1I**2) + 2 * math.pi * S * math.cos(theta) * (R2I - R3I)


def test_the_sliders_open_at_the_design_with_their_units(base):
    by_key = {c.key: c for c in explore.controls(base)}
    assert by_key["geometry.outer_wall_radius"].value == R2I
    assert by_key["geometry.fold_angle"].value == 25.0 and by_key["geometry.fold_angle"].unit == "deg"
    assert by_key["geometry.fold_walls"].value == N and by_key["geometry.fold_walls"].kind == "count"
    assert by_key["fem.wall_thickness"].value == T
    assert by_key["ties.count"].value == 8  # SLEEVE_TOML: [ties] count = 8
    assert by_key["pressure"].value == 125.0 and by_key["pressure"].title == "pressure P [kPa]"
    # every slider's label carries its unit, and its range holds its value
    for c in by_key.values():
        assert c.title.endswith(f"[{c.unit}]")
        assert c.start <= c.value <= c.end


def test_the_blocked_force_follows_a_moved_slider_by_hand(base):
    # Eq. 14 at y = 0: Fy = P (A1 + A2 - A3) - FK(0); θ0 moved to 30° and P to 150 kPa
    specs = explore.controls(base)
    design, p = explore.design_from(base, specs, {"geometry.fold_angle": 30.0, "pressure": 150.0}, ties=True)
    assert p == pytest.approx(0.150, rel=1e-15)
    e = explore.evaluate(design, p)
    expected = 0.150 * pressure_area(math.radians(30.0)) - FK0
    assert e.blocked_force == pytest.approx(expected, rel=1e-12)  # the same closed form: rounding only
    assert e.pressure_area == pytest.approx(pressure_area(math.radians(30.0)), rel=1e-12)
    # the stroke n S (1 - sin θ0) by hand
    assert e.stroke == pytest.approx(N * S * (1 - math.sin(math.radians(30.0))), rel=1e-12)
    # the curve's last point is the stroke, where cos θ = 0: Fy = P A1 - FK(stroke)
    y = e.stroke
    fk = 4.1481e-4 * y**3 + 1.2865e-2 * y**2 + 2.0789 * y - 0.2246
    assert e.extension[-1] == y
    assert e.force[-1] == pytest.approx(0.150 * math.pi * (R1O**2 - R1I**2) - fk, rel=1e-9)


def test_the_wall_gaps_by_hand(base):
    # the sleeve's walls: g = R2i - R3i = 5.35 mm, g cos 25° = 4.85 mm > S, so the closest points
    # are a fold apex and the other wall's leg end, sqrt(S² - 2 g S cos θ + g²), less t; a wall's
    # own legs S sin 2θ apart (θ <= 45°), less t (lssa.design.spec's closed forms)
    e = explore.evaluate(base, 0.125)
    g, c = R2I - R3I, math.cos(math.radians(25.0))
    assert e.wall_thickness == T
    assert e.wall_gap == pytest.approx(math.sqrt(S**2 - 2 * g * S * c + g**2) - T, rel=1e-12)
    assert e.fold_gap == pytest.approx(S * math.sin(math.radians(50.0)) - T, rel=1e-12)
    html = explore._numbers_html(e)
    assert "interpenetrate" not in html
    # walls 1 mm apart with 4.33 mm folds at 25°: g cos θ < S, legs g sin θ = 0.42 mm apart < t
    design, _ = explore.design_from(
        base, explore.controls(base), {"geometry.outer_wall_radius": 21.0}, ties=False
    )
    close = explore.evaluate(design, 0.125)
    assert close.wall_gap == pytest.approx(1.0 * math.sin(math.radians(25.0)) - T, rel=1e-12)
    assert "the walls interpenetrate" in explore._numbers_html(close)


def test_the_extension_limit_at_the_stroke_and_at_rest(base):
    specs = explore.controls(base)
    # 300 kPa: Fy(stroke) = P A1 - FK(40 mm) = 0.3 x 762.2 - 130.5 > 0, so the folds open fully
    design, p = explore.design_from(base, specs, {"pressure": 300.0}, ties=True)
    e = explore.evaluate(design, p)
    assert e.limited_by == "stroke" and e.extension_limit == pytest.approx(e.stroke, rel=1e-12)
    assert "beyond the 0–200 kPa" in explore._numbers_html(e)  # 300 kPa is outside the tests
    # 0 kPa: Fy(0, 0) = -FK(0) = +0.2246 N; the sleeve moves to the root of FK, 0.108 mm (Eq. 10:
    # 2.0789 y ≈ 0.2246 to first order: 0.1080 mm; the cubic's root 0.10799 mm)
    design, p = explore.design_from(base, specs, {"pressure": 0.0}, ties=True)
    e = explore.evaluate(design, p)
    root = np.roots([4.1481e-4, 1.2865e-2, 2.0789, -0.2246])
    real = float(root[np.abs(root.imag) < 1e-12].real[0])
    assert e.limited_by == "balance" and e.extension_limit == pytest.approx(real, abs=1e-6)


@pytest.mark.parametrize(
    "values, message",
    [
        ({"pressure": 301.0}, "page: pressure P [kPa]: 301: must be in [0, 300] kPa"),
        ({"geometry.fold_angle": -1.0}, "θ₀ fold angle at rest [deg]: -1: must be in [0, 85] deg"),
        ({"geometry.fold_walls": 3.5}, "n fold walls [-]: 3.5: must be a whole number"),
        ({"geometry.fold_length": float("nan")}, "S fold length [mm]: nan: must be finite"),
        ({"geometry.fold_length": "__import__('os')"}, "must be a number"),  # never evaluated
        ({"ties.count": True}, "tie strips per level [-]: True: must be a number"),
        ({"geometry.bogus": 1.0}, "page: unknown control 'geometry.bogus'"),
        # inside each slider's range, but R3i >= R2i: SleeveGeometry's own check, as a design file's
        ({"geometry.inner_wall_radius": 30.0}, "inner_wall_radius = 30 mm: must be smaller than"),
    ],
)
def test_page_input_is_checked_like_a_design_file(base, values, message):
    with pytest.raises(InputError) as info:
        explore.design_from(base, explore.controls(base), values, ties=True)
    assert message in str(info.value)
    assert "\n" not in str(info.value)


def test_the_written_design_file_round_trips_and_says_what_it_is(base, tmp_path):
    specs = explore.controls(base)
    design, _ = explore.design_from(
        base, specs, {"geometry.fold_angle": 30.0, "fem.wall_thickness": 0.6, "ties.count": 6}, ties=True
    )
    text = explore.explored_design_toml(design, "sleeve.toml", {"geometry.fold_angle": "was 25 deg"})
    target = explore.SaveTarget(tmp_path / "new.toml")
    path = target.write(text)
    back = load_actuator(path)
    assert back.geometry.fold_angle == pytest.approx(math.radians(30.0), rel=1e-10)
    assert back.geometry.outer_wall_radius == R2I and back.geometry.fold_walls == N
    assert back.fem["wall_thickness"] == "0.6 mm" and back.ties["count"] == 6
    assert back.stiffness.coefficients == base.stiffness.coefficients
    # the starting design's "identified from" no longer holds for changed values: not copied
    assert "identified_from" not in back.metadata
    assert back.metadata["status"] == "set by hand in lssa explore: not measured, not identified"
    assert "NOT re-derived for the changed geometry" in text
    assert 'fold_angle = "30 deg"  # set in lssa explore (was 25 deg)' in text
    # without ties: no [ties] table
    bare, _ = explore.design_from(base, specs, {}, ties=False)
    assert "[ties]" not in explore.explored_design_toml(bare, "sleeve.toml", {"ties": "removed"})


def test_the_save_target_never_overwrites_a_file_it_did_not_write(tmp_path):
    existing = tmp_path / "mine.toml"
    existing.write_text("keep me", encoding="utf-8")
    with pytest.raises(InputError, match="exists; pass --overwrite"):
        explore.SaveTarget(existing)
    assert existing.read_text(encoding="utf-8") == "keep me"
    explore.SaveTarget(existing, overwrite=True).write("replaced")
    assert existing.read_text(encoding="utf-8") == "replaced"
    # its own file, written earlier in the same run, is replaced by the next save
    target = explore.SaveTarget(tmp_path / "new.toml")
    target.write("first")
    target.write("second")
    assert (tmp_path / "new.toml").read_text(encoding="utf-8") == "second"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mine.toml", "new.toml"]  # no temporary left
    # a file that appears after the start (not this explorer's) is not replaced
    late = explore.SaveTarget(tmp_path / "late.toml")
    (tmp_path / "late.toml").write_text("someone else's", encoding="utf-8")
    with pytest.raises(InputError, match="exists"):
        late.write("mine")
    with pytest.raises(InputError, match="start lssa explore with --output PATH"):
        explore.SaveTarget(None).write("nowhere")


def test_the_wall_centre_line_by_hand():
    # two segments of 4 mm at 30°: out by 4 cos 30° = 3.4641 mm, up by 4 sin 30° = 2 mm each
    r, z = explore.wall_centre_line(20.0, 4.0, math.radians(30.0), 2)
    assert r == pytest.approx([20.0, 20.0 + 4 * math.cos(math.radians(30.0)), 20.0], rel=1e-15)
    assert z == pytest.approx([0.0, 2.0, 4.0], rel=1e-15)


def test_the_drawing_ranges_are_to_scale(base):
    e = explore.evaluate(base, 0.125)
    (r0, r1), (z0, z1) = explore._to_scale(base.geometry, e)
    # the same millimetres per pixel on both axes of the frame
    assert (r1 - r0) / explore._FRAME[0] == pytest.approx((z1 - z0) / explore._FRAME[1], rel=1e-12)
    assert r0 < R3I and r1 > R2I + S * math.cos(math.radians(25.0)) and z0 < 0


def test_an_array_design_is_refused(base):
    from lssa.model.actuator import Actuator
    from lssa.model.geometry import SleeveGeometry

    g = SleeveGeometry(25.0, 20.0, 25.0, 20.0, np.array([[7.0], [8.0]]), 0.0, 5)
    with pytest.raises(InputError, match="one design, not an array of 2"):
        explore.controls(Actuator(g, base.stiffness))
