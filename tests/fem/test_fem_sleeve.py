"""The sleeve section, its validation, and a coarse sleeve through all three load cases."""
# Near 100-110 kPa the assumed 0.5 mm walls reach a limit point under pressure control (a finding
# reported by the curve, see docs/fem.md); the coarse test runs at 75 kPa.

import math
import subprocess
import sys

import numpy as np
import pytest

from conftest import paper_before_25
from lssa import InputError, SleeveGeometry, load_actuator
from lssa.fem import SectionSettings, build_section, section_settings, solve_case
from lssa.fem.model import solve_pressure_cases

# the FE mechanics tests run on the paper design as shipped before issue 25 (frozen,
# conftest.paper_before_25): their thresholds and hand values were worked out on it; the shipped
# design's own checks load "paper" by name
PAPER = paper_before_25()
SHIPPED = load_actuator("paper")
COARSE = SectionSettings(element_size=1.0, elements_through_wall=2)


def test_import_lssa_and_lssa_fem_do_not_import_felupe():
    code = "import sys, lssa, lssa.fem; print('felupe' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False"


def test_section_of_the_paper_design():
    s = build_section(PAPER.geometry, SectionSettings())
    g = PAPER.geometry
    n, m = len(s.centre_line), s.settings.elements_through_wall
    assert s.points.shape == (n * (m + 1), 2) and s.cells.shape == (n * m, 4)
    # the stack is n S sin θ0 tall between the base's and the cap's planes
    top = g.fold_walls * g.fold_length * math.sin(g.fold_angle)
    c, t = s.settings.collar_height, s.settings.cap_thickness
    assert s.height == pytest.approx(top + 2 * c + t, rel=1e-9)
    # loaded and clamped faces are on the plates' outer faces
    assert np.allclose(s.points[s.cap_top, 0], top + c + t / 2)
    assert np.allclose(s.points[s.base_bottom, 0], -c - t / 2)
    # counter-clockwise quads: positive areas
    p = s.points[s.cells]
    area = 0.5 * np.sum(
        p[:, :, 0] * np.roll(p[:, :, 1], -1, 1) - np.roll(p[:, :, 0], -1, 1) * p[:, :, 1], axis=1
    )
    assert (area > 0).all()


@pytest.mark.parametrize("fillet", [0.3, 0.4, 0.5])
def test_fe_walls_keep_the_fold_length_despite_the_fillets(fillet):
    # Issue 8: each wall's centre line between the base's and the cap's planes must be n S long
    # (the length the hinged folds unfold to), measured on the mesh (mean of the two surfaces),
    # within 0.5 %: the mesh samples each fold's arc every 15° (chord error 0.3 % of an arc, which
    # is a tenth of a fold's length) and the straight legs exactly. Without the correction a
    # fillet of ρ shortens each fold by 2ρ tan(φ/2) - ρφ (φ the turn): several % here.
    g = PAPER.geometry
    s = build_section(g, SectionSettings(fold_fillet=fillet))
    outer, inner = s.wall_lengths()
    assert outer == pytest.approx(g.fold_walls * g.fold_length, rel=5e-3)
    assert inner == pytest.approx(g.fold_walls * g.fold_length, rel=5e-3)
    # the uncorrected polyline (reach S cos θ0) would have been short by the fillets' loss
    phi = math.pi - 2 * g.fold_angle
    loss = (g.fold_walls - 1) * (2 * fillet * math.tan(phi / 2) - fillet * phi)
    assert loss / (g.fold_walls * g.fold_length) > 0.05
    assert s.fold_reach > g.fold_length * math.cos(g.fold_angle)


def test_paper_design_walls_keep_clear_and_the_cap_spans_the_chamber():
    # Issue 8: the shipped section's walls keep more than a wall thickness between their centre
    # lines; the cap spans the chamber, so the FE cap area is the analytical
    # A1 = π (R1o² - R1i²) (R1o = R2i, R1i = R3i in paper.toml) up to the collars' thickening
    # towards the 1 mm cap where they turn straight (issue 25: measured on the mesh; within 4 %)
    g = SHIPPED.geometry
    settings = section_settings(SHIPPED.fem)
    s = build_section(g, settings)
    # more than the wall thickness the section needs: 1.52 mm at rest for the 0.7721 mm wall (issue 25)
    assert s.clearance > 1.5 * s.settings.wall_thickness
    a1 = math.pi * (g.cap_outer_radius**2 - g.cap_inner_radius**2)
    assert 0.96 * a1 < s.cap_area < a1


