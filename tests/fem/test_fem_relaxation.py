"""Relaxation past snaps and branch switching (lssa.fem.path.Relaxation, SleeveModel._relaxed)."""

import numpy as np
import pytest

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
    from lssa import load_actuator
    from lssa.fem.model import SleeveModel, _inputs
    from lssa.fem.section import build_section

    a = load_actuator("paper")
    settings, material, ties = _inputs(a, None, None, None)
    plain = SleeveModel(build_section(a.geometry, settings), material, ties)
    points, complete, _ = plain.run([(np.array([0.0, 0.01]), np.zeros(2))])
    assert complete
    relaxed = SleeveModel(build_section(a.geometry, settings), material, ties)
    relaxed.pressure.update(0.01)
    fun, check, spent = relaxed._relaxed(0.1, 1e-8)
    assert check.stable and spent > 2
    assert relaxed.cap_force(fun) == pytest.approx(points[-1][2], rel=1e-6)
    assert np.abs(relaxed.deformed - plain.deformed).max() < 1e-5
