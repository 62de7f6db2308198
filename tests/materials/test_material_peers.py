"""lssa.materials side by side with the `hyperelastic` package (a peer) on Treloar's data.

Both fit the same model to the same points by absolute least squares, so the constants must agree
to the optimisers' tolerance: linear models have one optimum, which lssa solves exactly and
`hyperelastic` (scipy's curve_fit) reaches iteratively, hence 1e-5 relative.
"""

from __future__ import annotations

import numpy as np
import pytest

from conftest import TRELOAR
from lssa.io.tensile import read_tensile_data
from lssa.materials import fit

hyperelastic = pytest.importorskip("hyperelastic")


def treloar_uniaxial():
    data = read_tensile_data(TRELOAR)
    uniaxial = next(d for d in data if d.loadcase == "uniaxial")
    return uniaxial.stretch, uniaxial.stress


def peer_fit(labels, stretch, stress):
    from hyperelastic import lab

    def material(**kwargs):
        model = hyperelastic.models.invariants.ThirdOrderDeformation(**kwargs)
        return hyperelastic.DeformationSpace(hyperelastic.InvariantsFramework(model))

    experiment = lab.Experiment(
        label="Treloar", displacement=stretch - 1.0, force=stress, area=1.0, length=1.0
    )
    simulation = lab.Simulation(
        loadcase=lab.Uniaxial(), stretch=experiment.stretch, material=material, labels=labels
    )
    optimize = lab.Optimize(
        experiments=[experiment], simulations=[simulation], parameters=np.full(len(labels), 0.1)
    )
    parameters, _ = optimize.curve_fit(method="lm", xtol=1e-14, ftol=1e-14, gtol=1e-14)
    return dict(zip(labels, parameters))


@pytest.mark.parametrize(
    "model, labels, to_peer",
    [
        ("neo_hookean", ["C10"], lambda p: {"C10": p["mu"] / 2}),  # μ = 2 C10
        ("mooney_rivlin_2", ["C10", "C01"], dict),
        ("yeoh_3", ["C10", "C20", "C30"], dict),
    ],
)
def test_same_constants_as_hyperelastic(model, labels, to_peer):
    stretch, stress = treloar_uniaxial()
    ours = to_peer(fit(model, {"uniaxial": (stretch, stress)}, error="absolute").parameters)
    theirs = peer_fit(labels, stretch, stress)
    for key in labels:
        assert ours[key] == pytest.approx(theirs[key], rel=1e-5), key


def test_neo_hookean_mu_on_treloar():
    # issue 4: μ = 0.5706 MPa on this file (felupe and `hyperelastic` agree); 4 digits given.
    stretch, stress = treloar_uniaxial()
    assert 2 * peer_fit(["C10"], stretch, stress)["C10"] == pytest.approx(0.5706, abs=5e-5)
