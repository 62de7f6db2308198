"""Tolerance and sensitivity of one design: printing scatter -> force-curve bands and Sobol indices.

A tolerance spec (TOML; ``examples/tolerance.toml``, ``docs/design.md``) gives the scatter of the
printed part around a design: each design-file value's distribution (``{ sd = ... }`` normal,
``{ tolerance = ... }`` uniform within ± it), and leakage as a loss of pressure (uniform between 0
and ``max``). :func:`tolerance` draws a Monte Carlo sample of printed sleeves, gives the percentile
bands of their force curve Fy(y) at the pressure, and the global sensitivity of three outputs
(blocked force, force at the required extension, extension limit) to each scattered value:
Sobol first-order and total indices with bootstrap confidence intervals
(:func:`scipy.stats.sobol_indices`, Saltelli 2010; :func:`sobol` is validated on the Ishigami
function in the tests).

The force is Eq. 14 with the design's FK(y) held fixed, times ``stiffness.scale``. A wall thickness
changes FK(y) through the FE, which this does not run: a spec that scatters ``fem.wall_thickness``
must say how FK follows it (``stiffness_exponent = k``: FK ∝ (t/t0)^k; 3 for folds in bending,
whose plate stiffness is E t³/12(1-ν²)), and the results say it is that assumption.
"""

from __future__ import annotations

import math
import os
import tomllib
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType

import numpy as np

from ..errors import InputError
from ..model.actuator import Actuator
from ..model.geometry import fold_cosine
from ..units import convert, parse
from .spec import KEYS, DesignSpace, Operating, Parameter

__all__ = [
    "Scatter",
    "ToleranceSpec",
    "SobolIndices",
    "ToleranceResult",
    "read_tolerance",
    "sobol",
    "tolerance",
    "OUTPUTS",
]

#: The scalar outputs whose sensitivity is computed, with their units.
OUTPUTS = ("blocked_force [N]", "force_at_extension [N]", "extension_limit [mm]")


@dataclass(frozen=True)
class Scatter:
    """The scatter of one value of a printed sleeve around its design value.

    Parameters
    ----------
    key : str
        ``table.key`` (:data:`lssa.design.spec.KEYS`), or ``leakage`` (a pressure loss).
    distribution : str
        ``"normal"`` (``width`` its standard deviation) or ``"uniform"`` (``width`` its half-width;
        leakage: between 0 and ``width``).
    width : float
        In the internal unit of the value (mm, rad, MPa for leakage).
    """

    key: str
    distribution: str
    width: float

    def dist(self, mean: float):
        """The frozen scipy.stats distribution of the value around `mean`."""
        from scipy import stats

        if self.key == "leakage":
            return stats.uniform(0.0, self.width)
        if self.distribution == "normal":
            return stats.norm(mean, self.width)
        return stats.uniform(mean - self.width, 2.0 * self.width)


@dataclass(frozen=True)
class ToleranceSpec:
    """A tolerance spec (:func:`read_tolerance`).

    Attributes
    ----------
    scatter : tuple of Scatter
    links : mapping
        ``table.key`` -> the key it follows (as a design space's ``[link]``).
    pressure : float
        P, the supply pressure (leakage takes its loss off it). [MPa]
    extensions : numpy.ndarray
        Where the force curve's bands are given. [mm]
    extension : float
        The required extension (the force there is an output). [mm]
    samples : int
        Monte Carlo samples of the bands.
    sobol_samples : int
        Base samples of the Sobol estimate (a power of 2; ``n (d + 2)`` evaluations).
    percentiles : tuple of float
    seed : int
    stiffness_exponent : float or None
        FK ∝ (t/t0)^k where the wall thickness scatters; None where it does not.
    source : str
    """

    scatter: tuple[Scatter, ...]
    links: Mapping[str, str] = field(default_factory=dict)
    pressure: float = 0.125
    extensions: np.ndarray = field(default_factory=lambda: np.linspace(0.0, 30.0, 31))
    extension: float = 20.0
    samples: int = 4096
    sobol_samples: int = 1024
    percentiles: tuple[float, ...] = (5.0, 50.0, 95.0)
    seed: int = 0
    stiffness_exponent: float | None = None
    source: str = ""

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(s.key for s in self.scatter)


