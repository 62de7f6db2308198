"""Implausible pressures in the Python API are refused as the command line refuses them (one check:
lssa.model.limits.check_pressure). Values: the issue's ``paper.blocked_force(125)`` (kPa meant, 111 767 N
before) and ``extension_limit(-0.1)`` (0.0 before)."""

from __future__ import annotations

import numpy as np
import pytest
from click.testing import CliRunner

import lssa
from lssa import InputError
from lssa.cli import cli
from lssa.model.limits import MAX_PRESSURE, TESTED_PRESSURE, check_pressure, untested_pressure


@pytest.fixture(scope="module")
def paper():
    return lssa.load_actuator("paper")


@pytest.mark.parametrize(
    "call",
    [
        lambda a: a.blocked_force(125),
        lambda a: a.extension_limit(20.0),
        lambda a: a.equilibrium_extension([0.1, 12.5], 10.0),
        lambda a: a.force(125, 0.0),
        lambda a: lssa.blocked_force(125, a),
        lambda a: lssa.extension_limit(np.array([0.1, 200.0]), a),
    ],
)
def test_a_pressure_above_10_MPa_is_refused(paper, call):
    with pytest.raises(InputError, match=r"pressure: .* MPa is above 10 MPa .*pressures are in MPa here"):
        call(paper)


@pytest.mark.parametrize(
    "call",
    [
        lambda a: a.extension_limit(-0.1),
        lambda a: a.blocked_force([0.1, -0.05]),
        lambda a: a.equilibrium_extension(-0.1, 0.0),
        lambda a: a.force(-0.1, 10.0),
    ],
)
def test_a_negative_pressure_is_refused(paper, call):
    with pytest.raises(InputError, match="a gauge pressure must not be negative"):
        call(paper)


def test_the_edges_pass(paper):
    # 0 and exactly 10 MPa are accepted; NaN (a masked point) passes through
    assert check_pressure([0.0, MAX_PRESSURE]).tolist() == [0.0, 10.0]
    assert np.isnan(check_pressure([np.nan, 0.1])[0])
    with pytest.raises(InputError):
        check_pressure(np.nextafter(MAX_PRESSURE, 20.0))
    with pytest.raises(InputError):
        check_pressure(-1e-300)
    # the blocked force at 125 kPa is still Eq. 14: P A(0) - FK(0), by hand from the design's area
    area = float(paper.pressure_area(0.0))
    assert float(paper.blocked_force(0.125).force) == pytest.approx(0.125 * area + 0.2246, rel=1e-12)


def test_untested_is_above_the_papers_200_kPa():
    assert TESTED_PRESSURE == 0.2  # Fig. 6 ramps to 200 kPa (§3.2)
    assert untested_pressure([0.0, 0.2]) is None and untested_pressure([0.2000001]) == 0.2000001


def test_the_cli_judges_the_same(tmp_path):
    """The command line refuses what the API refuses (exit 2, one line), and warns above 200 kPa."""
    runner = CliRunner()
    high = runner.invoke(cli, ["limits", "paper", "-p", "125MPa"])
    assert high.exit_code == 2 and "above 10 MPa" in high.output and "Traceback" not in high.output
    low = runner.invoke(cli, ["limits", "paper", "-p", "-5"])
    assert low.exit_code == 2 and "must not be negative" in low.output
    warned = runner.invoke(cli, ["limits", "paper", "-p", "300kPa"])
    assert warned.exit_code == 0 and "beyond the 0-200 kPa" in warned.output
