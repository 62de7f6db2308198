"""A material bracket of the FE predictions: the design's wall material and a Drucker-stable one
fitted to the same uniaxial curve.

A uniaxial tensile test fixes one load case of a hyperelastic model; the sleeve's walls are
loaded multiaxially (bent, stretched along the wall and around the hoop: between planar and
equibiaxial tension). Two models that fit the same uniaxial curve can differ there by a factor of
several: Table 1's five-parameter Mooney-Rivlin (MR5) gives a planar nominal stress of 12.0 MPa at
λ = 1.5 and a uniaxial one of 4.16 MPa; a Yeoh model with non-negative constants (Drucker-stable in
every load case) fitted to MR5's own uniaxial curve over 0-100 % strain gives 4.4 MPa planar at the
same stretch. Neither is the right one: the data cannot tell them apart. The bracket solves every FE
case with both and reports the two forces as a band (:class:`MaterialBracket`), so that a
prediction says how much of it rests on the multiaxial response nobody measured.

**The same protocol for both materials.** Where the design's wall thickness was identified from
its stiffness force (its ``[metadata] identified_from``, as the paper design's from Eq. 10), the
stable end's wall is identified again, with that material, from the same force
(:func:`identify_stable_wall`; the fold count and everything else held): each end is then a blind
prediction of its own. Where that identification fails (it does on the paper design: the Yeoh
needs a wall the assumed section cannot hold), the stable end is solved at the design's wall and
the bracket says so (:attr:`MaterialBracket.note`): the band is then the material's share alone.

Examples
--------
>>> from lssa import load_actuator
>>> from lssa.materials import TPU85A
>>> stable = stable_counterpart(TPU85A)
>>> stable.model, bool(stable.drucker_stable("planar", [1.5, 3.0]).all())
('yeoh_3', True)
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from ..units import convert

__all__ = [
    "BRACKET_MODEL",
    "BRACKET_STRAIN_RANGE",
    "IDENTIFICATION_EXTENSION",
    "MaterialBracket",
    "identify_stable_wall",
    "material_bracket",
    "stable_counterpart",
    "wall_was_identified",
]

#: The Drucker-stable model of the bracket: Yeoh (three terms) with non-negative constants; an
#: increasing, convex function of I1 is Drucker-stable in every load case. [-]
BRACKET_MODEL = "yeoh_3"

#: Engineering strains of the uniaxial curve the stable model is fitted to: the range the sleeve's
#: walls reach (the paper design's FE: principal stretches up to about 1.5 at 200 kPa), not the
#: coupon's 660 %, over which no stable Yeoh follows MR5's stiff start. [-]
BRACKET_STRAIN_RANGE = (0.0, 1.0)

#: Extensions at which the stable end's wall is identified from the design's stiffness force
#: (those within its stroke): Fig. 4's test range, 0-40 mm in 5 mm steps, where the paper design's
#: own wall was identified. [mm]
IDENTIFICATION_EXTENSION = tuple(float(v) for v in np.arange(0.0, 40.01, 5.0))


def wall_was_identified(actuator) -> bool:
    """Whether the design's wall thickness was identified from its stiffness force (its
    ``[metadata] identified_from`` names it), so that another material needs its own."""
    return "wall_thickness" in (actuator.metadata.get("identified_from") or {})


def identify_stable_wall(actuator, material, *, settings=None, ties=None, progress=None):
    """The wall thickness with which the FE stiffness case of `material` follows the design's
    stiffness force FK(y) (its ``[stiffness]``, Eq. 10) at :data:`IDENTIFICATION_EXTENSION`, by
    :func:`lssa.fem.identify.fem_calibrate` (the fillet follows the wall; the fold count and all else
    are the design's).

    The fit starts from the design's wall scaled by (μ_design / μ_material)^(1/3), the ratio at
    which a bending wall's stiffness μ t³ is the same. [mm]

    Parameters
    ----------
    actuator : Actuator
    material : lssa.materials.Material
    settings, ties, progress
        As for :func:`~lssa.fem.identify.fem_calibrate`.

    Returns
    -------
    lssa.fem.identify.FemCalibration
        Its ``success`` False (and message why) where the wall is not identified: a fit that did
        not converge, or one that ends on a bound or on a section the FE cannot build.
    """
    from .identify import FREE_PARAMETERS, fem_calibrate
    from .model import fem_material
    from .section import section_settings

    y = np.array([v for v in IDENTIFICATION_EXTENSION if v <= actuator.geometry.stroke])
    base = settings or section_settings(actuator.fem)
    ratio = fem_material(actuator).initial_shear_modulus() / material.initial_shear_modulus()
    lo, hi = FREE_PARAMETERS["wall_thickness"][:2]
    start = min(max(base.wall_thickness * ratio ** (1.0 / 3.0), lo), hi)
    return fem_calibrate(
        actuator,
        y,
        actuator.stiffness.force(y),
        free=("wall_thickness",),
        x0={"wall_thickness": start},
        settings=settings,
        ties=ties,
        material=material,
        progress=progress,
    )


def stable_counterpart(
    material, *, strain_range: tuple[float, float] = BRACKET_STRAIN_RANGE, points: int = 41
):
    """A Drucker-stable :data:`BRACKET_MODEL` fitted to `material`'s own uniaxial curve.

    Parameters
    ----------
    material : lssa.materials.Material
        The wall material (a ``(name, constants)`` pair is converted).
    strain_range : (float, float)
        Engineering strains of the curve fitted. [-]
    points : int
        Points of the curve, equally spaced in strain. [-]

    Returns
    -------
    lssa.materials.Material
        With its constants' source saying what it was fitted to.
    """
    from ..materials import Material, as_material, fit
    from ..materials.models import get_model

    material = as_material(material)
    stretch = 1.0 + np.linspace(strain_range[0], strain_range[1], points)
    result = fit(
        BRACKET_MODEL,
        {"uniaxial": (stretch, material.stress("uniaxial", stretch))},
        bounds={name: (0.0, np.inf) for name in get_model(BRACKET_MODEL).parameter_names},
    )
    return Material(
        BRACKET_MODEL,
        result.parameters,
        source=(
            f"fitted (C_i0 >= 0: Drucker-stable) to the uniaxial curve of {material.model} at "
            f"{100 * strain_range[0]:g}-{100 * strain_range[1]:g} % strain"
        ),
    )


@dataclass(frozen=True)
class MaterialBracket:
    """One FE case solved with two wall materials that fit the same uniaxial curve.

    Attributes
    ----------
    case : str
        The FE case (``"stiffness"``, ``"blocked"``, ``"extension"``).
    labels : tuple of str
        The two materials: the design's, then the Drucker-stable one.
    curves : tuple of FemCurve
        The case with each.
    materials : tuple of lssa.materials.Material
    walls : (float, float)
        The wall thickness each was solved with. [mm]
    identification : lssa.fem.identify.FemCalibration or None
        The stable end's own wall identified from the design's stiffness force
        (:func:`identify_stable_wall`), or None where the design's wall was not identified.
    """

    case: str
    labels: tuple[str, str]
    curves: tuple
    materials: tuple = field(repr=False)
    walls: tuple = (float("nan"), float("nan"))
    identification: object = field(default=None, repr=False)

    @property
    def note(self) -> str:
        """What each end's wall is, in a sentence: the design's for both, re-identified for the
        stable end, or the design's because the stable end's own could not be identified."""
        first, second = (f"{t:.4g} mm" for t in self.walls)
        fit = self.identification
        if fit is None:
            return f"both materials at the same wall ({first}; not identified for the stable end)"
        if fit.success:
            return (
                f"the wall identified for each material from the design's stiffness force: {self.labels[0]} {first}, "
                f"{self.labels[1]} {second} (its FE stiffness force {fit.rmse:.3g} N RMS from the design's over "
                f"{fit.extension.min():g}-{fit.extension.max():g} mm); each end is a prediction of its own"
            )
        return (
            f"the {self.labels[1]}'s own wall could not be identified from the design's stiffness force (best "
            f"{fit.parameters['wall_thickness']:.4g} mm, {fit.rmse:.3g} N RMS: {fit.message}); it is solved at the "
            f"design's wall ({first}), where its stiffness force is not the design's: the band is the material's "
            "share alone, not a blind prediction of the stable end"
        )

    @property
    def complete(self) -> bool:
        """Both curves reached their end."""
        return all(c.complete for c in self.curves)

    @property
    def message(self) -> str:
        return "; ".join(f"{label}: {c.message}" for label, c in zip(self.labels, self.curves))

    def to_frame(self):
        """One row per target point (pandas DataFrame): each material's force, and the band (``low``,
        ``high``, ``width``) where both points are results (trusted), else NaN."""
        import pandas as pd

        a, b = self.curves
        n = max(a.force.size, b.force.size)
        longer = a if a.force.size >= b.force.size else b

        def padded(values, fill):
            out = np.full(n, fill)
            out[: values.size] = values
            return out

        fa, fb = padded(a.force, np.nan), padded(b.force, np.nan)
        ok = padded(a.trusted, False) & padded(b.trusted, False)
        low = np.where(ok, np.fmin(fa, fb), np.nan)
        high = np.where(ok, np.fmax(fa, fb), np.nan)
        return pd.DataFrame(
            {
                "extension [mm]": longer.extension,
                "pressure [kPa]": convert(longer.pressure, "pressure", "kPa"),
                f"force {self.labels[0]} [N]": fa + 0.0,
                f"force {self.labels[1]} [N]": fb + 0.0,
                "band low [N]": low + 0.0,
                "band high [N]": high + 0.0,
                "band width [N]": high - low,
                "both trusted": ok,
            }
        )

    def plot(self, ax=None):
        """Both curves and the band between them. Returns the axes."""
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots(figsize=(6, 4))
        frame = self.to_frame()
        x = frame["pressure [kPa]"] if self.case == "blocked" else frame["extension [mm]"]
        ax.fill_between(
            x, frame["band low [N]"], frame["band high [N]"], color="0.85", label="material bracket"
        )
        for label, curve in zip(self.labels, self.curves):
            curve.plot(ax, label=f"FE, {label}")
        ax.legend(fontsize=8)
        return ax


def material_bracket(
    actuator,
    case: str,
    *,
    pressure: float = 0.0,
    extension: ArrayLike | None = None,
    settings=None,
    ties=None,
    pressure_steps: int | None = None,
    identify: bool | None = None,
    progress: Callable[[int], None] | None = None,
) -> MaterialBracket:
    """Solve an FE case with the design's material and with its Drucker-stable counterpart.

    Parameters
    ----------
    actuator : Actuator
    case : {"stiffness", "blocked", "extension"}
    pressure, extension, settings, ties, pressure_steps, progress
        As for :func:`lssa.fem.model.solve_case`.
    identify : bool, optional
        Identify the stable end's wall from the design's stiffness force first
        (:func:`identify_stable_wall`; about ten FE stiffness runs). Default: where the design's
        own wall was identified (:func:`wall_was_identified`).

    Returns
    -------
    MaterialBracket
    """
    from .model import fem_material, solve_case
    from .section import section_settings

    first = fem_material(actuator)
    second = stable_counterpart(first)
    label = "MR5 (Table 1)" if first.model == "mooney_rivlin_5" else first.model
    base = settings or section_settings(actuator.fem, where=f"{actuator.name or 'design'}: [fem]")
    own, fit = base, None
    if wall_was_identified(actuator) if identify is None else identify:
        fit = identify_stable_wall(actuator, second, settings=base, ties=ties)
        if fit.success:
            t = fit.parameters["wall_thickness"]
            own = base.replace(
                wall_thickness=t, **({"fold_fillet": fit.fillet_ratio * t} if fit.fillet_ratio else {})
            )
    curves = tuple(
        solve_case(
            actuator,
            case,
            pressure=pressure,
            extension=extension,
            settings=s,
            material=m,
            ties=ties,
            progress=progress,
            **({} if pressure_steps is None else {"pressure_steps": pressure_steps}),
        )
        for m, s in ((first, base), (second, own))
    )
    walls = (base.wall_thickness, own.wall_thickness)
    return MaterialBracket(case, (label, "stable Yeoh"), curves, (first, second), walls, fit)
