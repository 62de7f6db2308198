"""A chamber with no volume is refused before the run, in one line: what, where, which value (issue 26)."""

from __future__ import annotations

import pytest
from dyn_helpers import FixedVolume

import lssa
from lssa.dynamics import Load, Mechanics, Pneumatics, Step, System, Valve, simulate
from lssa.errors import InputError

VALVE = Valve(1e7, 0.3)


def flat(paper):
    """The paper's sleeve with its folds flat at rest (θ0 = 0): V(0) = n S sin θ0 (...) = 0 mm³."""
    sleeve = paper.replace(fold_angle=0.0)
    assert float(lssa.chamber_volume(0.0, sleeve.geometry)) == 0.0  # Eq. of lssa.chamber_volume at sin θ0 = 0
    return sleeve


def test_a_sleeve_with_no_volume_at_rest_and_no_dead_volume_is_refused(paper):
    # Before issue 26 this built, and a run held on the stop by a load failed with "float division by zero".
    with pytest.raises(InputError) as caught:
        System.from_actuator(flat(paper), Pneumatics(0.125, VALVE), Mechanics(1e-4, load=Load(5.0)))
    assert str(caught.value) == (
        "dead_volume: chamber volume 0 mm3 at y = 0 mm (sleeve 0 mm3 + dead volume 0 mm3): "
        "must be positive (give a dead volume: the tube and ports)"
    )


def test_a_fixed_volume_of_zero_is_refused():
    with pytest.raises(
        InputError,
        match=r"^dead_volume: chamber volume 0 mm3 at y = 0 mm \(sleeve 0 mm3 \+ dead volume 0 mm3\)",
    ):
        System(FixedVolume(0.0), Pneumatics(0.125, VALVE), Mechanics(1e-4))


def test_a_dead_volume_makes_the_flat_sleeve_run(paper):
    # The same sleeve with 1885 mm³ of tube (150 mm of 4 mm bore): it runs, and at the end rests at
    # the static extension limit at 125 kPa (1e-3 mm: the settling test's tolerance, test_simulate.py).
    sleeve = flat(paper)
    system = System.from_actuator(
        sleeve, Pneumatics(0.125, VALVE, dead_volume=1885.0), Mechanics(1e-4, damping=0.05)
    )
    run = simulate(system, Step(0.01), 1.0)
    assert run.success, run.message
    assert run.extension[-1] == pytest.approx(float(sleeve.extension_limit(0.125).extension), abs=1e-3)
