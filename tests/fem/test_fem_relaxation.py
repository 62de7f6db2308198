"""Relaxation past snaps and branch switching (lssa.fem.path.Relaxation, SleeveModel._relaxed:
pseudo-time first, converged pulls where it gives up)."""

import numpy as np
import pytest

from conftest import paper_before_25  # the paper design before issue 25: these cases were worked out on it

fem = pytest.importorskip("felupe")


def test_relaxation_item_is_a_viscous_pull_towards_the_last_state():
    # energy ½ c |u - u_prev|²: force c (u - u_prev), tangent c I (by hand for c = 0.5 N/mm)
    from lssa.fem.path import Relaxation

    mesh = fem.Rectangle(n=(2, 2))
    field = fem.FieldContainer([fem.Field(fem.RegionQuad(mesh), dim=2)])
    pull = Relaxation(field, 0.5)
    field[0].values[:] = np.arange(8.0).reshape(4, 2)
    assert np.allclose(pull.assemble.vector().toarray().ravel(), 0.5 * np.arange(8.0))
    assert np.allclose(pull.assemble.matrix().toarray(), 0.5 * np.eye(8))
    pull.previous = field[0].values.copy()
    assert np.allclose(pull.assemble.vector().toarray().ravel(), 0.0)


def test_relaxed_solve_ends_on_the_plain_equilibrium():
    # From rest at 10 kPa the sleeve's plain Newton solve and the relaxed one (pulled in
    # pseudo-time, then solved without the pull) must give the same state: the pull vanishes at
    # an equilibrium, so nothing of it is left in the result (the force to 1e-6 relative, the
    # solver's tolerance).
    from lssa.fem.model import SleeveModel, _inputs
    from lssa.fem.section import build_section

    a = paper_before_25()
    settings, material, ties = _inputs(a, None, None, None)
    plain = SleeveModel(build_section(a.geometry, settings), material, ties)
    points, complete, _ = plain.run([(np.array([0.0, 0.01]), np.zeros(2))])
    assert complete
    relaxed = SleeveModel(build_section(a.geometry, settings), material, ties)
    relaxed.pressure.update(0.01)
    fun, check, spent = relaxed._relaxed(0.1, 1e-8)
    assert check.stable and spent > 2
    assert relaxed.cap_force(fun) == pytest.approx(points[-1].force, rel=1e-6)
    assert np.abs(relaxed.deformed - plain.deformed).max() < 1e-5


def _paper_model():
    from lssa.fem.model import SleeveModel, _inputs
    from lssa.fem.section import build_section

    a = paper_before_25()
    settings, material, ties = _inputs(a, None, None, None)
    return SleeveModel(build_section(a.geometry, settings), material, ties)


def test_pseudo_time_ends_on_the_plain_equilibrium_and_every_iteration_moves():
    # From rest at 10 kPa: the pseudo-time steps (one Newton iteration each, the pull easing off
    # near rest) must end on the state of a plain Newton solve, to the solver's tolerance (1e-8
    # of the reactions: the force to 1e-6), and in fewer iterations than the converged pulls,
    # which spend 3-12 iterations a pull.
    plain = _paper_model()
    points, complete, _ = plain.run([(np.array([0.0, 0.01]), np.zeros(2))])
    assert complete
    fast, sure = _paper_model(), _paper_model()
    for m in (fast, sure):
        m.pressure.update(0.01)
    fun, check, spent = fast._pseudo_time(0.1, 1e-8)
    _, _, pulled = sure._pulled(0.1, 1e-8)
    assert check.stable and 2 < spent < pulled
    assert fast.cap_force(fun) == pytest.approx(points[-1].force, rel=1e-6)
    assert np.abs(fast.deformed - plain.deformed).max() < 1e-5


def test_pseudo_time_leaves_a_new_extension_to_the_converged_pulls():
    # A prescribed jump of the cap (5 mm from rest) is not for pseudo-time: it gives up at once
    # (no iteration spent), and the relaxation reaches the stiffness case's point by pulls
    # (FK(5 mm) of a plain solve, to the solver's tolerance).
    import felupe as fem

    plain = _paper_model()
    points, complete, _ = plain.run([(np.zeros(2), np.array([0.0, 5.0]))])
    assert complete
    m = _paper_model()
    m.run([(np.zeros(1), np.zeros(1))])
    m.boundaries["move"].value = 5.0
    with pytest.raises(fem.NewtonConvergenceError, match="prescribed displacements change") as info:
        m._pseudo_time(0.1, 1e-6)
    assert info.value.iterations == 0
    fun, check, spent = m._relaxed(0.1, 1e-6)
    assert m.cap_force(fun) == pytest.approx(points[-1].force, rel=1e-6)
    assert spent > 0


