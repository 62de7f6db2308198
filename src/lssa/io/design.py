"""Design files (TOML): read into an :class:`~lssa.model.actuator.Actuator`, and written back.

A design file has the tables ``[geometry]`` (keys = the fields of
:class:`~lssa.model.geometry.SleeveGeometry`, values with units as strings), ``[stiffness]``
(``coefficients`` highest power first, with ``extension_unit`` and ``force_unit``), and optional
``[material]`` (``model`` and its constants with units), ``[metadata]`` (free text: source,
print settings, which values are assumed), ``[fem]`` (read by :mod:`lssa.fem`), ``[ties]``
(:mod:`lssa.fem.ties`) and ``[pneumatics]`` (kept as written, read by
:func:`lssa.dynamics.config.read_pneumatics`).

>>> paper = load_actuator("paper")
>>> round(paper.geometry.stroke, 2), paper.stiffness.coefficients[0]
(67.55, 0.00041481)
"""

from __future__ import annotations

import math
import os
import tomllib
from collections.abc import Mapping
from dataclasses import fields
from importlib import resources
from pathlib import Path
from types import MappingProxyType
from typing import Any

from ..errors import InputError
from ..materials.material import Material
from ..model.actuator import Actuator
from ..model.geometry import SleeveGeometry
from ..model.stiffness import StiffnessPolynomial
from ..units import factor, parse

__all__ = ["load_actuator", "shipped_designs", "design_toml"]

_KINDS = {f.name: "length" for f in fields(SleeveGeometry)} | {"fold_angle": "angle", "fold_walls": "count"}
_TABLES = (
    "metadata",
    "geometry",
    "stiffness",
    "material",
    "fem",
    "ties",
    "pneumatics",
)  # [pneumatics]: lssa.dynamics.config


def shipped_designs() -> list[str]:
    """Names of the designs shipped with lssa (``paper``: the paper's actuator)."""
    return sorted(
        p.name[:-5]
        for p in resources.files("lssa.data").iterdir()
        if p.name.endswith(".toml") and "\n[geometry]" in "\n" + p.read_text(encoding="utf-8")
    )


def _resolve(design: str | os.PathLike) -> tuple[str, str]:
    path = Path(design)
    if path.exists():
        if path.is_dir():
            raise InputError("is a directory, not a design file", where=str(path))
        try:
            return str(path), path.read_text(encoding="utf-8-sig")
        except (OSError, UnicodeDecodeError) as exc:
            raise InputError(f"cannot read design file ({exc})", where=str(path)) from None
    name = str(design)
    if name in shipped_designs():
        return f"{name} (shipped)", resources.files("lssa.data").joinpath(f"{name}.toml").read_text(
            encoding="utf-8"
        )
    raise InputError(
        f"no such design file, and no shipped design of that name (shipped: {', '.join(shipped_designs())})",
        where=name,
    )


def load_actuator(design: str | os.PathLike) -> Actuator:
    """Read a design file (TOML), or a shipped design by name, into an :class:`Actuator`.

    Parameters
    ----------
    design : str or path-like
        Path of a TOML design file, or the name of a shipped design (e.g. ``"paper"``).

    Raises
    ------
    InputError
        Naming the file and key for a missing or unknown key, a wrong unit, a non-numeric value,
        or an invalid geometry.
    """
    where, text = _resolve(design)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"not valid TOML ({exc})", where=where) from None
    _check_keys(data, set(_TABLES), where, "table", required=("geometry", "stiffness"))
    for table in _TABLES:
        if table in data and not isinstance(data[table], dict):
            raise InputError(f"[{table}] must be a table", where=where)

    geometry = _read_geometry(data["geometry"], where)
    stiffness = _read_stiffness(data["stiffness"], where)
    material = _read_material(data["material"], where) if "material" in data else None
    metadata = dict(data.get("metadata", {}))
    name = str(metadata.get("name", Path(str(design)).stem))
    ties = MappingProxyType(dict(data["ties"])) if "ties" in data else None
    pneumatics = MappingProxyType(dict(data["pneumatics"])) if "pneumatics" in data else None
    return Actuator(
        geometry,
        stiffness,
        material,
        name,
        MappingProxyType(metadata),
        MappingProxyType(dict(data.get("fem", {}))),
        ties,
        pneumatics,
    )


def _check_keys(table: Mapping, allowed: set[str], where: str, what: str, *, required=()) -> None:
    for key in table:
        if key not in allowed:
            raise InputError(
                f"unknown {what} {key!r} (expected one of {', '.join(sorted(allowed))})", where=where
            )
    for key in required:
        if key not in table:
            raise InputError(f"missing {what} {key!r}", where=where)


def _read_geometry(table: Mapping, where: str) -> SleeveGeometry:
    at = f"{where}: [geometry]"
    _check_keys(table, set(_KINDS), at, "key", required=tuple(_KINDS))
    values: dict[str, float] = {}
    for key, kind in _KINDS.items():
        raw = table[key]
        if kind == "count":
            if isinstance(raw, bool) or not isinstance(raw, int):
                raise InputError(f"{key} = {raw!r}: must be a whole number", where=at)
            values[key] = raw
        else:
            values[key] = parse(raw, kind, where=f"{at} {key}")
    try:
        return SleeveGeometry(**values)
    except InputError as exc:
        raise InputError(str(exc), where=at) from None


