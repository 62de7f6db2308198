"""The design explorer (``lssa explore DESIGN``): a local browser app over one design.

Sliders for the geometry (the radii, fold length, fold angle and fold count), the wall thickness,
the tie-restraining layers, the pressure and the extension where Fy(P, y) is given; the force curve
(Eq. 14 over the stroke at the chosen pressure), the blocked force, Fy(P, y), the extension limit and
the half-section drawing follow each change; a button writes the design file to the one path the
user gave on the command line.

What the page changes and what it does not
------------------------------------------
Eq. 14 is ``Fy = P (A1 + A2 - A3) - FK(y)``: the sliders of the geometry and the pressure act on it
through the projected areas. Without a stiffness surrogate the stiffness force FK(y) is the
design's polynomial and stays as it is, so the wall thickness and the ties (which act on FK through
the material) change only the design file's ``[fem]`` and ``[ties]`` tables, read by ``lssa fem``;
the page and the written file say so.

With a stiffness surrogate (``--surrogate MODEL.json``, :mod:`lssa.design.surrogate`; see
:func:`open_surrogate`) FK(y) is the surrogate's for the design on the page: a cubic fitted by
least squares to its FK at the sampled extensions (as ``lssa sweep`` takes it), so the sliders of
the model's parameters (e.g. the fold angle, fold length and FE wall thickness) move FK too. The
band is ± 2 standard deviations of the surrogate's FK (``F = P A - FK`` with A exact: the band on F
is the band on FK), over the sampled extensions only; every number says its ± and the page says
when the design is outside the sampled space (outside the model's bounds, far from its samples,
or a value the model does not vary moved away from the starting design's, which its FE samples
held).

Safety (DESIGN.md, "Design at scale")
--------------------------------------
The server binds 127.0.0.1 unless told otherwise. Every value from the page is untrusted: it is
checked against its slider's range and kind (finite, whole where a count) and the design is built
through :class:`~lssa.model.geometry.SleeveGeometry`'s own checks, as a design file's values are;
nothing from the page is evaluated. The page cannot choose where to write: the design file goes to
the path given with ``-o/--output`` only, and a file that existed before the explorer started is replaced
only with ``--overwrite`` (the explorer's own earlier save in the same run is replaced).

The pure part of this module (:func:`controls`, :func:`design_from`, :func:`evaluate`,
:func:`explored_design_toml`, :func:`open_surrogate`) needs neither Panel nor a browser (the
surrogate needs scikit-learn, the ``design`` extra); :func:`build_page` and
:func:`serve` import Panel (the ``explore`` extra) when called.
"""

from __future__ import annotations

import html
import math
import os
import threading
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np

from ..errors import InputError
from ..model.actuator import Actuator
from ..model.geometry import SleeveGeometry
from ..model.limits import TESTED_PRESSURE as _TESTED_PRESSURE
from ..units import convert, parse, to_internal
from .spec import _base_value, fold_gap, wall_gap

__all__ = [
    "Control",
    "controls",
    "design_from",
    "Evaluation",
    "evaluate",
    "Band",
    "PageSurrogate",
    "open_surrogate",
    "BAND_SD",
    "AT_EXTENSION",
    "explored_design_toml",
    "SaveTarget",
    "wall_centre_line",
    "build_page",
    "serve",
    "DEFAULT_PRESSURE",
    "TESTED_PRESSURE",
]

#: The pressure the page opens at: Fig. 5's 125 kPa. [MPa]
DEFAULT_PRESSURE = 0.125
#: The highest pressure of the paper's tests (Fig. 6: 0-200 kPa); above it the page says so, as the
#: CLI warns (the one value, lssa.model.limits.TESTED_PRESSURE). [MPa]
TESTED_PRESSURE = _TESTED_PRESSURE
#: The FE's wall thickness where the design's [fem] table has none (lssa.fem.section's default). [mm]
FE_DEFAULT_WALL = 0.5
#: Where the page gives Fy(P, y) when it opens (or the stroke, if shorter). [mm]
AT_EXTENSION = 20.0
#: The band's half-width in the surrogate's predictive standard deviations (the page's ±).
BAND_SD = 2.0
#: A tie strip's defaults where the design has no [ties] table (lssa.fem.ties' defaults).
TIE_DEFAULTS = MappingProxyType({"levels": "all", "thickness": 0.5, "width": 2.0, "count": 8})

_SYMBOLS = {
    "cap_outer_radius": "R₁ₒ cap outer radius",
    "cap_inner_radius": "R₁ᵢ cap inner radius",
    "outer_wall_radius": "R₂ᵢ outer wall radius",
    "inner_wall_radius": "R₃ᵢ inner wall radius",
    "fold_length": "S fold length",
    "fold_angle": "θ₀ fold angle at rest",
    "fold_walls": "n fold walls",
}


@dataclass(frozen=True)
class Control:
    """One slider of the page: a design value as the page shows it, in `unit`.

    Parameters
    ----------
    key : str
        ``"geometry.<field>"``, ``"fem.wall_thickness"``, ``"ties.<key>"`` or ``"pressure"``.
    label : str
        What the page calls it, without the unit.
    unit : str
        The unit the slider shows (``mm``, ``deg``, ``kPa``, ``-`` for a count).
    kind : str
        The quantity's kind for :mod:`lssa.units` (``length``, ``angle``, ``pressure``, ``count``).
    start, end, step, value : float
        The slider's range, step and initial value. [`unit`]
    """

    key: str
    label: str
    unit: str
    kind: str
    start: float
    end: float
    step: float
    value: float

    @property
    def title(self) -> str:
        """The slider's label with its unit: ``"S fold length [mm]"``."""
        return f"{self.label} [{self.unit}]"

    def check(self, value: Any) -> float:
        """`value` from the page as a float (int for a count), or InputError naming this control.

        A value from the page is untrusted: it must be a finite number (not a string, not a
        boolean) inside ``[start, end]``, and whole for a count.
        """
        where = f"page: {self.title}"
        if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
            raise InputError(f"{value!r}: must be a number", where=where)
        number = float(value)
        if not math.isfinite(number):
            raise InputError(f"{number}: must be finite", where=where)
        slack = 1e-9 * max(abs(self.start), abs(self.end), 1.0)
        if not self.start - slack <= number <= self.end + slack:
            raise InputError(
                f"{number:g}: must be in [{self.start:g}, {self.end:g}] {self.unit}", where=where
            )
        if self.kind == "count":
            if number != round(number):
                raise InputError(f"{number:g}: must be a whole number", where=where)
            return int(round(number))
        return number

    def internal(self, value: float) -> float:
        """A checked display value in lssa's internal unit (mm, rad, MPa; a count as it is)."""
        return value if self.kind == "count" else float(to_internal(value, self.kind, self.unit))


