"""felupe across its versions: lssa.felupe_compat, lssa's own Newton test, no private felupe names,
and the paper sleeve's forces the same at both ends of the supported range (CI runs this file on
felupe 11.3 with the lowest numpy/scipy, and on the newest felupe 12)."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from lssa import load_actuator
from lssa.cli import cli
from lssa.errors import InputError
from lssa.felupe_compat import check_felupe, felupe_problem, felupe_untested, felupe_version, newton_options

fem = pytest.importorskip("felupe")

SRC = Path(__file__).resolve().parents[2] / "src" / "lssa"


def test_no_private_felupe_names_in_the_package():
    # felupe's private modules (felupe.tools._newton, felupe.mechanics._helpers) changed their
    # signatures from 11 to 12: lssa names none of them, nor anything with a leading underscore
    private = re.compile(r"felupe(\.\w+)*\._\w+|from felupe[\w.]* import [^\n]*\b_\w+")
    offenders = [
        f"{p.relative_to(SRC)}:{n}"
        for p in SRC.rglob("*.py")
        for n, line in enumerate(p.read_text(encoding="utf-8").splitlines(), 1)
        if private.search(line)
    ]
    assert not offenders


def test_the_installed_felupe_is_supported():
    assert check_felupe() == felupe_version() == fem.__version__
    assert felupe_problem() is None and felupe_untested() is None


@pytest.mark.parametrize(
    ("version", "problem"),
    [
        (None, "felupe is not installed"),
        ("11.2.0", "felupe 11.2.0 is installed; the FE model supports felupe >= 11.3"),
        ("9.5.0", "felupe 9.5.0 is installed; the FE model supports felupe >= 11.3"),
        ("11.3.0", None),
        ("12.3.0", None),
        ("12.10.1", None),
        ("13.0.0", None),
    ],
)
def test_versions_are_read_as_release_numbers(monkeypatch, version, problem):
    monkeypatch.setattr("lssa.felupe_compat.felupe_version", lambda: version)
    assert felupe_problem() == problem
    if problem is None:
        assert check_felupe() == version
    else:
        with pytest.raises(
            InputError, match=re.escape(f"the FE model needs felupe ({problem}): pip install 'lssa[fem]'")
        ):
            check_felupe()


def test_a_felupe_newer_than_tested_runs_with_a_warning(monkeypatch):
    monkeypatch.setattr("lssa.felupe_compat.felupe_version", lambda: "13.1.0")
    assert felupe_untested() == (
        "felupe 13.1.0 is newer than the versions lssa's FE is tested on (11.3 to 12.x): "
        "check its results against a tested felupe"
    )
    monkeypatch.setattr("lssa.felupe_compat.felupe_version", lambda: "12.9.0")
    assert felupe_untested() is None


def test_lssa_fem_with_an_unsupported_felupe_is_one_line_and_exit_2(monkeypatch, tmp_path):
    monkeypatch.setattr("lssa.felupe_compat.felupe_version", lambda: "11.2.0")
    out = tmp_path / "fk.csv"
    result = CliRunner().invoke(cli, ["fem", "paper", "-y", "5", "-o", str(out)])
    assert result.exit_code == 2 and not out.exists()
    assert result.stderr.strip().splitlines() == [
        "lssa: error: the FE model needs felupe (felupe 11.2.0 is installed; the FE model supports felupe >= 11.3): "
        "pip install 'lssa[fem]'"
    ]


def test_relative_residual_is_the_free_residual_over_the_reactions():
    from lssa.fem.model import REACTION_FLOOR, relative_residual

    # |(3, 4)| = 5 on the free DOFs, |12| on the fixed one: 5 / (1e-3 + 12) by hand
    f = np.array([3.0, 4.0, 0.0, 12.0])
    assert REACTION_FLOOR == 1e-3
    assert relative_residual(f, np.array([0, 1]), np.array([3])) == pytest.approx(5 / 12.001, rel=1e-15)
    assert relative_residual(f, np.array([0, 1, 2]), None) == pytest.approx(
        5 / 1e-3, rel=1e-15
    )  # no reactions: the floor


def test_felupe_calls_lssas_newton_test_with_whatever_keywords_it_has():
    # a neo-Hookean cube stretched 20 %: felupe 11 calls the check with its eight arguments, felupe 12
    # adds atol and reference; lssa's test takes both and decides with its own measure
    from lssa.fem.model import _convergence, relative_residual

    region = fem.RegionHexahedron(fem.Cube(n=3))
    field = fem.FieldContainer([fem.Field(region, dim=3)])
    boundaries, loadcase = fem.dof.uniaxial(field, move=0.2, clamped=True, return_loadcase=True)
    solid = fem.SolidBody(umat=fem.NeoHooke(mu=1.0, bulk=5.0), field=field)
    convergence = _convergence()
    res = fem.newtonraphson(
        items=[solid],
        **loadcase,
        tol=1e-10,
        verbose=0,
        check=convergence.check,
        plugins=[convergence],
        **newton_options(),
    )
    assert res.success and convergence.count == res.iterations
    assert relative_residual(res.fun, loadcase["dof1"], loadcase["dof0"]) < 1e-10
    assert newton_options() == ({"atol": 0.0} if int(fem.__version__.split(".")[0]) >= 12 else {})


# The paper sleeve's three cases on the default mesh (stiffness 5-40 mm, the identification's range;
# blocked to 125 kPa; extension 0-40 mm at 125 kPa), measured with felupe 12.3 on numpy 2.4 / scipy 1.17.
# Re-measured for issue 25 when the paper design took its ties as meshed webs (t = 0.772079 mm and
# n = 26 identified from Eq. 10 with the webs in place, R2i = 24.8017 mm from Fig. 6). felupe 11.3 on
# numpy 1.26 / scipy 1.15 (the lowest the bounds allow) gave the same to 12 digits but the last
# extension point, 2e-9 relative apart (round-off within Newton's tolerance of 1e-6 of the reactions).
# A change of the model moves them by far more (the webs' loaded faces: 1-2 %).
STIFFNESS = [
    -10.7784765657,
    -22.5730807352,
    -35.5578385347,
    -49.9754992234,
    -66.1521044111,
    -84.5242322755,
    -105.678725796,
    -130.398392279,
]
BLOCKED = [
    11.282312082,
    22.6053722042,
    33.9710543813,
    45.3797495823,
    56.8310074451,
    68.3238502568,
    79.8570108072,
    91.4291322494,
    103.038908256,
    114.685140998,
]
EXTENSION = [
    114.685140998,
    91.5370013599,
    63.0554037036,
    26.6121594093,
    -22.4629276602,
]


def test_paper_sleeve_forces_are_the_same_on_every_supported_felupe():
    from lssa.fem.model import solve_case, solve_pressure_cases

    paper = load_actuator("paper")
    stiffness = solve_case(paper, "stiffness", extension=np.arange(5.0, 41.0, 5.0))
    blocked, extension = solve_pressure_cases(paper, 0.125, np.array([0.0, 10.0, 20.0, 30.0, 40.0]))
    for curve, expected in ((stiffness, STIFFNESS), (blocked, BLOCKED), (extension, EXTENSION)):
        assert curve.complete and curve.stable.all()
        got = curve.force[-len(expected) :]
        np.testing.assert_allclose(got, expected, rtol=1e-8, atol=0)
    assert (stiffness.newton_iterations, blocked.newton_iterations, extension.newton_iterations) == (
        31,
        41,
        21,
    )
