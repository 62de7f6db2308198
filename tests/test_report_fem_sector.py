"""The FE section's discrete-tie study (lssa.report.sections.fem.sector), on hand-made curves: the
areas, the change, the flagged points left out, the blind Fig. 5 RMS, and the note without it."""

from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from lssa import load_actuator
from lssa.fem.section import SectionSettings
from lssa.fem.ties import tie_settings
from lssa.report.context import Context
from lssa.report.sections.fem import sector

PAPER = load_actuator("paper")
TIES = tie_settings(PAPER.ties)


def curve(y, force, penetration=None, case="extension"):
    """A sector curve's face: the columns lssa.report.sections.fem.findings.trusted reads."""
    y, force = np.asarray(y, float), np.asarray(force, float)
    pen = np.zeros_like(y) if penetration is None else np.asarray(penetration, float)
    frame = pd.DataFrame({"extension [mm]": y, "force [N]": force, "stable": True, "penetration [mm]": pen})
    return SimpleNamespace(
        case=case,
        extension=y,
        force=force,
        ties=TIES,
        dofs=52140,
        complete=len(y) == 5,
        message="converged" if len(y) == 5 else "step 15 of 15, to y = 40 mm did not converge",
        penetration_tolerance=1e-6,
        to_frame=lambda: frame,
    )


Y = np.array([0.0, 10.0, 20.0, 30.0, 40.0])
FK = np.array([0.0, 20.0, 50.0, 80.0, 120.0])  # the ring sector's stiffness force at 0 kPa [N]
RING_FK = curve(Y, -FK, case="stiffness")
STRIPS_FK = curve(Y, -(FK - 2.0), case="stiffness")  # 2 N softer
PAPER_F = np.array([112.0, 72.0, 41.0, 19.0, 0.0])  # Fig. 5, 125 kPa [N]


def run_and_found(ring, strips):
    frame = pd.DataFrame({"paper_force [N]": PAPER_F})
    found = SimpleNamespace(
        y=Y,
        fk_fe=FK,
        fk=FK + 1.0,
        area_fe=(np.array([110, 90, 60, 30, -10.0]) + FK) / 0.125,
        ok=np.ones(5, bool),
        frame=frame,
    )
    run = SimpleNamespace(
        pressure=0.125,
        kpa="125",
        settings=SectionSettings(wall_thickness=0.772, element_size=0.25, elements_through_wall=4),
        sector=((ring, RING_FK), (strips, STRIPS_FK)),
    )
    return run, found


def test_areas_change_and_rms_by_hand():
    ring = curve(Y, [114.0, 92.0, 65.0, 31.0, -14.0])
    # the strips: y = 0 and 10 mm pass through themselves (no contact in 3D), 40 mm not reached
    strips = curve(Y[:4], [151.0, 142.0, 127.0, 97.0], penetration=[0.74, 0.74, 0.0, 0.0])
    run, found = run_and_found(ring, strips)
    ctx = Context(PAPER, [], paper=True, fem=True, fem_sector=True)
    blocks, record, lines = sector.study(ctx, run, found)
    points = record["points"]
    # (F + F_K) / P, each with its own F_K: ring at 20 mm (65 + 50) / 0.125 = 920 mm², strips
    # (127 + 48) / 0.125 = 1400 mm²
    assert points["ring area [mm²]"][2] == pytest.approx(920.0, abs=1e-9)
    assert points["strips area [mm²]"][2] == pytest.approx(1400.0, abs=1e-9)
    assert points["strips F_K [N]"][2] == pytest.approx(48.0, abs=1e-12)
    assert np.isnan(points["strips F_y [N]"][4]) and points["strips quoted"] == [
        False,
        False,
        True,
        True,
        False,
    ]
    # the first point both quote is 20 mm: 1400 / 920 - 1 = +52.2 %; at 30 mm (97 + 78) / 0.125 = 1400
    # and (31 + 80) / 0.125 = 888
    assert record["area change at first quoted point"] == pytest.approx(1400 / 920 - 1, rel=1e-12)
    assert (
        "+52.2 % against the ties as a ring" in lines[0]
        and "1400 → 1400" in lines[0]
        and "920 → 888" in lines[0]
    )
    # Fig. 5 over 20 and 30 mm: ring sqrt(((65-41)² + (31-19)²)/2) = 18.97 N, strips sqrt((86² + 78²)/2) = 82.10 N
    rms = record["Fig. 5 RMS [N]"]
    assert rms["points"] == 2
    assert rms["ring"] == pytest.approx(np.sqrt((24**2 + 12**2) / 2), rel=1e-12)
    assert rms["strips"] == pytest.approx(np.sqrt((86**2 + 78**2) / 2), rel=1e-12)
    assert any("ends early" in line for line in lines)  # the strips' curve did not reach 40 mm
    assert record["elements around"] == 4 and record["section"] == {
        "elements through wall": 2,
        "element size [mm]": 0.6,
    }
    assert blocks[-1].name == "fem_sector"