def _length_control(key: str, label: str, value: float, *, lowest: float | None = None) -> Control:
    # a quarter to twice the design's value, in 0.01 mm steps (from a start on that grid, so that
    # the design's own value, given to 0.01 mm or finer, is where the slider opens)
    start = max(round(value / 4, 2), 0.01) if lowest is None else lowest
    return Control(key, label, "mm", "length", start, round(max(2 * value, start + 1.0), 2), 0.01, value)


def _fem_length(table: Mapping, key: str, default: float, where: str) -> float:
    raw = table.get(key)
    return default if raw is None else parse(raw, "length", where=f"{where} {key}")


def controls(actuator: Actuator, pressure: float = DEFAULT_PRESSURE) -> tuple[Control, ...]:
    """The page's sliders for `actuator`, opening at its values and at `pressure` [MPa].

    Ranges: each length from a quarter of the design's value to twice it (the cap's inner radius
    from 0), the fold angle 0-85 deg, the fold count 1 to twice the design's, the pressure 0-300 kPa
    (the paper tested 0-200 kPa), a tie strip's count 1-32.

    Examples
    --------
    >>> from lssa import Actuator, SleeveGeometry, StiffnessPolynomial
    >>> sleeve = Actuator(SleeveGeometry(25.0, 20.0, 25.0, 20.0, 8.0, 0.0, 5), StiffnessPolynomial((2.0, 0.0)))
    >>> [c.title for c in controls(sleeve)][4:8]
    ['S fold length [mm]', 'θ₀ fold angle at rest [deg]', 'n fold walls [-]', 'wall thickness [mm]']
    """
    g = actuator.geometry
    if g.shape:
        raise InputError(f"the explorer shows one design, not an array of {g.size}")
    out = []
    for name in (
        "cap_outer_radius",
        "cap_inner_radius",
        "outer_wall_radius",
        "inner_wall_radius",
        "fold_length",
    ):
        value = round(getattr(g, name), 6)
        lowest = 0.0 if name == "cap_inner_radius" else None
        out.append(_length_control(f"geometry.{name}", _SYMBOLS[name], value, lowest=lowest))
    angle = round(math.degrees(g.fold_angle), 6)
    out.append(Control("geometry.fold_angle", _SYMBOLS["fold_angle"], "deg", "angle", 0.0, 85.0, 0.1, angle))
    n = g.fold_walls
    out.append(Control("geometry.fold_walls", _SYMBOLS["fold_walls"], "-", "count", 1, max(2 * n, 4), 1, n))
    fem = dict(actuator.fem or {})
    wall = _fem_length(fem, "wall_thickness", FE_DEFAULT_WALL, "[fem]")
    out.append(
        Control("fem.wall_thickness", "wall thickness", "mm", "length", 0.1, 3.0, 0.01, round(wall, 4))
    )
    ties = dict(actuator.ties or {})
    count = ties.get("count", TIE_DEFAULTS["count"])
    if isinstance(count, bool) or not isinstance(count, int):
        raise InputError(f"count = {count!r}: must be a whole number", where="[ties]")
    out.append(Control("ties.count", "tie strips per level", "-", "count", 1, max(32, count), 1, count))
    thickness = _fem_length(ties, "thickness", TIE_DEFAULTS["thickness"], "[ties]")
    out.append(Control("ties.thickness", "tie strip thickness", "mm", "length", 0.1, 3.0, 0.01, thickness))
    width = _fem_length(ties, "width", TIE_DEFAULTS["width"], "[ties]")
    out.append(Control("ties.width", "tie strip width", "mm", "length", 0.2, 10.0, 0.01, width))
    kpa = round(float(convert(pressure, "pressure", "kPa")), 6)
    if not 0.0 <= kpa <= 300.0:
        raise InputError(f"{kpa:g} kPa: must be in [0, 300] kPa", where="--pressure")
    out.append(Control("pressure", "pressure P", "kPa", "pressure", 0.0, 300.0, 1.0, kpa))
    # where the page gives Fy(P, y): 20 mm (Fig. 5's middle; the surrogate's spec's operating
    # extension) or the stroke if shorter, on a range to twice the design's stroke
    at = round(min(AT_EXTENSION, g.stroke), 2)
    out.append(
        Control(
            "extension",
            "extension y of Fy(P, y)",
            "mm",
            "length",
            0.0,
            max(round(2 * g.stroke, 2), 1.0),
            0.01,
            at,
        )
    )
    return tuple(out)


def design_from(
    actuator: Actuator, controls_: tuple[Control, ...], values: Mapping[str, Any], *, ties: bool
) -> tuple[Actuator, float]:
    """The design the page shows, and its pressure [MPa], from the sliders' `values`.

    Parameters
    ----------
    actuator : Actuator
        The design the explorer started from (its stiffness, material, [fem] and [ties] kept).
    controls_ : tuple of Control
        :func:`controls` of that design.
    values : mapping
        Control key -> the value from the page, in the control's unit. Missing keys keep the
        control's initial value; unknown keys are refused.
    ties : bool
        Whether the design has tie-restraining layers (the page's check box).

    The ``extension`` slider (where the page gives Fy) is checked like the others; it is not part
    of the design.

    Raises
    ------
    InputError
        A value that is not a finite number in its slider's range (naming the slider and the
        value), or a geometry that :class:`SleeveGeometry` refuses (e.g. R₃ᵢ >= R₂ᵢ).
    """
    by_key = {c.key: c for c in controls_}
    for key in values:
        if key not in by_key:
            raise InputError(f"unknown control {str(key)[:40]!r}", where="page")
    checked = {c.key: c.internal(c.check(values.get(c.key, c.value))) for c in controls_}
    geometry = SleeveGeometry(
        **{k.split(".", 1)[1]: v for k, v in checked.items() if k.startswith("geometry.")}
    )
    fem = dict(actuator.fem or {})
    fem["wall_thickness"] = f"{checked['fem.wall_thickness']:.6g} mm"
    tie_table: dict[str, Any] | None = None
    if ties:
        tie_table = dict(actuator.ties or {"levels": TIE_DEFAULTS["levels"]})
        if tie_table.get("levels") == "none":
            tie_table["levels"] = "all"
        tie_table.pop("stiffness", None)  # the strips' size and count set the ring stiffness now
        tie_table["count"] = checked["ties.count"]
        tie_table["thickness"] = f"{checked['ties.thickness']:.6g} mm"
        tie_table["width"] = f"{checked['ties.width']:.6g} mm"
    design = Actuator(
        geometry,
        actuator.stiffness,
        actuator.material,
        actuator.name,
        actuator.metadata,
        MappingProxyType(fem),
        None if tie_table is None else MappingProxyType(tie_table),
        actuator.pneumatics,
    )
    return design, checked["pressure"]


