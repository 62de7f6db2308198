"""The three shared real files (Soft Robotics Materials Database) fitted as published, beside felupe.

felupe's ``Hyperelastic(...).optimize`` (scipy ``least_squares`` on incompressible uniaxial
nominal stress, a peer) fits the same engineering columns (stretch = 1 + engineering strain,
nominal = engineering stress) that ``read_tensile_data`` gives; each lssa fit must be at least as
good: its RMS of the same residuals (absolute in MPa, or relative) no larger than felupe's, to
1e-6 relative (both solve the same least-squares problem; the linear models have one optimum, which
lssa solves exactly and felupe reaches iteratively, so felupe can only tie or lose; for Ogden lssa
starts from several points, felupe from one, and both land on the same optimum to ~1e-9).
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np
import pytest

from lssa.io.tensile import read_tensile_data
from lssa.materials import fit

felupe = pytest.importorskip("felupe")

DATA = Path(__file__).parent / "data" / "srmd"
FILES = ["Dragon Skin 10 MEDIUM.csv", "Ecoflex 00-10.csv", "Psycho Paint.csv"]

#: lssa model -> felupe's function and its starting constants [MPa]
PEERS = {
    "neo_hookean": ("neo_hooke", {"mu": 0.1}),
    "mooney_rivlin_2": ("mooney_rivlin", {"C10": 0.1, "C01": 0.01}),
    "yeoh_3": ("yeoh", {"C10": 0.1, "C20": 0.0, "C30": 0.0}),
    "ogden_1": ("ogden_1", {"mu": 0.1, "alpha": 2.0}),  # nonlinear: lssa's starts against felupe's one start
}


def _felupe_material(model: str, function: str, start: dict):
    """felupe's own tensortrax model where it imports (felupe 11, with tensortrax); where it does
    not (felupe 12.3: its tensortrax models need a ``tensortrax.math.no_variation`` that no release
    has), lssa's strain energy as a felupe material, so that felupe's optimizer is still the peer."""
    from lssa.felupe_compat import tensortrax_models_work
    from lssa.materials import get_model, to_felupe

    if tensortrax_models_work():
        from felupe.constitution.tensortrax import Hyperelastic
        from felupe.constitution.tensortrax.models import hyperelastic

        if function == "ogden_1":  # felupe's optimize passes scalars; its ``ogden`` takes lists
            return Hyperelastic(lambda C, mu, alpha: hyperelastic.ogden(C, [mu], [alpha]), **start)
        return Hyperelastic(getattr(hyperelastic, function), **start)
    names = get_model(model).parameter_names  # the same start, in lssa's names
    return to_felupe(model, dict(zip(names, start.values())))


def engineering(name):
    with pytest.warns(UserWarning):  # the columns taken, the load case assumed: said, not silent
        (data,) = read_tensile_data(DATA / name)
    return data


def test_the_files_are_the_published_ones():
    # byte-for-byte copies of ../shared/data/srmd (the README there asks that they not be edited)
    digests = {name: hashlib.sha256((DATA / name).read_bytes()).hexdigest()[:12] for name in FILES}
    shared = Path("/work/shared/data/srmd")
    if shared.is_dir():
        for name in FILES:
            assert (shared / name).read_bytes() == (DATA / name).read_bytes()
    assert len(set(digests.values())) == 3
    assert (DATA / "README.md").read_text().count("ODbL") >= 1


@pytest.mark.parametrize("name", FILES)
def test_engineering_columns_are_taken(name):
    data = engineering(name)
    lines = (DATA / name).read_text().splitlines()
    # line 19 is the first data row: 'Time (s);True Strain;True Stress (MPa);Engineering Strain;Engineering Stress (MPa)'
    first = lines[data.lines[0] - 1].split(";")
    assert data.stretch[0] == pytest.approx(1.0 + float(first[3]), rel=1e-15)
    assert data.stress[0] == pytest.approx(float(first[4]), rel=1e-15)


@pytest.mark.parametrize("relative", [False, True], ids=["absolute", "relative"])
@pytest.mark.parametrize("model", list(PEERS))
@pytest.mark.parametrize("name", FILES)
def test_fit_at_least_as_good_as_felupe(name, model, relative):
    data = engineering(name)
    lam, P = data.stretch, data.stress
    function, start = PEERS[model]
    umat = _felupe_material(model, function, start)
    _, result = umat.optimize(ux=[lam, P], incompressible=True, relative=relative)
    theirs = float(np.sqrt(np.mean(result.fun**2)))
    ours_fit = fit(model, [data], error="relative" if relative else "absolute")
    residual = ours_fit.stress("uniaxial", lam) - P
    ours = float(np.sqrt(np.mean((residual / P if relative else residual) ** 2)))
    assert ours <= theirs * (1 + 1e-6), (ours, theirs, ours_fit.parameters)
