"""Tie-restraining layers as meshed webs (lssa.fem.web): a single web against Lamé, the webs in the section."""

import math

import numpy as np
import pytest

from lssa import InputError, load_actuator
from lssa.fem.ties import TieSettings, tie_levels, tie_pairs
from lssa.fem.web import annulus_edge_force, web_patch

pytest.importorskip("felupe")


def _single_web(a, b, t, divisions, rows):
    """A web alone: an annulus a..b, t thick, meshed by web_patch between two straight runs."""
    z = np.linspace(0.0, t, rows)
    start = np.stack([z, np.full(rows, a)], axis=1)
    end = np.stack([z, np.full(rows, b)], axis=1)
    new, cells = web_patch(start, end, divisions, 2 * rows)
    points = np.concatenate([start, end, new])
    lookup = np.arange(2 * rows)
    neg = cells < 0
    cells[neg] = lookup[-cells[neg] - 1]
    p = points[cells]
    signed = 0.5 * np.sum(p[..., 0] * np.roll(p[..., 1], -1, 1) - np.roll(p[..., 0], -1, 1) * p[..., 1], 1)
    cells[signed < 0] = cells[signed < 0, ::-1]
    return points, cells


def test_web_patch_joins_the_two_runs_with_quads_across():
    # 3 points a run, 4 elements across: 3 x 3 new interior points, 2 x 4 quads, whose corner ids
    # are the runs' placeholders (-1..-3 the start, -4..-6 the end) or new ids from 100
    new, cells = web_patch(np.array([[0, 1.0], [1, 1], [2, 1]]), np.array([[0, 5.0], [1, 5], [2, 5]]), 4, 100)
    assert new.shape == (9, 2) and cells.shape == (8, 4)
    assert np.allclose(new[:3, 1], 2.0) and np.allclose(new[-3:, 1], 4.0)  # r = 1 + 4 s, s = 1/4, 3/4
    assert set(cells[cells < 0].tolist()) == {-1, -2, -3, -4, -5, -6}
    assert set(cells[cells >= 0].tolist()) == set(range(100, 109))


def test_a_single_web_pulled_apart_gives_lames_force():
    """FE (felupe, MR5 of Table 1, the model's nearly-incompressible solid) against the exact Lamé
    plane-stress annulus with free faces (exact in 3D too: ε_rr + ε_θθ = 2A is uniform, so is ε_zz).

    a = 20, b = 24.8 mm (the paper design's chamber), t = 0.5 mm, δ = 1e-4 mm outward on the outer
    edge, the inner edge held radially, both free axially. Small strain: E = 9Kμ0/(3K + μ0), ν =
    (3K - 2μ0) / (2(3K + μ0)) with K = 5000 μ0 (the [fem] bulk_ratio), μ0 = 2 (C10 + C01) = 7.5556 MPa.
    Tolerance 0.1 % (measured 1.4e-5): bilinear quads represent u = A r + B/r with a relative error ~ (ℓ/(a d))² and
    the strain δ/ℓ = 2e-5 makes the geometric non-linearity ~ 1e-5; the closed form's narrow limit
    (strip formula x 4/3) is 10 % off at ℓ/a = 0.24, so the test tells the two apart.
    """
    import felupe as fem

    from lssa.fem.model import fem_material
    from lssa.fem.solid import AxisymmetricSolid
    from lssa.materials import as_material

    a, b, t, delta = 20.0, 24.8, 0.5, 1e-4
    points, cells = _single_web(a, b, t, divisions=12, rows=3)
    mesh = fem.Mesh(points, cells, "quad")
    region = fem.RegionQuad(mesh)
    u = fem.FieldAxisymmetric(region, dim=2)
    field = fem.FieldContainer([u])
    material = as_material(fem_material(load_actuator("paper")))
    mu0 = material.initial_shear_modulus()
    assert mu0 == pytest.approx(2 * (-3.1992 + 6.977), rel=1e-12)  # Table 1
    K = 5000 * mu0
    solid = AxisymmetricSolid(material.to_felupe(), field, bulk=K)
    inner = np.isclose(points[:, 1], a)
    outer = np.isclose(points[:, 1], b)
    pin = np.isclose(points[:, 1], a) & np.isclose(points[:, 0], 0.0)
    boundaries = {
        "inner": fem.Boundary(u, mask=inner, skip=(1, 0)),
        "outer": fem.Boundary(u, mask=outer, skip=(1, 0), value=delta),
        "pin": fem.Boundary(u, mask=pin, skip=(0, 1)),
    }
    fem.Job(steps=[fem.Step(items=[solid], boundaries=boundaries)]).evaluate(tol=1e-6)
    residual = solid.assemble.vector(field)
    force = float(fem.tools.force(field, residual, boundaries["outer"])[1])
    E = 9 * K * mu0 / (3 * K + mu0)
    nu = (3 * K - 2 * mu0) / (2 * (3 * K + mu0))
    exact = annulus_edge_force(a, b, t, delta, E=E, nu=nu)
    assert force == pytest.approx(exact, rel=1e-3)  # measured 1.4e-5 (felupe 12.3)
    strip = E * t * 2 * math.pi * 0.5 * (a + b) / (b - a) * delta  # uniaxial strips: E t 2πr / ℓ
    assert force / strip == pytest.approx(4 / 3, rel=0.12)  # the hoop constraint: 1/(1 - ν²) = 4/3
    assert abs(force / strip - 4 / 3) > 0.02  # ...but not the narrow limit at ℓ/a = 0.24