@dataclass(frozen=True)
class PageSurrogate:
    """A stiffness surrogate on the page (:func:`open_surrogate`).

    Attributes
    ----------
    model : lssa.design.surrogate.Surrogate
    path : str
        Its model file, as given.
    start : Actuator
        The design the explorer started from: the values the model does not vary are taken to be
        the ones its FE samples held, so a design whose other values moved away from them is
        outside the sampled space.
    """

    model: Any
    path: str
    start: Actuator

    def x(self, design: Actuator) -> np.ndarray:
        """`design`'s values of the model's parameters (internal units, the model's order); where
        the design has none (a tie value with the ties removed: outside the sampled space), the
        starting design's."""
        values = []
        for key in self.model.parameters:
            value = _base_value(design, key, "the design on the page")
            values.append(float(_base_value(self.start, key, self.path) if value is None else value))
        return np.array([values])


def open_surrogate(path: str | os.PathLike, start: Actuator) -> PageSurrogate:
    """Read a model file of ``lssa surrogate`` (:func:`lssa.design.surrogate.load`) for the page
    over `start`.

    Raises
    ------
    InputError
        One line, naming the file: missing or not a model file (the surrogate's own messages), a
        model of a value the design does not give, or a model of another base design: a value its
        FE samples held (the model's record, :func:`lssa.design.surrogate.held_values`) that the
        starting design does not, or the starting design outside the model's bounds.
    """
    from .spec import KEYS
    from .surrogate import check_held, design_held_values, load

    where = str(path)
    model = load(path)
    for key in model.parameters:
        if key not in KEYS or key.startswith("stiffness."):
            raise InputError(
                f"the surrogate varies {key!r}, which is no design-file value the page holds", where=where
            )
        if _base_value(start, key, where) is None:
            raise InputError(
                f"the surrogate varies {key}, which the starting design does not give", where=where
            )
    page = PageSurrogate(model, where, start)
    prediction = model.predict(page.x(start))
    if not prediction.in_bounds[0]:
        x = page.x(start)[0]
        for key, value, low, high in zip(model.parameters, x, model.low, model.high):
            if not low - 1e-9 * max(abs(low), 1.0) <= value <= high + 1e-9 * max(abs(high), 1.0):
                raise InputError(
                    f"a model of another base design: its {key} spans {_show(key, low)}-{_show(key, high)}, "
                    f"the starting design's is {_show(key, value)} (train one around this design: lssa surrogate)",
                    where=where,
                )
    check_held(model, design_held_values(start, model.parameters), where)
    return page


def _show(key: str, value: float) -> str:
    from .spec import KEYS

    kind = KEYS[key]
    if kind == "angle":
        return f"{math.degrees(value):.4g} deg"
    if kind == "length":
        return f"{value:.4g} mm"
    return f"{value:.4g}"


@dataclass(frozen=True)
class Band:
    """The stiffness surrogate's band on one design's force curve (:func:`evaluate`).

    Attributes
    ----------
    sd : numpy.ndarray
        The surrogate's predictive standard deviation of FK at each of the evaluation's
        extensions (:meth:`lssa.design.surrogate.Prediction.at`: linear between the sampled
        extensions); NaN beyond the largest, where the band is not known. [N]
    lower, upper : numpy.ndarray
        Fy ∓ :data:`BAND_SD` sd (NaN where `sd` is). [N]
    sampled_to : float
        The largest sampled extension. [mm]
    blocked_force_sd, force_at_sd : float
        sd of FK at 0 and at the evaluation's `at` (NaN beyond `sampled_to`). [N]
    extension_limit_range : tuple of float
        Where Fy - 2 sd and Fy + 2 sd fall to 0 (the stroke where one stays positive over it; NaN
        where that is beyond `sampled_to`, not known). [mm]
    extension_limit_pm : float
        The page's ± of y*: the larger side of `extension_limit_range` about y* (NaN where not
        known). [mm]
    inside : bool
        Inside the sampled space (:attr:`Prediction.inside`, and every value the model does not
        vary as the starting design's).
    why : str
        Why not, "" when inside.
    """

    sd: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    sampled_to: float
    blocked_force_sd: float
    force_at_sd: float
    extension_limit_range: tuple[float, float]
    extension_limit_pm: float
    inside: bool
    why: str


def _first_zero(y: np.ndarray, f: np.ndarray) -> float:
    """The first y where `f` (sampled at `y`) falls to 0 or below, linear between samples; the
    last y where `f` stays positive throughout; NaN where `f` turns unknown (NaN) first."""
    below = np.flatnonzero(~(f > 0.0))  # NaN counts: unknown there
    if below.size == 0:
        return float(y[-1])
    i = int(below[0])
    if not np.isfinite(f[i]):
        return math.nan
    if i == 0:
        return float(y[0])
    return float(y[i - 1] + (y[i] - y[i - 1]) * f[i - 1] / (f[i - 1] - f[i]))


def _held_moved(design: Actuator, start: Actuator, varied: tuple[str, ...]) -> list[str]:
    """The page's values other than the model's parameters that differ from the starting design's."""
    now = {c.key: c for c in controls(design)}
    was = {c.key: c for c in controls(start)}
    moved = []
    ties = design.ties is not None and start.ties is not None  # else: "added" or "removed" below
    for key, c in was.items():
        if key in varied or key in ("pressure", "extension") or (key.startswith("ties.") and not ties):
            continue
        if abs(float(now[key].value) - float(c.value)) > 1e-9 * max(abs(float(c.value)), 1.0):
            unit = "" if c.unit == "-" else f" {c.unit}"
            moved.append(f"{c.label} {now[key].value:g}{unit} (its FE samples: {c.value:g}{unit})")
    if (design.ties is None) != (start.ties is None):
        moved.append("tie-restraining layers " + ("added" if design.ties is not None else "removed"))
    return moved


