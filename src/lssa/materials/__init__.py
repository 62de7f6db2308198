"""Hyperelastic material characterization: models, load cases, fits, stability, export.

The paper fits its TPU 85A tensile data in ANSYS Workbench and keeps the 5-parameter
Mooney–Rivlin model (Table 1, :data:`TPU85A_MR5`). This package does that job: strain-energy
models with analytic derivatives (:data:`MODELS`, :func:`get_model`), the three homogeneous load
cases, least-squares fits of one or several load cases with standard errors (:func:`fit`,
:func:`fit_models`), Drucker stability (:func:`drucker_stable`, :func:`stability_report`), and
export to ANSYS, Abaqus and felupe (:func:`export`, :func:`to_felupe`). Units: MPa, stretch [-].

>>> from lssa.materials import get_model, stability_report, TPU85A_MR5
>>> print(stability_report("mooney_rivlin_5", TPU85A_MR5))
Drucker stability of mooney_rivlin_5, stretch 0.1 to 10:
  uniaxial     stable 0.6149-10
  equibiaxial  stable 0.1419-1.275
  planar       stable 0.1-0.1512, 0.5766-1.734, 6.612-10
"""

from importlib import import_module

#: Where each public name lives; imported on first use, so that reading a design file (which
#: needs only :class:`Material` and its model) does not import the fits and exports.
_WHERE = {
    **dict.fromkeys(
        ("SOLVERS", "export", "felupe_source", "to_abaqus", "to_ansys", "to_felupe"), "exporters"
    ),
    **dict.fromkeys(
        ("LoadCaseData", "MaterialFit", "ModelComparison", "as_data", "fit", "fit_models"), "fitting"
    ),
    **dict.fromkeys(
        (
            "ASTM_D638_TYPE_IV",
            "LOADCASES",
            "check_loadcase",
            "coupon_to_stretch_stress",
            "principal_stretches",
            "stretch_from_strain",
        ),
        "loadcases",
    ),
    **dict.fromkeys(
        (
            "MODELS",
            "TPU85A_MR5",
            "ArrudaBoyce",
            "Gent",
            "HyperelasticModel",
            "InvariantModel",
            "Ogden",
            "PolynomialModel",
            "get_model",
            "ogden_convert",
        ),
        "models",
    ),
    **dict.fromkeys(("Material", "as_material"), "material"),
    **dict.fromkeys(
        (
            "StabilityReport",
            "drucker_margin",
            "drucker_stable",
            "drucker_stable_at",
            "drucker_tangent",
            "stability_report",
            "stable_ranges",
        ),
        "stability",
    ),
}

__all__ = ["TPU85A", *_WHERE]


def __getattr__(name: str):
    if name == "TPU85A":
        #: Table 1 of the paper as a :class:`Material`: TPU 85A, 5-parameter Mooney-Rivlin [MPa].
        from .material import Material
        from .models import TPU85A_MR5

        value = Material(
            "mooney_rivlin_5", TPU85A_MR5, source="Abboodi, Table 1 (TPU 85A, ANSYS Workbench fit)"
        )
    elif name in _WHERE:
        value = getattr(import_module(f"{__name__}.{_WHERE[name]}"), name)
    else:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    globals()[name] = value  # once
    return value


def __dir__() -> list[str]:
    return sorted(__all__)
