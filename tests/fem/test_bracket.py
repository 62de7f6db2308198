"""The material bracket (lssa.fem.bracket): a Drucker-stable Yeoh fitted to MR5's uniaxial curve,
and every FE case solved with both."""

import numpy as np
import pytest

from lssa import load_actuator
from lssa.fem import SectionSettings
from lssa.fem.bracket import BRACKET_STRAIN_RANGE, material_bracket, stable_counterpart
from lssa.materials import TPU85A

PAPER = load_actuator("paper")


def _planar_mr5(lam, C10, C01, C20, C11, C02):
    # by hand: planar tension λ1 = λ, λ2 = 1, λ3 = 1/λ, so I1 = I2 = λ² + 1 + λ⁻²; nominal stress
    # P = 2 (λ - λ⁻³) (∂W/∂I1 + ∂W/∂I2) for the five-term Mooney-Rivlin (Eq. 1, corrected)
    i = lam**2 + 1 + lam**-2 - 3
    w1 = C10 + 2 * C20 * i + C11 * i
    w2 = C01 + C11 * i + 2 * C02 * i
    return 2 * (lam - lam**-3) * (w1 + w2)


def _planar_yeoh(lam, C10, C20, C30):
    i = lam**2 + 1 + lam**-2 - 3
    return 2 * (lam - lam**-3) * (C10 + 2 * C20 * i + 3 * C30 * i**2)


def test_mr5_planar_stress_is_the_issues_12_mpa():
    # issue 25: MR5 (Table 1) gives 12.0 MPa planar at λ = 1.5; by the closed form above 12.019 MPa
    got = float(TPU85A.stress("planar", 1.5))
    assert got == pytest.approx(_planar_mr5(1.5, **TPU85A.parameters), rel=1e-12)
    assert got == pytest.approx(12.0, abs=0.05)


def test_the_stable_counterpart_fits_the_same_uniaxial_curve_and_is_stable_everywhere():
    yeoh = stable_counterpart(TPU85A)
    c = yeoh.parameters
    assert yeoh.model == "yeoh_3" and min(c.values()) >= 0.0  # non-negative: Drucker-stable by construction
    for lc in ("uniaxial", "equibiaxial", "planar"):
        assert (
            yeoh.stable_ranges(lc, (0.1, 10.0)) == [(0.1, 10.0)]
            or yeoh.drucker_stable(lc, np.linspace(0.1, 10.0, 400)).all()
        )
    assert not TPU85A.drucker_stable("planar", np.array([2.0])).all()  # MR5 is not (0.58-1.73 only)
    # the same uniaxial curve, within 25 % RMS (relative) over 0-100 % strain: a stable Yeoh cannot
    # follow MR5's stiff start (1.74 MPa at 10 %), which is why the fit range is the walls' own
    lam = 1.0 + np.linspace(0.05, BRACKET_STRAIN_RANGE[1], 20)
    rel = yeoh.stress("uniaxial", lam) / TPU85A.stress("uniaxial", lam) - 1.0
    assert np.sqrt(np.mean(rel**2)) < 0.25
    # and far softer multiaxially: planar at λ = 1.5 below half of MR5's 12.0 MPa (issue 25: 4.7 MPa for
    # the audit's fit), by the Yeoh closed form
    planar = float(yeoh.stress("planar", 1.5))
    assert planar == pytest.approx(_planar_yeoh(1.5, **c), rel=1e-12)
    assert 3.0 < planar < 6.0


def test_bracket_of_the_stiffness_case_scales_with_the_shear_modulus_at_small_extension():
    # at small strain an incompressible solid's force is proportional to its shear modulus (same
    # geometry; the model's ties, contact penalty and bulk modulus scale with it too): the two
    # materials' FK(0.05 mm) are in the ratio of their initial shear moduli, to 1 % (the
    # nonlinearity of a 0.05 mm pull on a 40 mm stroke)
    coarse = SectionSettings(element_size=1.0, elements_through_wall=2)
    bracket = material_bracket(PAPER, "stiffness", extension=[0.05], settings=coarse, identify=False)
    assert bracket.complete, bracket.message
    assert bracket.walls[0] == bracket.walls[1] == coarse.wall_thickness and bracket.identification is None
    assert bracket.note.startswith("both materials at the same wall")
    mr5, yeoh = bracket.curves
    ratio = yeoh.force[-1] / mr5.force[-1]
    mu = bracket.materials[1].initial_shear_modulus() / bracket.materials[0].initial_shear_modulus()
    assert ratio == pytest.approx(mu, rel=0.01)
    frame = bracket.to_frame()
    assert frame["both trusted"].all()
    assert (frame["band low [N]"] <= frame["band high [N]"]).all()
    assert frame["band width [N]"].iloc[-1] == pytest.approx(abs(mr5.force[-1] - yeoh.force[-1]), rel=1e-12)
    assert list(frame.columns[:4]) == [
        "extension [mm]",
        "pressure [kPa]",
        "force MR5 (Table 1) [N]",
        "force stable Yeoh [N]",
    ]


