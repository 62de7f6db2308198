"""The FE check of chosen designs (lssa.design.fe_check, lssa optimize --fe-check).

The FE is replaced by stand-ins whose FK(y) is known in closed form (tests/design/test_surrogate.py's
``eq10_stand_in``: (t / 0.793)³ × the paper's Eq. 10), so what the check says can be set against
hand-computed numbers; the real FE check of a documented problem is measured in docs/optimize.md.
"""

from __future__ import annotations

import json
import textwrap

import numpy as np
import pytest
from test_surrogate import SPEC, eq10_stand_in, stand_in_key

from lssa.design import read_spec
from lssa.design import surrogate as S
from lssa.design.fe_check import FeCheck, check_table, fe_check, summary

pytest.importorskip("sklearn")

EQ10 = [4.1481e-4, 1.2865e-2, 2.0789, -0.2246]  # the paper's Eq. 10 [N, y in mm]
Y = np.array([0.0, 10.0, 20.0])


def _check(fe, sd, *, complete=True, inside=True):
    return FeCheck(
        "d.toml",
        Y,
        np.array(fe, float),
        np.array([0.0, 10.0, 20.0]),
        np.array(sd, float),
        inside,
        complete,
        "ok",
    )


def test_errors_in_sd_and_the_verdict_by_hand():
    # predicted 0/10/20 N, FE 0.3/11/19 N: errors -0.3 (ignored at y = 0, where FK(0) = 0 by
    # construction), -1 and +1 N; with sd 1 and 0.5 N: 1 sd and 2 sd, within 2 sd (the bound holds)
    c = _check([0.3, 11.0, 19.0], [0.0, 1.0, 0.5])
    np.testing.assert_allclose(c.error, [-0.3, -1.0, 1.0])
    np.testing.assert_allclose(c.z[1:], [-1.0, 2.0])
    assert c.within is True and c.verdict().startswith("within 2 sd")
    # sd 0.4 N at 20 mm: the same 1 N error is 2.5 sd, not within; the verdict names where and how far
    c = _check([0.3, 11.0, 19.0], [0.0, 1.0, 0.4])
    assert c.within is False
    assert c.verdict() == "NOT within 2 sd: worst at 20 mm, predicted - FE = +1.00 N = 2.50 sd"
    # outside the sampled space it says so
    assert "OUTSIDE the sampled space" in _check([0.0, 11.0, 19.0], [0.0, 1.0, 0.4], inside=False).verdict()


def test_no_stated_uncertainty_or_an_unfinished_fe_is_never_called_agreement():
    fixed = _check([0.0, 12.0, 25.0], [np.nan] * 3, inside=None)
    assert fixed.within is None
    assert fixed.verdict() == (
        "no uncertainty stated (the base design's FK held); largest error at 20 mm, predicted - FE = -5.00 N"
    )
    broken = _check([0.0, 12.0, np.nan], [0.0, 1.0, 1.0], complete=False)
    assert broken.within is None and broken.verdict().startswith("not checked")
    assert "none is judged" in summary([fixed])
    assert summary([_check([0.0, 11.0, 19.0], [0.0, 1.0, 0.5]), broken]) == (
        "the 2 chosen designs re-run in the FE stiffness case (fe_check.csv): 1 of 1 within 2 sd of the "
        "FK(y) they were chosen with; 1 not judged (the FE did not reach every extension)"
    )
    rows = check_table([fixed])
    assert rows["within 2 sd"] == ["", "", ""] and rows["error [N]"] == [0.0, -2.0, -5.0]


@pytest.fixture
def surrogate_space(tmp_path):
    base = read_spec(_write(tmp_path / "spec.toml", SPEC))
    run = S.train(base, tmp_path / "train", samples=24, held_out=0, solve=eq10_stand_in, key=stand_in_key)
    run.model.save(tmp_path / "model.json")
    text = textwrap.dedent(SPEC).replace(
        "seed = 2", 'seed = 2\nstiffness = "surrogate"\nsurrogate = "model.json"'
    )
    text = text.replace('pressure = "125 kPa"', 'pressure = "125 kPa"\nextension = "20 mm"')
    return read_spec(_write(tmp_path / "spec-s.toml", text))


def _write(path, text):
    path.write_text(textwrap.dedent(text), encoding="utf-8")
    return path


def test_a_surrogate_checked_against_its_own_truth_and_against_a_stiffer_fe(surrogate_space, tmp_path):
    x = surrogate_space.sample(3, "lhs", seed=5)
    k = (x[:, 2] / 0.793) ** 3
    truth = k[:, None] * np.polyval(EQ10, np.array(S.EXTENSIONS))[None, :]
    same = fe_check(
        surrogate_space, x, ["a", "b", "c"], tmp_path / "fe1", solve=eq10_stand_in, key=stand_in_key
    )
    # the FE's FK is the stand-in's closed form; the GP's mean is within 0.5 % of it (24 designs of a
    # smooth k; measured ~0.01 %, as in test_surrogate.py)
    np.testing.assert_allclose([c.fe for c in same], truth, rtol=1e-12)
    np.testing.assert_allclose([c.predicted[1:] for c in same], truth[:, 1:], rtol=0.005)
    assert all(c.inside for c in same) and all(np.all(c.sd[1:] > 0) for c in same)

    def stiffer(space, row, extension):  # an FE 30 % stiffer than the surrogate learnt
        out = eq10_stand_in(space, row, extension)
        return {**out, "stiffness": [1.3 * v for v in out["stiffness"]]}

    off = fe_check(surrogate_space, x, ["a", "b", "c"], tmp_path / "fe2", solve=stiffer, key=stand_in_key)
    # error = predicted - FE = -0.3 k Eq10(y): at 20 mm -0.3 × 49.82 k N, far beyond 2 sd of a GP that
    # fits its training data to 0.01 %
    np.testing.assert_allclose([c.error[4] for c in off], -0.3 * k * np.polyval(EQ10, 20.0), rtol=0.02)
    assert all(c.within is False for c in off)
    assert "0 of 3 within 2 sd" in summary(off)