def test_annulus_edge_force_by_hand():
    # a = 1, b = 2, t = 1, δ = 1, E = 1, ν = 0: A = 2/3, B = -2/3, σ(2) = A - B/4 = 2/3 + 1/6 = 5/6,
    # F = 2π 2 · 5/6 = 10π/3
    assert annulus_edge_force(1.0, 2.0, 1.0, 1.0, E=1.0, nu=0.0) == pytest.approx(10 * math.pi / 3, rel=1e-14)
    with pytest.raises(InputError, match="need 0 < a < b"):
        annulus_edge_force(2.0, 1.0, 1.0, 1.0, E=1.0, nu=0.0)


def test_tie_levels_and_a_web_has_no_springs():
    from lssa.fem.ties import tie_settings

    t = tie_settings({"representation": "web", "thickness": "0.4 mm", "levels": "outer"})
    assert (t.representation, t.thickness, t.levels) == ("web", 0.4, "outer")
    assert tie_levels(6, TieSettings()).tolist() == [1, 2, 3, 4, 5]
    assert tie_levels(6, TieSettings(levels="none")).size == 0
    with pytest.raises(InputError, match="a web's stiffness is its geometry's"):
        TieSettings(representation="web", stiffness=10.0)


# --- the webs in the section ---------------------------------------------------------------------

# a four-fold sleeve (R2i = 25.35, R3i = 20 mm, S = 4.33 mm, θ0 = 25°), coarse: seconds, not minutes
_G = None


def _small():
    from lssa import SleeveGeometry
    from lssa.fem.section import SectionSettings

    g = SleeveGeometry(25.35, 20.0, 25.35, 20.0, 4.33, math.radians(25), 4)
    return g, SectionSettings(wall_thickness=0.6, fold_fillet=0.5, element_size=0.3, elements_through_wall=2)