def _with_surrogate(actuator: Actuator, surrogate: PageSurrogate):
    """`actuator` with FK(y) the surrogate's cubic, and the surrogate's prediction for it."""
    from ..model.stiffness import StiffnessPolynomial, fit_stiffness

    prediction = surrogate.model.predict(surrogate.x(actuator))
    # the cubic by least squares through the GP's FK at the sampled extensions: the same cubic as
    # lssa.design.surrogate.polynomials gives lssa sweep and lssa optimize (a test checks it)
    cubic = fit_stiffness(prediction.extension, prediction.mean[0], degree=3).coefficients
    stiffness = StiffnessPolynomial(
        tuple(float(v) for v in cubic),
        source=f"the stiffness surrogate {surrogate.path} (a cubic fitted to its FK at "
        f"{prediction.extension[0]:g}-{prediction.extension[-1]:g} mm)",
    )
    design = Actuator(
        actuator.geometry,
        stiffness,
        actuator.material,
        actuator.name,
        actuator.metadata,
        actuator.fem,
        actuator.ties,
        actuator.pneumatics,
    )
    return design, prediction


@dataclass(frozen=True)
class Evaluation:
    """What the page shows of one design at one pressure (Eq. 14).

    Attributes
    ----------
    pressure : float
        P. [MPa]
    extension : numpy.ndarray
        y over ``[0, stroke]``. [mm]
    force : numpy.ndarray
        Fy(P, y) (Eq. 14). [N]
    pressure_force : numpy.ndarray
        P (A1 + A2 - A3). [N]
    stiffness_force : numpy.ndarray
        FK(y), the design's polynomial. [N]
    blocked_force : float
        Fy(P, 0). [N]
    extension_limit : float
        Where Fy falls to 0 (:func:`lssa.model.solvers.extension_limit`). [mm]
    limited_by : str
        ``"balance"``, ``"rest"``, ``"stroke"`` or ``"failed"`` (see :class:`~lssa.model.solvers.Equilibrium`).
    stroke : float
        The geometric stroke ``n S (1 - sin θ0)``. [mm]
    pressure_area : float
        A1 + A2 - A3 at rest. [mm²]
    wall_thickness : float
        t, the ``[fem]`` wall thickness (the FE's default where the design has none). [mm]
    wall_gap : float
        The two walls' surfaces apart at rest (:func:`lssa.design.spec.wall_gap`, sharp folds);
        negative: they interpenetrate. The gap only grows as the folds open. [mm]
    fold_gap : float
        A wall's own parallel legs' surfaces apart at rest (:func:`lssa.design.spec.fold_gap`). [mm]
    at : float
        Where :attr:`force_at` is. [mm]
    force_at : float
        Fy(P, `at`); NaN beyond the stroke. [N]
    band : Band or None
        The stiffness surrogate's band (None without a surrogate; FK is then the design's own).
    """

    pressure: float
    extension: np.ndarray
    force: np.ndarray
    pressure_force: np.ndarray
    stiffness_force: np.ndarray
    blocked_force: float
    extension_limit: float
    limited_by: str
    stroke: float
    pressure_area: float
    wall_thickness: float
    wall_gap: float
    fold_gap: float
    at: float = math.nan
    force_at: float = math.nan
    band: Band | None = None


def evaluate(
    actuator: Actuator,
    pressure: float,
    *,
    samples: int = 201,
    at: float | None = None,
    surrogate: PageSurrogate | None = None,
) -> Evaluation:
    """Eq. 14 of `actuator` over its stroke at `pressure` [MPa], with its limits.

    Parameters
    ----------
    at : float, optional
        Where to give Fy(P, y) (:attr:`Evaluation.force_at`). [mm]
    surrogate : PageSurrogate, optional
        FK(y) from the stiffness surrogate (a cubic fitted to its FK at the sampled extensions, as
        ``lssa sweep`` takes it) in place of the design's polynomial, with its band
        (:attr:`Evaluation.band`).

    Examples
    --------
    Flat folds (θ0 = 0), FK = 2 N/mm y: at rest A1 + A2 - A3 = π (25² - 20²) + 2π 8 (25 - 20)
    = 958.2 mm², so 0.1 MPa blocks 95.8 N; the stroke is n S = 40 mm.

    >>> from lssa import Actuator, SleeveGeometry, StiffnessPolynomial
    >>> sleeve = Actuator(SleeveGeometry(25.0, 20.0, 25.0, 20.0, 8.0, 0.0, 5), StiffnessPolynomial((2.0, 0.0)))
    >>> e = evaluate(sleeve, 0.1)
    >>> round(e.pressure_area, 1), round(e.blocked_force, 2), e.stroke, e.limited_by
    (958.2, 95.82, 40.0, 'balance')
    """
    prediction = None
    if surrogate is not None:
        actuator, prediction = _with_surrogate(actuator, surrogate)
    g = actuator.geometry
    y = np.linspace(0.0, g.stroke, samples)
    y[-1] = g.stroke
    result = actuator.force(pressure, y)
    area = np.asarray(actuator.pressure_area(y), dtype=float)
    limit = actuator.extension_limit(pressure)
    t = _fem_length(dict(actuator.fem or {}), "wall_thickness", FE_DEFAULT_WALL, "[fem]")
    wall = wall_gap(g.outer_wall_radius, g.inner_wall_radius, g.fold_length, g.fold_angle, t)
    force = np.asarray(result.force, dtype=float)
    at = math.nan if at is None else float(at)
    force_at = float(actuator.force(pressure, at).force) if 0.0 <= at <= g.stroke else math.nan
    extension_limit = float(limit.extension)
    band = None
    if prediction is not None:
        band = _band(y, force, at, extension_limit, prediction, actuator, surrogate)
    return Evaluation(
        pressure=float(pressure),
        extension=y,
        force=force,
        pressure_force=pressure * area,
        stiffness_force=np.asarray(actuator.stiffness.force(y), dtype=float),
        blocked_force=float(actuator.blocked_force(pressure).force),
        extension_limit=extension_limit,
        limited_by=str(limit.limited_by),
        stroke=float(g.stroke),
        pressure_area=float(area[0]),
        wall_thickness=t,
        wall_gap=float(wall),
        fold_gap=float(fold_gap(g.fold_length, g.fold_angle, t)),
        at=at,
        force_at=force_at,
        band=band,
    )


def _band(y, force, at, extension_limit, prediction, design, surrogate) -> Band:
    """The surrogate's band on Fy over `y`, and the ± of the numbers."""

    def sd_at(v: float) -> float:
        return float(prediction.at(v)[1][0]) if math.isfinite(v) else math.nan

    sd = np.array([sd_at(v) for v in y])
    lower, upper = force - BAND_SD * sd, force + BAND_SD * sd
    low, high = _first_zero(y, lower), _first_zero(y, upper)
    pm = max(extension_limit - low, high - extension_limit)
    why = _outside(design, prediction, surrogate)
    return Band(
        sd=sd,
        lower=lower,
        upper=upper,
        sampled_to=float(prediction.extension[-1]),
        blocked_force_sd=sd_at(0.0),
        force_at_sd=sd_at(at),
        extension_limit_range=(low, high),
        extension_limit_pm=float(pm) if math.isfinite(pm) else math.nan,
        inside=not why,
        why=why,
    )