@pytest.fixture()
def coarse_design(tmp_path):
    from pathlib import Path

    from lssa.data import __file__ as data

    text = (Path(data).parent / "paper.toml").read_text(encoding="utf-8")
    coarse = text.replace('element_size = "0.25 mm"', 'element_size = "1 mm"').replace(
        "elements_through_wall = 4", "elements_through_wall = 2"
    )
    assert coarse != text  # the mesh really is coarsened
    path = tmp_path / "coarse.toml"
    path.write_text(coarse, encoding="utf-8")
    return path


def test_cli_material_bracket_writes_both_forces_and_the_band(tmp_path, coarse_design):
    import pandas as pd
    from click.testing import CliRunner

    from lssa.cli import cli

    out, png = tmp_path / "band.csv", tmp_path / "band.png"
    args = ["fem", str(coarse_design), "--case", "stiffness", "-y", "0.05 mm", "--material-bracket"]
    result = CliRunner().invoke(cli, [*args, "-o", str(out), "--plot", str(png)])
    assert result.exit_code == 0, result.output
    assert "uniaxial data cannot fix the walls' multiaxial response" in result.output
    frame = pd.read_csv(out, comment="#")
    assert frame["both trusted"].all() and png.stat().st_size > 0
    a, b = frame["force MR5 (Table 1) [N]"], frame["force stable Yeoh [N]"]
    assert frame["band width [N]"].tolist() == pytest.approx((a - b).abs().tolist(), rel=1e-9)
    header = out.read_text().splitlines()[0]
    assert header.startswith("# lssa fem stiffness, material bracket (stable Yeoh: C10 = ")


def test_cli_material_bracket_refuses_the_sector_and_follow_in_one_line(coarse_design):
    from click.testing import CliRunner

    from lssa.cli import cli

    for extra in (["--model", "sector"], ["--case", "blocked", "--follow"]):
        result = CliRunner().invoke(cli, ["fem", str(coarse_design), "--material-bracket", *extra])
        assert result.exit_code == 2, result.output
        assert "--material-bracket" in result.output or "--follow" in result.output
        assert "Traceback" not in result.output


class _Fit:
    """A stand-in for fem_calibrate's FemCalibration (only what the bracket reads)."""

    def __init__(self, success, wall, ratio=0.8):
        self.success, self.parameters, self.fillet_ratio = success, {"wall_thickness": wall}, ratio
        self.rmse, self.message, self.extension = (
            0.5,
            "converged" if success else "on a limit of the FE",
            np.r_[0.0, 40.0],
        )


def _recording(monkeypatch, fit, calls=None):
    seen, starts = [], []

    def solve_case(actuator, case, *, settings, material, **kwargs):
        seen.append((material.model, settings.wall_thickness, settings.fold_fillet))
        if calls is not None:
            calls.append({"actuator": actuator, "case": case, **kwargs})
        return type("C", (), {"complete": True, "message": "converged"})()

    def identify(actuator, material, **kwargs):
        starts.append(material.model)
        if calls is not None:
            calls.append({"identify": actuator, "material": material, **kwargs})
        return fit

    monkeypatch.setattr("lssa.fem.model.solve_case", solve_case)
    monkeypatch.setattr("lssa.fem.bracket.identify_stable_wall", identify)
    return seen, starts


def test_the_stable_end_is_solved_at_its_own_identified_wall(monkeypatch):
    # the paper design's wall was identified from Eq. 10 ([metadata] identified_from), so by default
    # the Yeoh's is identified too, and its end solved there with the fillet following the wall
    seen, starts = _recording(monkeypatch, _Fit(True, 0.95, ratio=0.8))
    bracket = material_bracket(PAPER, "stiffness", extension=[5.0])
    assert starts == ["yeoh_3"]
    t0 = float(PAPER.fem["wall_thickness"].split()[0])
    assert seen[0][:2] == ("mooney_rivlin_5", t0)
    assert seen[1] == ("yeoh_3", 0.95, pytest.approx(0.8 * 0.95, rel=1e-12))
    assert bracket.walls == (t0, 0.95)
    assert "identified for each material" in bracket.note and "0.95 mm" in bracket.note


