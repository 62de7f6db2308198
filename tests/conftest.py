"""Shared fixtures: the paper's actuator and a simple hand-checkable geometry."""

from __future__ import annotations

import math
import os
import subprocess
import sys
from pathlib import Path

import pytest

import lssa

ROOT = Path(__file__).resolve().parents[1]
#: Treloar (1944), shipped with the package (a copy of shared/data/treloar1944.csv).
TRELOAR = ROOT / "src" / "lssa" / "data" / "treloar1944.csv"


@pytest.fixture
def paper() -> lssa.Actuator:
    return lssa.load_actuator("paper")


def earlier_paper() -> lssa.Actuator:
    """The paper design as lssa shipped it before issue 8: R1o = 24.6, R2i = 25, S = 8.068 mm, θ0 = 10°, n = 6.

    Its walls nest (the FE refuses it; paper.toml says why the shipped design changed), but the
    analytical equations hold for it, and it is a second geometry, independent of the shipped one,
    whose forces the tests work out by hand (test_force, test_solvers, test_static_load, test_compare).
    """
    return lssa.load_actuator("paper").replace(
        cap_outer_radius=24.6,
        outer_wall_radius=25.0,
        fold_length=8.068,
        fold_angle=math.radians(10.0),
        fold_walls=6,
    )


@pytest.fixture
def earlier() -> lssa.Actuator:
    return earlier_paper()


#: The paper design as shipped before issue 25 (R2i from Fig. 5's 112 N, S from its 40 mm stroke,
#: n = 16), frozen as a test fixture: tests that work out Eqs 6-14 by hand on a fixed design use it.
PAPER_BEFORE_25 = ROOT / "tests" / "data" / "paper_before_25.toml"


def paper_before_25() -> lssa.Actuator:
    """The paper design as lssa shipped it before issue 25 (``tests/data/paper_before_25.toml``)."""
    return lssa.load_actuator(PAPER_BEFORE_25)


@pytest.fixture
def before25() -> lssa.Actuator:
    return paper_before_25()


@pytest.fixture
def simple() -> lssa.SleeveGeometry:
    # Round numbers so that every area can be checked by hand: θ0 = 0, stroke n S = 40 mm.
    return lssa.SleeveGeometry(
        cap_outer_radius=25.0,
        cap_inner_radius=20.0,
        outer_wall_radius=25.0,
        inner_wall_radius=20.0,
        fold_length=8.0,
        fold_angle=0.0,
        fold_walls=5,
    )


def run_cli(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    """Run the real console script in a subprocess, as a user would.

    The installed ``lssa`` script beside the interpreter when there is one (``make test``),
    else ``python -m lssa`` on this checkout.
    """
    script = Path(sys.executable).with_name("lssa")
    command = [str(script)] if script.exists() else [sys.executable, "-m", "lssa"]
    env = dict(os.environ, PYTHONPATH=str(ROOT / "src") + os.pathsep + os.environ.get("PYTHONPATH", ""))
    return subprocess.run([*command, *args], capture_output=True, text=True, cwd=cwd, env=env, timeout=120)


def deg(value: float) -> float:
    return math.radians(value)