def test_webs_join_the_walls_chamber_surfaces_at_each_fold_level():
    from lssa.fem.section import build_section

    g, s = _small()
    ties = TieSettings(representation="web", thickness=0.5)
    bare = build_section(g, s)
    section = build_section(g, s, ties)
    assert [w.level for w in section.webs] == [1, 2, 3]  # n - 1 levels
    assert section.points[: len(bare.points)].tolist() == bare.points.tolist()  # walls unchanged
    assert section.cells[: len(bare.cells)].tolist() == bare.cells.tolist()
    h = 4.33 * math.sin(math.radians(25))
    chamber = set(bare.chamber.tolist())
    for w in section.webs:
        # the web's ends are the walls' own chamber-surface nodes, at the level ± half the web
        assert set(w.inner_run.tolist()) <= chamber and set(w.outer_run.tolist()) <= chamber
        for run in (w.inner_run, w.outer_run):
            assert np.all(np.abs(section.points[run, 0] - w.level * h) <= 0.5 * 0.5 + 0.3)
        # across the chamber: R2i - R3i between the surfaces; the ends sit on the fold arcs
        # (radius <= ρ + t/2 = 0.8 mm), whose radial sag within ± 0.4 mm of the apex is
        # 0.8 (1 - cos asin(0.4/0.8)) = 0.11 mm
        assert w.span == pytest.approx(25.35 - 20.0, abs=0.11)
        # the joints average the web's thickness: one end on a bend's inside, the other outside
        assert 0.5 * (w.inner_height + w.outer_height) == pytest.approx(0.5, rel=0.5)
    # every quad counter-clockwise and no ties as springs
    p = section.points[section.cells]
    signed = 0.5 * np.sum(p[..., 0] * np.roll(p[..., 1], -1, 1) - np.roll(p[..., 0], -1, 1) * p[..., 1], 1)
    assert np.all(signed > 0)
    assert tie_pairs(section, ties)[0].shape == (0, 2)
    # springs or no ties: the walls alone
    assert build_section(g, s, TieSettings()).webs == ()


def test_the_pressure_pushes_the_webs_faces_and_not_the_joints():
    # felupe's boundary region keeps only the faces on the mesh's surface: a joint of m nodes on
    # each wall takes m - 1 chamber faces out of the pressure's region (the web covers them), and
    # the web's lower and upper rows (divisions faces each) come in. The loaded surface is then the
    # air's whole boundary, closed: at rest a uniform pressure on a closed surface of revolution has
    # no axial resultant (Σ F_z = 0, to round-off against P times the cap area); left out, the web's
    # faces leave the joints' axial share unbalanced
    from lssa.fem.model import SleeveModel, fem_material
    from lssa.fem.section import build_section

    g, s = _small()
    ties = TieSettings(representation="web", thickness=0.5)
    material = fem_material(load_actuator("paper"))
    bare = SleeveModel(build_section(g, s), material)
    webbed = SleeveModel(build_section(g, s, ties), material, ties)
    joints = sum(len(w.inner_run) - 1 + len(w.outer_run) - 1 for w in webbed.section.webs)
    web_faces = sum(2 * (w.faces.shape[1] - 1) for w in webbed.section.webs)
    faces = [m.pressure.field[0].region.mesh.cells.shape[0] for m in (bare, webbed)]
    assert joints >= 3 * 2 and web_faces >= 3 * 2 * 2  # three webs, at least one face a joint
    assert faces[1] == faces[0] - joints + web_faces
    for w in webbed.section.webs:  # each face row runs from the internal wall's run to the external's
        assert set(w.faces[:, 0]) <= set(w.inner_run) and set(w.faces[:, -1]) <= set(w.outer_run)
    assert webbed.tie_springs is None
    for m in (bare, webbed):
        m.pressure.update(1.0)
        axial = m.pressure.assemble.vector().toarray().ravel()[0::2].sum()
        assert abs(axial) < 1e-9 * m.section.cap_area


def test_a_sleeve_with_webs_solves_and_the_webs_stiffen_it():
    # end to end through solve_case on the coarse four-fold sleeve: every point converged and
    # trusted, and the webs, holding the folds' apexes, make the stiffness force larger than the
    # walls alone (measured on the paper design: FK(40) 140.1 N with webs against 129.5 N with
    # springs; docs/fem.md)
    from dataclasses import replace

    from lssa.fem.model import solve_case

    g, s = _small()
    sleeve = replace(load_actuator("paper"), geometry=g)
    y = [1.0, 2.0]
    web = solve_case(sleeve, "stiffness", extension=y, settings=s, ties=TieSettings(representation="web"))
    bare = solve_case(sleeve, "stiffness", extension=y, settings=s, ties=TieSettings(levels="none"))
    assert np.all(web.trusted) and np.all(bare.trusted)
    assert np.all(-web.force[1:] > -bare.force[1:])