def test_no_point_in_common_quotes_nothing():
    ring = curve(Y, [114.0, 92.0, 65.0, 31.0, -14.0])
    strips = curve(Y[:2], [151.0, 142.0], penetration=[0.74, 0.74])
    run, found = run_and_found(ring, strips)
    _, record, lines = sector.study(Context(PAPER, [], paper=True, fem=True, fem_sector=True), run, found)
    assert "no effect is quoted" in lines[0] and "Fig. 5 RMS [N]" not in record


def test_not_run_says_how_and_a_design_without_ties_says_why():
    run, found = run_and_found(None, None)
    run.sector = None
    blocks, record, lines = sector.study(Context(PAPER, [], fem=True), run, found)
    assert record == {"run": False, "why": "--fe-sector not given"} and not lines
    assert "--fe-sector" in blocks[0].text
    from dataclasses import replace

    untied = replace(PAPER, ties=None)
    ctx = Context(untied, [], fem=True, fem_sector=True)
    assert sector.jobs(ctx, 0.125, Y) == {}
    blocks, record, _ = sector.study(ctx, run, found)
    assert "no tie-restraining layers" in record["why"] and blocks[0].kind == "warning"
    assert set(sector.jobs(Context(PAPER, [], fem=True, fem_sector=True), 0.125, Y)) == set(sector.JOBS)


def study_of(ring, strips, *, paper=True):
    run, found = run_and_found(ring, strips)
    ctx = Context(PAPER, [], paper=paper, fem=True, fem_sector=True)
    return sector.study(ctx, run, found), run, found


RING = curve(Y, [114.0, 92.0, 65.0, 31.0, -14.0])
STRIPS = curve(Y[:4], [151.0, 142.0, 127.0, 97.0], penetration=[0.74, 0.74, 0.0, 0.0])


def test_the_study_says_what_it_ran_and_keeps_every_point():
    (blocks, record, lines), run, found = study_of(RING, STRIPS)
    text, table = blocks[0], blocks[1]
    # half of 360° / 8 strips, 4 hexahedra, the section coarsened from 0.25 mm x 4 to 0.6 mm x 2
    for part in (
        "over half a tie period (22.5°), 4 hexahedra round",
        "coarsened to 2 linear quads through the wall and 0.6 mm along it (52\u2009140 and 52\u2009140 degrees of freedom)",
        "as 8 strips 2 mm wide with air between them",
        "(F_y + F_K) / P of its own extension and stiffness cases",
    ):
        assert part in text
    assert list(table.frame.columns) == [
        "extension y [mm]",
        "ring $F_y$ [N]",
        "strips $F_y$ [N]",
        "ring $F_K$ [N]",
        "strips $F_K$ [N]",
        "ring area [mm²]",
        "strips area [mm²]",
        "ring quoted",
        "strips quoted",
    ]
    assert table.caption.startswith("The sector with the ties as a ring and as strips: net force at 125 kPa")
    assert table.frame["ring $F_K$ [N]"].tolist() == FK.tolist()  # F_K = -F(0), the stiffness case's pull
    assert record["run"] is True and record["dofs"] == {"ring": 52140, "strips": 52140}
    assert record["ring extension"] == {"complete": True, "message": "converged"}
    assert record["strips extension"]["complete"] is False
    assert record["strips stiffness"] == {"complete": True, "message": "converged"}
    # the strips' extension ends early, said in one line naming the case and the layout
    assert lines[-1] == (
        "The sector's extension case with the ties as strips ends early: step 15 of 15, to y = 40 mm did not converge."
    )
    assert (
        "Fig. 5 RMS [N]" in record
        and "(y = 20, 30 mm): RMS 19 N with the ties as a ring, 82.1 N as strips" in lines[1]
    )


