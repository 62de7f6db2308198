"""The stiffness surrogate's machinery (lssa.design.surrogate) on a cheap stand-in for the FE.

The stand-in is a known smooth FK(y; x) (below), so the GP's error on held-out designs can be
checked against its closed form; one small real-FE test (tests/design/test_surrogate_fem.py) runs
the pipeline end to end on the FE itself.
"""

from __future__ import annotations

import json
import textwrap

import numpy as np
import pytest

from lssa.design import read_spec
from lssa.design import surrogate as S
from lssa.errors import InputError

pytest.importorskip("sklearn")

SPEC = """
[space]
base = "paper"
seed = 2

[vary]
"geometry.fold_angle" = { min = "22 deg", max = "28 deg" }
"geometry.fold_length" = { min = "4.2 mm", max = "4.8 mm" }
"fem.wall_thickness" = { min = "0.72 mm", max = "0.86 mm" }

[operating]
pressure = "125 kPa"
"""


def stand_in(space, row, extension):
    """A known smooth FK(y; θ0, S, t) [N] in the shape of Eq. 10 (a stiff linear term, a small
    cubic), growing with the wall thickness cubed as a bending stiffness does, falling with the
    fold length and angle; ~50 N at 20 mm and ~130 N at 40 mm near the paper design."""
    theta0, s, t = row
    y = np.asarray(extension, dtype=float)
    k = 2.1 * (t / 0.793) ** 3 * (4.5 / s) ** 2 * (1 + 0.8 * np.sin(theta0 - np.radians(25)))
    return {
        "stiffness": list(k * y + 4.1e-4 * y**3 * (t / 0.793)),
        "complete": True,
        "message": "stand-in",
        "seconds": 0.0,
    }


def stand_in_key(space, row, extension):
    """A hash of the row (the real key needs the FE's versions; the stand-in does not)."""
    return "s" + "-".join(f"{v:.12g}" for v in row).replace(".", "p")


@pytest.fixture
def space(tmp_path):
    path = tmp_path / "spec.toml"
    path.write_text(textwrap.dedent(SPEC), encoding="utf-8")
    return read_spec(path)


def _truth(space, x, extension=S.EXTENSIONS):
    return np.array([stand_in(space, row, extension)["stiffness"] for row in x])


def test_held_out_error_of_a_smooth_function_is_small_and_its_std_honest(space, tmp_path):
    run = S.train(space, tmp_path, samples=24, held_out=12, solve=stand_in, key=stand_in_key)
    h = run.model.held_out
    assert h.designs == 12 and h.extension == (20.0, 40.0)
    # the stand-in varies by ~±25 % over the box and is smooth (a product of powers and a sine): a GP
    # on 24 Sobol points interpolates it to well under 1 % (measured 0.02-0.1 %); 1 % leaves room for
    # another scikit-learn's optimiser while failing any broken scaling or target mix-up (>> 5 %)
    assert max(h.rms_percent) < 1.0 and max(h.max_percent) < 2.0
    # the same error recomputed here from the closed form, not from the model's own report
    x = space.sample(12, "lhs", seed=space.seed + 1)
    p = run.model.predict(x)
    fe = _truth(space, x)
    rel = 100 * np.abs(p.mean[:, 4] - fe[:, 4]) / fe[:, 4]
    assert np.sqrt(np.mean(rel**2)) == pytest.approx(h.rms_percent[0], rel=1e-9)
    # the GP's std covers its error: at least 80 % of held-out points within 2 sd (95 % if Gaussian
    # and calibrated; an overconfident model, e.g. the std of the normalised target, fails this)
    assert h.within_2sd >= 0.8
    assert p.inside.all()