def _outside(design: Actuator, prediction, surrogate: PageSurrogate) -> str:
    """Why `design` is outside the surrogate's sampled space ("" when it is inside)."""
    why = []
    if not prediction.in_bounds[0]:
        x = surrogate.x(design)[0]
        why += [
            f"{k} {_show(k, v)} beyond its sampled {_show(k, lo)}-{_show(k, hi)}"
            for k, v, lo, hi in zip(surrogate.model.parameters, x, surrogate.model.low, surrogate.model.high)
            if not lo - 1e-12 <= v <= hi + 1e-12
        ]
    elif not prediction.inside[0]:
        why.append("farther from its FE samples than their largest gap")
    why += _held_moved(design, surrogate.start, surrogate.model.parameters)
    return "; ".join(why)


def explored_design_toml(
    design: Actuator,
    started_from: str,
    changed: Mapping[str, str],
    *,
    surrogate: PageSurrogate | None = None,
) -> str:
    """The design file text of `design` as the explorer writes it (:func:`lssa.io.design.design_toml`).

    The metadata say where it started and that it was edited (the starting design's statements of
    what was identified or measured no longer hold for changed values, so they are left out); the
    stiffness says that FK was not re-derived for the changed geometry. With `surrogate`, FK(y) is
    the surrogate's for this design (the cubic the page used), and ``[metadata] stiffness_sd`` and
    ``in_sampled_space`` say how far to trust it, as ``lssa optimize``'s design files do.

    Parameters
    ----------
    design : Actuator
    started_from : str
        The design the explorer was started on (a path or a shipped name).
    changed : mapping
        ``"table.key"`` -> ``"was <old value>"`` for each value the page changed.
    """
    from ..io.design import design_toml

    metadata = {
        "name": design.name or "explored",
        "description": f"edited in lssa explore from {started_from}",
        "derived_from": started_from,
    }
    if "source" in design.metadata:
        metadata["source_of_start"] = str(design.metadata["source"])
    if changed:
        metadata["changed"] = "; ".join(f"{key} ({was})" for key, was in changed.items())
    metadata["status"] = (
        "set by hand in lssa explore: not measured, not identified"
        if changed
        else f"unchanged from {started_from}"
    )
    stiffness_note = (
        "FK(y) is the starting design's, NOT re-derived for the changed geometry, wall or ties "
        "(the explorer ran without a stiffness surrogate): run `lssa fem DESIGN --case stiffness`"
    )
    comments = {key: f"set in lssa explore ({was})" for key, was in changed.items()}
    if surrogate is not None:
        design, prediction = _with_surrogate(design, surrogate)
        e = prediction.extension
        why = _outside(design, prediction, surrogate)
        metadata["stiffness_sd"] = (
            f"{prediction.std[0].max():.4g} N (the GP's largest std over {e[0]:g}-{e[-1]:g} mm)"
        )
        metadata["in_sampled_space"] = (
            "yes" if not why else f"NO: outside the surrogate's sampled space ({why})"
        )
        stiffness_note = (
            "FK(y) of this design from the stiffness surrogate, not checked by the FE ([metadata] "
            "stiffness_sd, in_sampled_space): run `lssa fem DESIGN --case stiffness`"
        )
        comments["stiffness.coefficients"] = stiffness_note
    elif changed:
        comments["stiffness.coefficients"] = stiffness_note
    out = Actuator(
        design.geometry,
        design.stiffness,
        design.material,
        design.name,
        MappingProxyType(metadata),
        design.fem,
        design.ties,
        design.pneumatics,
    )
    return design_toml(out, comments=comments)


class SaveTarget:
    """Where the page's button writes: the one path of ``-o/--output``, checked when the explorer starts.

    A file that existed at start is replaced only with `overwrite`; once this explorer has written
    the file, later saves in the same run replace its own file.
    """

    def __init__(self, path: str | os.PathLike | None, *, overwrite: bool = False) -> None:
        from ..io.files import check_writable

        self.path = None if path is None else check_writable(path, overwrite=overwrite)
        self.overwrite = overwrite
        self._written = False
        self._lock = threading.Lock()

    def write(self, text: str) -> Path:
        """Write `text` atomically to the path; InputError when there is none or it may not be replaced."""
        from ..io.files import write_atomic

        if self.path is None:
            raise InputError("no file to write to: start lssa explore with --output PATH")
        with self._lock:
            path = write_atomic(self.path, text, overwrite=self.overwrite or self._written)
            self._written = True
        return path


# -- the page (Panel) ------------------------------------------------------------------------------


def _fmt(value: float, unit: str, digits: int = 4) -> str:
    if not math.isfinite(value):
        return f"— {unit}"
    text = f"{value:.{digits}g}"
    if "e" not in text and "." not in text and abs(value) >= 10 ** (digits - 1):
        text = f"{value:.0f}"
    return f"{text.replace('-', '−')} {unit}"


