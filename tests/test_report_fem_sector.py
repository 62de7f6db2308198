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