def _read_stiffness(table: Mapping, where: str) -> StiffnessPolynomial:
    at = f"{where}: [stiffness]"
    _check_keys(
        table,
        {"coefficients", "extension_unit", "force_unit", "source"},
        at,
        "key",
        required=("coefficients",),
    )
    raw = table["coefficients"]
    if not isinstance(raw, list) or not raw:
        raise InputError(f"coefficients = {raw!r}: must be a list of numbers, highest power first", where=at)
    for i, c in enumerate(raw):
        if isinstance(c, bool) or not isinstance(c, (int, float)) or not math.isfinite(c):
            raise InputError(f"coefficients[{i}] = {c!r}: must be a finite number", where=at)
    length = factor(str(table.get("extension_unit", "mm")), "length", where=f"{at} extension_unit")
    force = factor(str(table.get("force_unit", "N")), "force", where=f"{at} force_unit")
    n = len(raw) - 1
    # F = Σ c_k y_u^k with y_u = y / length: the coefficient of y^k [mm] is c_k force / length^k.
    coefficients = tuple(c * force / length ** (n - i) for i, c in enumerate(raw))
    return StiffnessPolynomial(coefficients, source=str(table.get("source", where)))


def _read_material(table: Mapping, where: str) -> Material:
    from ..materials import get_model

    at = f"{where}: [material]"
    if "model" not in table or not isinstance(table["model"], str):
        raise InputError("missing key 'model' (a material model name such as 'mooney_rivlin_5')", where=at)
    try:
        model = get_model(table["model"])
    except InputError as exc:
        raise InputError(f"model: {exc}", where=at) from None
    expected = tuple(model.parameter_names)
    given = [key for key in table if key not in {"model", "source"}]
    for key in given:
        if key not in expected:
            raise InputError(
                f"unknown constant {key!r} for {model.name} (expected {', '.join(expected)})", where=at
            )
    missing = [key for key in expected if key not in given]
    if missing:
        raise InputError(
            f"missing constant {missing[0]!r} of {model.name} (expected {', '.join(expected)})", where=at
        )
    kinds = {"MPa": "stress", "-": "dimensionless"}
    parameters = {
        key: parse(table[key], kinds[model.parameter_unit(key)], where=f"{at} {key}") for key in expected
    }
    return Material(model, parameters, source=str(table.get("source", "")))


def design_toml(actuator: Actuator, *, comments: Mapping[str, str] | None = None) -> str:
    """The design file text of `actuator` (round-trips through :func:`load_actuator`).

    Parameters
    ----------
    actuator : Actuator
    comments : mapping, optional
        ``"table.key"`` -> a comment written after that value (e.g. a standard error).

    Raises
    ------
    InputError
        For an actuator holding an array of designs (a design file holds one).
    """
    if actuator.geometry.shape:
        raise InputError(
            f"a design file holds one design, not an array of {actuator.geometry.size}; index one first"
        )
    comments = dict(comments or {})

    def line(table: str, key: str, value: str) -> str:
        note = comments.get(f"{table}.{key}")
        return f"{key} = {value}" + (f"  # {note}" if note else "")

    out: list[str] = []
    if actuator.metadata:
        out.append("[metadata]")
        out += [line("metadata", k, _toml_value(v)) for k, v in actuator.metadata.items()]
        out.append("")
    g = actuator.geometry
    out.append("[geometry]")
    for f in fields(SleeveGeometry):
        value = getattr(g, f.name)
        text = (
            str(value)
            if f.name == "fold_walls"
            else f'"{math.degrees(value):.10g} deg"'
            if f.name == "fold_angle"
            else f'"{value:.10g} mm"'
        )
        out.append(line("geometry", f.name, text))
    out += [
        "",
        "[stiffness]",
        line(
            "stiffness",
            "coefficients",
            "[" + ", ".join(f"{c:.10g}" for c in actuator.stiffness.coefficients) + "]",
        ),
    ]
    out += ['extension_unit = "mm"', 'force_unit = "N"']
    if actuator.stiffness.source:
        out.append(f"source = {_toml_value(actuator.stiffness.source)}")
    if actuator.material is not None:
        material = actuator.material
        out += ["", "[material]", f'model = "{material.model}"']
        out += [
            line("material", k, f'"{v:.10g} MPa"' if material.parameter_unit(k) == "MPa" else f"{v:.10g}")
            for k, v in material.parameters.items()
        ]
        if material.source:
            out.append(f"source = {_toml_value(material.source)}")
    if actuator.fem:
        out += ["", "[fem]"] + [line("fem", k, _toml_value(v)) for k, v in actuator.fem.items()]
    if actuator.ties is not None:
        out += ["", "[ties]"] + [line("ties", k, _toml_value(v)) for k, v in actuator.ties.items()]
    if actuator.pneumatics is not None:
        out += ["", "[pneumatics]"] + [
            line("pneumatics", k, _toml_value(v)) for k, v in actuator.pneumatics.items()
        ]
    return "\n".join(out) + "\n"


def _toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    if isinstance(value, Mapping):
        return "{" + ", ".join(f"{k} = {_toml_value(v)}" for k, v in value.items()) + "}"
    text = str(value).replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")
    return f'"{text}"'
