"""FE vs analytical vs paper, the tie effect, and the report section."""

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest

from lssa import load_actuator
from lssa.fem import SectionSettings, TieSettings
from lssa.fem.comparison import _paper_fig5, compare, report_section, tie_effect

PAPER = load_actuator("paper")
COARSE = SectionSettings(element_size=1.0)


def test_comparison_frame_columns_and_analytical_values():
    c = compare(PAPER, 0.075, extension=[10.0], settings=COARSE)
    frame = c.to_frame()
    assert frame["extension [mm]"].tolist() == [0.0, 10.0]
    # the analytical columns are Eq. 14's and the areas of lssa.model.force, unchanged
    assert np.allclose(frame["analytical_force [N]"], PAPER.force(0.075, [0.0, 10.0]).force)
    assert np.allclose(frame["projected_area [mm^2]"], PAPER.pressure_area([0.0, 10.0]))
    # the paper's values are quoted only at 125 kPa
    assert frame["paper_force [N]"].isna().all()
    # FE pressure area: what the pressure adds, per unit pressure
    fe = frame["fe_force [N]"] + frame["fe_stiffness_force [N]"]
    assert np.allclose(frame["fe_pressure_area [mm^2]"], fe / 0.075)
    # the checks travel with the rows; at 75 kPa every point of the shipped section is a result
    assert {"stable", "trusted", "penetration [mm]"} <= set(frame.columns) and frame["trusted"].all()
    # the blocked case is the same run's pressure ramp: its last point is the extension's first
    assert c.blocked.force[-1] == c.extension.force[0]
    assert len(c.plot()) == 2


def test_paper_fig5_values():
    # §3.1 of the paper: 112, 72, 41, 19 and ≈ 0 N at 0, 10, 20, 30, ≈ 40 mm, 125 kPa
    # (read from the package data of lssa.io.paper, not a copy)
    np.testing.assert_array_equal(
        _paper_fig5(0.125, np.array([0.0, 10.0, 20.0, 30.0, 40.0])), [112.0, 72.0, 41.0, 19.0, 0.0]
    )
    assert (
        np.isnan(_paper_fig5(0.125, np.array([5.0]))).all()
        and np.isnan(_paper_fig5(0.1, np.array([0.0]))).all()
    )


def test_tie_effect_with_and_without_ties():
    # Stiff ties (1000 N/mm a ring) across the chamber: at zero pressure the walls unfold in phase,
    # so the ties hardly change FK (< 2 %); under pressure they hold the walls together against
    # ballooning, so the blocked force changes. Coarse mesh, 50 kPa.
    effect = tie_effect(
        PAPER, 0.05, [10.0, 20.0], settings=COARSE, ties=TieSettings(stiffness=1000.0), pressure_steps=2
    )
    w, wo = effect.with_ties, effect.without_ties
    fk_w, fk_wo = -w["stiffness"].force[1:], -wo["stiffness"].force[1:]
    assert np.allclose(fk_w, fk_wo, rtol=0.02) and (fk_w >= fk_wo - 1e-9).all()
    assert w["blocked"].force[-1] != wo["blocked"].force[-1]
    frame = effect.to_frame()
    assert set(frame["model"]) == {"with ties", "without ties"} and set(frame["case"]) == {
        "stiffness",
        "blocked",
    }
    assert len(effect.plot()) == 2


def test_report_section_builds_titled_figures_with_frames_and_flags():
    from matplotlib.figure import Figure

    section = report_section(PAPER, 0.05, settings=COARSE, with_tie_effect=True)
    assert len(section) == 5  # the paper design has ties: with and without them is the fifth
    assert "tie-restraining" in section[-1][0]
    for title, fig, frame in section:
        assert isinstance(title, str) and isinstance(fig, Figure) and len(frame) > 0
        assert "trusted" in frame.columns


def test_static_load_force_is_the_blocked_force_less_the_weight_where_the_ramp_is_trusted():
    # a ramp F = 800 mm² · P (MPa -> N), trusted to 100 kPa, flagged at 125 kPa: by hand,
    # 50 kPa, 10 N: 800 · 0.05 - 10 = 30 N; 10 kPa, 10 N: 8 - 10 < 0, the cell reads 0;
    # 62.5 kPa between two points: 800 · 0.0625 - 0 = 50 N (linear interpolation of a line is exact);
    # 120 kPa lies past the last trusted point (100 kPa): NaN, never extrapolated
    from types import SimpleNamespace

    from lssa.fem.comparison import static_load_force

    p = np.array([0.0, 0.025, 0.05, 0.075, 0.1, 0.125])
    ramp = SimpleNamespace(pressure=p, force=800.0 * p, trusted=np.array([True] * 5 + [False]))
    got = static_load_force(ramp, [0.05, 0.01, 0.0625, 0.12, 0.2], [10.0, 10.0, 0.0, 0.0, 0.0])
    np.testing.assert_allclose(got[:3], [30.0, 0.0, 50.0], rtol=1e-12)
    assert np.isnan(got[3:]).all()
    # an untrusted point inside the ramp ends it there: nothing past 25 kPa is interpolated
    ramp.trusted = np.array([True, True, False, True, True, True])
    got = static_load_force(ramp, [0.02, 0.06], 0.0)
    assert abs(got[0] - 16.0) < 1e-12 and np.isnan(got[1])  # 800 · 0.02


def test_rmse_gives_the_signed_and_the_load_cell_numbers_side_by_side():
    # Issue 25: the cap only pushes on the load cell (§2.3), which reads max(F, 0). FE forces set by
    # hand to the paper's 112, 72, 41, 19, 0 N plus 3, -4, 0, 0, -12 N: signed RMS
    # sqrt((9 + 16 + 144) / 5) = 5.8138 N; read by the cell the -12 N at 40 mm is 0 N, on the
    # paper's 0: sqrt((9 + 16) / 5) = 2.2361 N (typed by hand; float round-off only)
    from types import SimpleNamespace

    from lssa.fem.comparison import FemComparison

    y = np.array([0.0, 10.0, 20.0, 30.0, 40.0])
    ok = np.ones(5, dtype=bool)

    def curve(force):
        return SimpleNamespace(
            extension=y, force=np.asarray(force, float), stable=ok, trusted=ok, penetration=0 * y
        )

    paper = load_actuator("paper")
    fe = np.array([112.0, 72.0, 41.0, 19.0, 0.0]) + np.array([3.0, -4.0, 0.0, 0.0, -12.0])
    c = FemComparison(paper, 0.125, curve(-paper.stiffness.force(y)), curve(fe), paper=True)
    rms = c.rmse()
    assert rms["points"] == 5
    assert rms["fe [N]"] == pytest.approx(5.813777, abs=1e-6)
    assert rms["fe max(F,0) [N]"] == pytest.approx(2.236068, abs=1e-6)
    # the analytical model's two numbers from its own forces, by the same rule
    f = paper.force(0.125, y).force
    d = f - np.array([112.0, 72.0, 41.0, 19.0, 0.0])
    dc = np.maximum(f, 0) - np.array([112.0, 72.0, 41.0, 19.0, 0.0])
    assert rms["analytical [N]"] == pytest.approx(np.sqrt(np.mean(d**2)), rel=1e-12)
    assert rms["analytical max(F,0) [N]"] == pytest.approx(np.sqrt(np.mean(dc**2)), rel=1e-12)