def test_a_stable_wall_that_cannot_be_identified_leaves_the_design_wall_and_says_so(monkeypatch):
    seen, _ = _recording(monkeypatch, _Fit(False, 0.9838))
    bracket = material_bracket(PAPER, "stiffness", extension=[5.0])
    t0 = float(PAPER.fem["wall_thickness"].split()[0])
    assert [w for _, w, _ in seen] == [t0, t0] and bracket.walls == (t0, t0)
    assert "could not be identified" in bracket.note and "on a limit of the FE" in bracket.note
    assert "not a blind prediction" in bracket.note
    # asked not to (or a design whose wall is a dimension): no identification at all
    seen, starts = _recording(monkeypatch, _Fit(True, 0.95))
    assert material_bracket(PAPER, "stiffness", extension=[5.0], identify=False).identification is None
    assert starts == []


def _calibrating(monkeypatch) -> dict:
    """fem_calibrate replaced by a recorder of what it is given (a successful 0.9 mm fit)."""
    got = {}

    def fem_calibrate(actuator, y, fk, **kwargs):
        got.update(actuator=actuator, y=y, fk=fk, **kwargs)
        return _Fit(True, 0.9)

    monkeypatch.setattr("lssa.fem.identify.fem_calibrate", fem_calibrate)
    return got


def test_the_stable_walls_fit_starts_where_the_bending_stiffness_is_the_same(monkeypatch):
    # μ t³ the same: t0 (μ_MR5 / μ_Yeoh)^(1/3), μ = 2 (C10 + C01) for MR5 (Table 1: 2 (-3.1992 + 6.977)
    # = 7.5556 MPa) and 2 C10 for the Yeoh; the data Eq. 10 at 0, 5, ..., 40 mm
    from lssa.fem import bracket as module

    got = _calibrating(monkeypatch)
    yeoh = stable_counterpart(TPU85A)
    module.identify_stable_wall(PAPER, yeoh)
    t0 = float(PAPER.fem["wall_thickness"].split()[0])
    expected = t0 * (2 * (-3.1992 + 6.977) / (2 * yeoh.parameters["C10"])) ** (1 / 3)
    assert got["x0"]["wall_thickness"] == pytest.approx(expected, rel=1e-12)
    assert got["free"] == ("wall_thickness",) and got["material"] is yeoh
    assert got["y"].tolist() == [0.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 35.0, 40.0]
    assert got["fk"] == pytest.approx(PAPER.stiffness.force(got["y"]), rel=1e-12)


def test_the_stable_counterpart_is_the_non_negative_least_squares_fit():
    # independently: the Yeoh's uniaxial nominal stress 2 (λ - λ⁻²) (C10 + 2 C20 i + 3 C30 i²),
    # i = λ² + 2/λ - 3, is linear in its constants, so the fit of relative residuals with C >= 0 is
    # a non-negative least-squares problem (scipy.optimize.nnls) on MR5's curve at the same 41
    # stretches of 0-100 % strain (the zero-stress point at λ = 1 has no relative residual). The
    # iterative fit must land on it to 1e-6 (its tolerances; 42 points instead of 41 move C10 by 2e-4)
    from scipy.optimize import nnls

    lam = 1.0 + np.linspace(0.0, 1.0, 41)
    P = np.asarray(TPU85A.stress("uniaxial", lam), dtype=float)
    i = lam**2 + 2.0 / lam - 3.0
    g = 2.0 * (lam - lam**-2)
    A = np.stack([g, 2.0 * g * i, 3.0 * g * i**2], axis=1)
    k = P != 0.0
    c, _ = nnls(A[k] / P[k, None], np.ones(k.sum()))
    yeoh = stable_counterpart(TPU85A)
    assert [yeoh.parameters[n] for n in ("C10", "C20", "C30")] == pytest.approx(c, rel=1e-6, abs=1e-9)
    assert (
        yeoh.source
        == "fitted (C_i0 >= 0: Drucker-stable) to the uniaxial curve of mooney_rivlin_5 at 0-100 % strain"
    )
    assert stable_counterpart(TPU85A, strain_range=(0.1, 0.5)).source.endswith("at 10-50 % strain")