def test_a_single_common_point_and_a_design_without_paper_data():
    strips = curve(Y[:3], [151.0, 142.0, 127.0], penetration=[0.74, 0.74, 0.0])
    (blocks, record, lines), _, _ = study_of(RING, strips, paper=False)
    # only 20 mm is quoted by both: no trend, and no Fig. 5 outside the paper's report
    assert "is +52.2 % against the ties as a ring, and at one extension only" in lines[0]
    assert "Fig. 5 RMS [N]" not in record and not any("Fig. 5" in line for line in lines)
    assert blocks[-1].caption == (
        "The net pressure area at 125 kPa against extension: the axisymmetric FE, the 3D sector with the ties as a "
        "ring and as strips; hollow points are flagged (the sector has no contact: a section passing through itself)."
    )
    assert len(blocks[-1].figure.axes[0].lines) == 4
    # a smaller area is a negative change, with the minus sign
    (_, _, lines), _, _ = study_of(
        curve(Y, [160.0, 150.0, 140.0, 130.0, 120.0]), curve(Y, [114.0, 92.0, 65.0, 31.0, -14.0])
    )
    # at y = 0: strips (114 - 2) / 0.125 = 896 against the ring's 160 / 0.125 = 1280 mm², -30 %
    assert "is −30 % against the ties as a ring" in lines[0]