def test_walls_straighten_at_the_geometric_stroke():
    # At y = n S (1 - sin θ0) walls n S long span the whole height, so the deformed centre line of
    # each wall is as long as the height times its membrane stretch: the FE force there (about
    # 160 N on two 0.5 mm walls of radius 20-25 mm, 70 mm² of wall section) is about 1.1 MPa, 5 %
    # strain at E = 3 μ0 = 23 MPa. So the ratio is between 1 and 1.10. A section whose fillets
    # shortened the walls (by 2ρ tan(φ/2) - ρφ a fold, 17 % here) would stretch them by more than
    # 1.2 there. At rest the wall is 1 / sin θ0 = 2.4 times its height. Coarse mesh, zero pressure.
    g = PAPER.geometry
    curve = solve_case(PAPER, "stiffness", extension=np.linspace(0, g.stroke, 6)[1:], settings=COARSE)
    assert curve.complete, curve.message
    s = curve.section
    height = s.top + g.stroke
    for length in s.wall_lengths(curve.deformed):
        assert 1.0 < length / height < 1.10
    assert s.wall_lengths()[0] / s.top == pytest.approx(1 / math.sin(g.fold_angle), rel=5e-3)


@pytest.mark.parametrize(
    "changes, match",
    [
        ({"wall_thickness": 2.0, "fold_fillet": 1.01}, "does not fit the fold pitch"),
        ({"fold_fillet": 0.2}, "must exceed half the wall thickness"),
        ({"fold_fillet": 1.2}, "does not fit the fold pitch"),
        ({"junction_fillet": 0.4}, "half the cap and base thickness"),
        ({"bulk_ratio": 100}, "at least 1000"),
    ],
)
def test_invalid_sections_are_one_clear_error(changes, match):
    with pytest.raises(InputError, match=match):
        build_section(PAPER.geometry, SectionSettings().replace(**changes))


def test_nested_walls_too_close_are_refused_before_meshing():
    # the earlier paper geometry (R2i 25, R3i 20, S 8.068, θ0 10°, n 6) nests: its legs lie
    # (R2i - R3i) sin θ' = 0.515 mm apart (θ' the legs' angle between the rounded folds), so a
    # 0.6 mm wall cannot exist there
    g = SleeveGeometry(24.6, 20.0, 25.0, 20.0, 8.068, math.radians(10), 6)
    with pytest.raises(InputError, match="nested walls.*walls would cross"):
        build_section(g, SectionSettings(fold_fillet=0.4, wall_thickness=0.6))


def test_thickness_not_less_than_fold_spacing():
    # parallel legs of one wall lie 2 S sin θ0 cos θ' apart (θ' <= θ0 the legs' angle between the
    # rounded folds): at most S sin 2θ0 = 0.64 mm for S = 1 mm, θ0 = 70°; a wide chamber so the
    # walls do not cross first
    g = SleeveGeometry(30.0, 20.0, 30.0, 20.0, 1.0, math.radians(70), 4)
    with pytest.raises(InputError, match="fold spacing"):
        build_section(g, SectionSettings(wall_thickness=0.9, fold_fillet=0.46))


def test_fem_table_parsing_errors_name_key_and_value():
    with pytest.raises(InputError, match=r"design\.toml: \[fem\] wall_thickness.*'3 kPa'"):
        section_settings({"wall_thickness": "3 kPa"}, where="design.toml: [fem]")
    with pytest.raises(InputError, match="elements_through_wall = 2.5"):
        section_settings({"elements_through_wall": 2.5})
    assert section_settings({"element_size": "0.1 cm"}).element_size == pytest.approx(1.0)


