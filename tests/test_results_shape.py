"""One shape for every result: success/status/message where a solver or fit ran, .to_frame(),
and .plot(ax=None) returning one matplotlib Axes."""

import warnings

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.axes import Axes  # noqa: E402

import lssa  # noqa: E402
from lssa.identify.calibrate import CalibrationWarning, calibrate  # noqa: E402
from lssa.identify.diagnostics import area_diagnostic  # noqa: E402
from lssa.io.paper import paper_experiments  # noqa: E402
from lssa.materials import TPU85A, fit, fit_models  # noqa: E402

PAPER = lssa.load_actuator("paper")


def _results():
    lam = np.linspace(1.0, 3.0, 15)
    data = {"uniaxial": (lam, TPU85A.stress("uniaxial", lam)), "planar": (lam, TPU85A.stress("planar", lam))}
    fig5 = paper_experiments()["fig5"]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CalibrationWarning)
        cal = calibrate(PAPER, fig5, ["fold_length"])
    return {
        "ForceResult": PAPER.force(np.array([0.1, 0.2])[:, None], np.linspace(0, 30, 4)),
        "BlockedForce": PAPER.blocked_force([0.1, 0.2]),
        "Equilibrium": PAPER.extension_limit([0.1, 0.2]),
        "PressureForForce": PAPER.pressure_for_force(50.0, [0.0, 10.0]),
        "StiffnessFit": lssa.fit_stiffness(
            np.linspace(0, 40, 9), PAPER.stiffness.force(np.linspace(0, 40, 9))
        ),
        "Calibration": cal,
        "AreaDiagnostic": area_diagnostic(fig5, PAPER),
        "MaterialFit": fit("mooney_rivlin_5", data),
        "ModelComparison": fit_models(["neo_hookean", "mooney_rivlin_5"], data),
        "Material": TPU85A,
    }


RESULTS = _results()


@pytest.mark.parametrize("name", list(RESULTS))
def test_plot_returns_one_axes(name):
    ax = RESULTS[name].plot()
    assert isinstance(ax, Axes), f"{name}.plot() returned {type(ax).__name__}"
    _, given = plt.subplots()
    assert RESULTS[name].plot(ax=given) is given
    plt.close("all")


@pytest.mark.parametrize(
    "name", ["BlockedForce", "Equilibrium", "PressureForForce", "StiffnessFit", "Calibration", "MaterialFit"]
)
def test_solver_and_fit_results_say_whether_they_succeeded(name):
    r = RESULTS[name]
    assert np.all(r.success) and isinstance(r.message, str) and r.message
    assert r.status is not None


def test_solver_results_have_frames_with_success():
    for name in ("BlockedForce", "Equilibrium", "PressureForForce"):
        frame = RESULTS[name].to_frame()
        assert "success" in frame and frame["success"].all() and "pressure [kPa]" in frame


def test_outside_the_stroke_is_not_a_success():
    r = PAPER.pressure_for_force(50.0, [10.0, 70.0])  # the paper's stroke is 67.55 mm (issue 25)
    assert (
        r.success.tolist() == [True, False] and np.isnan(r.pressure[1]) and "outside the stroke" in r.message
    )