def test_the_figure_draws_each_area_and_hollows_the_flagged():
    from lssa.report.style import PALETTE

    (blocks, _, _), run, found = study_of(RING, STRIPS)
    figure = blocks[-1]
    assert figure.name == "fem_sector" and figure.title == "What discrete tie strips do to the pressure area"
    assert "ties as a ring and as strips, and the area Fig. 5 implies" in figure.caption
    fig = figure.figure
    assert tuple(fig.get_size_inches()) == pytest.approx((5.6, 4.0))
    (ax,) = fig.axes
    assert ax.get_xlabel() == "extension $y$ [mm]" and ax.get_ylabel() == "pressure area $(F + F_K)/P$ [mm²]"
    lines = {line.get_label(): line for line in ax.lines}
    assert list(lines) == [
        "axisymmetric FE",
        "sector, ties as a ring",
        "sector, ties as strips",
        "sector, ties as strips, flagged (not a result)",
        "Fig. 5 with Eq. 10's $F_K$",
    ]
    axi = lines["axisymmetric FE"]
    assert list(axi.get_xdata()) == Y.tolist() and axi.get_ydata() == pytest.approx(found.area_fe)
    assert axi.get_color() == PALETTE[1]
    assert (axi.get_marker(), axi.get_linestyle(), axi.get_mec(), axi.get_mew()) == ("o", "-", "0.2", 0.4)
    ring = lines["sector, ties as a ring"]
    assert ring.get_ydata() == pytest.approx((RING.force + FK) / 0.125) and ring.get_color() == PALETTE[2]
    assert (ring.get_marker(), ring.get_linestyle(), ring.get_mec(), ring.get_mew()) == ("s", "-", "0.2", 0.4)
    strips = lines["sector, ties as strips"]
    # the quoted points only: 20 and 30 mm, (127 + 48) / 0.125 and (97 + 78) / 0.125
    assert list(strips.get_xdata()) == [20.0, 30.0] and strips.get_ydata() == pytest.approx([1400.0, 1400.0])
    assert strips.get_color() == PALETTE[3] and strips.get_marker() == "s" and strips.get_linestyle() == "-"
    hollow = lines["sector, ties as strips, flagged (not a result)"]
    # the flagged 0 and 10 mm, not the unreached 40 mm: (151 - 2) / 0.125, (142 + 18) / 0.125
    assert list(hollow.get_xdata()) == [0.0, 10.0] and hollow.get_ydata() == pytest.approx([1192.0, 1280.0])
    assert (hollow.get_marker(), hollow.get_linestyle(), hollow.get_mfc(), hollow.get_color()) == (
        "s",
        "None",
        "none",
        PALETTE[3],
    )
    implied = lines["Fig. 5 with Eq. 10's $F_K$"]
    assert list(implied.get_xdata()) == Y.tolist()
    assert implied.get_ydata() == pytest.approx((PAPER_F + FK + 1.0) / 0.125)  # found.fk: the design's F_K
    assert (implied.get_marker(), implied.get_linestyle(), implied.get_color(), implied.get_ms()) == (
        "^",
        "None",
        "k",
        5,
    )
    (legend,) = fig.legends
    assert [t.get_text() for t in legend.get_texts()] == list(lines)
    assert not legend.get_frame_on() and legend.get_texts()[0].get_fontsize() == 7
    assert ax.get_legend() is None  # the figure's legend, below the axes: the axes' covered the strips' curve
    import io

    fig.savefig(io.BytesIO(), format="png")  # lays the figure out (constrained)
    to_figure = fig.transFigure.inverted()
    box = legend.get_window_extent().transformed(to_figure)
    assert box.y1 <= ax.get_tightbbox().transformed(to_figure).y0  # under the axes and their labels
    assert (box.x0 + box.x1) / 2 == pytest.approx(0.5, abs=0.01)  # centred
    rows = sorted(t.get_window_extent().y0 for t in legend.get_texts())
    assert sum(b - a > 5 for a, b in zip(rows, rows[1:])) == 2  # five entries in two columns: three rows


def test_strips_that_do_not_fit_are_said_not_solved():
    from dataclasses import replace

    wide = replace(PAPER, ties=dict(PAPER.ties) | {"width": "25 mm"})  # wider than 360° / 16 round 24.8 mm
    ctx = Context(wide, [], fem=True, fem_sector=True)
    assert sector.jobs(ctx, 0.125, Y) == {}
    why = sector.refusal(ctx)
    assert why.startswith("ties: 8 strips of width 25 mm") and "below the half period 22.5°" in why
    run, found = run_and_found(RING, STRIPS)
    run.sector = None
    blocks, record, lines = sector.study(ctx, run, found)
    assert (
        blocks[0].text
        == f"Discrete tie strips (3D sector): not run, the sector cannot take this design ({why})."
    )
    assert record == {"run": False, "why": why} and lines == []
    # asked for nothing: the info note says how, and names the docs
    blocks, _, _ = sector.study(Context(PAPER, [], fem=True), run, found)
    assert blocks[0].kind == "info" and blocks[0].text.startswith(
        "Discrete tie strips (3D sector): not run in this report."
    )
    assert blocks[0].text == (
        "Discrete tie strips (3D sector): not run in this report. The option --fe-sector adds it: the sector of "
        "lssa.fem.sector with the [ties] as strips and as a ring at the reference pressure, and what the strips do "
        "to the pressure area (minutes: the paper design about 7 min on two cores; docs/fem.md)."
    )