def test_shipped_paper_design_has_a_valid_fem_table():
    # the wall thickness identified with the fold count from Eq. 10 on the default mesh with the tie
    # webs in place (paper.toml, issue 25): 0.772079 mm with n = 26 (the profile over n picks 26; the
    # identification itself: test_fem_identify.py; its run: docs/fem.md)
    PAPER = SHIPPED
    s = section_settings(PAPER.fem)
    assert s.wall_thickness == pytest.approx(0.772079) and PAPER.geometry.fold_walls == 26
    assert s.fold_fillet == pytest.approx(0.8 * 0.772079, rel=1e-5)
    assert (s.element_size, s.elements_through_wall) == (
        SectionSettings().element_size,
        SectionSettings().elements_through_wall,
    )
    build_section(PAPER.geometry, s)
    from pathlib import Path

    from lssa.data import __file__ as data

    text = (Path(data).parent / "paper.toml").read_text(encoding="utf-8")
    fem_table = text.split("\n[fem]\n")[1].split("\n[ties]\n")[0]
    assert "Eq. 10 with fold_walls" in fem_table and "RMS residual 0.29 N" in fem_table
    ties_table = text.split("\n[ties]\n")[1]
    assert 'representation = "web"' in ties_table and "ASSUMED" in ties_table


@pytest.fixture(scope="module")
def coarse_curves():
    blocked, extension = solve_pressure_cases(PAPER, 0.075, [10, 20], settings=COARSE, pressure_steps=3)
    return {
        "stiffness": solve_case(PAPER, "stiffness", extension=[10, 20, 30, 40], settings=COARSE),
        "blocked": blocked,
        "extension": extension,
    }


def test_coarse_sleeve_runs_all_three_cases(coarse_curves):
    st, bl, ex = coarse_curves["stiffness"], coarse_curves["blocked"], coarse_curves["extension"]
    for curve in coarse_curves.values():
        assert curve.complete, curve.message
        assert curve.dofs == curve.section.points.size
        assert curve.integration_points == 4 * len(curve.section.cells)
    # stiffness: the actuator pulls back (negative net force), more with more extension
    assert st.extension.tolist() == [0, 10, 20, 30, 40]
    assert st.force[0] == pytest.approx(0, abs=1e-6) and (np.diff(st.force) < 0).all()
    # blocked: pushes, more with more pressure; of the order of P times the chamber's area
    assert (np.diff(bl.force) > 0).all()
    chamber = math.pi * (PAPER.geometry.outer_wall_radius**2 - PAPER.geometry.inner_wall_radius**2)
    assert 0.5 * 0.075 * chamber < bl.force[-1] < 2 * 0.075 * chamber
    # extension at 75 kPa starts at the blocked force (one run: the same point); pressure adds to
    # the stiffness curve
    assert ex.extension[0] == 0 and ex.force[0] == bl.force[-1]
    assert (ex.pressure == 0.075).all()
    assert ex.force[1] > st.force[1] and ex.force[2] > st.force[2]
    # at 75 kPa and over the stroke at zero pressure every point is stable and does not pass
    # through itself (issue 8: the shipped section does not nest); the chamber grows with y and P
    for curve in coarse_curves.values():
        assert (
            curve.trusted.all()
            and (curve.negative_eigenvalues == 0).all()
            and (curve.min_eigenvalue > 0).all()
        )
        assert (curve.penetration == 0).all()
    assert (np.diff(st.chamber_volume) > 0).all() and (np.diff(bl.chamber_volume) > 0).all()


def test_curve_frame_plot_and_shape(coarse_curves):
    import matplotlib

    matplotlib.use("Agg")
    curve = coarse_curves["stiffness"]
    frame = curve.to_frame()
    assert list(frame.columns) == [
        "extension [mm]",
        "pressure [kPa]",
        "force [N]",
        "trusted",
        "stable",
        "min eigenvalue [N/mm]",
        "negative eigenvalues [-]",
        "penetration [mm]",
        "chamber volume [mm^3]",
        "Newton iterations [-]",
        "Drucker-unstable points [-]",
    ]
    assert frame["trusted"].tolist() == curve.trusted.tolist()
    assert curve.plot().get_xlabel() == "extension y [mm]"
    ax = curve.plot_shape()
    assert len(ax.collections) == 2
    # the deformed cap moved up by the last extension
    top = curve.deformed[curve.section.cap_top, 0] - curve.section.points[curve.section.cap_top, 0]
    assert np.allclose(top, 40.0)


