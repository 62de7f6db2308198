"""The default (adaptive) load ramp of the FE cases: refined from rest where its points do not all
converge to results, and never a point past one that is not a result (lssa.fem.model)."""

import numpy as np
import pytest

import lssa.fem.model as fm
from lssa import load_actuator
from lssa.fem.plugins import FemPoint

PAPER = load_actuator("paper")


def test_refined_path_puts_equal_substeps_between_the_targets_and_marks_the_given_ones():
    # by hand: 0 -> 10 -> 20 kPa (y = 0) then 20 kPa at y = 0 again (no move: not split) and y = 8 mm
    p = np.array([0.0, 10.0, 20.0, 20.0, 20.0])
    y = np.array([0.0, 0.0, 0.0, 0.0, 8.0])
    fp, fy, keep = fm._refined(p, y, 2)
    assert fp.tolist() == [0.0, 2.5, 5.0, 7.5, 10.0, 12.5, 15.0, 17.5, 20.0, 20.0, 20.0, 20.0, 20.0, 20.0]
    assert fy.tolist() == [0.0] * 10 + [2.0, 4.0, 6.0, 8.0]
    assert keep.tolist() == [True, False, False, False, True, False, False, False, True, True] + [
        False
    ] * 3 + [True]
    assert fp[keep].tolist() == p.tolist() and fy[keep].tolist() == y.tolist()
    same = fm._refined(p, y, 0)
    assert same[0] is p and same[2].all()


def _point(p, y, iterations=3, stable=True, penetration=0.0):
    return FemPoint(
        y,
        p,
        100.0 * p,
        iterations,
        0,
        stable,
        0.01 if stable else -0.01,
        0 if stable else 1,
        penetration,
        1.0,
    )


def test_reported_points_carry_the_iterations_of_the_substeps_before_them():
    points = [_point(0.0, 0.0, 1), _point(0.05, 0.0, 4), _point(0.1, 0.0, 5), _point(0.15, 0.0, 2)]
    got = fm._reported(points, np.array([True, False, True, False]))
    assert [q.pressure for q in got] == [0.0, 0.1]
    assert [q.iterations for q in got] == [1, 9]  # 4 + 5: the substep's and the target's


class _FakeModel:
    """Stands in for SleeveModel: a path on which every substep longer than `longest` [MPa, mm]
    fails (as a step past a snap does), and a point unstable where `unstable(p, y, step)` says."""

    longest = 0.006
    unstable = staticmethod(lambda p, y, step: False)
    made = []

    def __init__(self, section, material, ties):
        self.section, self.integration_points, self.dofs = section, 4, 8
        self.deformed = section.points
        _FakeModel.made.append(self)

    def run(self, ramps, *, max_cutbacks, progress=None):
        (p, y), points = ramps[0], []
        for i in range(len(p)):
            step = 0.0 if i == 0 else max(abs(p[i] - p[i - 1]), abs(y[i] - y[i - 1]) / 1000)
            if step > self.longest:
                return points, False, f"step {i + 1} of {len(p)} did not converge"
            points.append(_point(p[i], y[i], stable=not self.unstable(p[i], y[i], step)))
        return points, True, "converged"


@pytest.fixture
def fake(monkeypatch):
    _FakeModel.made = []
    monkeypatch.setattr(fm, "SleeveModel", _FakeModel)
    monkeypatch.setattr(_FakeModel, "unstable", staticmethod(lambda p, y, step: False))
    return _FakeModel


def test_a_ramp_that_fails_with_fixed_steps_reaches_its_end_by_default(fake):
    # 200 kPa in 20 kPa steps fails at once (substeps of at most 6 kPa converge): the fixed ramp ends at
    # 0 kPa; the default refines twice (10, then 5 kPa substeps) and reports the 11 points of 20 kPa steps
    fixed = fm.solve_case(PAPER, "blocked", pressure=0.2, pressure_steps=10)
    assert not fixed.complete and fixed.pressure.tolist() == [0.0] and len(fake.made) == 1
    curve = fm.solve_case(PAPER, "blocked", pressure=0.2)
    assert curve.complete and curve.trusted.all()
    assert curve.pressure == pytest.approx(np.linspace(0.0, 0.2, 11), abs=1e-15)
    assert len(fake.made) == 1 + 3  # the fixed run, then the default's three tries
    assert "refined to 4 substeps a step" in curve.message
    assert curve.iterations[1:].tolist() == [12] * 10  # 4 substeps of 3 iterations each a reported point