def test_the_page_word_for_word():
    # sector forces near the paper design's (docs/fem.md), by hand: at 20 mm the ring's area
    # (65.48 + 50) / 0.125 = 923.84 mm², the strips' (127.44 + 48) / 0.125 = 1403.52 (+51.9 %); at
    # 30 mm (31.30 + 80) / 0.125 = 890.4 and (97.34 + 78) / 0.125 = 1402.72; Fig. 5 at 20 and 30 mm:
    # sqrt((24.48² + 12.30²) / 2) = 19.37 N and sqrt((86.44² + 78.34²) / 2) = 82.49 N
    ring = curve(Y, [114.23, 92.36, 65.48, 31.30, -14.21])
    strips = curve(Y[:4], [151.3, 141.75, 127.44, 97.34], penetration=[0.74, 0.74, 0.0, 0.0])
    (blocks, record, lines), _, _ = study_of(ring, strips)
    assert lines[0] == (
        "Discrete tie strips (3D sector, 125 kPa): the pressure area at y = 20 mm is +51.9 % against the ties as a "
        "ring, and over y = 20–30 mm the strips' area goes 1404 → 1403 mm² where the ring's goes 923.8 → 890.4 mm² "
        "(the points both layouts quote)."
    )
    assert lines[1] == (
        "Blind Fig. 5 by the sector, over the 2 of its points both layouts quote (y = 20, 30 mm): RMS 19.4 N with "
        "the ties as a ring, 82.5 N as strips."
    )
    assert blocks[0] == (
        "Discrete tie strips: the 3D sector (lssa.fem.sector, experimental) over half a tie period (22.5°), 4 "
        "hexahedra round, on the section coarsened to 2 linear quads through the wall and 0.6 mm along it "
        "(52\u2009140 and 52\u2009140 degrees of freedom). The same ties as above, swept round the whole circumference "
        "(a ring: the axisymmetric model's), or as 8 strips 2 mm wide with air between them (how the layers are "
        "printed; their count and width are assumed, the paper gives neither). The sector has no contact: a point "
        "whose section passes through itself is flagged. Each layout's pressure area is (F(P) − F(0)) / P = "
        "(F_y + F_K) / P of its own extension and stiffness cases."
    )
    assert blocks[1].caption == (
        "The sector with the ties as a ring and as strips: net force at 125 kPa, stiffness force at 0 kPa and "
        "pressure area (a point not quoted is flagged or not reached)."
    )
    assert blocks[-1].caption == (
        "The net pressure area at 125 kPa against extension: the axisymmetric FE, the 3D sector with the ties as a "
        "ring and as strips, and the area Fig. 5 implies with Eq. 10's stiffness force; hollow points are flagged "
        "(the sector has no contact: a section passing through itself)."
    )
    assert list(record["points"]) == [c.replace("$", "") for c in blocks[1].frame.columns]
    (_, _, lines), _, _ = study_of(ring, curve(Y[:2], [151.3, 141.75], penetration=[0.74, 0.74]))
    assert lines[0] == (
        "Discrete tie strips (3D sector): no extension where both layouts give a result (flagged or not reached); "
        "no effect is quoted."
    )
    # every layout's case that ends early, each named
    short = curve(Y[:4], [114.23, 92.36, 65.48, 31.30])
    run, found = run_and_found(short, strips)
    run.sector = (
        (short, curve(Y[:4], -FK[:4], case="stiffness")),
        (strips, curve(Y[:4], -FK[:4], case="stiffness")),
    )
    _, _, lines = sector.study(Context(PAPER, [], paper=True, fem=True, fem_sector=True), run, found)
    assert [line.split(" ends early")[0] for line in lines[2:]] == [
        "The sector's extension case with the ties as a ring",
        "The sector's stiffness case with the ties as a ring",
        "The sector's extension case with the ties as strips",
        "The sector's stiffness case with the ties as strips",
    ]