class _Curve:
    """A hand-made FE curve (what to_frame and plot read)."""

    def __init__(self, y, f, ok, p=0.125):
        self.extension, self.force = np.asarray(y, float), np.asarray(f, float)
        self.trusted, self.pressure = np.asarray(ok, bool), np.full(len(y), p)

    def plot(self, ax, label):
        ax.plot(self.extension, self.force, label=label)


def test_the_band_is_given_only_where_both_points_are_results():
    # by hand: the longer curve sets the rows; the shorter one's missing point and an untrusted one
    # give NaN bands; low/high/width are min/max/|difference| of the two forces
    a = _Curve([0.0, 10.0, 20.0], [5.0, 2.0, -1.0], [True, True, False])
    b = _Curve([0.0, 10.0], [4.0, 3.5], [True, True])
    bracket = MaterialBracketOf((a, b))
    frame = bracket.to_frame()
    assert frame["extension [mm]"].tolist() == [0.0, 10.0, 20.0]
    assert frame["pressure [kPa]"].tolist() == pytest.approx([125.0] * 3, rel=1e-12)
    assert frame["force A [N]"].tolist() == [5.0, 2.0, -1.0]
    f_b = frame["force B [N]"].tolist()
    assert f_b[:2] == [4.0, 3.5] and np.isnan(f_b[2])
    assert frame["both trusted"].tolist() == [True, True, False]
    assert frame["band low [N]"].tolist()[:2] == [4.0, 2.0] and np.isnan(frame["band low [N]"].iloc[2])
    assert frame["band high [N]"].tolist()[:2] == [5.0, 3.5] and np.isnan(frame["band high [N]"].iloc[2])
    assert frame["band width [N]"].tolist()[:2] == [1.0, 1.5] and np.isnan(frame["band width [N]"].iloc[2])
    # the other way round (the stable end the longer): the same rows
    swapped = MaterialBracketOf((b, a)).to_frame()
    assert swapped["extension [mm]"].tolist() == [0.0, 10.0, 20.0]
    assert swapped["band width [N]"].tolist()[:2] == [1.0, 1.5]
    # an untrusted point of the shorter curve too, with a trusted one of the longer at the same row
    c = _Curve([0.0, 10.0], [4.0, 3.5], [True, False])
    assert MaterialBracketOf((a, c)).to_frame()["both trusted"].tolist() == [True, False, False]
    # a row only the longer curve reaches is no band even where that point is a result
    full = _Curve([0.0, 10.0, 20.0], [5.0, 2.0, -1.0], [True, True, True])
    for pair in ((full, b), (b, full)):
        frame = MaterialBracketOf(pair).to_frame()
        assert frame["both trusted"].tolist() == [True, True, False]
        assert np.isnan(frame["band low [N]"].iloc[2]) and np.isnan(frame["band high [N]"].iloc[2])
    # -0.0 is written as 0.0 (a stiffness force at rest): the columns add 0.0
    zero = MaterialBracketOf((_Curve([0.0], [-0.0], [True]), _Curve([0.0], [-0.0], [True]))).to_frame()
    for column in ("force A [N]", "force B [N]", "band low [N]", "band high [N]"):
        assert str(zero[column].iloc[0]) == "0.0", column


def MaterialBracketOf(curves):  # noqa: N802 - a factory of the dataclass with two named ends
    from lssa.fem.bracket import MaterialBracket

    return MaterialBracket("extension", ("A", "B"), curves, (None, None))


def test_the_bracket_passes_its_case_on_to_both_ends(monkeypatch):
    # what the caller gives reaches each end's solve unchanged, and the identification gets the
    # design, its section and ties
    from lssa.fem.ties import tie_settings

    calls = []
    _recording(monkeypatch, _Fit(True, 0.95), calls)
    ties = tie_settings(PAPER.ties)
    progress = print
    bracket = material_bracket(
        PAPER, "extension", pressure=0.1, extension=[5.0, 9.0], ties=ties, pressure_steps=7, progress=progress
    )
    identify, *solves = calls
    assert identify["identify"] is PAPER and identify["ties"] is ties
    assert identify["settings"].wall_thickness == bracket.walls[0]
    assert len(solves) == 2 and bracket.case == "extension"
    for call in solves:
        assert call["actuator"] is PAPER and call["case"] == "extension"
        assert call["pressure"] == 0.1 and call["extension"] == [5.0, 9.0]
        assert call["ties"] is ties and call["progress"] is progress and call["pressure_steps"] == 7
    calls.clear()
    material_bracket(PAPER, "stiffness", extension=[5.0], identify=False)
    assert all("pressure_steps" not in c for c in calls) and all(c["pressure"] == 0.0 for c in calls)
    assert all(c["ties"] is None and c["progress"] is None for c in calls)


