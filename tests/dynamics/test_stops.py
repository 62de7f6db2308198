"""A cap that rests on its lower stop with no force on it (issue 26): it stays there, with no
stop event, until a force moves it; then it leaves the stop once."""

from __future__ import annotations

import numpy as np
import pytest

from lssa import StiffnessPolynomial
from lssa.dynamics import Mechanics, Pneumatics, Step, System, Valve, simulate

#: Eq. 10 without its constant term: FK(0) = 0 N, so at atmospheric pressure the cap sits
#: exactly on the lower stop (y = 0) with no force either way.
NO_FORCE_AT_REST = StiffnessPolynomial((4.1481e-4, 1.2865e-2, 2.0789, 0.0))


def system(paper, kind="3/2"):
    sleeve = paper.replace(stiffness=NO_FORCE_AT_REST)
    return System.from_actuator(
        sleeve,
        Pneumatics(0.125, Valve(1e7, 0.3), kind=kind, dead_volume=1885.0),
        Mechanics(1e-4, damping=0.05),
    )


@pytest.mark.parametrize(
    "kind, level", [("5/3", 0.0), ("3/2", 0.0)]
)  # 5/3 at 0: both sides shut; 3/2 at 0: exhausting
@pytest.mark.parametrize("method", ["LSODA", "odeint"])
def test_a_cap_at_rest_on_its_stop_stays_there_with_no_event(paper, kind, level, method):
    # Nothing moves: the valve passes no air (shut, or open to the atmosphere the chamber is at:
    # p2/p1 = 1, no flow), so P = 0 and Fy(0, 0) = 0 - FK(0) = 0: every rate is exactly 0, and
    # the pressure and extension stay exactly 0 (no tolerance: no arithmetic gives round-off).
    run = simulate(system(paper, kind), Step(0.0, level=level), 0.1, method=method)
    assert run.success, run.message
    assert run.events == ()
    assert np.all(run.pressure == 0.0) and np.all(run.extension == 0.0)


def test_the_cap_leaves_its_stop_once_when_the_valve_opens(paper):
    # Shut until 0.05 s, then open to the 125 kPa supply: as soon as P > 0, Fy(P, 0) = P A(0) > 0
    # pushes the cap off the stop: one event, at the step (within the integrator's first step,
    # 1e-4 s), and the run settles where Fy(125 kPa, y) = 0, the static extension limit (1e-3 mm,
    # as the settling test of test_simulate.py).
    run = simulate(system(paper), Step(0.05), 0.6)
    assert run.success, run.message
    assert [what for _, what in run.events] == ["left the lower stop (0 mm)"]
    assert run.events[0][0] == pytest.approx(0.05, abs=1e-4)
    limit = float(paper.replace(stiffness=NO_FORCE_AT_REST).extension_limit(0.125).extension)
    assert run.extension[-1] == pytest.approx(limit, abs=1e-3)