def test_std_grows_away_from_the_samples_and_the_flags_say_where(space, tmp_path):
    run = S.train(space, tmp_path, samples=16, held_out=0, solve=stand_in, key=stand_in_key)
    m = run.model
    low, high = space.bounds
    at_sample = m.predict(m.x[:1])
    assert at_sample.std[0, 4] < 0.01 * at_sample.mean[0, 4]  # a training point: known to the noise term
    assert at_sample.inside[0] and at_sample.distance[0] == pytest.approx(0.0, abs=1e-12)
    outside = m.predict((low + 0.5 * (high - low) + np.array([0, 0, 1.0 * (high[2] - low[2])]))[None, :])
    assert not outside.in_bounds[0] and not outside.inside[0]
    assert outside.std[0, 4] > 5 * at_sample.std[0, 4]
    # the corner of the box is inside the bounds; with the samples kept to the box's one half it is
    # farther from them than any sample from its neighbour: flagged as outside the sampled space
    half = S.fit(
        space,
        [
            S.FeSample(
                "k%d" % i,
                row,
                np.array(S.EXTENSIONS),
                np.array(stand_in(space, row, S.EXTENSIONS)["stiffness"]),
                True,
                "",
                0.0,
            )
            for i, row in enumerate(
                low
                + (high - low)
                * np.vstack([space.sample(12, "sobol")[:, :2].T, np.full(12, 0.0)]).T
                * np.array([0.5, 0.5, 1])
                + np.array([0, 0, 0])
            )
        ],
    )
    corner = half.predict(high[None, :])
    assert corner.in_bounds[0] and not corner.inside[0]
    assert corner.distance[0] > half.reach