def test_the_default_ramp_stops_refining_once_it_reaches_the_end(fake):
    fake.longest = 1.0
    try:
        curve = fm.solve_case(PAPER, "blocked", pressure=0.2)
    finally:
        fake.longest = 0.006
    assert curve.complete and len(fake.made) == 1 and curve.message == "converged"


def test_no_point_past_an_unstable_one_is_reported(fake, monkeypatch):
    # unstable at 120 kPa when reached in a 20 or 10 kPa substep: the fixed ramp ends there, the unstable
    # point kept and flagged (not trusted), nothing after it; the default reaches 200 kPa through 5 kPa
    # substeps, every point a result
    fake.longest = 1.0
    monkeypatch.setattr(
        fake, "unstable", staticmethod(lambda p, y, step: abs(p - 0.12) < 1e-9 and step > 0.006)
    )
    try:
        fixed = fm.solve_case(PAPER, "blocked", pressure=0.2, pressure_steps=10)
        assert not fixed.complete and fixed.pressure[-1] == pytest.approx(0.12)
        assert fixed.trusted.tolist() == [True] * 6 + [False]
        assert "is unstable: the path past it is not a result" in fixed.message
        curve = fm.solve_case(PAPER, "blocked", pressure=0.2)
        assert curve.complete and curve.trusted.all() and curve.pressure[-1] == pytest.approx(0.2)
    finally:
        fake.longest = 0.006


def test_a_penetrating_point_also_ends_the_curve(fake, monkeypatch):
    fake.longest = 1.0
    real = _point

    def deep(p, y, iterations=3, stable=True, penetration=0.0):  # 1 mm through a wall at 40 kPa
        return real(p, y, iterations, stable, 1.0 if abs(p - 0.04) < 1e-12 else 0.0)

    monkeypatch.setitem(globals(), "_point", deep)  # what the fake model's run calls
    try:
        fixed = fm.solve_case(PAPER, "blocked", pressure=0.2, pressure_steps=10)
    finally:
        fake.longest = 0.006
    assert fixed.pressure[-1] == pytest.approx(0.04) and not fixed.complete
    assert "passes through itself (1 mm)" in fixed.message


def test_the_extension_case_refines_its_extension_steps_too(fake):
    # extension at 125 kPa in 10 mm steps, where substeps of at most 6 mm (and 6 kPa) converge: the
    # fixed ramp fails on its pressure steps; the default refines both and reports the given extensions
    y = np.array([10.0, 20.0])
    fixed = fm.solve_case(PAPER, "extension", pressure=0.125, extension=y, pressure_steps=10)
    assert not fixed.complete and fixed.extension.size == 0
    curve = fm.solve_case(PAPER, "extension", pressure=0.125, extension=y)
    assert curve.complete and curve.extension.tolist() == [0.0, 10.0, 20.0]
    blocked, ext = fm.solve_pressure_cases(PAPER, 0.125, y)
    assert blocked.complete and ext.complete and ext.extension.tolist() == [0.0, 10.0, 20.0]
    assert blocked.pressure == pytest.approx(np.linspace(0.0, 0.125, 11), abs=1e-15)


