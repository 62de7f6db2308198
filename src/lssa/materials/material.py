"""A hyperelastic material: a strain-energy model together with its constants.

:class:`Material` is what the design file's ``[material]`` table, the finite-element model and the
report hold (felupe's ``ConstitutiveMaterial`` is the anchor: a model that carries its parameters,
can evaluate, plot and optimise itself, returning a fitted copy and the optimiser's result). The
function-style API (``get_model(name).stress(lc, stretch, **constants)``, ``fit(model, data)``,
``stable_ranges(model, constants, lc)``, ``to_ansys(model, constants)`` ...) stays; the methods
here call it.

>>> from lssa.materials import Material, TPU85A_MR5
>>> tpu = Material("mooney_rivlin_5", **TPU85A_MR5)
>>> round(float(tpu.stress("uniaxial", 7.6)), 2)       # 660 % strain, Table 1 [MPa]
35.11
>>> round(tpu.initial_shear_modulus(), 4)               # 2 (C10 + C01) [MPa]
7.5556
>>> tpu.stable_ranges("equibiaxial")[0]                 # Drucker-stable equibiaxial stretches [-]
(0.1419..., 1.275...)
"""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType
from typing import Any

import numpy as np

from ..errors import InputError
from .models import HyperelasticModel, get_model

__all__ = ["Material", "as_material"]