def test_model_file_round_trips_as_json_and_refits_to_the_same_predictions(space, tmp_path):
    run = S.train(space, tmp_path, samples=12, held_out=4, solve=stand_in, key=stand_in_key)
    path = run.model.save(tmp_path / "model.json")
    data = json.loads(path.read_text())
    assert (data["format"], data["version"]) == (S.FORMAT, S.VERSION)
    again = S.load(path)
    x = space.sample(50, "lhs", seed=9)
    a, b = run.model.predict(x), again.predict(x)
    # the same kernel hyperparameters on the same data: the same GP, to round-off of the solve
    np.testing.assert_allclose(b.mean, a.mean, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(b.std, a.std, rtol=1e-7, atol=1e-9)
    assert again.held_out == run.model.held_out
    with pytest.raises(InputError, match="exists"):
        run.model.save(path)


@pytest.mark.parametrize(
    "text, message",
    [
        ("not json", "not a surrogate model file"),
        ('{"format": "other"}', "not a surrogate model file"),
        ('{"format": "lssa-stiffness-surrogate", "version": 99}', "version 99"),
        ('{"format": "lssa-stiffness-surrogate", "version": 1, "x": [[1]]}', "broken"),
    ],
)
def test_a_bad_model_file_is_one_clear_error(tmp_path, text, message):
    path = tmp_path / "m.json"
    path.write_text(text)
    with pytest.raises(InputError, match=message):
        S.load(path)


def test_finished_samples_are_never_solved_again(space, tmp_path):
    calls = []

    def counted(space, row, extension):
        calls.append(tuple(row))
        return stand_in(space, row, extension)

    x = space.sample(6, "sobol")
    first = S.fe_samples(space, x[:4], tmp_path, solve=counted, key=stand_in_key)
    assert len(calls) == 4 and not any(s.cached for s in first)
    second = S.fe_samples(space, x, tmp_path, solve=counted, key=stand_in_key)
    assert len(calls) == 6  # only the two new ones
    assert [s.cached for s in second] == [True] * 4 + [False] * 2
    np.testing.assert_array_equal(second[0].stiffness, first[0].stiffness)


def test_a_non_converged_sample_is_left_out_and_said(space, tmp_path):
    def half_fails(space, row, extension):
        out = stand_in(space, row, extension)
        if row[0] > np.radians(25):
            out = {**out, "complete": False, "message": "step 6 did not converge"}
        return out

    run = S.train(space, tmp_path, samples=8, held_out=0, solve=half_fails, key=stand_in_key)
    left = run.model.metadata["left_out"]
    assert left and all(v == "step 6 did not converge" for v in left.values())
    assert run.model.x.shape[0] == 8 - len(left)
    assert "not converged and left out" in run.message


def test_the_real_key_changes_with_the_design(space):
    x = space.sample(2, "sobol")
    a, b = (S.sample_key(space, row, S.EXTENSIONS) for row in x)
    assert a != b and len(a) == 32
    assert S.sample_key(space, x[0], S.EXTENSIONS) == a


def test_dask_two_workers_give_the_same_samples(space, tmp_path):
    pytest.importorskip("distributed")
    from lssa.design.distributed import close, connect

    client = connect(workers=2, processes=False)
    try:
        x = space.sample(6, "sobol")
        remote = S.fe_samples(space, x, tmp_path / "dask", client=client, solve=stand_in, key=stand_in_key)
    finally:
        close(client)
    local = S.fe_samples(space, x, tmp_path / "local", solve=stand_in, key=stand_in_key)
    for a, b in zip(remote, local):
        np.testing.assert_array_equal(a.stiffness, b.stiffness)
        assert a.key == b.key


def test_prediction_between_extensions_and_outside_them():
    e = np.array([0.0, 10.0, 20.0])
    p = S.Prediction(
        e,
        np.array([[0.0, 20.0, 50.0]]),
        np.array([[0.0, 1.0, 3.0]]),
        np.array([True]),
        np.array([True]),
        np.zeros(1),
    )
    m, s = p.at(15.0)  # halfway between 20 and 50 N, and between 1 and 3 N
    assert (m[0], s[0]) == (35.0, 2.0)
    m, s = p.at(25.0)
    assert np.isnan(m[0]) and np.isnan(s[0])


def eq10_stand_in(space, row, extension):
    """FK(y) = (t / 0.793)³ × Eq. 10 (4.1481e-4 y³ + 1.2865e-2 y² + 2.0789 y - 0.2246 N, the paper's)."""
    y = np.asarray(extension, dtype=float)
    k = (row[2] / 0.793) ** 3
    return {
        "stiffness": list(k * np.polyval([4.1481e-4, 1.2865e-2, 2.0789, -0.2246], y)),
        "complete": True,
        "message": "stand-in",
        "seconds": 0.0,
    }


def test_a_sweep_with_the_surrogate_takes_each_designs_stiffness(space, tmp_path):
    from lssa.design.sweep import evaluate

    run = S.train(space, tmp_path, samples=24, held_out=0, solve=eq10_stand_in, key=stand_in_key)
    model = run.model.save(tmp_path / "model.json")
    spec = tmp_path / "spec-s.toml"
    text = textwrap.dedent(SPEC).replace(
        "seed = 2", 'seed = 2\nstiffness = "surrogate"\nsurrogate = "model.json"'
    )
    spec.write_text(text.replace('pressure = "125 kPa"', 'pressure = "125 kPa"\nextension = "20 mm"'))
    s_space = read_spec(spec)
    other = tmp_path / "spec-f.toml"
    other.write_text(
        spec.read_text().replace('stiffness = "surrogate"\nsurrogate = "model.json"', 'stiffness = "fixed"')
    )
    fixed = read_spec(other)
    assert model.is_file() and fixed.stiffness == "fixed"
    x = space.sample(20, "lhs", seed=7)
    got = evaluate(s_space.designs(x))
    base = evaluate(fixed.designs(x))
    k = (x[:, 2] / 0.793) ** 3
    fk20 = k * np.polyval([4.1481e-4, 1.2865e-2, 2.0789, -0.2246], 20.0)
    # the force at 20 mm is P A(20) - FK(20): the fixed sweep's with Eq. 10 (k = 1) plus (1 - k) Eq. 10(20),
    # here k FK_Eq10 exactly in the stand-in; the GP error on 24 designs of this smooth k is < 0.5 %
    # of FK (measured ~0.01 %), the cubic fitted to a cubic is exact
    expect = base["force_at_extension [N]"] + (1 - k) * np.polyval(
        [4.1481e-4, 1.2865e-2, 2.0789, -0.2246], 20.0
    )
    np.testing.assert_allclose(got["force_at_extension [N]"], expect, atol=0.005 * fk20.max())
    np.testing.assert_allclose(got["stiffness_at_extension [N]"], fk20, rtol=0.005)
    assert np.all(got["stiffness_sd_at_extension [N]"] > 0) and np.all(
        got["stiffness_sd_max [N]"] >= got["stiffness_sd_at_extension [N]"]
    )
    # the blocked force: P A(0) - FK(0), FK(0) = k × (-0.2246 N)
    np.testing.assert_allclose(
        got["blocked_force [N]"], base["blocked_force [N]"] + (1 - k) * -0.2246, atol=0.02
    )
    # inside the sampled space only where the extension limit is within 40 mm as well
    assert np.array_equal(got["in_sampled_space"], got["extension_limit [mm]"] <= 40.0)
    assert "in_sampled_space" not in base


@pytest.mark.parametrize(
    "extra, message",
    [
        ('stiffness = "surrogate"', "go together"),
        ('surrogate = "model.json"', "go together"),
        ('stiffness = "surrogate"\nsurrogate = "none.json"', "no such model file"),
        ('stiffness = "learned"', 'the only choice is "fixed"'),
    ],
)
def test_a_spec_without_its_model_is_one_clear_error(tmp_path, extra, message):
    (tmp_path / "model.json").write_text("{}")
    path = tmp_path / "spec.toml"
    path.write_text(textwrap.dedent(SPEC).replace("seed = 2", "seed = 2\n" + extra))
    with pytest.raises(InputError, match=message):
        read_spec(path)


def test_optimize_with_the_surrogate_says_so_in_its_notes_and_design_files(space, tmp_path):
    pytest.importorskip("pymoo")
    from lssa.design.optimize import chosen_design_toml, optimize, parse_objective

    run = S.train(space, tmp_path, samples=16, held_out=0, solve=eq10_stand_in, key=stand_in_key)
    run.model.save(tmp_path / "model.json")
    spec = tmp_path / "spec-s.toml"
    text = textwrap.dedent(SPEC).replace(
        "seed = 2", 'seed = 2\nstiffness = "surrogate"\nsurrogate = "model.json"'
    )
    spec.write_text(text.replace('pressure = "125 kPa"', 'pressure = "125 kPa"\nextension = "20 mm"'))
    result = optimize(
        read_spec(spec), [parse_objective("max force_at_extension")], population=8, generations=2
    )
    assert "stiffness surrogate" in result.notes[0] and "base design's" not in result.notes[0]
    text = chosen_design_toml(result, 0, 1)
    assert "stiffness_sd" in text and "in_sampled_space" in text and "from the stiffness surrogate" in text
    # the design file's FK(y) is the design's own: k Eq. 10 with k = (t / 0.793)³ (the stand-in)
    from lssa.io.design import load_actuator

    (tmp_path / "chosen.toml").write_text(text, encoding="utf-8")
    a = load_actuator(tmp_path / "chosen.toml")
    k = (result.x[0, 2] / 0.793) ** 3
    np.testing.assert_allclose(
        a.stiffness.coefficients, k * np.array([4.1481e-4, 1.2865e-2, 2.0789, -0.2246]), rtol=0.01, atol=0.005
    )


def test_adaptive_samples_go_where_the_surrogate_is_least_sure_and_lower_its_error(space, tmp_path):
    first = S.train(space, tmp_path, samples=6, held_out=0, solve=stand_in, key=stand_in_key).model
    x = space.sample(40, "lhs", seed=11)
    truth = _truth(space, x)
    before = first.predict(x)
    pool = space.sample(512, "sobol", seed=space.seed + 2)
    sd = first.predict(pool)
    score = (sd.std[:, 1:] / np.abs(sd.mean[:, 1:])).max(axis=1)
    model, added = S.adapt(
        space, first, tmp_path, add=6, batch=2, candidates=512, solve=stand_in, key=stand_in_key
    )
    assert len(added) == 6 and model.x.shape[0] == 12 and model.metadata["adaptive"] == 6
    # the first design added is the candidate the first model was least sure of (its largest relative std)
    np.testing.assert_array_equal(added[0].x, pool[np.argmax(score)])
    after = model.predict(x)
    # six designs more where the std was largest: the error of FK at 20 mm over 40 fresh designs (against
    # the closed form) falls by a fifth at least (measured: by more), and so does the largest std
    err = lambda p: np.sqrt(np.mean(((p.mean[:, 4] - truth[:, 4]) / truth[:, 4]) ** 2))  # noqa: E731
    assert err(after) < 0.8 * err(before)
    assert after.std[:, 4].max() < before.std[:, 4].max()


def test_a_sample_that_did_not_converge_is_kept_by_the_json_policy_and_read_back_as_nan(tmp_path):
    # an FE sample whose curve stopped holds NaN forces: written as "NaN" (lssa.json_format, never a
    # bare NaN or null), read back as NaN, and the sample says it is not complete
    import json

    from lssa.design import surrogate as s

    path = tmp_path / "k.json"
    s._write_json(
        path, {"stiffness": [1.5, float("nan")], "complete": False, "message": "stopped", "seconds": 2.0}
    )
    assert json.loads(path.read_text(encoding="utf-8"))["stiffness"] == [1.5, "NaN"]
    sample = s._record("k", [0.1], [0.0, 5.0], json.loads(path.read_text(encoding="utf-8")), True)
    assert sample.stiffness[0] == 1.5 and np.isnan(sample.stiffness[1]) and not sample.complete


def test_a_model_is_refused_for_a_space_whose_fixed_values_differ(space, tmp_path):
    from lssa.design.sweep import evaluate

    run = S.train(space, tmp_path, samples=8, held_out=0, solve=eq10_stand_in, key=stand_in_key)
    run.model.save(tmp_path / "model.json")
    # the model records what its FE samples held: the paper design's R3i = 20 mm, its material, ...
    held = S.load(tmp_path / "model.json").metadata["held"]
    assert held["geometry.inner_wall_radius"] == 20.0 and held["material"].startswith(
        "Material('mooney_rivlin_5'"
    )
    assert "geometry.fold_angle" not in held and "fem.wall_thickness" not in held  # varied
    text = textwrap.dedent(SPEC).replace(
        "seed = 2", 'seed = 2\nstiffness = "surrogate"\nsurrogate = "model.json"'
    )
    text = text.replace('pressure = "125 kPa"', 'pressure = "150 kPa"\nextension = "10 mm"')
    same = tmp_path / "same.toml"
    same.write_text(text)  # another operating point: the same designs, the model fits
    x = space.sample(3, "lhs", seed=3)
    assert np.all(np.isfinite(evaluate(read_spec(same).designs(x))["force_at_extension [N]"]))
    other = tmp_path / "other.toml"
    other.write_text(text + '\n[fixed]\n"geometry.inner_wall_radius" = "19.5 mm"\n')
    with pytest.raises(InputError, match=r"held geometry.inner_wall_radius = 20.0, these designs hold 19.5"):
        evaluate(read_spec(other).designs(x))
    # a model file written before the record existed is not checked (nothing to check against)
    data = json.loads((tmp_path / "model.json").read_text())
    del data["metadata"]["held"]
    (tmp_path / "model.json").write_text(json.dumps(data))
    assert np.all(np.isfinite(evaluate(read_spec(other).designs(x))["force_at_extension [N]"]))