def _numbers_html(e: Evaluation) -> str:
    kpa = float(convert(e.pressure, "pressure", "kPa"))
    why = {
        "balance": "Fy = 0 inside the stroke",
        "rest": "Fy(P, 0) ≤ 0: the sleeve does not move",
        "stroke": "Fy > 0 over the whole stroke: the folds open fully",
        "failed": "the root finder did not converge",
    }.get(e.limited_by, e.limited_by)
    touching = '<b class="lssa-flag" style="color:#b00020">the walls interpenetrate</b>'
    b = e.band
    unknown = "" if b is None else f"± not known: beyond the surrogate's sampled 0–{b.sampled_to:g} mm"

    def pm(value: float, sd: float, unit: str, note: str) -> tuple[str, str]:
        """The value with its ± 2 sd where there is a surrogate, and its note."""
        if b is None or not math.isfinite(value):
            return _fmt(value, unit), note
        if not math.isfinite(sd):
            return _fmt(value, unit), f"{note}; {unknown}" if note else unknown
        return f"{_fmt(value, '')[:-1]} ± {_fmt(sd, unit, 2)}", note

    at_note = "Eq. 14" if math.isfinite(e.force_at) else "beyond the stroke"
    force_at = pm(e.force_at, BAND_SD * b.force_at_sd if b else math.nan, "N", at_note)
    blocked = pm(e.blocked_force, BAND_SD * b.blocked_force_sd if b else math.nan, "N", "Eq. 14 at y = 0")
    limit = pm(e.extension_limit, b.extension_limit_pm if b else math.nan, "mm", why)
    if b is not None and math.isfinite(b.extension_limit_pm):
        low, high = b.extension_limit_range
        limit = (limit[0], f"{why}; Fy ∓ 2 sd fall to 0 at {_fmt(low, 'mm')} and {_fmt(high, 'mm')}")
    rows = [
        ("pressure", "lssa-pressure", _fmt(kpa, "kPa"), ""),
        ("blocked force Fy(P, 0)", "lssa-blocked-force", *blocked),
        (f"net force Fy(P, y) at y = {_fmt(e.at, 'mm')}", "lssa-force-at", *force_at),
        ("extension limit y*", "lssa-extension-limit", *limit),
        ("geometric stroke n S (1 − sin θ₀)", "lssa-stroke", _fmt(e.stroke, "mm"), ""),
        ("pressure area A₁ + A₂ − A₃ at rest", "lssa-pressure-area", _fmt(e.pressure_area, "mm²"), ""),
        (
            "gap between the walls at rest",
            "lssa-wall-gap",
            _fmt(e.wall_gap, "mm"),
            f"surfaces, sharp folds, t = {_fmt(e.wall_thickness, 'mm')}"
            + (" " + touching if e.wall_gap < 0 else ""),
        ),
        (
            "gap between a wall's own folds at rest",
            "lssa-fold-gap",
            _fmt(e.fold_gap, "mm"),
            touching if e.fold_gap < 0 else "",
        ),
    ]
    body = "".join(
        f'<tr><th style="text-align:left;padding-right:1em">{html.escape(name)}</th>'
        f'<td id="{ident}" style="text-align:right;padding-right:1em">{html.escape(value)}</td>'
        f"<td>{note}</td></tr>"  # the notes are this module's text and numbers, never the page's
        for name, ident, value, note in rows
    )
    warning = (
        f'<p class="lssa-flag">{kpa:.4g} kPa is beyond the 0–200 kPa of the paper\'s tests: the model has '
        "not been compared with measurements there.</p>"
        if e.pressure > TESTED_PRESSURE * (1 + 1e-9)
        else ""
    )
    return f'{_surrogate_html(e)}<table class="lssa-numbers">{body}</table>{warning}'


def _surrogate_html(e: Evaluation) -> str:
    """The line above the numbers: where FK comes from, what ± means, and whether the surrogate
    extrapolates for this design."""
    b = e.band
    if b is None:
        return ""
    text = (
        '<p class="lssa-surrogate">FK(y) from the stiffness surrogate; ± is '
        f"{BAND_SD:g} sd of its FK (the band on the curve likewise, over its sampled 0–{b.sampled_to:g} mm)"
    )
    if b.inside:
        return text + ": inside the sampled space.</p>"
    return (
        text + '.</p><p class="lssa-flag lssa-outside" style="color:#b00020"><b>outside the sampled space: '
        f"the surrogate extrapolates</b> ({html.escape(b.why)})</p>"
    )


def wall_centre_line(
    radius: float, fold_length: float, angle: float, walls: int
) -> tuple[np.ndarray, np.ndarray]:
    """Centre-line points (r, z) of one folded wall from the base up: n segments of length S at θ,
    folding outwards from `radius` (:mod:`lssa.model.geometry`'s kinematics). [mm]

    Examples
    --------
    >>> r, z = wall_centre_line(20.0, 4.0, math.radians(30.0), 2)
    >>> [round(float(v), 4) for v in r], [round(float(v), 4) for v in z]
    ([20.0, 23.4641, 20.0], [0.0, 2.0, 4.0])
    """
    k = np.arange(walls + 1)
    return radius + fold_length * math.cos(angle) * (k % 2), fold_length * math.sin(angle) * k


def _angle_at(g: SleeveGeometry, extension: float) -> float:
    if not math.isfinite(extension):
        return g.fold_angle
    return float(g.fold_angle_at(min(max(extension, 0.0), g.stroke)))


def _draw_section(design: Actuator, e: Evaluation, section, parts, tie_lines, ties: bool) -> None:
    g = design.geometry
    at_limit = _angle_at(g, e.extension_limit)
    for name, radius in (("inner", g.inner_wall_radius), ("outer", g.outer_wall_radius)):
        r, z = wall_centre_line(radius, g.fold_length, g.fold_angle, g.fold_walls)
        section[name].data = {"r": r, "z": z}
        r, z = wall_centre_line(radius, g.fold_length, at_limit, g.fold_walls)
        section[f"{name}_y"].data = {"r": r, "z": z}
    top = g.fold_walls * g.fold_length * math.sin(g.fold_angle)
    plate = 0.04 * max(g.outer_wall_radius, 5.0)
    low = min(g.inner_wall_radius, g.cap_inner_radius)
    high = max(g.outer_wall_radius, g.cap_outer_radius) + g.fold_length * math.cos(g.fold_angle)
    parts.data = {
        "left": [g.cap_inner_radius, low],
        "right": [g.cap_outer_radius, high],
        "bottom": [top, -plate],
        "top": [top + plate, 0.0],
        "color": ["#8c8c8c", "#cccccc"],
    }
    if ties:
        ri, zi = wall_centre_line(g.inner_wall_radius, g.fold_length, g.fold_angle, g.fold_walls)
        ro, zo = wall_centre_line(g.outer_wall_radius, g.fold_length, g.fold_angle, g.fold_walls)
        levels = range(1, g.fold_walls)
        tie_lines.data = {"xs": [[ri[k], ro[k]] for k in levels], "ys": [[zi[k], zo[k]] for k in levels]}
    else:
        tie_lines.data = {"xs": [], "ys": []}


_FRAME = (300, 380)  # the half-section's plot area [px]: ranges set to its aspect, so it is to scale


def _to_scale(g: SleeveGeometry, e: Evaluation) -> tuple[tuple[float, float], tuple[float, float]]:
    """Ranges (r, z) [mm] that hold the section at rest and at the extension limit, to scale."""
    low = min(g.inner_wall_radius, g.cap_inner_radius)
    high = max(g.outer_wall_radius, g.cap_outer_radius) + g.fold_length * math.cos(g.fold_angle)
    tall = g.fold_walls * g.fold_length * math.sin(max(g.fold_angle, _angle_at(g, e.extension_limit)))
    margin = 0.08 * max(high - low, tall, 1.0)
    (r0, r1), (z0, z1) = (low - margin, high + margin), (-margin, tall + margin)
    scale = max((r1 - r0) / _FRAME[0], (z1 - z0) / _FRAME[1])  # mm per pixel, the same on both axes
    rc, zc = (r0 + r1) / 2, (z0 + z1) / 2
    return (rc - scale * _FRAME[0] / 2, rc + scale * _FRAME[0] / 2), (
        zc - scale * _FRAME[1] / 2,
        zc + scale * _FRAME[1] / 2,
    )


