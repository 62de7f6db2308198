"""The felupe code that ``lssa fit-material --export felupe`` writes runs, for every model, on the
installed felupe (CI runs this at both ends: felupe 11.3 with its tensortrax models, and felupe 12.3,
whose tensortrax models do not import), and gives lssa's stress."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from lssa.cli import cli
from lssa.felupe_compat import felupe_version, tensortrax_models_work
from lssa.materials import MODELS, get_model, principal_stretches

TRELOAR = (
    Path(__file__).resolve().parents[2] / "src" / "lssa" / "data" / "treloar1944.csv"
)  # Treloar (1944), shipped

pytest.importorskip("felupe")

#: Felupe's tensortrax models and lssa's own closed forms (lssa.materials.to_felupe).
TENSORTRAX = {"mooney_rivlin_2", "yeoh_3", "arruda_boyce", "ogden_1", "ogden_2", "ogden_3"}


def _uniaxial_nominal(umat, lam):
    """Uniaxial nominal stress of an isochoric felupe material: F = diag(λ, λ^-1/2, λ^-1/2), the
    lateral directions stress-free, so P = (P11 λ1 - P33 λ3) / λ1. [MPa]"""
    l = np.stack(principal_stretches("uniaxial", lam))
    F = np.zeros((3, 3, 1, lam.size))
    for a in range(3):
        F[a, a, 0] = l[a]
    P = umat.gradient([F, None])[0][:, :, 0]
    return (P[0, 0] * l[0] - P[2, 2] * l[2]) / l[0]


@pytest.mark.parametrize("name", sorted(MODELS))
def test_exported_felupe_code_runs_and_gives_lssas_stress(tmp_path, name):
    out = tmp_path / f"{name}.py"
    result = CliRunner().invoke(
        cli,
        [
            "fit-material",
            str(TRELOAR),
            "--case",
            "uniaxial",
            "--model",
            name,
            "--format",
            "json",
            "--export",
            "felupe",
            "--export-file",
            str(out),
        ],
    )
    assert result.exit_code == 0, result.output
    name = get_model(name).name  # "yeoh" is yeoh_3
    parameters = json.loads(result.stdout)[name]["parameters"]
    code = out.read_text()
    namespace = {}
    exec(compile(code, str(out), "exec"), namespace)  # noqa: S102 - the file the command wrote
    lam = np.array([1.5, 3.0, 5.0])  # three stretches across Treloar's uniaxial range (1.0-7.6)
    expected = get_model(name).stress("uniaxial", lam, **parameters)
    got = _uniaxial_nominal(namespace["umat"], lam)
    uses_felupes_own = name in TENSORTRAX and tensortrax_models_work()
    # the code holds the constants to the last bit: lssa's own material (its strain energy's
    # derivatives in the principal stretches) gives the closed form to 1e-10, the round-off of
    # Mooney-Rivlin 9's cancelling terms on Treloar's data (7e-11 measured); felupe's tensortrax
    # models differentiate through eigvalsh (Ogden), within 1e-7 of the stress there
    np.testing.assert_allclose(got, expected, rtol=1e-6 if uses_felupes_own else 1e-9, atol=1e-12)
    # the export's own first comment line (the command puts a WARNING above it for a fit it does not trust)
    comments = [
        line for line in code.splitlines() if line.startswith("#") and not line.startswith("# WARNING: the ")
    ]
    if name == "neo_hookean":
        assert "felupe.NeoHooke(" in code and "lssa" not in code.split("import felupe")[1]
    elif uses_felupes_own:
        assert "felupe.constitution.tensortrax.Hyperelastic(" in code and "from lssa" not in code
    elif name in TENSORTRAX:  # felupe's own is broken here: the first comment line says so
        assert comments[0].startswith(
            f"# felupe {felupe_version()}'s own {name} (its tensortrax models) does not import here"
        )
        assert "from lssa.materials import to_felupe" in code
    else:
        assert (
            comments[0]
            == f"# felupe has no built-in {name} model: this code needs lssa (lssa.materials.to_felupe)"
        )


def test_tensortrax_models_work_says_whether_they_import():
    try:
        from felupe.constitution.tensortrax import Hyperelastic  # noqa: F401
        from felupe.constitution.tensortrax.models.hyperelastic import mooney_rivlin  # noqa: F401

        works = True
    except ImportError:  # felupe 12.3: "cannot import name 'no_variation' from 'tensortrax.math'"
        works = False
    assert tensortrax_models_work() is works
