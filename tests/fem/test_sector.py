"""The 3D sector model (lssa.fem.sector) on a small four-fold sleeve: mesh, ties, symmetry, and its
agreement with the axisymmetric model where the state is axisymmetric (ties as a ring)."""

import math
from dataclasses import replace

import numpy as np
import pytest

from lssa import InputError, SleeveGeometry, load_actuator
from lssa.fem import SectionSettings, solve_case
from lssa.fem.sector import (
    SectorSettings,
    _hat_integrals,
    _setup,
    sector_mesh,
    solve_sector_case,
    tie_springs,
)
from lssa.fem.ties import TieSettings, tie_pairs, tie_settings

PAPER = load_actuator("paper")
# a four-fold sleeve of its own (R2i = R1o = 25.35 mm, R3i = R1i = 20 mm, S = 4.33 mm, θ0 = 25°;
# not read from paper.toml, whose section is identified and changes), with the paper's material:
# stroke 4 S (1 - sin 25°) = 10.0 mm
SMALL = replace(
    PAPER,
    geometry=SleeveGeometry(25.35, 20.0, 25.35, 20.0, 4.33, math.radians(25), 4),
    ties={"levels": "all", "count": 8, "representation": "springs"},
)
COARSE = SectionSettings(wall_thickness=0.5, element_size=1.0, elements_through_wall=2, contact_penalty=0.0)
RING = TieSettings(levels="all", count=8)
# the paper's webs (0.5 mm thick, 8 strips 2 mm wide) as geometry (lssa.fem.web)
WEB_TABLE = {"levels": "all", "count": 8, "representation": "web", "thickness": "0.5 mm", "width": "2 mm"}
WEB = tie_settings(WEB_TABLE)
WEBBED = replace(SMALL, ties=WEB_TABLE)


def test_hat_integrals_by_hand():
    # hats on 0, 1, 2: over [0, 2] the trapezoid weights 1/2, 1, 1/2; over [0, 0.5] the first hat
    # gives ∫(1 - φ) = 0.5 - 0.125 = 0.375 and the second ∫φ = 0.125
    assert _hat_integrals(np.array([0.0, 1.0, 2.0]), 2.0) == pytest.approx([0.5, 1.0, 0.5], abs=1e-15)
    assert _hat_integrals(np.array([0.0, 1.0, 2.0]), 0.5) == pytest.approx([0.375, 0.125, 0.0], abs=1e-15)


def test_sector_spans_half_a_tie_period_plane_by_plane():
    mesh = sector_mesh(SMALL, COARSE, SectorSettings(3))
    n2 = len(mesh.section.points)
    assert mesh.angle == pytest.approx(math.pi / 8)  # 8 strips (the paper's [ties] count): 22.5°
    assert mesh.planes == 4 and len(mesh.points) == 4 * n2
    assert mesh.weights.sum() == pytest.approx(mesh.angle, rel=1e-14)
    for j, phi in enumerate(mesh.angles):
        x = mesh.points[j * n2 : (j + 1) * n2]
        assert np.arctan2(x[:, 2], x[:, 1]) == pytest.approx(np.full(n2, phi), abs=1e-12)
        # each plane is the section itself in (z, r)
        assert mesh.meridian(mesh.points, j) == pytest.approx(mesh.section.points, abs=1e-12)
    graded = sector_mesh(SMALL, COARSE, SectorSettings(3, grading=4.0))
    steps = np.diff(graded.angles)
    assert steps[-1] / steps[0] == pytest.approx(4.0) and graded.angles[-1] == pytest.approx(math.pi / 8)