def _section_title(g: SleeveGeometry, e: Evaluation) -> str:
    rest = g.fold_walls * g.fold_length * math.sin(g.fold_angle)
    return f"half-section to scale: {_fmt(rest, 'mm')} tall at rest, dashed at y* = {_fmt(e.extension_limit, 'mm')}"


_CAVEAT = (
    "Eq. 14: Fy = P (A₁ + A₂ − A₃) − FK(y). FK(y) is the starting design's stiffness polynomial and "
    "does not follow the sliders: started without a stiffness surrogate (`--surrogate MODEL.json`), "
    "the wall thickness and the ties change only the design file's [fem] and [ties] tables (for "
    "`lssa fem`), and no uncertainty band is drawn."
)


def _surrogate_caveat(surrogate: PageSurrogate) -> str:
    labels = {c.key: c.label for c in controls(surrogate.start)}
    varied = ", ".join(labels.get(k, k) for k in surrogate.model.parameters)
    top = float(surrogate.model.extension[-1])
    return (
        "Eq. 14: Fy = P (A₁ + A₂ − A₃) − FK(y). FK(y) is the stiffness surrogate's "
        f"({html.escape(Path(surrogate.path).name)}, a GP of {surrogate.model.x.shape[0]} FE designs "
        f"over {varied}) for the design on the page: a cubic fitted to its FK at "
        f"{surrogate.model.extension[0]:g}–{top:g} mm, as `lssa sweep` takes it. The shaded band is "
        f"Fy ± {BAND_SD:g} sd of the surrogate's FK (the pressure force is exact), drawn over the "
        f"sampled 0–{top:g} mm only: beyond, FK is the cubic's extrapolation and its uncertainty is "
        "not known. Its FE samples held every other value at the starting design's: moving those "
        "takes the design outside the sampled space, and the page says so. Not checked by the FE: "
        "`lssa fem DESIGN --case stiffness`."
    )


