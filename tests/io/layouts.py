"""One table of numbers written in each layout instruments use (for tests/io/test_every_command.py).

:func:`write` puts the same numbers (rounded to six decimals, so that every layout holds them exactly)
into lssa's own CSV, a semicolon export with decimal commas, a Bluehill-style export (a units row in
parentheses, thousands separators in quoted cells), a testXpert II German export, a tab-separated log
and a workbook with its data on its second sheet.
"""

from __future__ import annotations

import numpy as np

#: The layouts, and the reader options a command needs for each (the workbook's sheet).
OPTIONS = {
    "lssa": [],
    "semicolon": [],
    "bluehill": [],
    "testxpert": [],
    "tab": [],
    "xlsx": ["--sheet", "Data"],
}

#: Each layout's name of each quantity, and its unit.
NAMES = {
    "lssa": {
        "time": "time [s]",
        "extension": "extension [mm]",
        "force": "force [N]",
        "pressure": "pressure [kPa]",
        "strain": "strain [%]",
        "stress": "nominal stress [MPa]",
    },
    "semicolon": {
        "time": "Time (s)",
        "extension": "Extension (mm)",
        "force": "Load (N)",
        "pressure": "Pressure (kPa)",
        "strain": "Strain (%)",
        "stress": "Stress (MPa)",
    },
    "bluehill": {
        "time": "Time",
        "extension": "Extension",
        "force": "Load",
        "pressure": "Pressure",
        "strain": "Tensile strain (Extension)",
        "stress": "Tensile stress",
    },
    "testxpert": {
        "time": "Prüfzeit",
        "extension": "Standardweg",
        "force": "Standardkraft",
        "pressure": "Druck",
        "strain": "Dehnung",
        "stress": "Spannung",
    },
    "tab": {
        "time": "Time (s)",
        "extension": "Displacement (mm)",
        "force": "Force (N)",
        "pressure": "Pressure (kPa)",
        "strain": "Strain (%)",
        "stress": "Stress (MPa)",
    },
}
NAMES["xlsx"] = NAMES["semicolon"]
UNITS = {"time": "s", "extension": "mm", "force": "N", "pressure": "kPa", "strain": "%", "stress": "MPa"}


def rounded(columns: dict) -> dict:
    """The columns rounded to six decimals: what every layout can hold exactly."""
    return {k: np.round(np.asarray(v, float), 6) for k, v in columns.items()}


def write(layout: str, path, columns: dict, test: str | None = None):
    """Write `columns` (quantity -> values, in :data:`UNITS`; already :func:`rounded`) in `layout`."""
    names = [NAMES[layout][k] for k in columns]
    values = list(zip(*(np.asarray(v, float).tolist() for v in columns.values())))
    fixed = [[f"{x:.6f}" for x in row] for row in values]
    if layout == "lssa":
        lines = [f"# test: {test}"] if test else []
        lines += [",".join(names)] + [",".join(row) for row in fixed]
        path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    elif layout == "semicolon":
        lines = ["Machine;Instron 5569", "Operator;A. N. Other", ""]
        lines += [";".join(names)] + [";".join(c.replace(".", ",") for c in row) for row in fixed]
        path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    elif layout == "bluehill":
        lines = ['"Sample","S-1"', '"Method","lab 12"', ""]
        lines += [",".join(f'"{n}"' for n in names), ",".join(f'"({UNITS[k]})"' for k in columns)]
        lines += [",".join(f'"{x:,.6f}"' for x in row) for row in values]  # thousands separators
        path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    elif layout == "testxpert":
        lines = ["Prüfvorschrift;Hausnorm 7", "Prüfer;Muster", ""]
        lines += [";".join(names), ";".join(UNITS[k] for k in columns)]
        lines += [";".join(c.replace(".", ",") for c in row) for row in fixed]
        path.write_text("\n".join(lines) + "\n", encoding="latin-1")
    elif layout == "tab":
        lines = ["\t".join(names)] + ["\t".join(row) for row in fixed]
        path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    elif layout == "xlsx":
        import pandas as pd

        with pd.ExcelWriter(path) as writer:
            pd.DataFrame([["Report", "lab 12"]]).to_excel(
                writer, sheet_name="Info", header=False, index=False
            )
            pd.DataFrame([names, *values]).to_excel(writer, sheet_name="Data", header=False, index=False)
    else:  # pragma: no cover
        raise ValueError(layout)
    return path


def suffix(layout: str) -> str:
    return {"xlsx": ".xlsx", "testxpert": ".txt", "tab": ".tsv"}.get(layout, ".csv")