@dataclass(frozen=True)
class SobolIndices:
    """First-order and total Sobol indices of outputs to inputs, with confidence intervals.

    Attributes
    ----------
    inputs : tuple of str
    outputs : tuple of str
    first, total : numpy.ndarray
        ``(outputs, inputs)``: S1 and ST.
    first_interval, total_interval : numpy.ndarray
        ``(2, outputs, inputs)``: low and high ends of the bootstrap intervals.
    confidence : float
        Their confidence level.
    n : int
        Base samples (``n (d + 2)`` evaluations).
    """

    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    first: np.ndarray
    total: np.ndarray
    first_interval: np.ndarray
    total_interval: np.ndarray
    confidence: float
    n: int

    def to_frame(self):
        """One row per output and input: S1, its interval, ST, its interval."""
        import pandas as pd

        rows = []
        for i, out in enumerate(self.outputs):
            for j, name in enumerate(self.inputs):
                rows.append(
                    {
                        "output": out,
                        "input": name,
                        "S1": self.first[i, j],
                        "S1 low": self.first_interval[0, i, j],
                        "S1 high": self.first_interval[1, i, j],
                        "ST": self.total[i, j],
                        "ST low": self.total_interval[0, i, j],
                        "ST high": self.total_interval[1, i, j],
                    }
                )
        return pd.DataFrame(rows)


def sobol(
    func: Callable[[np.ndarray], np.ndarray],
    dists: Sequence,
    n: int,
    *,
    inputs: Sequence[str] | None = None,
    outputs: Sequence[str] | None = None,
    seed: int = 0,
    confidence: float = 0.95,
    resamples: int = 100,
) -> SobolIndices:
    """Sobol indices of ``func`` by :func:`scipy.stats.sobol_indices` (Saltelli 2010), with
    bootstrap intervals.

    Parameters
    ----------
    func : callable
        ``func(x)`` with ``x`` of shape ``(d, n)`` -> outputs of shape ``(s, n)`` (or ``(n,)``).
    dists : sequence
        One frozen scipy.stats distribution an input.
    n : int
        Base samples, a power of 2.
    inputs, outputs : sequence of str, optional
        Names.
    seed : int
    confidence : float
    resamples : int
        Bootstrap resamples.

    Returns
    -------
    SobolIndices
        NaN for an output that does not vary over the sample.

    Raises
    ------
    InputError
        For `n` not a power of 2.
    """
    from scipy import stats

    if isinstance(n, bool) or int(n) != n or n < 2 or int(n) & (int(n) - 1):
        raise InputError(f"sobol_samples = {n!r}: must be a power of 2 (>= 2)")
    import warnings

    # scipy >= 1.15 (lssa's floor) takes the generator as rng. An output that does not vary has no
    # indices: NaN (scipy divides by its variance, 0), and no interval; that is what they say
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        warnings.filterwarnings("ignore", message=".*BCa confidence interval cannot be calculated.*")
        result = stats.sobol_indices(func=func, n=int(n), dists=list(dists), rng=np.random.default_rng(seed))
        boot = result.bootstrap(confidence_level=confidence, n_resamples=resamples)
    first = np.atleast_2d(result.first_order)
    total = np.atleast_2d(result.total_order)
    fi = np.asarray(
        [
            np.atleast_2d(boot.first_order.confidence_interval.low),
            np.atleast_2d(boot.first_order.confidence_interval.high),
        ]
    )
    ti = np.asarray(
        [
            np.atleast_2d(boot.total_order.confidence_interval.low),
            np.atleast_2d(boot.total_order.confidence_interval.high),
        ]
    )
    d = first.shape[1]
    return SobolIndices(
        tuple(inputs) if inputs is not None else tuple(f"x{i + 1}" for i in range(d)),
        tuple(outputs) if outputs is not None else tuple(f"y{i + 1}" for i in range(first.shape[0])),
        first,
        total,
        fi,
        ti,
        confidence,
        int(n),
    )