def test_out_of_range_inputs():
    with pytest.raises(InputError, match="out of range"):
        solve_case(PAPER, "stiffness", extension=[10, 50], settings=COARSE)
    with pytest.raises(InputError, match="must increase"):
        solve_case(PAPER, "stiffness", extension=[20, 10], settings=COARSE)
    with pytest.raises(InputError, match="needs a positive pressure"):
        solve_case(PAPER, "blocked", pressure=0.0, settings=COARSE)
    with pytest.raises(InputError, match="case 'bend'"):
        solve_case(PAPER, "bend")


def test_a_step_that_does_not_converge_ends_the_curve_and_says_so():
    # no cut-backs and one huge step, solved as given (not the adaptive default, which would refine
    # it): Newton cannot reach 40 mm at once from rest
    curve = solve_case(PAPER, "stiffness", extension=[40], settings=COARSE, max_cutbacks=0, adaptive=False)
    assert not curve.complete
    assert (
        "did not converge" in curve.message and "y = 40 mm" in curve.message and "P = 0 kPa" in curve.message
    )
    assert curve.extension.tolist() == [0.0]  # only the converged rest point, nothing extrapolated


def test_newton_iterations_count_the_failed_attempts(monkeypatch):
    # one 40 mm step from rest: the full step fails (it diverges, or felupe's Newton gives up
    # after 16 iterations), the cut-backs then converge in halves; the points carry every
    # iteration, the failed ones included: as many as Newton's convergence checks, one an
    # iteration, over every attempt
    import lssa.fem.model as fm

    checks, attempts = [], []
    made = fm._convergence

    def counting(**kwargs):
        plugin = made(**kwargs)
        check, before = plugin.check, plugin.before_newton

        def counted_check(*args, **kw):
            checks.append(1)
            return check(*args, **kw)

        def counted_before(*args, **kw):
            attempts.append(1)
            return before(*args, **kw)

        plugin.check, plugin.before_newton = counted_check, counted_before
        return plugin

    monkeypatch.setattr(fm, "_convergence", counting)
    curve = solve_case(PAPER, "stiffness", extension=[40], settings=COARSE, max_cutbacks=6)
    assert curve.complete, curve.message
    assert len(attempts) > 2  # the full step failed and was cut back
    assert int(curve.iterations.sum()) == len(checks)


def test_linear_solve_turns_a_bad_system_into_a_failed_newton_attempt():
    # a NaN tangent (inverted cells of a trial state) and a singular one end the attempt as
    # felupe's NewtonConvergenceError (cut back or relaxed), not SuperLU's RuntimeError
    fem = pytest.importorskip("felupe")
    import scipy.sparse as sp

    from lssa.fem.model import _linear_solve

    good = sp.csr_matrix(np.array([[2.0, 1.0], [1.0, 3.0]]))
    np.testing.assert_allclose(_linear_solve(good, np.array([3.0, 4.0])), [1.0, 1.0])  # 2+1 = 3, 1+3 = 4
    with pytest.raises(fem.NewtonConvergenceError, match="not finite"):
        _linear_solve(sp.csr_matrix(np.array([[np.nan, 0.0], [0.0, 1.0]])), np.ones(2))
    with pytest.raises(fem.NewtonConvergenceError, match="not finite"):
        _linear_solve(good, np.array([np.inf, 0.0]))
    with pytest.raises(fem.NewtonConvergenceError, match="factorized"):
        _linear_solve(sp.csr_matrix(np.array([[1.0, 1.0], [1.0, 1.0]])), np.ones(2))


def test_secant_predictor_extrapolates_only_a_continued_smooth_ramp():
    # after points at y = 5 and 10 mm the predictor for 15 mm is u10 + (15 - 10)/(10 - 5) (u10 - u5),
    # exactly (the secant); a pressure (the predictor works at zero pressure only), a step more
    # than twice the last, one backwards and a point reached by a snap give no prediction (the
    # state stays at u10)
    from lssa.fem.model import SleeveModel, _inputs

    settings, material, ties = _inputs(PAPER, COARSE, None, None)
    model = SleeveModel(build_section(PAPER.geometry, settings), material, ties)
    points, complete, _ = model.run([(np.zeros(3), np.array([0.0, 5.0, 10.0]))])
    assert complete
    u5, u10 = model._previous[0].copy(), model._converged[0].copy()
    assert not np.allclose(u5, u10)
    for p, y in ((0.01, 10.0), (0.0, 25.0 + 1e-9), (0.0, 5.0)):
        model._predict(p, y)
        np.testing.assert_array_equal(model.displacement.values, u10)
    model._predict(0.0, 15.0)
    np.testing.assert_allclose(model.displacement.values, u10 + 1.0 * (u10 - u5), rtol=0, atol=1e-12)
    model._back()
    model._predict(0.0, 12.5)
    np.testing.assert_allclose(model.displacement.values, u10 + 0.5 * (u10 - u5), rtol=0, atol=1e-12)
    model._back()
    model._keep(0.0, 10.0, smooth=False)  # as after a relaxation past a snap
    model._predict(0.0, 15.0)
    np.testing.assert_array_equal(model.displacement.values, u10)