class Material:
    """A strain-energy model and its constants.

    Parameters
    ----------
    model : str or HyperelasticModel
        A model of :mod:`lssa.materials` (``"mooney_rivlin_5"``, ``"ogden_3"`` ...).
    parameters : mapping, optional
        The constants as one mapping (positional; the form of ``Material(model, dict)``).
    source : str, optional
        Where the constants come from (a table, a fit); not part of equality.
    **constants : float
        The constants keyed like the model's keyword arguments (:attr:`parameter_names`): moduli
        [MPa], exponents and limits (Ogden's ``alpha``, ``lambda_m``, ``Jm``) [-].

    Notes
    -----
    Immutable and hashable; two materials are equal when model and constants are.

    Examples
    --------
    >>> Material("neo_hookean", mu=1.5)
    Material('neo_hookean', mu=1.5)
    >>> Material("neo_hookean", nu=1.5)
    Traceback (most recent call last):
    ...
    lssa.errors.InputError: neo_hookean: parameters missing mu; unknown nu; expected mu
    """

    __slots__ = ("_model", "_constants", "_source")

    def __init__(
        self,
        model: str | HyperelasticModel,
        parameters: Mapping[str, float] | None = None,
        /,
        *,
        source: str = "",
        **constants: float,
    ) -> None:
        if isinstance(model, Material):
            raise InputError("Material(model, ...) takes a model name or model, not a Material")
        m = get_model(model)
        if parameters is not None:
            if not isinstance(parameters, Mapping):
                raise InputError(f"parameters = {parameters!r}: must be a mapping of constants", where=m.name)
            overlap = set(parameters) & set(constants)
            if overlap:
                raise InputError(f"{', '.join(sorted(overlap))} given twice", where=m.name)
            constants = {**parameters, **constants}
        values = m.parameters(m.vector(constants))  # checks names, numbers, finiteness
        object.__setattr__(self, "_model", m)
        object.__setattr__(self, "_constants", tuple(values.items()))
        object.__setattr__(self, "_source", str(source))

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"Material is immutable; use .replace({name}=...)")

    # -- what it holds -----------------------------------------------------------------------
    @property
    def model(self) -> str:
        """The model's name (e.g. ``"mooney_rivlin_5"``)."""
        return self._model.name

    @property
    def strain_energy(self) -> HyperelasticModel:
        """The strain-energy model object (:mod:`lssa.materials.models`)."""
        return self._model

    @property
    def parameters(self) -> Mapping[str, float]:
        """The constants, keyed like the model's arguments (read-only). [MPa, -]"""
        return MappingProxyType(dict(self._constants))

    @property
    def parameter_names(self) -> tuple[str, ...]:
        return self._model.parameter_names

    @property
    def source(self) -> str:
        """Where the constants come from."""
        return self._source

    def parameter_unit(self, name: str) -> str:
        """``"MPa"`` for a modulus, ``"-"`` for an exponent or a limit."""
        return self._model.parameter_unit(name)

    def replace(self, *, source: str | None = None, **constants: float) -> "Material":
        """A copy with some constants (or the source) changed."""
        return Material(
            self._model,
            {**dict(self._constants), **constants},
            source=self._source if source is None else source,
        )

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Material):
            return NotImplemented
        return self.model == other.model and self._constants == other._constants

    def __hash__(self) -> int:
        return hash((self.model, self._constants))

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={v!r}" for k, v in self._constants)
        return f"Material({self.model!r}, {args})"

    def __reduce__(self):
        return (_rebuild, (self.model, dict(self._constants), self._source))

    # -- evaluation ---------------------------------------------------------------------------
    def stress(self, loadcase: str, stretch) -> np.ndarray:
        """Nominal stress [MPa] in a homogeneous load case at `stretch` [-]."""
        return self._model.stress(loadcase, stretch, **dict(self._constants))

    def energy(self, loadcase: str, stretch) -> np.ndarray:
        """Strain energy per undeformed volume [MPa = mJ/mm³] in a load case at `stretch` [-]."""
        return self._model.energy(loadcase, stretch, **dict(self._constants))

    def initial_shear_modulus(self) -> float:
        """μ0, the small-strain shear modulus. [MPa]"""
        return float(self._model.initial_shear_modulus(**dict(self._constants)))

    # -- stability ----------------------------------------------------------------------------
    def drucker_stable(self, loadcase: str, stretch) -> np.ndarray:
        """Where Drucker-stable in a load case (:func:`lssa.materials.drucker_stable`)."""
        from .stability import drucker_stable

        return drucker_stable(self._model, dict(self._constants), loadcase, stretch)

    def drucker_stable_at(self, stretches) -> np.ndarray:
        """Where Drucker-stable at (..., 3) principal stretches (:func:`lssa.materials.drucker_stable_at`)."""
        from .stability import drucker_stable_at

        return drucker_stable_at(self._model, dict(self._constants), stretches)

    def stable_ranges(self, loadcase: str | None = None, stretch_range: tuple[float, float] | None = None):
        """Drucker-stable stretch intervals: a list for one load case, a :class:`StabilityReport` for all.

        Parameters
        ----------
        loadcase : {"uniaxial", "equibiaxial", "planar"}, optional
            One load case (returns a list of ``(lo, hi)``); all three if omitted (returns a
            :class:`~lssa.materials.StabilityReport`).
        stretch_range : (float, float), optional
            Stretches checked [-], default 0.1 to 10.
        """
        from .stability import DEFAULT_RANGE, stability_report, stable_ranges

        rng = DEFAULT_RANGE if stretch_range is None else stretch_range
        if loadcase is None:
            return stability_report(self._model, dict(self._constants), rng)
        return stable_ranges(self._model, dict(self._constants), loadcase, rng)

    # -- fitting ------------------------------------------------------------------------------
    def fit(self, data, **kwargs) -> tuple["Material", Any]:
        """Fit this material's model to data: ``(fitted copy, MaterialFit)``.

        The current constants are the starting point of a nonlinear fit (``x0``) unless `kwargs`
        give one; a linear model's fit is exact and needs none. Check ``result.success`` (and
        ``result.status``) before using the copy: it holds the best point found either way.

        Parameters
        ----------
        data
            As :func:`lssa.materials.fit`.
        **kwargs
            Passed to :func:`lssa.materials.fit` (``error``, ``weights``, ``strain_range``,
            ``bounds``, ``x0``, ``starts``, ``max_nfev``).
        """
        from .fitting import fit

        if not self._model.linear and "x0" not in kwargs and "starts" not in kwargs:
            kwargs["x0"] = dict(self._constants)
        result = fit(self._model, data, **kwargs)
        return Material.from_fit(result), result

    @classmethod
    def from_fit(cls, fit) -> "Material":
        """The constants of a :class:`~lssa.materials.MaterialFit` as a material (source: the fit's status).

        Parameters
        ----------
        fit : MaterialFit
            A fit's result (:func:`lssa.materials.fit`); check its ``success`` and ``status`` first.
        """
        return cls(fit.model, fit.parameters, source=f"fit ({fit.status})")

    # -- export -------------------------------------------------------------------------------
    def to_felupe(self):
        """A felupe constitutive material of the isochoric part (:func:`lssa.materials.to_felupe`)."""
        from .exporters import to_felupe

        return to_felupe(self._model, dict(self._constants))

    def to_ansys(self, **kwargs) -> str:
        """ANSYS MAPDL ``TB,HYPER`` commands (:func:`lssa.materials.to_ansys`)."""
        from .exporters import to_ansys

        return to_ansys(self._model, dict(self._constants), **kwargs)

    def to_abaqus(self, **kwargs) -> str:
        """An Abaqus ``*HYPERELASTIC`` card (:func:`lssa.materials.to_abaqus`)."""
        from .exporters import to_abaqus

        return to_abaqus(self._model, dict(self._constants), **kwargs)

    def export(self, solver: str, **kwargs) -> str:
        """The constants as text for ``"ansys"``, ``"abaqus"`` or ``"felupe"``."""
        from .exporters import export

        return export(self._model, dict(self._constants), solver, **kwargs)

    # -- presentation -------------------------------------------------------------------------
    def to_frame(self):
        """One row per constant: value and unit (pandas.DataFrame)."""
        import pandas as pd

        return pd.DataFrame(
            {
                "value": [v for _, v in self._constants],
                "unit": [self.parameter_unit(k) for k, _ in self._constants],
            },
            index=pd.Index([k for k, _ in self._constants], name=self.model),
        )

    def plot(self, ax=None, *, loadcases=("uniaxial", "equibiaxial", "planar"), stretch=(1.0, 3.0)):
        """Nominal stress against stretch in each load case, dashed where Drucker-unstable.

        Returns
        -------
        matplotlib Axes
        """
        if ax is None:
            import matplotlib.pyplot as plt

            _, ax = plt.subplots(figsize=(6, 4))
        lam = np.linspace(float(stretch[0]), float(stretch[1]), 200)
        for i, lc in enumerate(loadcases):
            s = np.asarray(self.stress(lc, lam), dtype=float)
            ok = self.drucker_stable(lc, lam)
            ax.plot(lam, np.where(ok, s, np.nan), "-", color=f"C{i}", label=lc)
            if not ok.all():
                ax.plot(lam, np.where(ok, np.nan, s), "--", color=f"C{i}", label=f"{lc} (Drucker-unstable)")
        ax.set_xlabel("stretch λ [-]")
        ax.set_ylabel("nominal stress [MPa]")
        ax.set_title(self.model)
        ax.legend(fontsize=8)
        return ax


def _rebuild(model, constants, source):
    return Material(model, constants, source=source)


def as_material(material, parameters: Mapping[str, float] | None = None) -> Material:
    """A :class:`Material` from a Material, a ``(name, constants)`` pair, or a name and constants.

    The one place the older ``(name, dict)`` form is accepted.

    Parameters
    ----------
    material : Material, (str, mapping) or str
        A material, a pair of a model name and its constants, or a model name.
    parameters : mapping, optional
        The constants when `material` is a model name. [MPa, -]

    Examples
    --------
    >>> as_material(("neo_hookean", {"mu": 1.0})) == Material("neo_hookean", mu=1.0)
    True
    """
    if isinstance(material, Material):
        if parameters is not None:
            raise InputError("a Material already holds its constants")
        return material
    if parameters is None and isinstance(material, tuple) and len(material) == 2:
        material, parameters = material
    return Material(material, dict(parameters or {}))