def build_page(
    actuator: Actuator,
    started_from: str,
    target: SaveTarget,
    pressure: float = DEFAULT_PRESSURE,
    surrogate: PageSurrogate | None = None,
):
    """The explorer's page for one browser session (a Panel layout).

    Parameters
    ----------
    actuator : Actuator
        The starting design.
    started_from : str
        Its path or shipped name (shown, and written into the saved file's metadata).
    target : SaveTarget
        Where the button writes.
    pressure : float
        The pressure the page opens at. [MPa]
    surrogate : PageSurrogate, optional
        FK(y) and its band from the stiffness surrogate (:func:`open_surrogate`).
    """
    import panel as pn
    from bokeh.models import ColumnDataSource, Label, Range1d, Span
    from bokeh.plotting import figure as bokeh_figure

    specs = controls(actuator, pressure)
    widgets: dict[str, Any] = {}
    for c in specs:
        cls = pn.widgets.IntSlider if c.kind == "count" else pn.widgets.FloatSlider
        kwargs = {} if c.kind == "count" else {"format": "0[.][0000]"}
        widgets[c.key] = cls(
            name=c.title, start=c.start, end=c.end, step=c.step, value=c.value, width=320, **kwargs
        )
    ties_box = pn.widgets.Checkbox(name="tie-restraining layers", value=actuator.ties is not None)
    status = pn.pane.HTML("", sizing_mode="stretch_width", css_classes=["lssa-status"])
    numbers = pn.pane.HTML("", css_classes=["lssa-numbers-pane"])
    save = pn.widgets.Button(
        name=f"write {target.path.name}" if target.path else "write design file (start with --output PATH)",
        button_type="primary",
        disabled=target.path is None,
    )

    source = ColumnDataSource({"y": [], "force": [], "pressure_force": [], "stiffness_force": []})
    points = ColumnDataSource({"y": [], "force": []})
    band = ColumnDataSource({"y": [], "lower": [], "upper": [], "pm": []})
    plot = bokeh_figure(
        frame_height=300,
        frame_width=400,
        x_axis_label="extension y [mm]",
        y_axis_label="force [N]",
        title="Eq. 14 over the stroke",
        tools="pan,wheel_zoom,box_zoom,reset,save",
    )
    if surrogate is not None:
        plot.varea(
            "y",
            "lower",
            "upper",
            source=band,
            color="#1f5fa8",
            alpha=0.25,
            legend_label=f"Fy ± {BAND_SD:g} sd of FK (surrogate)",
        )
        top = float(surrogate.model.extension[-1])
        plot.add_layout(Span(location=top, dimension="height", line_color="#1f5fa8", line_dash="dotted"))
        plot.add_layout(
            Label(
                x=top,
                y=4,
                y_units="screen",
                x_offset=3,
                text=f"sampled to {top:g} mm",
                text_font_size="8pt",
                text_color="#1f5fa8",
            )
        )
    plot.line("y", "force", source=source, line_width=2.5, color="#1f5fa8", legend_label="net force Fy [N]")
    plot.line(
        "y",
        "pressure_force",
        source=source,
        line_dash="dashed",
        color="#c0392b",
        legend_label="P (A₁ + A₂ − A₃) [N]",
    )
    plot.line(
        "y", "stiffness_force", source=source, line_dash="dotted", color="#555555", legend_label="FK(y) [N]"
    )
    plot.scatter("y", "force", source=points, size=9, color="#1f5fa8")
    spread = None  # the band's half-width on its own scale (a good surrogate's is a line's width above)
    if surrogate is not None:
        spread = bokeh_figure(
            frame_height=110,
            frame_width=400,
            x_range=plot.x_range,
            x_axis_label="extension y [mm]",
            y_axis_label=f"{BAND_SD:g} sd [N]",
            title=f"the band's half-width: {BAND_SD:g} sd of the surrogate's FK",
            tools="pan,wheel_zoom,box_zoom,reset,save",
        )
        spread.line("y", "pm", source=band, line_width=2, color="#1f5fa8")
        spread.add_layout(Span(location=top, dimension="height", line_color="#1f5fa8", line_dash="dotted"))
    plot.add_layout(Span(location=0.0, dimension="width", line_color="#999999", line_width=1))
    plot.add_layout(plot.legend[0], "right")
    section = {
        name: ColumnDataSource({"r": [], "z": []}) for name in ("inner", "outer", "inner_y", "outer_y")
    }
    parts = ColumnDataSource({"left": [], "right": [], "bottom": [], "top": [], "color": []})
    tie_lines = ColumnDataSource({"xs": [], "ys": []})
    drawing = bokeh_figure(
        frame_height=_FRAME[1],
        frame_width=_FRAME[0],
        x_range=Range1d(0.0, 1.0),
        y_range=Range1d(0.0, 1.0),
        x_axis_label="radius r [mm]",
        y_axis_label="height z [mm]",
        title="half-section",
        tools="pan,wheel_zoom,box_zoom,reset,save",
    )
    drawing.quad("left", "right", "top", "bottom", color="color", source=parts, line_width=0)
    drawing.multi_line("xs", "ys", source=tie_lines, line_dash="dotted", color="#2e8b57", line_width=1.5)
    for name, color, label in (
        ("inner", "#1f5fa8", "internal wall R₃ᵢ"),
        ("outer", "#c0392b", "external wall R₂ᵢ"),
    ):
        drawing.line(
            "r", "z", source=section[name], color=color, line_width=2.5, legend_label=f"{label}, at rest"
        )
        drawing.scatter("r", "z", source=section[name], color=color, size=4)
        drawing.line(
            "r",
            "z",
            source=section[f"{name}_y"],
            color=color,
            line_width=1.2,
            alpha=0.45,
            line_dash="dashed",
            legend_label=f"{label}, at the extension limit",
        )
    drawing.add_layout(drawing.legend[0], "right")
    drawing.legend.label_text_font_size = "8pt"

    state: dict[str, Any] = {"design": actuator, "pressure": pressure}

    def values() -> dict[str, Any]:
        return {key: w.value for key, w in widgets.items()}

    def changed_keys(design: Actuator) -> dict[str, str]:
        out = {}
        for c in specs:
            if c.key in ("pressure", "extension") or (c.key.startswith("ties.") and not ties_box.value):
                continue
            now = widgets[c.key].value
            if abs(float(now) - float(c.value)) > 1e-12:
                out[c.key] = f"was {c.value:g} {c.unit}" if c.unit != "-" else f"was {c.value:g}"
        if ties_box.value != (actuator.ties is not None):
            out["ties.levels" if ties_box.value else "ties"] = "added" if ties_box.value else "removed"
        return out

    def update(*_events) -> None:
        try:
            design, p = design_from(actuator, specs, values(), ties=ties_box.value)
            e = evaluate(design, p, at=float(widgets["extension"].value), surrogate=surrogate)
        except InputError as exc:
            status.object = f'<p class="lssa-error" style="color:#b00020">{html.escape(str(exc))}</p>'
            save.disabled = True
            return
        state.update(design=design, pressure=p)
        source.data = {
            "y": e.extension,
            "force": e.force,
            "pressure_force": e.pressure_force,
            "stiffness_force": e.stiffness_force,
        }
        if e.band is not None:
            known = np.isfinite(e.band.sd)  # the band only where the surrogate sampled FK
            band.data = {
                "y": e.extension[known],
                "lower": e.band.lower[known],
                "upper": e.band.upper[known],
                "pm": BAND_SD * e.band.sd[known],
            }
        ys = [0.0] + ([e.extension_limit] if math.isfinite(e.extension_limit) else [])
        points.data = {"y": ys, "force": [e.blocked_force] + ([0.0] if len(ys) > 1 else [])}
        numbers.object = _numbers_html(e)
        status.object = ""
        save.disabled = target.path is None
        _draw_section(design, e, section, parts, tie_lines, ties_box.value)
        drawing.title.text = _section_title(design.geometry, e)
        (x0, x1), (z0, z1) = _to_scale(design.geometry, e)
        drawing.x_range.update(start=x0, end=x1)
        drawing.y_range.update(start=z0, end=z1)

    def on_save(_event) -> None:
        design = state["design"]
        try:
            text = explored_design_toml(design, started_from, changed_keys(design), surrogate=surrogate)
            path = target.write(text)
        except (InputError, OSError) as exc:
            status.object = f'<p class="lssa-error" style="color:#b00020">{html.escape(str(exc))}</p>'
            return
        kpa = float(convert(state["pressure"], "pressure", "kPa"))
        status.object = (
            f'<p class="lssa-saved">wrote {html.escape(str(path))} (the pressure, {kpa:.4g} kPa, is not part '
            "of a design file)</p>"
        )

    for w in widgets.values():
        w.param.watch(update, "value")  # live while dragging: one evaluation is a few ms
    ties_box.param.watch(update, "value")
    save.on_click(on_save)
    update()

    geometry = [widgets[c.key] for c in specs if c.key.startswith("geometry.")]
    ties_widgets = [widgets[c.key] for c in specs if c.key.startswith("ties.")]
    side = pn.Column(
        pn.pane.Markdown("### geometry"),
        *geometry,
        pn.pane.Markdown("### wall and ties" + (" (FE only)" if surrogate is None else "")),
        widgets["fem.wall_thickness"],
        ties_box,
        *ties_widgets,
        pn.pane.Markdown("### load"),
        widgets["pressure"],
        widgets["extension"],
        save,
        width=360,
    )
    main = pn.Column(
        pn.pane.Markdown(f"## lssa explore: {html.escape(Path(started_from).name)}"),
        numbers,
        status,
        pn.pane.Bokeh(plot),
        *([] if spread is None else [pn.pane.Bokeh(spread)]),
        pn.pane.Bokeh(drawing),
        pn.pane.Markdown(_CAVEAT if surrogate is None else _surrogate_caveat(surrogate), width=620),
    )
    return pn.Row(side, main)


def serve(
    actuator: Actuator,
    started_from: str,
    target: SaveTarget,
    *,
    pressure: float = DEFAULT_PRESSURE,
    address: str = "127.0.0.1",
    port: int = 5006,
    show: bool = False,
    surrogate: PageSurrogate | None = None,
) -> None:
    """Serve the explorer at ``http://address:port/`` until interrupted (Ctrl-C).

    Parameters
    ----------
    actuator, started_from, target, pressure
        As :func:`build_page`.
    address : str
        The interface to bind: 127.0.0.1 (this machine only) unless told otherwise.
    port : int
        The TCP port.
    show : bool
        Open the page in the default browser.
    surrogate : PageSurrogate, optional
        As :func:`build_page`.
    """
    import panel as pn

    controls(actuator, pressure)  # bad input refused before the server starts
    origins = [f"{address}:{port}"] + ([f"localhost:{port}"] if address == "127.0.0.1" else [])
    pn.serve(
        {"/": lambda: build_page(actuator, started_from, target, pressure, surrogate)},
        address=address,
        port=port,
        websocket_origin=origins,
        show=show,
        title=f"lssa explore: {started_from}",
        print_url=False,
    )