def test_felupe_calls_a_plain_objects_hooks_and_has_the_cutbacks_growth():
    # lssa.fem.plugins' classes do not subclass felupe.Plugin: felupe dispatches hooks by name (11.3
    # and 12.x); the cut-back's growth factor (2 by default) is what lets a cut increment grow back
    fem = pytest.importorskip("felupe")

    class Counting:  # not callable: a callable is run as an after_substep function instead
        def __init__(self):
            self.substeps = 0

        def after_substep(self, context, state):
            self.substeps += 1

    mesh = fem.Cube(n=2)
    field = fem.FieldContainer([fem.Field(fem.RegionHexahedron(mesh), dim=3)])
    boundaries = fem.dof.uniaxial(field, clamped=True)
    if isinstance(boundaries, tuple):  # felupe 11: (boundaries, loadcase)
        boundaries = boundaries[0]
    solid = fem.SolidBody(umat=fem.NeoHooke(mu=1.0, bulk=5.0), field=field)
    step = fem.Step(items=[solid], ramp={boundaries["move"]: [0.0, 0.05, 0.1]}, boundaries=boundaries)
    counting = Counting()
    fem.Job([step], plugins=[counting]).evaluate(verbose=0)
    assert counting.substeps == 3
    assert fem.CutbackPlugin().growth == 2.0 and fem.CutbackPlugin(max_cutbacks=2).max_cutbacks == 2


def test_an_unstable_substep_between_reported_points_ends_the_curve_too(fake, monkeypatch):
    # unstable at 110 kPa, a substep of the refined ramps (reported: every 20 kPa): the curve ends
    # there, that substep reported as its last point, flagged; 120 kPa and on are not reported
    monkeypatch.setattr(fake, "unstable", staticmethod(lambda p, y, step: abs(p - 0.11) < 1e-9))
    curve = fm.solve_case(PAPER, "blocked", pressure=0.2)
    assert not curve.complete
    assert curve.pressure == pytest.approx([0.0, 0.02, 0.04, 0.06, 0.08, 0.1, 0.11], abs=1e-15)
    assert curve.trusted.tolist() == [True] * 6 + [False]


def test_a_real_jump_that_fails_as_given_reaches_its_end_by_default(monkeypatch):
    # the FE itself, on the paper design as shipped before issue 25 (0.48 mm walls, 16 folds; wall
    # mesh 0.5 mm x 2): 40 mm from rest in one step, with no cut-backs and no shorter extensions
    # for the relaxation, fails as given (Newton diverges, the relaxation cannot take the whole
    # jump); the default solves it again in substeps and reaches 40 mm, every point a result, at
    # the force of a stepped curve (the same equilibrium, to 1e-5: the solver's tolerance of 1e-6
    # on the reactions, with margin)
    from conftest import paper_before_25
    from lssa.fem import SectionSettings

    paper, mesh = paper_before_25(), SectionSettings(element_size=0.5, elements_through_wall=2)
    monkeypatch.setattr(fm, "RELAXATION_RUNGS", 0)
    given = fm.solve_case(paper, "stiffness", extension=[40.0], settings=mesh, max_cutbacks=0, adaptive=False)
    assert not given.complete and given.extension.tolist() == [0.0]
    curve = fm.solve_case(paper, "stiffness", extension=[40.0], settings=mesh, max_cutbacks=0)
    assert curve.complete and curve.trusted.all() and curve.extension.tolist() == [0.0, 40.0]
    assert "refined to" in curve.message
    stepped = fm.solve_case(paper, "stiffness", extension=[10.0, 20.0, 30.0, 40.0], settings=mesh)
    assert curve.force[-1] == pytest.approx(stepped.force[-1], rel=1e-5)


def test_lssa_fem_uses_the_default_ramp_unless_a_step_is_given(tmp_path, monkeypatch):
    # the CLI passes pressure_steps=None (adaptive) without --pressure-step, the step count with it
    from click.testing import CliRunner

    from lssa.cli import cli

    seen = []
    real = fm.solve_case

    def spy(*args, **kwargs):
        seen.append(kwargs.get("pressure_steps"))
        return real(*args, **{**kwargs, "pressure": 0.005, "pressure_steps": 1})  # cheap, the same shape

    monkeypatch.setattr("lssa.fem.solve_case", spy)
    for extra, expected in (([], None), (["--pressure-step", "5kPa"], 4)):
        out = tmp_path / f"b{len(seen)}.csv"
        args = ["fem", "paper", "--case", "blocked", "-p", "20kPa", *extra, "-o", str(out)]
        result = CliRunner().invoke(cli, args)
        assert result.exit_code == 0, result.output
        assert seen[-1] == expected
