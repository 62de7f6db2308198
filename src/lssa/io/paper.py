"""The paper's published values (package data, each with its source) as tables and experiments.

>>> fig5 = paper_experiments()["fig5"]
>>> fig5.data["force"].tolist()
[112.0, 72.0, 41.0, 19.0, 0.0]

References
----------
M. Abboodi, "Analytical and Experimental Force Analysis of a Soft Linear Pneumatic Actuator",
§2.1, §3.1, §3.2, Table 1.
"""

from __future__ import annotations

import math
import tomllib
from functools import lru_cache
from importlib import resources
from typing import TYPE_CHECKING, Any

import numpy as np

from ..units import STANDARD_GRAVITY, convert, parse, to_internal
from .experiments import REGENERATED, Experiment

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

__all__ = ["paper_values", "paper_experiments", "paper_material_curve"]

_VALUE_KINDS = {"force": "force", "length": "length", "pressure": "pressure"}


@lru_cache(maxsize=1)
def _paper_records() -> tuple[dict[str, Any], ...]:
    text = resources.files("lssa.data").joinpath("paper_values.toml").read_text(encoding="utf-8")
    return tuple(tomllib.loads(text)["value"])


def _magnitude(text: str | None) -> tuple[float, str]:
    """A '<number> <unit>' string as (number, unit), unconverted."""
    if text is None:
        return math.nan, ""
    number, _, unit = str(text).partition(" ")
    return float(number), unit.strip()


def paper_values() -> "pd.DataFrame":
    """Every value the paper publishes about the LSSA, with its source (package data).

    Returns
    -------
    pandas.DataFrame
        Columns ``id``, ``quantity``, ``value`` and ``unit`` (as published), ``kind``
        (constant / measurement / qualitative), ``approximate``, ``test``, ``pressure [kPa]``,
        ``extension [mm]``, ``load [kg]``, ``low``, ``high``, ``source``.

    Examples
    --------
    >>> values = paper_values().set_index("id")
    >>> row = values.loc["fig6.3.5kg.200kPa"]
    >>> float(row["value"]), row["unit"], float(row["pressure [kPa]"]), float(row["load [kg]"])
    (130.0, 'N', 200.0, 3.5)
    """
    import pandas as pd

    rows = []
    for record in _paper_records():
        value, unit = _magnitude(record.get("value"))
        rows.append(
            {
                "id": record["id"],
                "quantity": record["quantity"],
                "value": value,
                "unit": unit,
                "kind": record["kind"],
                "approximate": bool(record.get("approximate", False)),
                "test": record.get("test", ""),
                "pressure [kPa]": convert(parse(record["pressure"], "pressure"), "pressure", "kPa")
                if "pressure" in record
                else math.nan,
                "extension [mm]": parse(record["extension"], "length") if "extension" in record else math.nan,
                "load [kg]": convert(parse(record["load"], "mass"), "mass", "kg")
                if "load" in record
                else math.nan,
                "low": _magnitude(record.get("low"))[0],
                "high": _magnitude(record.get("high"))[0],
                "source": record["source"],
            }
        )
    return pd.DataFrame(rows)


def paper_experiments() -> dict[str, Experiment]:
    """The measured values of §3 as experiments: ``"fig5"`` and ``"fig6"``.

    ``fig5`` is the prescribed-extension test at 125 kPa (§3.1); ``fig6`` the static-load test's
    quoted points (§3.2: 0 and 1 kg at 200 kPa, 3.5 kg at 0, 60 and 200 kPa). These are the
    numbers of the text, not points read off the figures.
    """
    import pandas as pd

    values = paper_values()
    out = {}
    fig5 = values[
        (values["test"] == "prescribed_extension")
        & (values["kind"] == "measurement")
        & (values["unit"] == "N")
    ]
    out["fig5"] = Experiment(
        "prescribed_extension",
        pd.DataFrame(
            {
                "extension": fig5["extension [mm]"].to_numpy(),
                "pressure": to_internal(fig5["pressure [kPa]"].to_numpy(), "pressure", "kPa"),
                "force": fig5["value"].to_numpy(),
            }
        ),
        {"pressure": "125 kPa", "source": "§3.1"},
        "paper §3.1 (Fig. 5), values quoted in the text",
        "paper, Fig. 5 (§3.1)",
    )
    fig6 = values[(values["test"] == "static_load") & (values["unit"] == "N")]
    out["fig6"] = Experiment(
        "static_load",
        pd.DataFrame(
            {
                "pressure": to_internal(fig6["pressure [kPa]"].to_numpy(), "pressure", "kPa"),
                "load": fig6["load [kg]"].to_numpy() * STANDARD_GRAVITY,
                "force": fig6["value"].to_numpy(),
            }
        ),
        {"source": "§3.2"},
        "paper §3.2 (Fig. 6), values quoted in the text",
        "paper, Fig. 6 (§3.2)",
    )
    return out


def paper_material_curve(max_strain: float = 6.6, points: int = 67) -> Experiment:
    """The uniaxial nominal stress of TPU 85A from Table 1's constants (correct Eq. 1).

    **Regenerated from published constants, not a measurement** (the label says so): the paper's
    measured curve (Fig. 1b) is not published as numbers. Uses the 5-parameter Mooney-Rivlin
    model of :mod:`lssa.materials`, with Eq. 1 corrected (see ``docs/experiments.md``).

    Parameters
    ----------
    max_strain : float
        Largest engineering strain, 6.6 = 660 % as in §2.1. [-]
    points : int
        Number of points from zero strain.
    """
    import pandas as pd

    from .. import materials

    model = materials.get_model("mooney_rivlin_5")
    stretch = np.linspace(1.0, 1.0 + max_strain, points)
    stress = np.asarray(model.stress("uniaxial", stretch, **materials.TPU85A_MR5), dtype=float)
    data = pd.DataFrame({"loadcase": "uniaxial", "stretch": stretch, "nominal stress": stress})
    return Experiment(
        "tensile", data, {"note": REGENERATED}, "Table 1 (Mooney-Rivlin 5)", f"Table 1, {REGENERATED}"
    )
