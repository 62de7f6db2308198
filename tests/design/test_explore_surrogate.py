"""``lssa explore`` with a stiffness surrogate (``--surrogate MODEL.json``): FK(y) of the design on
the page from the surrogate, its band (Fy ± 2 sd of the surrogate's FK) and the numbers' ±, against a
small surrogate trained here on a closed-form stand-in for the FE (as tests/design/test_surrogate.py
does: no FE runs)."""

from __future__ import annotations

import json
import math
import textwrap
from pathlib import Path

import numpy as np
import pytest
from test_explore import SLEEVE_TOML

from lssa.design import explore
from lssa.errors import InputError
from lssa.io.design import load_actuator

pytest.importorskip("sklearn")

# a space around test_explore.py's sleeve (θ0 = 25°, S = 4.33 mm, t = 0.4834 mm) with 20 fold walls
# instead of 16: its stroke 20 × 4.33 mm × (1 - sin 25°) = 50.0 mm goes past the sampled 40 mm
SLEEVE_20 = SLEEVE_TOML.replace("fold_walls = 16", "fold_walls = 20").replace(
    'name = "sleeve"', 'name = "sleeve-20"'
)
SPEC = """
[space]
base = "sleeve-20.toml"
seed = 5

[vary]
"geometry.fold_angle" = { min = "22 deg", max = "28 deg" }
"geometry.fold_length" = { min = "4.0 mm", max = "4.6 mm" }
"fem.wall_thickness" = { min = "0.42 mm", max = "0.55 mm" }

[operating]
pressure = "125 kPa"
"""
EQ10 = (4.1481e-4, 1.2865e-2, 2.0789, -0.2246)
#: the sampled extensions of the small model (five GPs: quick to train) [mm]
EXTENSIONS = (0.0, 10.0, 20.0, 30.0, 40.0)


def scale(theta0: float, s: float, t: float) -> float:
    """The stand-in's FK / Eq. 10: a bending stiffness (t³, 1/S²), stiffer at a larger fold angle."""
    return (t / 0.4834) ** 3 * (4.33 / s) ** 2 * (1 + 0.8 * math.sin(theta0 - math.radians(25.0)))


def stand_in(space, row, extension):
    """FK(y) = scale × Eq. 10, plus a small ripple over the designs (±1.5 N at 40 mm), as an FE mesh
    that follows the geometry gives, so that the GP's std is not ~0 (its white-noise term takes it)."""
    theta0, s, t = row
    y = np.asarray(extension, dtype=float)
    ripple = 1.5 * (y / 40.0) * math.sin(40.0 * theta0 + 30.0 * s + 60.0 * t)
    return {
        "stiffness": list(scale(theta0, s, t) * np.polyval(EQ10, y) + ripple),
        "complete": True,
        "message": "stand-in",
        "seconds": 0.0,
    }


def train_model(directory: Path, samples: int = 10) -> tuple[str, Path, Path]:
    """The 20-wall sleeve's design file, a spec around it and a surrogate of the stand-in on it in
    `directory`: (design path, spec path, model path)."""
    from lssa.design import read_spec
    from lssa.design import surrogate as S

    design = directory / "sleeve-20.toml"
    design.write_text(SLEEVE_20, encoding="utf-8")
    spec = directory / "spec.toml"
    spec.write_text(textwrap.dedent(SPEC), encoding="utf-8")
    run = S.train(
        read_spec(spec),
        directory / "run",
        samples=samples,
        held_out=0,
        extension=EXTENSIONS,
        solve=stand_in,
        key=lambda space, row, extension: "s" + "-".join(f"{v:.12g}" for v in row).replace(".", "p"),
    )
    return str(design), spec, run.model.save(directory / "model.json")


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    directory = tmp_path_factory.mktemp("surrogate")
    design, spec, model = train_model(directory)
    return load_actuator(design), spec, model


@pytest.fixture(scope="module")
def page(trained):
    base, spec, model = trained
    return explore.open_surrogate(model, base)


