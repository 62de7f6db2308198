"""Identification of a design's unknowns from test data (bounded nonlinear least squares).

:func:`calibrate` identifies a chosen subset of the design's unknowns from prescribed-extension
and static-load tests by bounded nonlinear least squares (:func:`scipy.optimize.least_squares`,
trust-region reflective). The names that can be freed (:func:`parameter_names`):

- the geometry (Fig. 3): ``cap_outer_radius``, ``cap_inner_radius``, ``outer_wall_radius``,
  ``inner_wall_radius``, ``fold_length`` [mm], ``fold_angle`` [rad];
- the stiffness polynomial (Eq. 9): ``k0``, ``k1``, ... the coefficient of y**k [N/mm**k]
  (Eq. 10's d, c, b, a are k0, k1, k2, k3);
- ``stiffness_scale`` [-]: one factor on the whole FK(y) under pressure, the hypothesis that the
  stiffness under pressure is not the one measured at zero pressure (a zero-pressure stiffness
  test among the data is therefore modelled with the unscaled FK);
- ``contact_extension`` [mm]: the static-load test's y_c (:mod:`lssa.model.static_load`).

The parameters are optimised in units of their starting values (one that starts at 0 in units of
the width of its bounds, or of 1 where they are infinite), so that a cubic coefficient of
4e-4 N/mm³ and a radius of 25 mm have steps of the same size; the Jacobian is analytic (the
derivatives of Eqs 6-8 and 14 with the fold kinematics, :func:`_jacobian`). Standard errors come from the Jacobian at the optimum,
``cov = s² (JᵀJ)⁻¹`` with ``s²`` the residual variance on ``N - p`` degrees of freedom, and the
correlation matrix from ``cov``. Each parameter is judged by the one criterion of
:mod:`lssa.identifiability` (:attr:`Calibration.identifiability`), with these scales: a length or
the fold angle, the starting design's value; the coefficient ``k_i``, the range of the measured
forces over the largest measured extension to the power i; ``stiffness_scale``, 1; the contact
extension, the stroke. A :class:`CalibrationWarning` (never silence) says when the data cannot
identify the parameters: fewer points than parameters, a (nearly) singular Jacobian, correlations
above 0.99, a standard error more than 10 times the value and 10 times the scale (not
identifiable), a standard error merely above the value (not significant), or a value on its bound.

The model-free diagnostic of the pressure area and the table of hypotheses are in
:mod:`lssa.identify.diagnostics`.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field, fields
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import InputError
from ..identifiability import CORRELATION_LIMIT, NOT_IDENTIFIABLE, NOT_SIGNIFICANT, Identifiability, assess
from ..model.geometry import SleeveGeometry
from ..model.stiffness import StiffnessPolynomial

if TYPE_CHECKING:  # pragma: no cover
    from ..io.experiments import Experiment
    from ..model.actuator import Actuator
    from .compare import Comparison

__all__ = [
    "CalibrationWarning",
    "parameter_names",
    "Calibration",
    "calibrate",
]

_GEOMETRY = tuple(f.name for f in fields(SleeveGeometry) if f.name != "fold_walls")
_UNITS = {name: "mm" for name in _GEOMETRY} | {
    "fold_angle": "rad",
    "stiffness_scale": "-",
    "contact_extension": "mm",
}
_CORRELATION_LIMIT = CORRELATION_LIMIT  # lssa.identifiability's (c)
_CONDITION_LIMIT = 1e-8
#: Default upper bound of a free length, in units of its starting value: the sleeve stays a sleeve.
_GROWTH = 4.0


class CalibrationWarning(UserWarning):
    """The data do not identify the parameters well (see the message)."""


def parameter_names(actuator: "Actuator") -> list[str]:
    """Names :func:`calibrate` can free for this actuator.

    >>> from lssa import load_actuator
    >>> parameter_names(load_actuator("paper"))[-6:]
    ['k0', 'k1', 'k2', 'k3', 'stiffness_scale', 'contact_extension']
    """
    return [
        *_GEOMETRY,
        *(f"k{k}" for k in range(actuator.stiffness.degree + 1)),
        "stiffness_scale",
        "contact_extension",
    ]


def _unit(name: str) -> str:
    if name in _UNITS:
        return _UNITS[name]
    k = int(name[1:])
    return "N" if k == 0 else "N/mm" if k == 1 else f"N/mm^{k}"


def _get(actuator: "Actuator", name: str, contact_extension: float) -> float:
    if name in _GEOMETRY:
        return float(getattr(actuator.geometry, name))
    if name == "stiffness_scale":
        return 1.0
    if name == "contact_extension":
        return float(contact_extension)
    c = actuator.stiffness.coefficients
    return float(c[len(c) - 1 - int(name[1:])])


def _apply(actuator: "Actuator", values: Mapping[str, float]) -> tuple["Actuator", float]:
    """The actuator with `values` set, and the contact extension (0 if not among them)."""
    geometry = {k: v for k, v in values.items() if k in _GEOMETRY}
    coefficients = _coefficients(actuator, values)
    scale = values.get("stiffness_scale", 1.0)
    changed = actuator.replace(**geometry) if geometry else actuator
    if scale != 1.0 or coefficients != list(actuator.stiffness.coefficients):
        source = actuator.stiffness.source
        if "stiffness_scale" in values:
            source = f"{scale:.6g} x ({source or 'FK'}) (calibrated)"
        elif any(name[0] == "k" and name[1:].isdigit() for name in values):
            source = f"calibrated, starting from {source or 'the design'}"
        changed = changed.replace(
            stiffness=StiffnessPolynomial(tuple(scale * c for c in coefficients), source=source)
        )
    return changed, float(values.get("contact_extension", 0.0))


@dataclass(frozen=True)
class Calibration:
    """Identified parameters with their uncertainty.

    Attributes
    ----------
    actuator : Actuator
        The design with the identified values.
    initial : Actuator
        The design calibration started from.
    names : tuple of str
        The free parameters.
    values, initial_values, standard_errors : dict
        Name -> value in the unit system (:meth:`to_frame` gives units). ``standard_errors`` are
        NaN when the data cannot give them.
    lower, upper : dict
        The bounds used.
    correlation : numpy.ndarray
        Correlation matrix of the parameters, in the order of `names`.
    contact_extension : float
        y_c of the static-load test, identified or as given. [mm]
    rmse : float
        Root-mean-square residual over all points. [N]
    dof : int
        Points minus free parameters.
    warnings : tuple of str
        What the identifiability checks found (also issued as :class:`CalibrationWarning`).
    converged : bool
        True only if :func:`scipy.optimize.least_squares` stopped on a tolerance (its status
        > 0); a fit stopped by the evaluation limit (status 0) is not converged.
    identifiable : bool
        False when the data cannot determine the free parameters: no degrees of freedom left, a
        (nearly) singular Jacobian (the standard errors are NaN then), or a parameter that the one
        criterion of :mod:`lssa.identifiability` finds not identifiable (see `identifiability`
        and `warnings`).
    identifiability : Identifiability
        Each free parameter's verdict: identified, not significant or not identifiable.
    bounded : tuple of str
        The parameters on their bound, or within one standard error of it (their symmetric
        interval is not meaningful; also in `warnings`).
    flags : tuple of (str, tuple of str)
        One per entry of `warnings`, in order: what it says, as a kind (``"not converged"``,
        ``"rejected steps"``, ``"no degrees of freedom"``, ``"not identifiable"``,
        ``"correlated"``, ``"not significant"``, ``"on bound"``, ``"near bound"``), and the
        parameters it names (for a reader that must not parse the warning's text).
    status : int
        ``least_squares``'s status: -1 improper input, 0 the evaluation limit, 1-4 a tolerance met.
    message : str
        ``least_squares``'s message, with what makes the fit untrustworthy if anything does.
    result : scipy.optimize.OptimizeResult
        The optimizer's own result.

    :meth:`design_toml` refuses to write a design file from a fit that is not converged or not
    identifiable unless told ``accept_unconverged=True``, and then marks it inside the file.
    """

    actuator: "Actuator" = field(repr=False)
    initial: "Actuator" = field(repr=False)
    names: tuple[str, ...]
    values: dict[str, float]
    initial_values: dict[str, float] = field(repr=False)
    standard_errors: dict[str, float]
    lower: dict[str, float] = field(repr=False)
    upper: dict[str, float] = field(repr=False)
    correlation: np.ndarray = field(repr=False)
    contact_extension: float
    rmse: float
    dof: int
    experiments: tuple["Experiment", ...] = field(repr=False, default=())
    warnings: tuple[str, ...] = ()
    result: Any = field(repr=False, default=None)
    converged: bool = True
    identifiable: bool = True
    status: int = 1
    message: str = ""
    identifiability: Identifiability | None = field(repr=False, default=None)
    bounded: tuple[str, ...] = ()
    flags: tuple[tuple[str, tuple[str, ...]], ...] = ()

    @property
    def success(self) -> bool:
        """True if converged and identifiable: the values may be quoted as a result."""
        return self.converged and self.identifiable

    @property
    def parameters(self) -> dict[str, float]:
        """The identified values, keyed like :func:`calibrate`'s `free` names."""
        return dict(self.values)

    def comparisons(self) -> list["Comparison"]:
        """Each experiment against the calibrated model."""
        from .compare import compare

        return [
            compare(
                e,
                _for_test(self.actuator, self.initial, self.values, e.kind),
                contact_extension=self.contact_extension,
                model="calibrated",
            )
            for e in self.experiments
        ]

    def to_frame(self):
        """Parameter, unit, initial value, identified value, standard error, bounds, and the verdict
        of :mod:`lssa.identifiability` (identified, not significant, not identifiable) (pandas)."""
        import pandas as pd

        verdicts = self.identifiability.verdicts if self.identifiability is not None else {}
        return pd.DataFrame(
            {
                "parameter": list(self.names),
                "unit": [_unit(n) for n in self.names],
                "initial": [self.initial_values[n] for n in self.names],
                "value": [self.values[n] for n in self.names],
                "standard error": [self.standard_errors[n] for n in self.names],
                "lower": [self.lower[n] for n in self.names],
                "upper": [self.upper[n] for n in self.names],
                "identifiability": [verdicts.get(n, "") for n in self.names],
            }
        )

    def correlation_frame(self):
        """The correlation matrix as a labelled pandas DataFrame."""
        import pandas as pd

        return pd.DataFrame(self.correlation, index=list(self.names), columns=list(self.names))

    def design_toml(self, *, accept_unconverged: bool = False) -> str:
        """A design file of the calibrated actuator, each identified value with its standard error.

        Parameters
        ----------
        accept_unconverged : bool
            Write it even if the fit did not converge or is not identifiable. The file then says
            so: ``calibration_status`` in ``[metadata]`` (``"NOT CONVERGED"``, ``"NOT
            IDENTIFIABLE"``) and the reason in ``calibration``.

        Raises
        ------
        InputError
            For a fit that is not converged or not identifiable, unless `accept_unconverged`.
        """
        from ..io.design import design_toml

        problems = ([] if self.converged else [f"did not converge ({self.message})"]) + (
            [] if self.identifiable else ["is not identifiable from these data"]
        )
        if problems and not accept_unconverged:
            raise InputError(
                f"the calibration {' and '.join(problems)}; no design file written "
                "(accept_unconverged=True, or --accept-unconverged, writes it marked as such)",
                where="calibrate",
            )

        comments = {}
        for name in self.names:
            se = self.standard_errors[name]
            text = (
                "n/a"
                if not math.isfinite(se)
                else f"{math.degrees(se):.3g} deg"
                if name == "fold_angle"
                else f"{se:.3g} {_unit(name)}"
            )
            note = f"calibrated, ± {text} (1 s.e.), RMSE {self.rmse:.3g} N on {self.dof + len(self.names)} points"
            if name in _GEOMETRY:
                comments[f"geometry.{name}"] = note
            elif name == "contact_extension":
                continue
            else:
                comments["stiffness.coefficients"] = (
                    comments.get("stiffness.coefficients", "calibrated:") + f" {name} ± {text};"
                )
        metadata = dict(self.actuator.metadata)
        verdict = " and ".join(
            t
            for ok, t in ((self.converged, "NOT CONVERGED"), (self.identifiable, "NOT IDENTIFIABLE"))
            if not ok
        )
        metadata["calibration_status"] = verdict or "converged"
        flagged = (
            set(self.identifiability.not_identifiable)
            if self.identifiability is not None
            else set(self.names)
        )
        insignificant = (
            set(self.identifiability.not_significant) if self.identifiability is not None else set()
        )
        marks: dict[str, list[str]] = {}
        for name in (
            self.names
        ):  # each value says what it is not: not converged, not identifiable (lssa.identifiability)
            key = (
                f"geometry.{name}"
                if name in _GEOMETRY
                else "stiffness.coefficients"
                if name not in ("contact_extension",)
                else None
            )
            own = [
                t
                for ok, t in (
                    (self.converged, "NOT CONVERGED"),
                    (self.identifiable or name not in flagged, "NOT IDENTIFIABLE"),
                )
                if not ok
            ] or (["not significant"] if name in insignificant else [])
            if key and own:
                marks.setdefault(key, [])
                marks[key] += [t for t in own if t not in marks[key]]
        for key, own in marks.items():
            comments[key] = f"{' and '.join(own)}: " + comments.get(key, "")
        metadata["calibration"] = (
            f"lssa calibrate: free {', '.join(self.names)}; RMSE {self.rmse:.4g} N"
            + (
                f"; static-load contact_extension {self.contact_extension:.4g} mm"
                if "contact_extension" in self.names
                else ""
            )
            + ("; WARNINGS: " + " | ".join(self.warnings) if self.warnings else "")
            + (f"; {verdict}: {self.message}" if verdict else "")
        )
        return design_toml(self.actuator.replace(metadata=metadata), comments=comments)

    def plot(self, ax=None):
        """Residuals before and after calibration, per point. Returns the axes."""
        from .compare import compare

        if ax is None:
            import matplotlib.pyplot as plt

            _, ax = plt.subplots(figsize=(6, 4))
        y_c = self.initial_values.get("contact_extension", self.contact_extension)  # the start, or as given
        before = np.concatenate(
            [compare(e, self.initial, contact_extension=y_c).residuals for e in self.experiments]
        )
        after = np.concatenate([c.residuals for c in self.comparisons()])
        index = np.arange(before.size)
        ax.bar(index - 0.2, before, 0.4, label="initial design")
        ax.bar(index + 0.2, after, 0.4, label=f"calibrated (RMSE {self.rmse:.1f} N)")
        ax.axhline(0.0, color="0.5", lw=0.8)
        ax.set_xlabel("data point")
        ax.set_ylabel("predicted - measured [N]")
        ax.legend(fontsize=8)
        return ax


def _parse_free(free: Iterable[str] | str, actuator: "Actuator") -> tuple[str, ...]:
    if isinstance(free, str):
        free = [n.strip() for n in free.split(",") if n.strip()]
    names = tuple(free)
    allowed = parameter_names(actuator)
    if not names:
        raise InputError(f"no free parameters; choose from {', '.join(allowed)}")
    for name in names:
        if name not in allowed:
            raise InputError(f"unknown parameter {name!r}; choose from {', '.join(allowed)}")
    if len(set(names)) != len(names):
        raise InputError(f"a parameter is named twice in {', '.join(names)}")
    return names


def _area_derivatives(y: np.ndarray, g: SleeveGeometry) -> dict[str, np.ndarray]:
    """d(A1 + A2 - A3)/d(name) at extensions `y` (Eqs 6-8 with sin θ = sin θ0 + y/(nS)). [mm]

    With A = π (R1o² - R1i²) + 2π S cos θ (R2i - R3i) and the fold kinematics,
    d cos θ/dS = tan θ y/(n S²), d cos θ/dθ0 = -tan θ cos θ0, d cos θ/dy = -tan θ/(n S).
    """
    theta = g.fold_angle_at(y)
    cos = np.cos(theta)
    tan = np.sin(theta) / np.maximum(cos, 1e-12)  # the walls stand vertical only at the stroke itself
    gap = g.outer_wall_radius - g.inner_wall_radius
    ring = 2.0 * np.pi * g.fold_length * cos
    return {
        "cap_outer_radius": np.full_like(cos, 2.0 * np.pi * g.cap_outer_radius),
        "cap_inner_radius": np.full_like(cos, -2.0 * np.pi * g.cap_inner_radius),
        "outer_wall_radius": ring,
        "inner_wall_radius": -ring,
        "fold_length": 2.0 * np.pi * gap * (cos + tan * y / (g.fold_walls * g.fold_length)),
        "fold_angle": -2.0 * np.pi * g.fold_length * gap * tan * np.cos(g.fold_angle),
        "extension": -2.0 * np.pi * gap * tan / g.fold_walls,
    }


def _jacobian(
    actuator: "Actuator",
    initial: "Actuator",
    names: Sequence[str],
    values: Mapping[str, float],
    experiments: Sequence["Experiment"],
    y_c: float,
) -> np.ndarray:
    """d(predicted force)/d(free parameter) of every point (rows) for the names (columns). [N/unit]

    The model of each point is ``P A(y) - s Σ k_i y^i`` (prescribed extension; the static-load test
    at y = y_c less the load where the cell reads, zero where it does not; the stiffness test
    without the pressure term and with the opposite sign), so every column is analytic. The onset
    pressure only chooses which static-load points read; its own dependence on the parameters
    is a jump, not a slope. `actuator` has `values` applied to `initial` (:func:`_apply`).
    """
    from ..model.static_load import static_load_force

    scale = values.get("stiffness_scale", 1.0)
    unscaled = _coefficients(initial, values)
    rows = []
    for e in experiments:
        d = e.data
        if e.kind == "static_load":
            p = d["pressure"].to_numpy(dtype=float)
            y = np.full(p.shape, y_c)
            reads = (
                static_load_force(p, d["load"].to_numpy(dtype=float), actuator, contact_extension=y_c) > 0.0
            )
            sign = 1.0
        else:
            y = d["extension"].to_numpy(dtype=float)
            p = d["pressure"].to_numpy(dtype=float) if e.kind == "prescribed_extension" else np.zeros_like(y)
            reads = np.ones(y.shape, dtype=bool)
            sign = -1.0 if e.kind == "stiffness" else 1.0  # a stiffness test measures +FK
        s = 1.0 if e.kind == "stiffness" else scale  # ... at zero pressure, unscaled (_for_test)
        area = _area_derivatives(y, actuator.geometry)
        columns = []
        for name in names:
            if name in _GEOMETRY:
                column = p * area[name]
            elif name == "stiffness_scale":
                column = -np.polyval(unscaled, y) if e.kind != "stiffness" else np.zeros_like(y)
            elif name == "contact_extension":
                column = (
                    (p * area["extension"] - actuator.stiffness.stiffness(y))
                    if e.kind == "static_load"
                    else np.zeros_like(y)
                )
            else:  # k_i, the coefficient of y**i, scaled by s
                column = -s * y ** int(name[1:])
            columns.append(sign * np.where(reads, column, 0.0))
        rows.append(np.column_stack(columns))
    return np.vstack(rows)


def _for_test(changed: "Actuator", initial: "Actuator", values: Mapping[str, float], kind: str) -> "Actuator":
    """The actuator a test is modelled with: a zero-pressure stiffness test keeps the unscaled FK."""
    if kind == "stiffness" and "stiffness_scale" in values:
        return _apply(initial, {**values, "stiffness_scale": 1.0})[0]
    return changed


def _coefficients(actuator: "Actuator", values: Mapping[str, float]) -> list[float]:
    """The stiffness coefficients of `actuator` with the free ``k_i`` of `values`, before the scale."""
    c = list(actuator.stiffness.coefficients)
    for name, value in values.items():
        if name[0] == "k" and name[1:].isdigit():
            c[len(c) - 1 - int(name[1:])] = value
    return c


def _default_bounds(
    name: str, actuator: "Actuator", experiments: Sequence["Experiment"], free: Sequence[str]
) -> tuple[float, float]:
    g = actuator.geometry
    if name == "fold_angle":
        return 0.0, math.radians(89.0)
    if name == "fold_length":
        reach = max(
            (float(e.data["extension"].max()) for e in experiments if "extension" in e.data), default=0.0
        )
        if "fold_angle" not in free and reach > 0:  # keep every measured extension inside the stroke
            return reach / (g.fold_walls * (1.0 - math.sin(g.fold_angle))) * (
                1 + 1e-9
            ), _GROWTH * g.fold_length
        return 1e-6, _GROWTH * g.fold_length
    # the geometry's own order (SleeveGeometry): R1i < R1o, R3i < R2i, when the partner is fixed
    partner = {
        "cap_outer_radius": ("cap_inner_radius", 1),
        "cap_inner_radius": ("cap_outer_radius", -1),
        "outer_wall_radius": ("inner_wall_radius", 1),
        "inner_wall_radius": ("outer_wall_radius", -1),
    }
    if name in partner:
        other, side = partner[name]
        lo = 0.0 if name == "cap_inner_radius" else 1e-6
        high = _GROWTH * getattr(g, name)
        if other not in free:
            edge = getattr(g, other)
            return (edge * (1 + 1e-6), high) if side > 0 else (lo, edge * (1 - 1e-6))
        return lo, high
    if name in _GEOMETRY:
        return 1e-6, _GROWTH * getattr(g, name)
    if name == "stiffness_scale":
        return 0.0, math.inf
    if name == "contact_extension":
        return 0.0, g.stroke
    return -math.inf, math.inf


def calibrate(
    actuator: "Actuator",
    experiments: "Experiment | Sequence[Experiment]",
    free: Iterable[str] | str,
    *,
    bounds: Mapping[str, tuple[float, float]] | None = None,
    initial: Mapping[str, float] | None = None,
    contact_extension: float = 0.0,
    max_nfev: int | None = None,
) -> Calibration:
    """Identify `free` parameters of `actuator` from tests by bounded least squares.

    Parameters
    ----------
    actuator : Actuator
        The starting design; what is not free stays as it is.
    experiments : Experiment or sequence of Experiment
        Prescribed-extension, static-load and/or stiffness tests. The residual of every point is
        predicted minus measured force [N], all points weighted alike.
    free : iterable of str, or str "a,b"
        Names from :func:`parameter_names`.
    bounds : mapping, optional
        Name -> (lower, upper) in the unit system (mm, rad, N/mm**k, -); defaults keep radii and
        lengths positive and below 4 times their starting value, the fold angle in [0, 89°], every measured extension inside the stroke
        (when ``fold_length`` is free and ``fold_angle`` is not), and the stiffness scale >= 0.
    initial : mapping, optional
        Starting values (default: the design's, 1 for ``stiffness_scale``, `contact_extension`).
    contact_extension : float
        y_c of the static-load test, when not free. [mm]
    max_nfev : int, optional
        Limit of residual evaluations (``least_squares``'s default when omitted); a fit that
        reaches it is returned with ``converged=False``.

    Returns
    -------
    Calibration
        Check ``converged``/``identifiable`` (``success``) before quoting its values.

    Raises
    ------
    InputError
        For an unknown or repeated name, bounds of a name that is not free, a lower bound not
        below the upper, a starting value outside its bounds, or a starting design that cannot
        predict the data.

    Warns
    -----
    CalibrationWarning
        When the data do not identify the parameters (see the module's notes).

    Examples
    --------
    >>> import numpy as np, pandas as pd
    >>> from lssa import load_actuator
    >>> from lssa.io.experiments import Experiment
    >>> paper = load_actuator("paper")
    >>> truth = paper.replace(fold_length=8.5, inner_wall_radius=19.0)
    >>> y, p = np.meshgrid([0.0, 10, 20, 30], [0.05, 0.1, 0.15])
    >>> data = pd.DataFrame({"extension": y.ravel(), "pressure": p.ravel(),
    ...                      "force": truth.force(p, y).force.ravel()})
    >>> fit = calibrate(paper, Experiment("prescribed_extension", data), ["fold_length", "inner_wall_radius"])
    >>> {k: round(v, 4) for k, v in fit.values.items()}
    {'fold_length': 8.5, 'inner_wall_radius': 19.0}
    """
    from scipy.optimize import least_squares

    from ..io.experiments import Experiment
    from .compare import predict

    experiments = (experiments,) if isinstance(experiments, Experiment) else tuple(experiments)
    if not experiments:
        raise InputError("no test data to calibrate on")
    for e in experiments:
        if e.kind == "tensile":
            raise InputError(
                "a tensile test identifies material constants (lssa.materials), not the actuator",
                where=e.source,
            )
    names = _parse_free(free, actuator)
    bounds = dict(bounds or {})
    for name in bounds:
        if name not in names:
            raise InputError(f"bounds given for {name!r}, which is not free (free: {', '.join(names)})")
    start = {n: _get(actuator, n, contact_extension) for n in names} | {
        k: float(v) for k, v in (initial or {}).items() if k in names
    }
    lower, upper = {}, {}
    for n in names:
        lo, hi = bounds.get(n, _default_bounds(n, actuator, experiments, names))
        if not lo < hi:
            raise InputError(f"bounds of {n}: lower {lo:g} must be below upper {hi:g}")
        lower[n], upper[n] = float(lo), float(hi)
        if not lo <= start[n] <= hi:
            origin = "given" if n in (initial or {}) else "the design's"
            raise InputError(
                f"{n} = {start[n]:.6g} {_unit(n)} ({origin} starting value) is outside its bounds "
                f"[{lo:.6g}, {hi:.6g}] {_unit(n)}; give a starting value inside them (initial=) or wider bounds"
            )
    typical = np.array(
        [abs(start[n]) or (upper[n] - lower[n] if math.isfinite(upper[n] - lower[n]) else 1.0) for n in names]
    )
    typical = np.where(typical > 0, typical, 1.0)
    measured = np.concatenate([e.data["force"].to_numpy(dtype=float) for e in experiments])

    invalid = [0]  # trial designs the geometry does not allow

    def model(u: np.ndarray) -> np.ndarray:
        values = dict(zip(names, (u * typical).tolist()))
        try:
            changed, y_c = _apply(actuator, values)
            if "contact_extension" not in names:
                y_c = contact_extension
            predicted = np.concatenate(
                [
                    predict(e, _for_test(changed, actuator, values, e.kind), contact_extension=y_c)
                    for e in experiments
                ]
            )
        except InputError:
            # A design the bounds allow but the geometry does not (R1i >= R1o with both free, a
            # measured extension beyond the stroke): not a penalty with a made-up slope, but a
            # non-finite residual, which least_squares' trust region rejects (it shrinks the step
            # and tries again); the Jacobian is only ever evaluated at accepted, valid points.
            invalid[0] += 1
            return np.full(measured.shape, np.nan)
        return predicted - measured

    u0 = np.array([start[n] for n in names]) / typical
    lb = np.array([lower[n] for n in names]) / typical
    ub = np.array([upper[n] for n in names]) / typical
    if not np.all(np.isfinite(model(u0))):
        raise InputError(
            "the starting design cannot predict the data (an extension beyond its stroke, or an invalid geometry)"
        )

    def jacobian(u: np.ndarray) -> np.ndarray:
        values = dict(zip(names, (u * typical).tolist()))
        changed, y_c = _apply(actuator, values)  # only at accepted points, which are valid designs
        if "contact_extension" not in names:
            y_c = contact_extension
        return _jacobian(changed, actuator, names, values, experiments, y_c) * typical

    result = least_squares(
        model,
        u0,
        jac=jacobian,
        bounds=(lb, ub),
        method="trf",
        x_scale=1.0,
        xtol=1e-12,
        ftol=1e-12,
        gtol=1e-12,
        max_nfev=max_nfev,
    )
    converged = bool(result.status > 0)
    u = result.x
    values = dict(zip(names, (u * typical).tolist()))
    fitted, y_c = _apply(actuator, values)
    if "contact_extension" not in names:
        y_c = contact_extension
    residual = result.fun
    n, p = residual.size, len(names)
    dof = n - p
    rmse = float(np.sqrt(np.mean(residual**2)))
    messages = []
    flags: list[tuple[str, tuple[str, ...]]] = []  # one per message: its kind and the parameters it names
    if not converged:
        flags.append(("not converged", ()))
        messages.append(
            f"NOT CONVERGED after {result.nfev} evaluations: {result.message}; the values are the last point reached, not a result"
        )
    if invalid[0]:
        flags.append(("rejected steps", ()))
        messages.append(
            f"{invalid[0]} trial step(s) reached designs the geometry does not allow and were rejected; "
            "the optimum may lie on that edge (check the geometry's order of radii and the stroke)"
        )

    jac = np.asarray(result.jac) * 1.0
    # full_matrices: with fewer points than parameters, vt's last row must still span the null space
    _, singular, vt = np.linalg.svd(jac, full_matrices=True)
    cov_u = np.full((p, p), np.nan)
    identifiable = dof > 0
    if dof <= 0:
        flags.append(("no degrees of freedom", ()))
        messages.append(
            f"{n} data points for {p} free parameters: no degrees of freedom left, no standard errors"
        )
    if singular.size < p or singular[-1] <= _CONDITION_LIMIT * singular[0]:
        direction = vt[-1]
        combo = " + ".join(
            f"{c:.2g}*{names[i]}"
            for i, c in sorted(enumerate(direction), key=lambda t: -abs(t[1]))
            if abs(c) > 0.1
        )
        flags.append(("not identifiable", tuple(names[i] for i, c in enumerate(direction) if abs(c) > 0.1)))
        messages.append(
            f"not identifiable: the data do not change when moving {combo} (relative units); fix one of them"
        )
        identifiable = False
    elif dof > 0:
        s2 = float(residual @ residual) / dof
        cov_u = s2 * (vt.T / singular**2) @ vt
    covariance = cov_u * np.outer(typical, typical)
    se = np.sqrt(np.diag(covariance))
    with np.errstate(invalid="ignore", divide="ignore"):
        correlation = covariance / np.outer(se, se)
    for i in range(p):
        for j in range(i + 1, p):
            if abs(correlation[i, j]) > _CORRELATION_LIMIT:
                flags.append(("correlated", (names[i], names[j])))
                messages.append(
                    f"{names[i]} and {names[j]} are correlated at {correlation[i, j]:+.4f}: the data identify only a combination"
                )
    verdict = _identifiability(names, values, se, correlation, start, typical, experiments, actuator)
    bounded = []
    for i, name in enumerate(names):
        finding = verdict[name]
        if finding.verdict == NOT_IDENTIFIABLE and finding.large:  # (b) and (c) are said above
            flags.append(("not identifiable", (name,)))
            messages.append(f"not identifiable: {name} = {finding.reason.split('; correlated with ')[0]}")
        elif finding.verdict == NOT_SIGNIFICANT:
            flags.append(("not significant", (name,)))
            messages.append(f"not significant: {name} = {finding.reason}")
        if np.isclose(u[i], lb[i], rtol=1e-6, atol=1e-9) or np.isclose(u[i], ub[i], rtol=1e-6, atol=1e-9):
            bounded.append(name)
            flags.append(("on bound", (name,)))
            messages.append(
                f"{name} = {values[name]:.4g} {_unit(name)} is on its bound; its standard error is not meaningful"
            )
        elif math.isfinite(se[i]) and min(values[name] - lower[name], upper[name] - values[name]) < se[i]:
            bounded.append(name)
            flags.append(("near bound", (name,)))
            messages.append(
                f"{name} = {values[name]:.4g} {_unit(name)} is within one standard error ({se[i]:.3g}) of its bound: "
                "the symmetric interval is not meaningful there"
            )
    identifiable = identifiable and verdict.identifiable
    for message in messages:
        warnings.warn(message, CalibrationWarning, stacklevel=2)
    return Calibration(
        actuator=fitted,
        initial=actuator,
        names=names,
        values=values,
        initial_values=start,
        standard_errors={n_: float(s) for n_, s in zip(names, se)},
        lower=lower,
        upper=upper,
        correlation=correlation,
        contact_extension=float(y_c),
        rmse=rmse,
        dof=dof,
        experiments=experiments,
        warnings=tuple(messages),
        result=result,
        converged=converged,
        identifiable=identifiable,
        status=int(result.status),
        message=str(result.message) + ("" if identifiable else "; not identifiable from these data"),
        identifiability=verdict,
        bounded=tuple(bounded),
        flags=tuple(flags),
    )


def _identifiability(
    names, values, se, correlation, start, typical, experiments, actuator
) -> Identifiability:
    """The one criterion (lssa.identifiability) with the scales of the module's notes."""
    forces = np.concatenate([e.data["force"].to_numpy(dtype=float) for e in experiments])
    reach = (
        max(
            (
                float(np.max(np.abs(e.data["extension"].to_numpy(dtype=float))))
                for e in experiments
                if "extension" in e.data
            ),
            default=0.0,
        )
        or actuator.geometry.stroke
    )
    force_range = float(np.ptp(forces))
    scales, texts = {}, {}
    for name, t in zip(names, typical):
        if name == "stiffness_scale":
            scales[name], texts[name] = 1.0, "a factor of order one"
        elif name == "contact_extension":
            scales[name], texts[name] = actuator.geometry.stroke, "the stroke"
        elif name in _GEOMETRY:
            scales[name], texts[name] = abs(start[name]) or float(t), "the starting design's value"
        else:  # k_i [N/mm^i]
            i = int(name[1:])
            scales[name] = force_range / reach**i
            texts[name] = (
                "the force range"
                if i == 0
                else "the force range per extension reached" + (f"^{i}" if i > 1 else "")
            )
    return assess(
        dict(values),
        {n: float(s) for n, s in zip(names, se)},
        scale=scales,
        correlation=correlation,
        scale_text=texts,
        units={n: _unit(n) for n in names},
    )