def test_secant_predictor_saves_newton_iterations_and_changes_no_point():
    # the predictor only moves the start of each Newton solve: every converged point is the same
    # equilibrium to the solver's tolerance (1e-6 relative), reached in fewer iterations
    from lssa.fem.model import SleeveModel, _inputs

    settings, material, ties = _inputs(PAPER, COARSE, None, None)
    y = np.linspace(0.0, 40.0, 9)
    runs = {}
    for predict in (True, False):
        model = SleeveModel(build_section(PAPER.geometry, settings), material, ties)
        points, complete, _ = model.run([(np.zeros_like(y), y)], predict=predict)
        assert complete
        runs[predict] = np.array([(q.force, q.iterations) for q in points])
    np.testing.assert_allclose(runs[True][:, 0], runs[False][:, 0], rtol=1e-6, atol=1e-6)
    assert runs[True][:, 1].sum() < runs[False][:, 1].sum()


def test_linear_solve_pivots_on_the_diagonal_and_refines():
    # tridiag(1, e, 1) with e = 1e-9, indefinite: every symmetric ordering meets a pivot of order e
    # (growth 1/e); the solve on diagonal pivots, with its refinement step, must still agree with
    # LAPACK's partially pivoted dense solve (an independent reference) to 1e-10
    import scipy.sparse as sp

    from lssa.fem.model import _linear_solve

    e = 1e-9
    A = np.array([[e, 1.0, 0.0], [1.0, e, 1.0], [0.0, 1.0, e]])
    b = np.array([1.0, 2.0, 3.0])
    np.testing.assert_allclose(_linear_solve(sp.csr_matrix(A), b), np.linalg.solve(A, b), rtol=1e-10)


def test_a_diverging_load_step_attempt_fails_at_once():
    # A load step's attempt whose residual passes 1e6 of the reactions (or is NaN) ends at once,
    # so that the cut-back tries sooner; 1e5 goes on (a converging attempt of the paper sleeve
    # peaks at 3e4), and so does any attempt of a relaxation's own solves (give_up False).
    from types import SimpleNamespace

    import felupe as fem

    from lssa.fem.model import DIVERGED_RESIDUAL, _convergence

    assert DIVERGED_RESIDUAL == 1e6
    load_step, relaxation = _convergence(give_up=True), _convergence()
    for fnorm in (2e6, np.nan):
        with pytest.raises(fem.NewtonConvergenceError, match="diverged"):
            load_step.after_iteration(None, SimpleNamespace(success=False, fnorm=fnorm))
        relaxation.after_iteration(None, SimpleNamespace(success=False, fnorm=fnorm))
    load_step.after_iteration(None, SimpleNamespace(success=False, fnorm=1e5))


def test_newton_accepts_a_stalled_attempt_only_at_its_last_iteration_and_below_the_floor():
    # felupe's measure: |r on the free DOFs| / (1e-3 + |r on the fixed ones|); here 3e-6 / (1e-3 + 1)
    # = 2.997e-6: above a tolerance of 1e-6, below 10x it. Accepted only at iteration 16 (MAXITER);
    # 2e-5 / 1.001 is above 10x and never accepted; 5e-7 / 1.001 always is
    from lssa.fem.model import MAXITER, RESIDUAL_FLOOR, _convergence

    assert MAXITER == 16 and RESIDUAL_FLOOR == 10.0
    free, fixed = np.array([0, 1]), np.array([2])

    def residual(r):
        return np.array([r * 0.6, r * 0.8, 1.0])  # |free| = r, |fixed| = 1

    def run(r):
        plugin = _convergence()
        plugin.before_newton(None, None)
        return [
            plugin.check(np.zeros(3), None, residual(r), np.inf, 1e-6, free, fixed)[2] for _ in range(MAXITER)
        ]

    stalled = run(3e-6)
    assert stalled == [False] * (MAXITER - 1) + [True]
    assert run(2e-5) == [False] * MAXITER
    assert run(5e-7) == [True] * MAXITER
    plugin = _convergence()
    plugin.before_newton(None, None)
    fnorm = plugin.check(np.zeros(3), None, residual(3e-6), np.inf, 1e-6, free, fixed)[1]
    assert fnorm == pytest.approx(3e-6 / 1.001, rel=1e-12)