def test_fk_is_the_surrogates_cubic_as_a_sweep_takes_it(trained, page):
    # the page's FK(y) is the cubic lssa.design.surrogate.polynomials fits for lssa sweep and
    # lssa optimize (least squares through the GP's FK at the sampled extensions)
    from lssa.design import read_spec
    from lssa.design.surrogate import horner, polynomials

    base, spec, model = trained
    text = spec.read_text().replace(
        "seed = 5", f'seed = 5\nstiffness = "surrogate"\nsurrogate = "{model.name}"'
    )
    spec_s = spec.with_name("spec-s.toml")
    spec_s.write_text(text, encoding="utf-8")
    space = read_spec(spec_s)
    specs = explore.controls(base)
    values = {"geometry.fold_angle": 26.5, "geometry.fold_length": 4.1, "fem.wall_thickness": 0.5}
    design, p = explore.design_from(base, specs, values, ties=True)
    e = explore.evaluate(design, p, at=20.0, surrogate=page)
    x = np.array([[math.radians(26.5), 4.1, 0.5]])
    cs, prediction, _ = polynomials(space, space.designs(x), np.ones(1, dtype=bool))
    np.testing.assert_allclose(
        e.stiffness_force, horner(np.repeat(cs, e.extension.size, 0), e.extension), rtol=1e-9, atol=1e-9
    )
    # and that is the stand-in's FK to the GP's error: scale × Eq. 10 (+ the ripple, < 0.3 N at 20 mm)
    fk20 = scale(math.radians(26.5), 4.1, 0.5) * np.polyval(EQ10, 20.0)
    assert abs(np.interp(20.0, e.extension, e.stiffness_force) - fk20) < 0.02 * fk20
    # Eq. 14 with that FK: Fy(P, 20 mm) = P A(20 mm) - FK(20 mm)
    fk = float(horner(cs, 20.0)[0])
    assert e.force_at == pytest.approx(p * float(design.pressure_area(20.0)) - fk, rel=1e-12)
    # the surrogate's FK is not the design's polynomial (Eq. 10 for every design)
    plain = explore.evaluate(design, p, at=20.0)
    assert abs(plain.force_at - e.force_at) > 5.0


def test_the_band_is_the_force_two_sd_of_the_surrogates_fk(trained, page):
    base, spec, model = trained
    e = explore.evaluate(base, 0.125, at=20.0, surrogate=page)
    b = e.band
    prediction = page.model.predict(np.array([[math.radians(25.0), 4.33, 0.4834]]))
    sd = np.array([prediction.at(v)[1][0] for v in e.extension])
    np.testing.assert_allclose(b.sd, sd, rtol=1e-12)
    np.testing.assert_allclose(b.lower, e.force - 2.0 * sd, rtol=1e-12)
    np.testing.assert_allclose(b.upper, e.force + 2.0 * sd, rtol=1e-12)
    assert b.force_at_sd == pytest.approx(prediction.at(20.0)[1][0], rel=1e-12)
    assert b.blocked_force_sd == pytest.approx(prediction.std[0, 0], rel=1e-12)
    assert 0.0 < b.force_at_sd < 2.0 and b.sampled_to == 40.0
    # y* lies in the band's range, where Fy - 2 sd and Fy + 2 sd fall to 0 (the sleeve's y* ~ 26 mm)
    low, high = b.extension_limit_range
    assert low < e.extension_limit < high
    assert b.extension_limit_pm == pytest.approx(max(e.extension_limit - low, high - e.extension_limit))
    for edge, sign in ((low, -1.0), (high, 1.0)):
        f = np.interp(edge, e.extension, e.force) + sign * 2.0 * np.interp(edge, e.extension, b.sd)
        assert abs(f) < 1e-6
    assert b.inside and b.why == ""
    html = explore._numbers_html(e)
    assert f'id="lssa-force-at" style="text-align:right;padding-right:1em">{e.force_at:.4g} ± ' in html
    assert "inside the sampled space" in html and "extrapolates" not in html


def test_beyond_the_sampled_extensions_the_band_is_not_known(trained, page):
    # the stroke is 50 mm, the surrogate sampled FK to 40 mm: no band past it, and Fy(P, 45 mm) has no ±
    base, spec, model = trained
    e = explore.evaluate(base, 0.125, at=45.0, surrogate=page)
    assert e.stroke == pytest.approx(50.0, abs=0.01)
    beyond = e.extension > 40.0
    assert beyond.any() and np.isnan(e.band.sd[beyond]).all() and np.isfinite(e.band.sd[~beyond]).all()
    assert np.isnan(e.band.lower[beyond]).all() and np.isnan(e.band.upper[beyond]).all()
    assert math.isfinite(e.force_at) and math.isnan(e.band.force_at_sd)
    assert e.band.inside  # the design is inside the sampled space; only the extension is not
    assert "± not known: beyond the surrogate's sampled 0–40 mm" in explore._numbers_html(e)
    # at 300 kPa Fy > 0 over the whole stroke: y* = 50 mm and its ± is not known either
    high = explore.evaluate(base, 0.3, surrogate=page)
    assert high.limited_by == "stroke" and math.isnan(high.band.extension_limit_pm)
    # the fold count is no parameter of the surrogate (its FE samples held 20): outside the sampled space
    design, p = explore.design_from(base, explore.controls(base), {"geometry.fold_walls": 18}, ties=True)
    moved = explore.evaluate(design, p, surrogate=page)
    assert not moved.band.inside and moved.band.why == "n fold walls 18 (its FE samples: 20)"
    assert "outside the sampled space: the surrogate extrapolates" in explore._numbers_html(moved)


