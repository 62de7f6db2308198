"""A MaterialFit built by hand, not by a fit: the tests of results.py and plots.py read it."""

import numpy as np

from lssa.materials.results import MaterialFit


def fit_stub(model="neo_hookean", parameters=None, *, data=(), **kwargs) -> MaterialFit:
    """A converged fit of `model` (neo-Hookean, μ = 1 MPa by default); `kwargs` override any field."""
    parameters = {"mu": 1.0} if parameters is None else parameters
    base = dict(
        model=model,
        parameters=parameters,
        standard_errors={k: 0.01 for k in parameters},
        correlation=np.eye(len(parameters)),
        error="relative",
        objective=0.5,
        rms={"uniaxial": 0.01},
        r2=0.99,
        r2_by_loadcase={"uniaxial": 0.99},
        converged=True,
        message="done",
        data=tuple(data),
    )
    base.update(kwargs)
    return MaterialFit(**base)
