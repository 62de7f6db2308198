"""The material section: the wall material's model curve, its Drucker-stable ranges, every tensile test."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..blocks import Bullets, Formula, ReportFigure, ReportTable, Section, SectionResult
from ..context import Context
from ..fmt import number
from .names import MODEL_NAMES as _MODEL_NAMES

if TYPE_CHECKING:  # pragma: no cover
    pass


def _design_material_curve(actuator, paper: bool, top: float | None = None):
    import pandas as pd

    from ... import materials
    from ...io.experiments import Experiment

    stretch = np.linspace(1.0, top or 7.6, 67)  # the paper's coupons: to ≈ 660 % (§2.1)
    stress = materials.get_model(actuator.material.model).stress(
        "uniaxial", stretch, **dict(actuator.material.parameters)
    )
    data = pd.DataFrame(
        {"loadcase": "uniaxial", "stretch": stretch, "nominal stress": np.asarray(stress, dtype=float)}
    )
    label = (
        "regenerated from Table 1's constants, not a measurement"
        if paper
        else "regenerated from the design's constants, not a measurement"
    )
    return Experiment("tensile", data, {"note": label}, "design file [material]", label)


def _model_stress(material, case: str, stretch):
    from ... import materials

    return np.asarray(
        materials.get_model(material.model).stress(case, stretch, **dict(material.parameters)), dtype=float
    )


def material_section(ctx: Context) -> SectionResult | None:
    """The wall material (None: the design has no [material] and no tensile test is given)."""
    from ...materials import stable_ranges
    from ..figures import material_figure

    tensile = ctx.of_kind("tensile")
    material = ctx.actuator.material
    if material is None and not tensile:
        return None
    section = Section("Material: TPU 85A (Table 1)" if ctx.paper else "Material", anchor="material")
    curves = []
    record: dict[str, Any] = {}
    if material is not None:
        top = max([float(t.data["stretch"].max()) for t in tensile] or [7.6 if ctx.paper else 3.0])
        curve = _design_material_curve(ctx.actuator, ctx.paper, top)
        curves.append(curve)
        if material.model == "mooney_rivlin_5":
            section.add("The wall material is a five-parameter Mooney-Rivlin solid, incompressible:")
            section.add(
                Formula(
                    "W = C_{10}(I_1 - 3) + C_{01}(I_2 - 3) + C_{20}(I_1 - 3)^2 + C_{11}(I_1 - 3)(I_2 - 3) + C_{02}(I_2 - 3)^2",
                    "Eq. 1, corrected" if ctx.paper else "",
                )
            )
            if ctx.paper:
                section.add(
                    "Eq. 1 of the paper repeats the $C_{10}$ term and writes $C_{02}$ with $(I_1 - 3)^2$; the form above is "
                    "the standard one, and with Table 1's constants it gives a stress consistent with a TPU 85A curve."
                )
        else:
            section.add(
                f"The wall material is the {_MODEL_NAMES.get(material.model, material.model)} model of lssa.materials with the "
                "design's constants (table above)."
            )
        stress = curve.data["nominal stress"].to_numpy()
        strain = float((curve.data["stretch"].iloc[-1] - 1) * 100)
        stable = {
            case: [list(r) for r in stable_ranges(material.model, dict(material.parameters), case)]
            for case in ("uniaxial", "equibiaxial", "planar")
        }
        record.update(
            {
                "model": material.model,
                "parameters [MPa]": dict(material.parameters),
                "label": curve.label,
                "max strain [%]": strain,
                "nominal stress at max strain [MPa]": float(stress[-1]),
                "Drucker-stable stretch ranges (0.1-10)": stable,
            }
        )
        section.add(
            f"The model curve is {curve.label}: at {number(strain)} % strain it gives {number(float(stress[-1]))} MPa."
        )
        items = []
        for case, ranges in stable.items():
            text = ", ".join(f"{number(lo)} to {number(hi)}" for lo, hi in ranges) or "none"
            items.append(f"{case}: stretch {text}")
        flagged = "; the FE section flags such points" if ctx.fem is not False else ""
        section.add(
            Bullets(
                items,
                "Drucker-stable stretch ranges within 0.1–10 (outside them the constants must not be "
                f"trusted{flagged}):",
            )
        )
    if tensile:
        import pandas as pd

        rows = []
        for test in tensile:
            d = test.data
            row = {
                "test": test.label,
                "file": Path(test.source).name,
                "load cases": ", ".join(dict.fromkeys(d["loadcase"])),
                "points": len(d),
                "max strain [%]": float((d["stretch"].max() - 1) * 100),
                "max stress [MPa]": float(d["nominal stress"].max()),
            }
            if material is not None:
                residual = np.concatenate(
                    [
                        _model_stress(material, case, g["stretch"].to_numpy())
                        - g["nominal stress"].to_numpy()
                        for case, g in d.groupby("loadcase", sort=False)
                    ]
                )
                row["model RMSE [MPa]"] = float(np.sqrt(np.mean(residual**2)))
            rows.append(row)
        frame = pd.DataFrame(rows)
        section.add(
            f"{len(tensile)} tensile test{'s' if len(tensile) > 1 else ''} given; each is drawn and listed"
            + (", with the model's RMS stress error at its stretches." if material is not None else ".")
        )
        section.add(ReportTable("Tensile tests.", frame, name="tensile"))
        record["tests"] = frame.to_dict("records")
    what = " and ".join(
        ([("the model curve (line)")] if curves else [])
        + (["every tensile test (markers)"] if tensile else [])
    )
    section.add(
        ReportFigure(
            "material",
            material_figure(curves, tensile),
            title="stress against strain",
            caption=f"Nominal stress against engineering strain: {what}.",
        )
    )
    return SectionResult(section, results={"material": record})