@pytest.mark.parametrize("layout", ["ring", "discrete"])
def test_each_tie_level_carries_its_share_of_the_ring(layout):
    # the axisymmetric ring stiffness k of a level over the 2 count half periods of the ring: the
    # sector holds k / (2 count), whichever the layout
    mesh = sector_mesh(SMALL, COARSE, SectorSettings(6))
    mu0 = PAPER.material.initial_shear_modulus()
    pairs2d, levels = tie_pairs(mesh.section, RING)
    X = mesh.section.points
    ring = RING.ring_stiffness(np.linalg.norm(X[pairs2d[:, 1]] - X[pairs2d[:, 0]], axis=1), mu0)
    pairs, k = tie_springs(mesh, RING, layout, mu0)
    n2 = len(X)
    for (a, b), k_ring in zip(pairs2d, ring):
        mine = (pairs[:, 0] % n2 == a) & (pairs[:, 1] % n2 == b)
        assert k[mine].sum() == pytest.approx(k_ring / 16, rel=1e-12)
        planes = pairs[mine, 0] // n2
        assert (pairs[mine, 1] // n2 == planes).all()  # a spring stays in its meridian plane
        if layout == "discrete":  # a 2 mm strip's half at r ≈ 22 mm: 2.6°, within the first 2 planes
            assert planes.max() <= 2
        else:
            assert len(planes) == mesh.planes
    assert len(levels) == 3


def test_strips_wider_than_the_period_are_refused():
    mesh = sector_mesh(SMALL, COARSE, SectorSettings(2))
    with pytest.raises(InputError, match="do not fit round"):
        tie_springs(mesh, RING.replace(width=20.0), "discrete", 1.0)
    # webs: wider than the period, or no element between two strips
    with pytest.raises(InputError, match="half width .* below the half period"):
        sector_mesh(replace(SMALL, ties=WEB_TABLE | {"width": "25 mm"}), COARSE, SectorSettings(2))
    with pytest.raises(InputError, match="elements_around >= 2"):
        sector_mesh(WEBBED, COARSE, SectorSettings(1))


def test_webs_are_swept_as_strips_or_as_a_ring():
    ring = sector_mesh(WEBBED, COARSE, SectorSettings(4, tie_layout="ring"))
    strips = sector_mesh(WEBBED, COARSE, SectorSettings(4, tie_layout="discrete"))
    section = ring.section
    web_cells = np.concatenate([w.cells for w in section.webs])
    web_only = np.setdiff1d(np.unique(section.cells[web_cells]), np.delete(section.cells, web_cells, axis=0))
    n2, nc = len(section.points), len(section.cells)
    assert len(section.webs) == 3 and len(ring.cells) == 4 * nc and len(ring.orphans) == 0
    # the strip's edge is a plane: half of 2 mm at the webs' mean radius (about 2.2°), one
    # hexahedron of the four inside it
    r_mean = np.mean(section.points[np.unique(section.cells[web_cells]), 1])
    assert section.points[:, 1].min() < r_mean < section.points[:, 1].max()
    assert strips.angles[1] == pytest.approx(1.0 / r_mean, rel=1e-12) and strips.web_layers == 1
    assert strips.angles[-1] == pytest.approx(math.pi / 8)
    # the webs' hexahedra only in the strip; their own points beyond it in none, held
    assert len(strips.cells) == 4 * nc - 3 * len(web_cells)
    assert np.array_equal(strips.orphans, np.concatenate([web_only + j * n2 for j in (2, 3, 4)]))
    assert len(strips.plane_cells(1)) == nc and len(strips.plane_cells(2)) == nc - len(web_cells)


def test_the_pressure_pushes_a_strips_faces_and_its_edge():
    # a strip's own boundary in the chamber: its lower and upper face (each web's divisions quads
    # across, in the strip's one layer) and its edge face on plane 1 (the web's cells there);
    # none of the webs' faces beyond the strip, where there is air
    model, _, _ = _setup(WEBBED, COARSE, None, WEB, SectorSettings(2, tie_layout="discrete"))
    section, mesh = model.section, model.mesh
    n2 = len(section.points)
    faces = model.pressure.field[0].region.mesh_faces().cells  # the loaded quads
    planes = faces // n2
    web_points = np.unique(section.cells[np.concatenate([w.cells for w in section.webs])])
    on_web = np.isin(faces % n2, web_points).all(axis=1)
    edge = on_web & (planes == 1).all(axis=1)
    assert edge.sum() == sum(len(w.cells) for w in section.webs)
    across = sum(2 * (w.faces.shape[1] - 1) for w in section.webs)  # lower and upper, one layer
    sides = on_web & ~edge & (planes.max(axis=1) <= 1) & (planes.min(axis=1) == 0)
    assert sides.sum() == across
    assert not np.isin(faces, mesh.orphans).any()  # nothing of a web beyond it
    # where there is no strip the walls' surfaces under its joints are in the air again: pushed,
    # m - 1 quads along each wall's joint of m points, in the one layer beyond the strip
    joints = np.concatenate([np.r_[w.inner_run, w.outer_run] for w in section.webs])
    under = np.isin(faces % n2, joints).all(axis=1) & (planes.min(axis=1) == 1)
    assert under.sum() == sum(len(w.inner_run) + len(w.outer_run) - 2 for w in section.webs)
    assert mesh.web_layers == 1


def test_cut_faces_move_in_their_own_planes():
    model, _, _ = _setup(SMALL, COARSE, None, RING, SectorSettings(2, tie_layout="ring"))
    u = np.zeros(model.dofs)
    u[model.dof1] = model.T @ np.random.default_rng(1).normal(size=model.T.shape[1])
    u = u.reshape(-1, 3)
    n2 = len(model.section.points)
    last = model.mesh.angle
    normal = np.array([0.0, -math.sin(last), math.cos(last)])
    assert np.abs(u[:n2, 2]).max() < 1e-14  # φ = 0: no z (normal) component
    assert np.abs(u[-n2:] @ normal).max() < 1e-14  # φ = Δφ
    assert np.abs(u[n2:-n2]).max() > 0.1  # interior planes free
    # each free node of a face keeps two of its three DOFs (base and cap nodes are prescribed)
    held = len(np.unique(np.concatenate([model.section.base_bottom, model.section.cap_top])))
    assert model.T.shape[1] == len(model.dof1) - 2 * (n2 - held)


def test_bad_sector_settings_are_one_clear_error():
    with pytest.raises(InputError, match="elements_around = 0"):
        SectorSettings(elements_around=0)
    with pytest.raises(InputError, match="tie_layout = 'web'"):
        SectorSettings(tie_layout="web")
    with pytest.raises(InputError, match="grading"):
        SectorSettings(grading=-1.0)
    with pytest.raises(InputError, match="linear hexahedra only"):
        sector_mesh(SMALL, COARSE.replace(element_order=2))
    with pytest.raises(InputError, match="case 'bulge'"):
        solve_sector_case(SMALL, "bulge")
    with pytest.raises(InputError, match="out of range"):
        solve_sector_case(SMALL, "stiffness", extension=[50.0], settings=COARSE)


def fk_convergence(design, ties):
    """FK at 4 mm: the axisymmetric model and ring sectors with 1 and 2 hexahedra round 22.5°."""
    common = dict(extension=[4.0], settings=COARSE, ties=ties)
    axi = solve_case(design, "stiffness", **common)
    sectors = {
        n: solve_sector_case(design, "stiffness", sector=SectorSettings(n, tie_layout="ring"), **common)
        for n in (1, 2)
    }
    return axi, sectors


def blocked_sectors(design, ties, p):
    """Sectors of 2 hexahedra with the ties as a ring and as strips, at pressure p in one step:
    layout -> (model, points)."""
    out = {}
    for layout in ("ring", "discrete"):
        model, _, _ = _setup(design, COARSE, None, ties, SectorSettings(2, tie_layout=layout))
        points, complete, message = model.run([(0.0, 0.0), (p, 0.0)])
        assert complete, message
        out[layout] = (model, points)
    return out


@pytest.fixture(scope="module")
def stiffness_runs():
    return fk_convergence(SMALL, RING)


def test_ring_sector_converges_to_the_axisymmetric_model(stiffness_runs):
    # with the ties as a ring the exact solution is the axisymmetric one; the hexahedra's error
    # over the hoop falls as (element angle)² (measured on the paper design: +32 %, +8 %, +2 % at 1,
    # 2, 4 elements; bench_sector --quick: +6.3, +1.6, +0.4 % at 2, 4, 8), so that halving the angle
    # divides it by about 4 (3-5 allowed: a rate, not a value)
    axi, sectors = stiffness_runs
    fk = -axi.force[-1]
    err = {n: -c.force[-1] / fk - 1 for n, c in sectors.items()}
    assert all(c.complete and c.trusted.all() for c in sectors.values())
    assert err[1] > err[2] > 0
    assert 3.0 < err[1] / err[2] < 5.0
    assert err[2] < 0.1
    # the same columns as the axisymmetric model's
    assert list(sectors[2].to_frame().columns) == list(axi.to_frame().columns)
    # the chamber volume agrees to the order of the force's error
    assert sectors[2].chamber_volume[-1] == pytest.approx(axi.chamber_volume[-1], rel=0.01)


def test_an_axisymmetric_state_is_periodic_with_any_sector():
    # with the ties as a ring the sector's angle is arbitrary: 4 strips (45°, 2 elements) and 8
    # strips (22.5°, 1 element) have the same element angle, so the same full-ring force to
    # round-off; the factor 2π/Δφ and the second face's orientation both enter
    y = [2.0]
    ties = RING.replace(stiffness=40.0)  # given as a ring stiffness: the same ring for any count
    common = dict(extension=y, settings=COARSE)
    a = solve_sector_case(
        SMALL, "stiffness", ties=ties.replace(count=4), sector=SectorSettings(2, tie_layout="ring"), **common
    )
    b = solve_sector_case(
        SMALL, "stiffness", ties=ties, sector=SectorSettings(1, tie_layout="ring"), **common
    )
    assert a.force[-1] == pytest.approx(b.force[-1], rel=1e-6)
    assert a.chamber_volume[-1] == pytest.approx(b.chamber_volume[-1], rel=1e-9)


@pytest.fixture(scope="module")
def blocked_runs():
    """30 kPa in one step (far below the folds' closing) on the axisymmetric model and on sectors
    of 2 hexahedra with the ties as a ring and as strips; the sectors' models kept."""
    p, ties = 0.03, RING.replace(stiffness=40.0)
    axi = solve_case(SMALL, "blocked", pressure=p, settings=COARSE, ties=ties, pressure_steps=1)
    return axi, blocked_sectors(SMALL, ties, p)


def test_blocked_force_ring_agrees_and_discrete_ties_let_the_walls_bulge(blocked_runs):
    axi, runs = blocked_runs
    (ring, ring_points), (discrete, discrete_points) = runs["ring"], runs["discrete"]
    # ring: the axisymmetric blocked force within the hoop discretisation (2 elements: measured
    # -0.5 % on this sleeve at 125 kPa, bench_sector --quick; 2 % allowed)
    assert ring_points[-1][2] == pytest.approx(axi.force[-1], rel=0.02)
    assert ring_points[-1][5] and discrete_points[-1][5]  # both stable
    # discrete strips hold the walls only near φ = 0: the chamber swells more than with the ring
    assert discrete_points[-1][9] > ring_points[-1][9] * 1.001
    # the ring's state is axisymmetric (no displacement out of the meridian planes, round-off);
    # the strips' is not
    assert ring.hoop_displacement() < 1e-8 < 1e-4 < discrete.hoop_displacement()


def test_principal_stretches_at_every_integration_point(blocked_runs):
    model = blocked_runs[1]["ring"][0]
    stretches = model.principal_stretches()
    assert stretches.shape == (model.integration_points, 3)
    assert model.integration_points == 8 * len(model.mesh.cells)  # 2x2x2 Gauss points a hexahedron
    assert (np.diff(stretches, axis=1) >= 0).all()
    assert stretches.max() > 1.001  # loaded, not at rest
    u = model.displacement.values.copy()
    model.displacement.values[:] = 0.0
    assert model.principal_stretches() == pytest.approx(1.0, abs=1e-12)
    model.displacement.values[:] = u


@pytest.fixture(scope="module")
def web_runs():
    """The webs as geometry: FK at 4 mm (axisymmetric; ring sectors of 1 and 2 hexahedra) and 30 kPa
    blocked in one step (axisymmetric; ring and strips, 2 hexahedra)."""
    p = 0.03
    axi_fk, fk = fk_convergence(WEBBED, WEB)
    axi_blocked = solve_case(WEBBED, "blocked", pressure=p, settings=COARSE, ties=WEB, pressure_steps=1)
    blocked = {
        layout: (model, points[-1]) for layout, (model, points) in blocked_sectors(WEBBED, WEB, p).items()
    }
    return axi_fk, fk, axi_blocked, blocked


def test_web_ring_sector_converges_to_the_axisymmetric_webs(web_runs):
    # the webs swept round the whole half period are the axisymmetric model's rings: FK's error
    # falls as (element angle)², +21 % and +5.2 % at 1 and 2 hexahedra measured (rate 4; 3-5
    # allowed, a rate, not a value); the blocked force with 2 of them -0.2 % measured (2 % allowed,
    # the issue's criterion), which also says that the pressure on the webs' faces on the cut
    # planes, normal to them, does nothing
    axi_fk, fk, axi_blocked, blocked = web_runs
    err = {n: fk[n].force[-1] / axi_fk.force[-1] - 1 for n in fk}
    assert all(c.complete and c.trusted.all() for c in fk.values())
    assert 3.0 < err[1] / err[2] < 5.0 and 0 < err[2] < 0.1
    ring, strips = blocked["ring"][1], blocked["discrete"][1]
    assert ring[2] == pytest.approx(axi_blocked.force[-1], rel=0.02)
    assert blocked["ring"][0].hoop_displacement() < 1e-8  # axisymmetric to round-off
    # strips hold the walls only near φ = 0: the chamber swells more between them (measured +8.9 %
    # with 4 hexahedra), and the state is not axisymmetric
    assert strips[9] > ring[9] * 1.02 and blocked["discrete"][0].hoop_displacement() > 1e-3
    assert ring[5] and strips[5] and strips[8] == 0.0  # stable, nothing passes through itself