def test_a_flagged_stiffness_point_is_not_quoted_and_near_misses_are_not_points():
    # the ring's stiffness case flagged at 30 mm: its area there is not a result, whatever its
    # extension case says; a strips' point 1e-6 mm from 20 mm is not the point at 20 mm
    ring_fk = curve(Y, -FK, penetration=[0.0, 0.0, 0.0, 0.5, 0.0], case="stiffness")
    strips = curve([0.0, 10.0, 20.000001, 30.0], [151.0, 142.0, 127.0, 97.0])
    run, found = run_and_found(RING, strips)
    run.sector = ((RING, ring_fk), (strips, STRIPS_FK))
    _, record, _ = sector.study(Context(PAPER, [], paper=True, fem=True, fem_sector=True), run, found)
    assert record["points"]["ring quoted"] == [True, True, True, False, True]
    assert np.isnan(record["points"]["strips F_y [N]"][2]) and record["points"]["strips quoted"][2] is False


@pytest.mark.parametrize("ring_f, text", [(65.0, "is +0 %"), (60.4, "is +0.5 %")])
def test_the_change_carries_its_sign(ring_f, text):
    # at 20 mm the ring's area is (ring_f + 50) / 0.125; the strips' (F + 48) / 0.125 is made equal
    # to it (+0 %, not −0 %) or 0.5 % above it (+0.5 %, not −0.5 %): F = factor (ring_f + 50) − 48
    ring = curve(Y, [114.0, 92.0, ring_f, 31.0, -14.0])
    factor = 1.0 if text == "is +0 %" else 1.005
    strips = curve([20.0], [factor * (ring_f + 50.0) - 48.0])
    run, found = run_and_found(ring, strips)
    run.sector = ((ring, RING_FK), (strips, curve([20.0], [-48.0], case="stiffness")))
    _, _, lines = sector.study(Context(PAPER, [], paper=True, fem=True, fem_sector=True), run, found)
    assert f"y = 20 mm {text} against the ties as a ring, and at one extension only" in lines[0]


def test_why_the_study_cannot_run():
    from dataclasses import replace

    # ties asked for at no fold level: two fold walls have one level, k = 1, which is not "inner"
    two = replace(
        PAPER, geometry=replace(PAPER.geometry, fold_walls=2), ties=dict(PAPER.ties) | {"levels": "inner"}
    )
    assert sector.refusal(Context(two, [], fem=True, fem_sector=True)) == (
        "the design has no tie-restraining layers ([ties]), so there are no strips to compare with a ring"
    )
    # a [fem] table the section cannot take: the message names the design's table
    broken = replace(PAPER, fem=dict(PAPER.fem) | {"element_size": "-1 mm"})
    assert sector.refusal(Context(broken, [], fem=True, fem_sector=True)).startswith("paper: [fem]")
    unnamed = replace(broken, name=None)
    assert sector.refusal(Context(unnamed, [], fem=True, fem_sector=True)).startswith("design: [fem]")
    broken = replace(PAPER, ties=dict(PAPER.ties) | {"count": 0})
    assert sector.refusal(Context(broken, [], fem=True, fem_sector=True)).startswith("paper: [ties]")
    # not asked for: the info note, even for a design the sector could not take
    untied = replace(PAPER, ties=None)
    run, found = run_and_found(RING, STRIPS)
    run.sector = None
    blocks, record, _ = sector.study(Context(untied, [], fem=True), run, found)
    assert blocks[0].kind == "info" and record["why"] == "--fe-sector not given"


def test_the_half_period_to_three_figures():
    # 7 strips: 180° / 7 = 25.714°, shown to 3 significant figures
    ring = curve(Y, [114.0, 92.0, 65.0, 31.0, -14.0])
    ring.ties = tie_settings(dict(PAPER.ties) | {"count": 7})
    (blocks, _, _), _, _ = study_of(ring, STRIPS)
    assert "over half a tie period (25.7°)" in blocks[0] and "as 7 strips 2 mm wide" in blocks[0]