@dataclass(frozen=True)
class ToleranceResult:
    """Monte Carlo bands of the force curve and the Sobol indices of one design's scatter.

    Attributes
    ----------
    extension : numpy.ndarray
        y. [mm]
    nominal : numpy.ndarray
        Fy(y) of the design as drawn, at the supply pressure. [N]
    percentiles : tuple of float
    band : numpy.ndarray
        ``(percentiles, extensions)``: the percentiles of Fy(y) over the printed sleeves that
        reach y (NaN where fewer than 10 % reach it). [N]
    reach : numpy.ndarray
        The fraction of sleeves whose stroke reaches each y.
    samples : int
        Monte Carlo samples (valid geometry).
    sensitivity : SobolIndices
    stiffness : str
        How FK(y) was had (the assumption every number rests on).
    """

    extension: np.ndarray
    nominal: np.ndarray
    percentiles: tuple[float, ...]
    band: np.ndarray
    reach: np.ndarray
    samples: int
    sensitivity: SobolIndices
    stiffness: str

    def band_frame(self):
        """The bands as a table: extension, nominal force, each percentile, the fraction reaching."""
        import pandas as pd

        columns = {"extension [mm]": self.extension, "nominal force [N]": self.nominal}
        for q, row in zip(self.percentiles, self.band, strict=True):
            columns[f"P{q:g} force [N]"] = row
        columns["reach [-]"] = self.reach
        return pd.DataFrame(columns)

    def plot(self, ax=None):
        """The bands, the nominal curve, returns the axes."""
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots(figsize=(6, 4))
        lo, hi = self.band[0], self.band[-1]
        ax.fill_between(
            self.extension, lo, hi, alpha=0.3, label=f"P{self.percentiles[0]:g}-P{self.percentiles[-1]:g}"
        )
        if len(self.percentiles) > 2:
            ax.plot(
                self.extension,
                self.band[len(self.band) // 2],
                "--",
                label=f"P{self.percentiles[len(self.band) // 2]:g}",
            )
        ax.plot(self.extension, self.nominal, "k-", lw=1, label="as designed")
        ax.axhline(0.0, color="0.6", lw=0.8)
        ax.set_xlabel("extension y [mm]")
        ax.set_ylabel("net force $F_y$ [N]")
        ax.legend()
        return ax


# -- reading a tolerance spec ----------------------------------------------------------------------

_ANALYSIS = (
    "pressure",
    "extensions",
    "extension",
    "samples",
    "sobol_samples",
    "percentiles",
    "seed",
    "stiffness_exponent",
)


def read_tolerance(path: str | os.PathLike) -> ToleranceSpec:
    """Read a tolerance spec (TOML): ``[scatter]``, optional ``[link]``, ``[analysis]``.

    Raises
    ------
    InputError
        One line naming the file, the key and the value.
    """
    path = Path(path)
    where = str(path)
    if not path.is_file():
        raise InputError("no such tolerance spec" if not path.exists() else "not a file", where=where)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8-sig"))
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"cannot read ({exc})", where=where) from None
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"not valid TOML ({exc})", where=where) from None
    for key in data:
        if key not in ("scatter", "link", "analysis"):
            raise InputError(f"unknown table {key!r} (expected one of scatter, link, analysis)", where=where)
    from .spec import _flatten

    raw = dict(data.get("scatter", {}))
    leakage = raw.pop("leakage", None)
    scatter = []
    for key, value in _flatten(
        raw, f"{where}: [scatter]", leaf=lambda v: "sd" in v or "tolerance" in v
    ).items():
        at = f"{where}: [scatter] {key}"
        if not isinstance(value, dict) or len(value) != 1 or next(iter(value)) not in ("sd", "tolerance"):
            raise InputError(
                f"= {value!r}: must be {{ sd = ... }} (normal) or {{ tolerance = ... }} (uniform ±)", where=at
            )
        ((what, width),) = value.items()
        kind = KEYS[key]
        if kind == "count":
            raise InputError("a whole number does not scatter", where=at)
        w = (
            parse(width, kind, where=f"{at}.{what}")
            if not (
                kind == "dimensionless" and isinstance(width, (int, float)) and not isinstance(width, bool)
            )
            else float(width)
        )
        if not (math.isfinite(w) and w > 0):
            raise InputError(f"{what} = {width!r}: must be positive", where=at)
        scatter.append(Scatter(key, "normal" if what == "sd" else "uniform", w))
    if leakage is not None:
        at = f"{where}: [scatter] leakage"
        if not isinstance(leakage, dict) or set(leakage) != {"max"}:
            raise InputError(
                f'= {leakage!r}: must be {{ max = "5 kPa" }} (a pressure loss, uniform from 0)', where=at
            )
        w = parse(leakage["max"], "pressure", where=f"{at}.max")
        if not w > 0:
            raise InputError(f"max = {leakage['max']!r}: must be positive", where=at)
        scatter.append(Scatter("leakage", "uniform", w))
    if not scatter:
        raise InputError("[scatter] names no value", where=where)
    links = {}
    for key, origin in _flatten(data.get("link", {}), f"{where}: [link]").items():
        if not isinstance(origin, str) or origin not in KEYS or KEYS[origin] != KEYS[key]:
            raise InputError(
                f"= {origin!r}: must name a key of the same kind", where=f"{where}: [link] {key}"
            )
        links[key] = origin
    analysis = data.get("analysis", {})
    at = f"{where}: [analysis]"
    for key in analysis:
        if key not in _ANALYSIS:
            raise InputError(f"unknown key {key!r} (expected one of {', '.join(_ANALYSIS)})", where=at)
    values: dict = {}
    if "pressure" in analysis:
        values["pressure"] = parse(analysis["pressure"], "pressure", where=f"{at} pressure")
        if not values["pressure"] > 0:
            raise InputError(f"pressure = {analysis['pressure']!r}: must be positive", where=at)
    if "extension" in analysis:
        values["extension"] = parse(analysis["extension"], "length", where=f"{at} extension")
    if "extensions" in analysis:
        ext = analysis["extensions"]
        if not isinstance(ext, dict) or set(ext) != {"min", "max", "points"}:
            raise InputError(
                f"extensions = {ext!r}: must be {{ min = ..., max = ..., points = N }}", where=at
            )
        lo = parse(ext["min"], "length", where=f"{at} extensions.min")
        hi = parse(ext["max"], "length", where=f"{at} extensions.max")
        pts = ext["points"]
        if isinstance(pts, bool) or not isinstance(pts, int) or pts < 2 or not 0 <= lo < hi:
            raise InputError(f"extensions = {ext!r}: 0 <= min < max and points >= 2", where=at)
        values["extensions"] = np.linspace(lo, hi, pts)
    for key, minimum in (("samples", 10), ("sobol_samples", 2), ("seed", 0)):
        if key in analysis:
            v = analysis[key]
            if isinstance(v, bool) or not isinstance(v, int) or v < minimum:
                raise InputError(f"{key} = {v!r}: must be a whole number >= {minimum}", where=at)
            values[key] = v
    if "sobol_samples" in values and values["sobol_samples"] & (values["sobol_samples"] - 1):
        raise InputError(f"sobol_samples = {values['sobol_samples']}: must be a power of 2", where=at)
    if "percentiles" in analysis:
        q = analysis["percentiles"]
        if (
            not isinstance(q, list)
            or len(q) < 2
            or not all(isinstance(v, (int, float)) and 0 <= v <= 100 for v in q)
            or sorted(q) != q
        ):
            raise InputError(f"percentiles = {q!r}: must be two or more numbers in 0..100, rising", where=at)
        values["percentiles"] = tuple(float(v) for v in q)
    if "stiffness_exponent" in analysis:
        k = analysis["stiffness_exponent"]
        if isinstance(k, bool) or not isinstance(k, (int, float)) or not math.isfinite(k):
            raise InputError(f"stiffness_exponent = {k!r}: must be a number", where=at)
        values["stiffness_exponent"] = float(k)
    spec = ToleranceSpec(tuple(scatter), MappingProxyType(links), source=where, **values)
    if "fem.wall_thickness" in spec.names and spec.stiffness_exponent is None:
        raise InputError(
            "scatters fem.wall_thickness, which changes FK(y) through the FE, not the analytical model: give "
            "[analysis] stiffness_exponent = k (FK ∝ (t/t0)^k; 3 for folds in bending) or leave it out",
            where=f"{where}: [scatter]",
        )
    return spec