def test_the_blocked_curve_of_a_shared_run_has_the_shape_at_the_end_of_its_ramp(coarse_curves):
    # one model runs the pressure ramp and then the extension: the blocked curve's deformed section
    # is the state at the end of the ramp (the cap where it was held, y = 0), not the last extension's
    bl, ex = coarse_curves["blocked"], coarse_curves["extension"]
    top = bl.section.cap_top
    assert np.allclose(bl.deformed[top, 0], bl.section.points[top, 0], atol=1e-9)
    assert np.allclose(ex.deformed[top, 0], bl.section.points[top, 0] + ex.extension[-1], atol=1e-9)


def test_a_ramp_that_ends_where_the_extension_case_fails_is_complete(monkeypatch):
    # the pressure ramp reached P (all its points) and the first extension step failed: the blocked
    # case is complete, the extension case ends early with the failure's message (before, the
    # blocked curve got the extension's message)
    import lssa.fem.model as model
    from lssa.fem.plugins import FemPoint

    def run(self, ramps, **kwargs):  # every target at y = 0 converges, the first at y > 0 fails
        p, y = (np.concatenate([r[i] for r in ramps]) for i in (0, 1))
        p = p[: int(np.argmax(y > 0))]
        points = [FemPoint(0.0, float(q), 100 * float(q), 3, 0, True, 1e-3, 0, 0.0, 1.0) for q in p]
        return points, False, "step 5 of 6, to y = 10 mm at P = 75 kPa, did not converge"

    monkeypatch.setattr(model.SleeveModel, "run", run)
    bl, ex = solve_pressure_cases(PAPER, 0.075, [10, 20], settings=COARSE, pressure_steps=3)
    assert (
        bl.complete
        and bl.message == "converged"
        and bl.pressure.tolist() == pytest.approx([0, 0.025, 0.05, 0.075])
    )
    assert not ex.complete and "y = 10 mm" in ex.message and ex.extension.tolist() == [0.0]


def test_a_material_with_no_positive_shear_modulus_is_refused_before_solving():
    # a neo-Hookean wall with μ = -1 MPa: the FE's bulk modulus and contact penalty scale with μ0, and
    # such a wall is unstable at small strain; the run used to hang in the eigen solve
    from lssa.errors import InputError
    from lssa.materials import Material

    with pytest.raises(InputError, match=r"initial shear modulus -1 MPa"):
        solve_case(
            PAPER,
            "stiffness",
            extension=[5.0],
            settings=COARSE,
            material=Material("neo_hookean", {"mu": -1.0}),
        )


def test_principal_stretches_are_those_of_c_in_closed_form():
    # The Drucker check's principal stretches come from the in-plane 2×2 block of C = FᵀF and the
    # hoop stretch; on a randomly moved coarse section they must be the square roots of the
    # eigenvalues of the whole 3×3 C from LAPACK, ascending, to round-off
    from lssa.fem.model import SleeveModel, _inputs
    from lssa.fem.section import build_section

    _, material, ties = _inputs(PAPER, None, None, None)
    m = SleeveModel(build_section(PAPER.geometry, COARSE), material, ties)
    m.displacement.values[:] = 0.01 * np.random.default_rng(4).standard_normal(m.displacement.values.shape)
    F = m.displacement.extract()
    C = np.einsum("ki...,kj...->...ij", F, F).reshape(-1, 3, 3)
    expected = np.sqrt(np.linalg.eigvalsh(C))
    assert np.ptp(expected, axis=1).min() > 1e-3  # three distinct stretches somewhere, not the identity
    np.testing.assert_allclose(m.principal_stretches(), expected, rtol=1e-12, atol=1e-12)