def test_relaxation_turns_to_pulls_where_pseudo_time_gives_up(monkeypatch):
    # With a budget of one pseudo-time step the relaxation at 10 kPa from rest cannot finish in
    # pseudo-time; it starts again from the same state with pulls and still ends on the plain
    # equilibrium, counting the step it spent first.
    import lssa.fem.model as fm

    monkeypatch.setattr(fm, "RELAXATION_STEPS", 1)
    m, ref = _paper_model(), _paper_model()
    for x in (m, ref):
        x.pressure.update(0.01)
    fun, check, spent = m._relaxed(0.1, 1e-8)
    rfun, _, pulled = ref._pulled(0.1, 1e-8)
    assert spent == pulled + 1
    assert m.cap_force(fun) == pytest.approx(ref.cap_force(rfun), rel=1e-9)


def test_an_extension_too_far_to_relax_is_reached_through_shorter_ones(monkeypatch):
    # One 38 mm step from rest with no cut-backs (wall mesh 0.5 mm x 2): Newton fails, and so does
    # the relaxation of the whole jump; relaxing a shorter extension first (kept but not recorded)
    # and going on from there reaches 38 mm, at the force the curve has when it is stepped there
    # by cut-backs (the same equilibrium: to the solver's tolerance). Without the shorter
    # extensions the step fails. (38 mm since issue 25's wall placement: this section's 40 mm jump
    # now fails through the shorter extensions too, and its 37.8 mm needs no relaxation at all.)
    import lssa.fem.model as fm
    from lssa.fem import SectionSettings, solve_case

    paper, mesh = paper_before_25(), SectionSettings(element_size=0.5, elements_through_wall=2)
    stepped = solve_case(paper, "stiffness", extension=[10.0, 20.0, 30.0, 38.0], settings=mesh)
    jumped = solve_case(paper, "stiffness", extension=[38.0], settings=mesh, max_cutbacks=0, adaptive=False)
    assert jumped.complete and "by relaxation" in jumped.message
    assert jumped.extension.tolist() == [0.0, 38.0]  # the extension on the way is not a point of the curve
    assert jumped.force[-1] == pytest.approx(stepped.force[-1], rel=1e-5)
    monkeypatch.setattr(fm, "RELAXATION_RUNGS", 0)
    direct = solve_case(paper, "stiffness", extension=[38.0], settings=mesh, max_cutbacks=0, adaptive=False)
    assert not direct.complete and "nor by relaxation" in direct.message


def test_a_failed_target_leaves_the_last_recorded_point_not_a_step_on_the_way(monkeypatch):
    # On the coarse mesh (1 mm x 2) one 40 mm jump from rest fails even through shorter
    # extensions; the model (its deformed shape, the curve's last point) is then at rest, the
    # recorded point, not at a shorter extension it relaxed to on the way.
    from lssa.fem import SectionSettings
    from lssa.fem.model import SleeveModel, _inputs
    from lssa.fem.section import build_section

    a = paper_before_25()
    _, material, ties = _inputs(a, None, None, None)
    m = SleeveModel(
        build_section(a.geometry, SectionSettings(element_size=1.0, elements_through_wall=2)), material, ties
    )
    points, complete, message = m.run([(np.zeros(2), np.array([0.0, 40.0]))], max_cutbacks=0)
    assert not complete and len(points) == 1
    assert "shorter extensions" in message
    assert np.abs(m.displacement.values).max() < 1e-9  # at rest, as recorded


def test_a_failed_relaxation_counts_the_iterations_of_both_tries(monkeypatch):
    # One pseudo-time step allowed, and the pulls give up after their first solve: the relaxation
    # at 10 kPa from rest fails, and its error carries the one pseudo-time step plus the pulls'
    # iterations (those of the pulls alone from the same state), so that the point the curve
    # reaches next counts every iteration spent on the way.
    import felupe as fem

    import lssa.fem.model as fm

    monkeypatch.setattr(fm, "RELAXATION_STEPS", 1)
    monkeypatch.setattr(fm, "PULL_ITERATIONS", 1)
    m, ref = _paper_model(), _paper_model()
    for x in (m, ref):
        x.pressure.update(0.01)
    with pytest.raises(fem.NewtonConvergenceError) as alone:
        ref._pulled(0.1, 1e-8)
    with pytest.raises(fem.NewtonConvergenceError) as both:
        m._relaxed(0.1, 1e-8)
    assert alone.value.iterations > 1
    assert both.value.iterations == alone.value.iterations + 1


D10 = """
[metadata]
name = "D10"
[geometry]
cap_outer_radius = "17 mm"
cap_inner_radius = "12 mm"
outer_wall_radius = "17 mm"
inner_wall_radius = "12 mm"
fold_length = "4 mm"
fold_angle = "35 deg"
fold_walls = 10
[stiffness]
coefficients = [0.0, 0.01, 1.5, 0.0]
extension_unit = "mm"
force_unit = "N"
[fem]
wall_thickness = "0.4 mm"
fold_fillet = "0.3 mm"
"""