# -- the analysis ------------------------------------------------------------------------------------


def _space(actuator: Actuator, spec: ToleranceSpec) -> DesignSpace:
    """A design space over the scattered values (their ranges are only nominal: nothing samples them)."""
    parameters = []
    for s in spec.scatter:
        if s.key == "leakage":
            continue
        parameters.append(Parameter(s.key, KEYS[s.key], -math.inf, math.inf))
    if not parameters:  # leakage alone: a parameter that does not move
        parameters.append(Parameter("stiffness.scale", "dimensionless", 1.0, 1.0 + 1e-9))
    return DesignSpace(
        actuator,
        tuple(parameters),
        links=MappingProxyType(dict(spec.links)),
        operating=Operating(spec.pressure),
        stiffness="fixed",
        source=spec.source,
    )


def _stiffness_note(actuator: Actuator, spec: ToleranceSpec) -> str:
    note = (
        f"FK(y) held fixed: the design's stiffness polynomial ({actuator.stiffness.source or 'its [stiffness]'}) "
        "times stiffness.scale"
    )
    if spec.stiffness_exponent is not None:
        note += (
            f", times (t/t0)^{spec.stiffness_exponent:g} for the wall thickness t (an assumption, not the FE)"
        )
    return note


def tolerance(actuator: Actuator, spec: ToleranceSpec) -> ToleranceResult:
    """Monte Carlo bands of Fy(y) and Sobol indices of `actuator` under the scatter of `spec`.

    Parameters
    ----------
    actuator : Actuator
        One design (its values are the means of the scatter).
    spec : ToleranceSpec

    Returns
    -------
    ToleranceResult

    Raises
    ------
    InputError
        For an array of designs, or a scattered value the design does not hold.
    """
    if actuator.geometry.shape:
        raise InputError("tolerance is of one design, not an array of designs")
    space = _space(actuator, spec)
    means = []
    for s in spec.scatter:
        if s.key == "leakage":
            means.append(0.0)
            continue
        value = space.base_value(s.key)
        if value is None:
            raise InputError(f"scatters {s.key}, which the design does not give", where=spec.source)
        means.append(float(value))
    dists = [s.dist(m) for s, m in zip(spec.scatter, means, strict=True)]
    t0 = space.base_value("fem.wall_thickness")
    c = np.asarray(actuator.stiffness.coefficients, dtype=float)
    y = np.asarray(spec.extensions, dtype=float)
    ye = spec.extension

    def split(x):
        """Sample columns (n, d) -> the designs, the pressure each sees, the stiffness factor."""
        x = np.asarray(x, dtype=float)
        leak = np.zeros(x.shape[0])
        geometry_columns = []
        for j, s in enumerate(spec.scatter):
            if s.key == "leakage":
                leak = x[:, j]
            else:
                geometry_columns.append(x[:, j])
        if not geometry_columns:
            geometry_columns.append(np.ones(x.shape[0]))
        designs = space.designs(np.column_stack(geometry_columns))
        scale = designs.column("stiffness.scale").copy()
        if spec.stiffness_exponent is not None and t0:
            scale = scale * (designs.column("fem.wall_thickness") / t0) ** spec.stiffness_exponent
        return designs, spec.pressure - leak, scale

    def force(designs, p, scale, extensions):
        col = designs.column
        theta0, s_, n_ = col("geometry.fold_angle"), col("geometry.fold_length"), col("geometry.fold_walls")
        a1 = np.pi * (col("geometry.cap_outer_radius") ** 2 - col("geometry.cap_inner_radius") ** 2)
        ring = 2 * np.pi * s_ * (col("geometry.outer_wall_radius") - col("geometry.inner_wall_radius"))
        with np.errstate(invalid="ignore"):
            cos = fold_cosine(extensions[None, :], theta0[:, None], s_[:, None], n_[:, None])
            f = (
                p[:, None] * (a1[:, None] + ring[:, None] * cos)
                - scale[:, None] * np.polyval(c, extensions)[None, :]
            )
        f[~designs.valid] = np.nan
        return f

    def outputs(x_dn):
        """(d, n) -> (3, n): blocked force, force at the required extension, extension limit."""
        designs, p, scale = split(np.asarray(x_dn).T)
        f = force(designs, p, scale, np.array([0.0, ye]))
        limit = np.full(len(designs), np.nan)
        ok = designs.valid & (scale > 0) & (p > 0)
        if ok.any():
            geometry = designs.geometry()
            sub = ok[designs.valid]
            eq = Actuator(geometry, actuator.stiffness).extension_limit(
                np.where(sub, p[designs.valid] / np.where(sub, scale[designs.valid], 1.0), 0.0)
            )
            limit[np.flatnonzero(designs.valid)[sub]] = np.asarray(eq.extension)[sub]
        return np.vstack([f[:, 0], f[:, 1], limit])

    # Monte Carlo bands
    rng = np.random.default_rng(spec.seed)
    x = np.column_stack([d.rvs(size=spec.samples, random_state=rng) for d in dists])
    designs, p, scale = split(x)
    curves = force(designs, p, scale, y)[designs.valid]
    reach = np.mean(np.isfinite(curves), axis=0) if len(curves) else np.zeros(y.size)
    with np.errstate(invalid="ignore"), _quiet():
        band = (
            np.nanpercentile(curves, spec.percentiles, axis=0)
            if len(curves)
            else np.full((len(spec.percentiles), y.size), np.nan)
        )
    band[:, reach < 0.1] = np.nan
    with np.errstate(invalid="ignore"):
        nominal = actuator.force(spec.pressure, y).force
    indices = sobol(
        outputs,
        dists,
        spec.sobol_samples,
        inputs=spec.names,
        outputs=OUTPUTS,
        seed=spec.seed,
    )
    return ToleranceResult(
        y,
        np.asarray(nominal, dtype=float),
        spec.percentiles,
        band,
        reach,
        int(len(curves)),
        indices,
        _stiffness_note(actuator, spec),
    )


class _quiet:
    """Silence numpy's 'All-NaN slice' warning (a column no sleeve reaches: NaN, then masked)."""

    def __enter__(self):
        import warnings

        self._ctx = warnings.catch_warnings()
        self._ctx.__enter__()
        warnings.simplefilter("ignore", RuntimeWarning)

    def __exit__(self, *exc):
        return self._ctx.__exit__(*exc)


def shown(key: str, value: float) -> str:
    """A scattered value with its unit, for messages and tables."""
    if key == "leakage":
        return f"{convert(value, 'pressure', 'kPa'):.4g} kPa"
    kind = KEYS[key]
    if kind == "angle":
        return f"{math.degrees(value):.4g} deg"
    return f"{value:.4g} mm" if kind == "length" else f"{value:.4g}"