def test_a_fixed_spec_is_checked_against_the_base_designs_eq10(tmp_path):
    space = read_spec(
        _write(tmp_path / "spec.toml", SPEC.replace("seed = 2", 'seed = 2\nstiffness = "fixed"'))
    )
    x = space.sample(2, "lhs", seed=1)
    checks = fe_check(space, x, ["a", "b"], tmp_path / "fe", solve=eq10_stand_in, key=stand_in_key)
    # the prediction is the paper design's FK(y) for both; the paper design's own file holds Eq. 10
    for c in checks:
        np.testing.assert_allclose(c.predicted, space.base.stiffness.force(np.array(S.EXTENSIONS)))
        assert c.within is None and c.inside is None


def test_optimize_writes_the_check_beside_the_front(surrogate_space, tmp_path, monkeypatch):
    pytest.importorskip("pymoo")
    from click.testing import CliRunner

    from lssa.cli import cli as main

    # the CLI's FE check runs lssa.design.surrogate.fe_stiffness: the stand-in in its place
    monkeypatch.setattr(S, "fe_stiffness", eq10_stand_in)
    monkeypatch.setattr(S, "sample_key", stand_in_key)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    monkeypatch.chdir(tmp_path)
    args = ["optimize", "spec-s.toml", "--objective", "max force_at_extension", "--objective", "min wall_gap"]
    result = CliRunner().invoke(
        main, [*args, "--population", "8", "--generations", "2", "--designs", "2", "-o", "out"]
    )
    assert result.exit_code == 0, result.output
    assert "FE check of the chosen designs" in result.output and "within 2 sd" in result.output
    marker = json.loads((tmp_path / "out" / "_lssa_optimize.json").read_text())
    assert set(marker["fe_check"]) == {"designs/design-01.toml", "designs/design-02.toml"}
    assert marker["notes"][0].startswith("the 2 chosen designs re-run in the FE")
    assert "fe_check.csv" in marker["files"] and (tmp_path / "out" / "fe_check.png").is_file()
    design = (tmp_path / "out" / "designs" / "design-01.toml").read_text()
    assert "fe_check = " in design and "not_checked" not in design
    # lssa report of the result: a section of the check, its verdicts in results.json
    report = CliRunner().invoke(main, ["report", "out", "-o", "rep"])
    assert report.exit_code == 0, report.output
    html = (tmp_path / "rep" / "report.html").read_text()
    assert 'id="fe-check"' in html and "The chosen designs in the FE" in html
    found = json.loads((tmp_path / "rep" / "results.json").read_text())
    assert "fe_check" in json.dumps(found)
    # the FE results are kept in the cache by hash: a second run solves nothing
    calls = []
    monkeypatch.setattr(S, "fe_stiffness", lambda *a: calls.append(a) or eq10_stand_in(*a))
    again = CliRunner().invoke(
        main, [*args, "--population", "8", "--generations", "2", "--designs", "2", "-o", "out", "--overwrite"]
    )
    assert again.exit_code == 0, again.output
    assert calls == []
    # --no-fe-check: the note that nothing was checked, no check files
    none = CliRunner().invoke(
        main, [*args, "--population", "8", "--generations", "2", "-o", "out2", "--no-fe-check"]
    )
    assert none.exit_code == 0 and not (tmp_path / "out2" / "fe_check.csv").exists()
    assert "no design was checked by the FE model" in none.output


def test_the_shipped_problem_is_the_surrogates_space(tmp_path):
    # examples/optimize-surrogate.toml takes the model `lssa surrogate examples/surrogate.toml -o
    # out/surrogate` writes (docs/optimize.md): the same varied keys and bounds, so that model fits it
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    trained_on = read_spec(root / "examples" / "surrogate.toml")
    run = S.train(trained_on, tmp_path / "t", samples=8, held_out=0, solve=eq10_stand_in, key=stand_in_key)
    (tmp_path / "out" / "surrogate").mkdir(parents=True)
    run.model.save(tmp_path / "out" / "surrogate" / "model.json")
    (tmp_path / "examples").mkdir()
    spec = tmp_path / "examples" / "optimize-surrogate.toml"
    spec.write_text(
        (root / "examples" / "optimize-surrogate.toml").read_text(encoding="utf-8"), encoding="utf-8"
    )
    space = read_spec(spec)
    assert space.stiffness == "surrogate"
    assert [p.key for p in space.parameters] == [p.key for p in trained_on.parameters]
    np.testing.assert_array_equal(space.bounds, trained_on.bounds)