def test_a_branch_switch_that_rests_on_saddles_holds_the_pull(tmp_path, monkeypatch):
    # A ten-fold sleeve (an outside design of the review) at 125 kPa, extended 4.26 mm: Newton
    # converges to a saddle (one negative eigenvalue). Pushed along its mode and relaxed with the
    # pull easing to Newton's own steps, it came to rest on saddles both ways with the polyline
    # contact (-0.0007 and -0.0019 N/mm, measured); with the smooth contact one way still does,
    # the other finds the stable point. Here the eased relaxations from a push are refused, so
    # that the held pull (twice the negative eigenvalue's magnitude: each step descends) must find
    # it: every point of the case stable, the same 58.41 N.
    import felupe

    import lssa.fem.model as fm
    from lssa import load_actuator

    path = tmp_path / "d10.toml"
    path.write_text(D10)
    a = load_actuator(str(path))
    held = []
    relaxed = fm.SleeveModel._relaxed

    def spy(self, c, tol, push=None, *, hold=False):
        if push is not None and not hold:
            held.append((hold, None))
            raise felupe.NewtonConvergenceError("refused by the test")
        result = relaxed(self, c, tol, push, hold=hold)
        held.append((hold, result[1].stable))
        return result

    monkeypatch.setattr(fm.SleeveModel, "_relaxed", spy)
    blocked, extension = fm.solve_pressure_cases(a, 0.125, fm.default_extension(a.geometry, 4)[:1])
    assert extension.complete and extension.stable.all() and blocked.stable.all()
    assert (True, True) in held and (False, None) in held
    # 62.94 N since issue 25 (the walls' chamber-facing surfaces on R2i and R3i: a chamber one wall
    # wider than before, when it was 58.41 N)
    assert extension.force[-1] == pytest.approx(62.94, abs=0.05)


def test_the_step_after_a_snap_is_cut_back_like_any_other(monkeypatch):
    # Stiffness steps 0, 5, 10 mm (wall mesh 0.5 mm x 2) with every Newton attempt at 5 mm made to
    # fail: 5 mm is reached by relaxation, and the ramp goes on in a new felupe job from there. Its
    # first attempt at 10 mm is made to fail too: the cut-back to 7.5 mm must then go ahead as
    # anywhere else (felupe's cut-backs interpolate from the previous substep, which a new job has
    # only because it begins with the last converged point), so that 10 mm is reached by Newton
    # and only step 2 is by relaxation; the point at 10 mm is FK(10 mm) of the plain run.
    import felupe as fem

    import lssa.fem.model as fm
    from lssa.fem import SectionSettings
    from lssa.fem.section import build_section

    a = paper_before_25()
    _, material, ties = fm._inputs(a, None, None, None)
    section = build_section(a.geometry, SectionSettings(element_size=0.5, elements_through_wall=2))
    ramp = [(np.zeros(3), np.array([0.0, 5.0, 10.0]))]
    plain, _, _ = fm.SleeveModel(section, material, ties).run(ramp)
    m = fm.SleeveModel(section, material, ties)
    made, tries = fm._convergence, {5.0: 0, 10.0: 0}

    def failing(**kwargs):
        plugin = made(**kwargs)
        before = plugin.before_newton

        def before_newton(context, state):
            y = float(m.boundaries["move"].value)
            if kwargs.get("give_up") and y in tries:  # the load steps' attempts, not the relaxation's solves
                tries[y] += 1
                reached = (
                    getattr(m, "_converged", None) is not None and m._converged[3] == 5.0
                )  # the new job's first substep
                if (y == 5.0 and not reached) or (y == 10.0 and tries[y] == 1):
                    raise fem.NewtonConvergenceError(f"made to fail at {y} mm")
            return before(context, state)

        plugin.before_newton = before_newton
        return plugin

    monkeypatch.setattr(fm, "_convergence", failing)
    points, complete, message = m.run(ramp)
    assert complete and "step 2 by relaxation" in message, message
    assert tries[10.0] >= 2  # cut back, then 10 mm again
    assert [p.extension for p in points] == [0.0, 5.0, 10.0]
    assert points[2].force == pytest.approx(plain[2].force, rel=1e-6)


def test_a_step_that_converges_through_a_wall_is_refused_and_cut_back(monkeypatch):
    # A load step's Newton iterates can carry a node through a wall, deeper than the contact
    # reaches, and converge to a state that passes through itself. Such a converged attempt fails
    # and is cut back. Here the first converged state of the step to 10 kPa (the second state
    # checked: the first is the ramp's start at rest) is declared crossing: the step is then
    # reached through its cut-back, with more Newton iterations, on the same force.
    import lssa.fem.model as fm
    from lssa.fem import SectionSettings

    a = paper_before_25()
    s = SectionSettings(element_size=1.0, elements_through_wall=2)
    plain = fm.solve_case(a, "blocked", pressure=0.02, settings=s, pressure_steps=2)
    calls = []

    def crossing(self):
        calls.append(True)
        return len(calls) == 2

    monkeypatch.setattr(fm.SleeveModel, "_crossing", crossing)
    refused = fm.solve_case(a, "blocked", pressure=0.02, settings=s, pressure_steps=2)
    assert refused.complete and plain.complete
    assert refused.iterations[1] > plain.iterations[1]
    assert refused.force == pytest.approx(plain.force, rel=1e-6, abs=1e-9)