def test_a_design_with_another_material_names_it(monkeypatch):
    from dataclasses import replace

    from lssa.materials import Material

    _recording(monkeypatch, _Fit(True, 0.95))
    other = replace(PAPER, material=Material("neo_hookean", mu=4.0))
    bracket = material_bracket(other, "stiffness", extension=[5.0], identify=False)
    assert bracket.labels == ("neo_hookean", "stable Yeoh")
    # a fit that keeps the fillet fixed (no ratio) leaves the design's fillet at the new wall
    seen, _ = _recording(monkeypatch, _Fit(True, 0.95, ratio=None))
    material_bracket(PAPER, "stiffness", extension=[5.0])
    assert seen[1][1] == 0.95 and seen[1][2] == seen[0][2]


def test_the_stable_walls_fit_passes_on_its_options_and_the_stroke_bounds_its_data(monkeypatch):
    # a stand-in design whose stroke is exactly 30 mm: the data end at 30 mm (inclusive)
    import types

    from lssa.fem import bracket as module

    got = _calibrating(monkeypatch)
    short = types.SimpleNamespace(
        material=None,
        fem=PAPER.fem,
        stiffness=PAPER.stiffness,
        name="short",
        geometry=types.SimpleNamespace(stroke=30.0),
    )
    settings, ties, progress = SectionSettings(wall_thickness=0.6, fold_fillet=0.5), object(), object()
    module.identify_stable_wall(
        short, stable_counterpart(TPU85A), settings=settings, ties=ties, progress=progress
    )
    assert got["actuator"] is short and got["y"].tolist() == [0.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0]
    assert got["settings"] is settings and got["ties"] is ties and got["progress"] is progress


def test_a_bad_fem_table_is_named_in_the_error(monkeypatch):
    from dataclasses import replace

    from lssa import InputError

    _recording(monkeypatch, _Fit(True, 0.95))
    bad = replace(PAPER, fem=dict(PAPER.fem) | {"wall_thickness": "-1 mm"})
    with pytest.raises(InputError, match=r"paper: \[fem\]"):
        material_bracket(bad, "stiffness", extension=[5.0])
    with pytest.raises(InputError, match=r"design: \[fem\]"):
        material_bracket(replace(bad, name=""), "stiffness", extension=[5.0])


def test_the_plot_shades_the_band_between_the_two_curves():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    a = _Curve([0.0, 10.0, 20.0], [5.0, 2.0, -1.0], [True, True, True])
    b = _Curve([0.0, 10.0, 20.0], [4.0, 3.5, 0.5], [True, True, False])
    ax = MaterialBracketOf((a, b)).plot()
    band = ax.collections[0]
    assert band.get_label() == "material bracket"
    # a light grey band under the curves, on a 6 x 4 in figure of its own
    assert band.get_facecolor()[0][:3] == pytest.approx((0.85, 0.85, 0.85))
    assert tuple(ax.figure.get_size_inches()) == (6.0, 4.0)
    # the shaded polygon spans low..high at 0 and 10 mm (the 20 mm point of b is not a result)
    vertices = np.concatenate([path.vertices for path in band.get_paths()])
    inside = vertices[np.isfinite(vertices).all(axis=1)]
    assert inside[:, 0].max() == pytest.approx(10.0) and inside[:, 0].min() == pytest.approx(0.0)
    assert inside[:, 1].min() == pytest.approx(2.0) and inside[:, 1].max() == pytest.approx(5.0)
    assert [line.get_label() for line in ax.get_lines()] == ["FE, A", "FE, B"]
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["material bracket", "FE, A", "FE, B"]
    assert ax.get_legend().get_texts()[0].get_fontsize() == 8
    plt.close(ax.figure)
    # a blocked bracket is drawn over the pressure [kPa], on the axes given
    fig, given = plt.subplots()
    blocked = MaterialBracketOf((a, b))
    object.__setattr__(blocked, "case", "blocked")
    assert blocked.plot(given) is given
    xs = np.concatenate([path.vertices for path in given.collections[0].get_paths()])[:, 0]
    assert np.nanmax(xs) == pytest.approx(125.0)
    plt.close(fig)