def test_outside_the_bounds_the_page_says_the_surrogate_extrapolates(trained, page):
    base, spec, model = trained
    specs = explore.controls(base)
    inside, p = explore.design_from(base, specs, {"fem.wall_thickness": 0.54}, ties=True)
    outside, _ = explore.design_from(base, specs, {"fem.wall_thickness": 0.7}, ties=True)
    a = explore.evaluate(inside, p, at=20.0, surrogate=page)
    b = explore.evaluate(outside, p, at=20.0, surrogate=page)
    assert a.band.inside and not b.band.inside
    assert "fem.wall_thickness 0.7 mm beyond its sampled 0.42 mm-0.55 mm" in b.band.why
    assert b.band.force_at_sd > a.band.force_at_sd  # the GP is less sure away from its samples
    # the pressure and the extension the numbers are at are no design values: still inside
    moved, p = explore.design_from(base, specs, {"pressure": 150.0, "extension": 10.0}, ties=True)
    assert explore.evaluate(moved, p, at=10.0, surrogate=page).band.inside
    # a design value the surrogate does not vary, moved: outside (its FE samples held the start's)
    wider, p = explore.design_from(base, specs, {"geometry.outer_wall_radius": 26.0}, ties=True)
    why = explore.evaluate(wider, p, surrogate=page).band.why
    assert why == "R₂ᵢ outer wall radius 26 mm (its FE samples: 25.35 mm)"
    bare, p = explore.design_from(base, specs, {}, ties=False)
    assert explore.evaluate(bare, p, surrogate=page).band.why == "tie-restraining layers removed"


def test_the_written_file_takes_the_surrogates_fk_and_says_so(trained, page):
    base, spec, model = trained
    design, p = explore.design_from(base, explore.controls(base), {"fem.wall_thickness": 0.5}, ties=True)
    text = explore.explored_design_toml(
        design, "sleeve.toml", {"fem.wall_thickness": "was 0.4834 mm"}, surrogate=page
    )
    e = explore.evaluate(design, p, surrogate=page)
    path = Path(model).with_name("written.toml")
    path.write_text(text, encoding="utf-8")
    back = load_actuator(path)
    np.testing.assert_allclose(back.stiffness.force(e.extension), e.stiffness_force, rtol=1e-9, atol=1e-9)
    assert back.metadata["in_sampled_space"] == "yes"
    assert back.metadata["stiffness_sd"].endswith("N (the GP's largest std over 0-40 mm)")
    assert "from the stiffness surrogate, not checked by the FE" in text


@pytest.mark.parametrize(
    "edit, message",
    [
        (None, "no such surrogate model file"),
        ("not json", "not a surrogate model file"),
        ({"format": "something else"}, "not a surrogate model file"),
        # the paper design's fold angle is in the model's bounds, but not its wall: another base
        (
            "paper",
            "a model of another base design: its fem.wall_thickness spans 0.42 mm-0.55 mm, the starting design's is 0.7721 mm",
        ),
        (
            {"parameters": ["geometry.fold_angle", "geometry.fold_length", "stiffness.scale"]},
            "the surrogate varies 'stiffness.scale'",
        ),
    ],
)
def test_a_bad_model_is_one_clear_error(trained, tmp_path, edit, message):
    base, spec, model = trained
    path = tmp_path / "model.json"
    start = base
    if edit == "not json":
        path.write_text("{ not json", encoding="utf-8")
    elif edit == "paper":
        path = model
        start = load_actuator("paper")
    elif isinstance(edit, dict):
        data = json.loads(model.read_text(encoding="utf-8"))
        path.write_text(json.dumps({**data, **edit}), encoding="utf-8")
    with pytest.raises(InputError) as info:
        explore.open_surrogate(path, start)
    assert message in str(info.value) and str(path) in str(info.value)
    assert "\n" not in str(info.value)


def test_the_command_refuses_a_model_of_another_base_design_in_one_line(trained, tmp_path, monkeypatch):
    pytest.importorskip("panel")
    from click.testing import CliRunner

    from lssa.cli import cli

    base, spec, model = trained
    monkeypatch.chdir(tmp_path)
    result = CliRunner().invoke(cli, ["explore", "paper", "--surrogate", str(model), "-o", "x.toml"])
    assert result.exit_code == 2, result.output
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"lssa: error: {model}: a model of another base design"), (
        lines
    )
    assert list(tmp_path.iterdir()) == []


def test_a_start_that_differs_in_a_value_the_samples_held_is_refused(trained):
    # the model records its FE samples' R3i (20 mm in test_explore.py's sleeve); a start with another
    # R3i but every varied value inside the bounds is a model of another base design all the same
    from dataclasses import replace

    base, spec, model = trained
    other = replace(
        base, geometry=replace(base.geometry, inner_wall_radius=base.geometry.inner_wall_radius - 0.5)
    )
    with pytest.raises(InputError, match=r"held geometry.inner_wall_radius = 20.0, these designs hold 19.5"):
        explore.open_surrogate(model, other)
