r"""Fitted constants to the solvers: ANSYS MAPDL ``TB,HYPER``, Abaqus ``*HYPERELASTIC``, felupe.

All exports are in the lssa unit system (mm, N, MPa, s), stated in a comment, and incompressible
(D = 0; in ANSYS d = 0 needs mixed u-P elements, in Abaqus/Standard D1 = 0 hybrid elements;
Abaqus/Explicit does not accept a fully incompressible material and needs a finite D1).

>>> from lssa.materials import TPU85A_MR5
>>> print(to_ansys("mooney_rivlin_5", TPU85A_MR5))  # doctest: +ELLIPSIS
! lssa: mooney_rivlin_5 hyperelastic constants; units mm, N, MPa (N/mm^2), s
! incompressible: d = 0 (use mixed u-P elements)
TB,HYPER,1,1,5,MOONEY
TBDATA,1,-3.1992,6.977,0.0281,-0.074972,0.92155,0
>>> print(to_abaqus("mooney_rivlin_5", TPU85A_MR5, name="TPU85A"))  # doctest: +ELLIPSIS
** lssa: mooney_rivlin_5 hyperelastic constants; units mm, N, MPa (N/mm^2), s
** incompressible: D = 0 (Abaqus/Standard: use hybrid elements; Abaqus/Explicit needs a finite D)
*MATERIAL, NAME=TPU85A
*HYPERELASTIC, POLYNOMIAL, N=2
-3.1992, 6.977, 0.0281, -0.074972, 0.92155, 0., 0.

References
----------
ANSYS Mechanical APDL Material Reference, Sect. 4.6 "Hyperelastic material constants"
(TB,HYPER options NEO, MOONEY, POLY, YEOH, OGDEN, BOYCE, GENT). Abaqus Analysis User's Guide,
Sect. 22.5.1 "Hyperelastic behavior of rubberlike materials" (*HYPERELASTIC).
"""

from __future__ import annotations

import re
from typing import NamedTuple

import numpy as np

from ..errors import InputError
from .models import HyperelasticModel, Ogden, PolynomialModel, get_model, ogden_convert

__all__ = [
    "SOLVERS",
    "export",
    "to_ansys",
    "to_abaqus",
    "felupe_source",
    "to_felupe",
    "check_material_name",
    "material_name_from_path",
]

#: The solvers :func:`export` writes for.
SOLVERS = ("ansys", "abaqus", "felupe")

_UNITS = "units mm, N, MPa (N/mm^2), s"


def _num(x: float) -> str:
    s = f"{x:.10g}"
    return s


def _exact(x: float) -> str:
    """A float as Python reads it back to the last bit (felupe's code: ten digits lose up to 5e-7
    of the stress of a polynomial whose terms cancel, as Mooney-Rivlin 9 fitted to Treloar's)."""
    return repr(float(x))


def _abq(x: float) -> str:
    s = _num(x)
    return s if any(c in s for c in ".eE") else s + "."


def _poly_kind(model: PolynomialModel) -> tuple[str, int]:
    """('neo', 1), ('full', N) for a complete polynomial of order N, ('reduced', N), or ('mr3', 2)."""
    ij = [(t.i, t.j) for t in model.terms]
    if model.name == "neo_hookean":
        return "neo", 1
    for n in range(1, 10):
        if ij == [(i, k - i) for k in range(1, n + 1) for i in range(k, -1, -1)]:
            return "full", n
        if ij == [(i, 0) for i in range(1, n + 1)]:
            return "reduced", n
    if ij == [(1, 0), (0, 1), (1, 1)]:
        return "mr3", 2
    raise InputError(f"no export for the polynomial {model.name}")  # pragma: no cover


def _lines(values, per_line, fmt) -> list[str]:
    return [", ".join(fmt(v) for v in values[k : k + per_line]) for k in range(0, len(values), per_line)]


def to_ansys(model, parameters: dict, *, material: int = 1, name: str | None = None) -> str:
    """ANSYS MAPDL commands ``TB,HYPER`` + ``TBDATA`` for the model [MPa], incompressible (d = 0).

    Supported: neo_hookean (NEO), mooney_rivlin_2/3/5/9 (MOONEY), polynomial_N (POLY),
    yeoh_N and reduced_polynomial_N (YEOH), ogden_N (OGDEN, Ogden's convention), arruda_boyce
    (BOYCE), gent (GENT).

    Parameters
    ----------
    model : str or HyperelasticModel
        A model name or model.
    parameters : dict
        The model's parameters [MPa].
    material : int, default 1
        The MAPDL material number.
    name : str, optional
        A material name, written in the comment line (:func:`check_material_name`).
    """
    if name is not None:
        name = check_material_name(name, "export ansys")
    model = get_model(model)
    p = model.vector(parameters)
    if isinstance(model, PolynomialModel):
        kind, n = _poly_kind(model)
        if kind == "neo":
            tb, npts, values = "NEO", 1, [p[0], 0.0]
        elif model.name.startswith("mooney_rivlin") or kind == "mr3":
            tb, npts, values = "MOONEY", len(p), list(p) + [0.0]
        elif kind == "full":
            tb, npts, values = "POLY", n, list(p) + [0.0] * n
        else:
            tb, npts, values = "YEOH", n, list(p) + [0.0] * n
    elif isinstance(model, Ogden):
        q = model.vector(ogden_convert(model.parameters(p), source=model.convention, target="ogden"))
        tb, npts, values = "OGDEN", model.n, list(q) + [0.0] * model.n
    elif model.name == "arruda_boyce":
        tb, npts, values = "BOYCE", 1, list(p) + [0.0]
    elif model.name == "gent":
        tb, npts, values = "GENT", 1, list(p) + [0.0]
    else:  # pragma: no cover - every model of MODELS is handled above
        raise InputError(f"ANSYS has no TB,HYPER option for {model.name}", where="export ansys")
    head = f"! lssa: {model.name} hyperelastic constants" + (f" of {name}" if name else "")
    out = [f"{head}; {_UNITS}", "! incompressible: d = 0 (use mixed u-P elements)"]
    out.append(f"TB,HYPER,{material},1,{npts},{tb}")
    for k in range(0, len(values), 6):
        out.append(f"TBDATA,{k + 1}," + ",".join(_num(v) for v in values[k : k + 6]))
    return "\n".join(out)


def check_material_name(name: str, where: str = "material name") -> str:
    """`name` if it is a valid Abaqus and ANSYS material name, else :class:`InputError`.

    Rules (the stricter of the two solvers): 1 to 80 characters, a letter first, then letters,
    digits, ``_`` or ``-`` (Abaqus labels must begin with a letter and may not contain
    blanks, commas, quotes or periods; MAPDL component names are letters, digits and ``_``).

    Parameters
    ----------
    name : str
    where : str
        Where it came from, for the error message.
    """
    text = str(name)
    if not re.fullmatch(r"[A-Za-z][A-Za-z0-9_-]{0,79}", text):
        raise InputError(
            f"material name {text!r} must be 1-80 characters, a letter first, then letters, digits, _ or -",
            where=where,
        )
    return text


def material_name_from_path(path: str) -> str:
    """A valid material name from a data file's stem: invalid characters become ``_``, a leading
    non-letter gets ``M_`` (e.g. ``"85a tpu.csv"`` -> ``"M_85a_tpu"``)."""
    from pathlib import Path

    stem = re.sub(r"[^A-Za-z0-9_-]", "_", Path(str(path)).stem) or "MATERIAL"
    if not stem[0].isalpha():
        stem = "M_" + stem
    return stem[:80]


def to_abaqus(model, parameters: dict, *, name: str = "MATERIAL") -> str:
    """An Abaqus ``*MATERIAL`` with a ``*HYPERELASTIC`` block [MPa], incompressible (D = 0).

    Supported: neo_hookean (NEO HOOKE, C10 = mu/2), mooney_rivlin_2 (MOONEY-RIVLIN),
    mooney_rivlin_3/5/9 and polynomial_N, N <= 6 (POLYNOMIAL, absent terms 0), yeoh_3 (YEOH),
    yeoh_N and reduced_polynomial_N, N <= 6 (REDUCED POLYNOMIAL), ogden_N, N <= 6 (OGDEN,
    converted to Abaqus's 2 mu/alpha^2 convention), arruda_boyce (ARRUDA-BOYCE). Abaqus has no
    built-in Gent model.

    Parameters
    ----------
    model : str or HyperelasticModel
        A model name or model.
    parameters : dict
        The model's parameters [MPa].
    name : str, default "MATERIAL"
        The material name (:func:`check_material_name`; the CLI derives it from the data file).

    Raises
    ------
    InputError
        For a model Abaqus lacks, or an invalid name.
    """
    name = check_material_name(name, "export abaqus")
    model = get_model(model)
    p = model.vector(parameters)
    where = "export abaqus"
    if isinstance(model, PolynomialModel):
        kind, n = _poly_kind(model)
        if kind == "neo":
            opt, values = "NEO HOOKE", [p[0] / 2.0, 0.0]
        elif model.name == "mooney_rivlin_2":
            opt, values = "MOONEY-RIVLIN", list(p) + [0.0]
        elif kind in ("full", "mr3"):
            if n > 6:
                raise InputError(
                    f"Abaqus's POLYNOMIAL model has N <= 6; {model.name} has N = {n}", where=where
                )
            full = {f"C{i}{k - i}": 0.0 for k in range(1, n + 1) for i in range(k, -1, -1)}
            full.update(model.parameters(p))
            opt, values = f"POLYNOMIAL, N={n}", list(full.values()) + [0.0] * n
        else:
            if n > 6:
                raise InputError(
                    f"Abaqus's REDUCED POLYNOMIAL model has N <= 6; {model.name} has N = {n}", where=where
                )
            opt = "YEOH" if n == 3 else f"REDUCED POLYNOMIAL, N={n}"
            values = list(p) + [0.0] * n
    elif isinstance(model, Ogden):
        if model.n > 6:
            raise InputError(f"Abaqus's OGDEN model has N <= 6; {model.name} has N = {model.n}", where=where)
        q = model.vector(ogden_convert(model.parameters(p), source=model.convention, target="abaqus"))
        opt, values = f"OGDEN, N={model.n}", list(q) + [0.0] * model.n
    elif model.name == "arruda_boyce":
        opt, values = "ARRUDA-BOYCE", list(p) + [0.0]
    else:
        raise InputError(
            f"Abaqus has no built-in {model.name} model (a UHYPER subroutine would be needed)", where=where
        )
    out = [
        f"** lssa: {model.name} hyperelastic constants; {_UNITS}",
        "** incompressible: D = 0 (Abaqus/Standard: use hybrid elements; Abaqus/Explicit needs a finite D)",
    ]
    out += [f"*MATERIAL, NAME={name}", f"*HYPERELASTIC, {opt}"]
    out += _lines(values, 8, _abq)
    return "\n".join(out)


def _felupe_builtin(model, p: dict):
    """felupe code (a line) for a model felupe has built in, and what it needs; or None.

    neo_hookean is ``felupe.NeoHooke`` (felupe 11 and 12); mooney_rivlin_2, yeoh_3, ogden_N and
    arruda_boyce are felupe's tensortrax models (named as felupe 11 and 12 both name them).
    """
    if model.name == "neo_hookean":
        return f"umat = felupe.NeoHooke(mu={_exact(p['mu'])})", "felupe only"
    from ..felupe_compat import TENSORTRAX_HYPERELASTIC, TENSORTRAX_MODELS

    tt = f"{TENSORTRAX_HYPERELASTIC}({TENSORTRAX_MODELS}"
    if model.name == "mooney_rivlin_2":
        line = f"umat = {tt}.mooney_rivlin, C10={_exact(p['C10'])}, C01={_exact(p['C01'])})"
    elif model.name == "yeoh_3":
        line = f"umat = {tt}.yeoh, C10={_exact(p['C10'])}, C20={_exact(p['C20'])}, C30={_exact(p['C30'])})"
    elif model.name == "arruda_boyce":  # felupe's C1 and limit are lssa's mu and lambda_m
        line = f"umat = {tt}.arruda_boyce, C1={_exact(p['mu'])}, limit={_exact(p['lambda_m'])})"
    elif isinstance(model, Ogden):  # felupe's ogden is in Abaqus's convention, 2 mu / alpha^2
        q = ogden_convert(p, source=model.convention, target="abaqus")
        mu = ", ".join(_exact(q[f"mu{k}"]) for k in range(1, model.n + 1))
        alpha = ", ".join(_exact(q[f"alpha{k}"]) for k in range(1, model.n + 1))
        line = f"umat = {tt}.ogden, mu=[{mu}], alpha=[{alpha}])"
    else:
        return None
    return line, "felupe and tensortrax (pip install felupe tensortrax)"


def felupe_source(model, parameters: dict) -> str:
    """Python code that builds a felupe material of the model (isochoric part).

    For the models felupe has built in (neo_hookean: ``felupe.NeoHooke``; mooney_rivlin_2,
    yeoh_3, ogden_N (converted to felupe's 2 mu/alpha^2 convention) and arruda_boyce
    (``C1`` = mu, ``limit`` = lambda_m): felupe's tensortrax models, which need tensortrax too)
    the code does not need lssa. For the others (e.g. mooney_rivlin_5 with its C02,
    polynomials, gent), and for felupe's tensortrax models where they do not import in the
    installed versions (felupe 12.3), it needs lssa: ``lssa.materials.to_felupe``; its first
    comment line says so, and why.

    Parameters
    ----------
    model : str or HyperelasticModel
        A model name or model.
    parameters : dict
        The model's parameters [MPa].
    """
    model = get_model(model)
    p = model.parameters(model.vector(parameters))
    head = [
        f"# lssa: {model.name} hyperelastic constants; {_UNITS}",
        "# isochoric part; add the volumetric part with felupe.SolidBodyNearlyIncompressible(umat, field, bulk=...)",
    ]
    from ..felupe_compat import felupe_version, tensortrax_models_work

    builtin = _felupe_builtin(model, p)
    if builtin is None:
        why = f"# felupe has no built-in {model.name} model: this code needs lssa (lssa.materials.to_felupe)"
    elif "tensortrax" in builtin[1] and not tensortrax_models_work():
        why = (
            f"# felupe {felupe_version() or '(not installed)'}'s own {model.name} (its tensortrax models) does not "
            "import here: this code needs lssa (lssa.materials.to_felupe)"
        )
    else:
        line, needs = builtin
        return "\n".join(head + [f"# felupe's built-in model; needs {needs}", "import felupe", line])
    args = ", ".join(f"{k}={_exact(v)}" for k, v in p.items())
    return "\n".join(
        [why]
        + head
        + ["from lssa.materials import to_felupe", f"umat = to_felupe({model.name!r}, dict({args}))"]
    )


def export(model, parameters: dict, solver: str, **kwargs) -> str:
    """The constants as text for `solver` (``"ansys"``, ``"abaqus"`` or ``"felupe"``).

    Parameters
    ----------
    model : str or HyperelasticModel
        A model name or model.
    parameters : dict
        The model's parameters [MPa].
    solver : {"ansys", "abaqus", "felupe"}
    **kwargs
        Passed on (``material=`` and ``name=`` for ANSYS, ``name=`` for Abaqus; felupe takes none
        and ignores ``name``).

    Raises
    ------
    InputError
        For an unknown solver, or a model the solver lacks (one line saying so).
    """
    key = str(solver).strip().lower()
    if key not in SOLVERS:
        raise InputError(f"unknown solver {solver!r}; expected one of {', '.join(SOLVERS)}", where="export")
    if key == "felupe":
        kwargs.pop("name", None)
    return {"ansys": to_ansys, "abaqus": to_abaqus, "felupe": felupe_source}[key](model, parameters, **kwargs)


# ---------------------------------------------------------------------------------------------
# felupe: a constitutive material from the analytic derivatives
# ---------------------------------------------------------------------------------------------
def to_felupe(model, parameters: dict):
    r"""A felupe constitutive material for the isochoric (distortional) part of the model.

    The strain energy is :math:`\Psi(\bar\lambda_1, \bar\lambda_2, \bar\lambda_3)` of the
    isochoric principal stretches :math:`\bar\lambda_a = J^{-1/3}\lambda_a`; stress and
    tangent are computed in closed form from the model's log-strain derivatives (spectral
    form, with the limit for equal stretches), not by automatic differentiation. Wrap it for a
    nearly-incompressible solid as ``felupe.SolidBodyNearlyIncompressible(umat, field, bulk=K)``
    (3D or axisymmetric fields). The parameters are in ``umat.kwargs`` (felupe's
    ``optimize`` and ``copy`` work on them).

    Parameters
    ----------
    model : str or HyperelasticModel
    parameters : dict
        [MPa]

    Returns
    -------
    felupe.ConstitutiveMaterial
        With ``gradient([F, statevars])`` -> ``[P, statevars]`` and ``hessian`` -> ``[A]``.
    """
    import felupe  # noqa: F401  (the fem extra)

    model = get_model(model)
    model.vector(parameters)
    return _felupe_class()(model, **model.parameters(model.vector(parameters)))


_CLASS = None


def _felupe_class():
    global _CLASS
    if _CLASS is not None:
        return _CLASS
    import felupe

    class IsochoricHyperelastic(felupe.ConstitutiveMaterial):
        """Isochoric part of an lssa hyperelastic model as a felupe material (see :func:`to_felupe`)."""

        def __init__(self, model: HyperelasticModel, **kwargs):
            self.model = model
            self.kwargs = dict(kwargs)
            self.x = [np.zeros(0)]
            self._last = None  # the principal state of the last f (:meth:`axisymmetric`)

        def copy(self):
            return IsochoricHyperelastic(self.model, **self.kwargs)

        def _p(self):
            return self.model.vector({k: float(np.asarray(v).ravel()[0]) for k, v in self.kwargs.items()})

        def gradient(self, x, out=None):
            F = x[0]
            with np.errstate(divide="ignore", invalid="ignore", over="ignore"):  # NaN for inverted elements
                if _axisymmetric(F):
                    return [_axisymmetric_response(self.model, self._p(), F, tangent=False), x[-1]]
                S, _ = _second_piola(self.model, self._p(), F, tangent=False)
            return [np.einsum("iI...,IJ...->iJ...", F, S), x[-1]]

        def axisymmetric(self, f, tangent: bool = False):
            """P (5, ...), or A (5, 5, ...) if `tangent`, of the five components f (5, ...) of an
            axisymmetric F (:func:`axisymmetric_response`). The principal state of the last f is
            kept: an FE solid asks for the stress and then the tangent at the same f."""
            flat = np.reshape(f, (5, -1))
            last = self._last
            state = (
                last
                if last is not None and last.f.shape == flat.shape and np.array_equal(last.f, flat)
                else None
            )
            p = self._p()
            with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
                if state is None:
                    state = self._last = _principal(self.model, p, flat.copy(), tangent)
                return axisymmetric_response(self.model, p, f, tangent, state)

        def hessian(self, x, out=None):
            F = x[0]
            with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
                if _axisymmetric(F):
                    return [_axisymmetric_response(self.model, self._p(), F, tangent=True)]
                S, CC = _second_piola(self.model, self._p(), F, tangent=True)
            A = np.einsum("iI...,IJKL...,kK...->iJkL...", F, CC, F, optimize=True)
            eye = np.eye(3).reshape((3, 3) + (1,) * (F.ndim - 2))
            A += np.einsum("ik...,JL...->iJkL...", eye * np.ones(F.shape[2:]), S)
            return [A]

    _CLASS = IsochoricHyperelastic
    return _CLASS


def _second_piola(model: HyperelasticModel, p, F, tangent: bool):
    r"""Second Piola–Kirchhoff stress S and :math:`\mathbb C = 4\,\partial^2 W/\partial C\partial C`.

    With the eigenvalues :math:`c_a` of :math:`C = F^TF` and :math:`e_a = \tfrac12\ln c_a`, the
    isochoric energy has :math:`\tau_a = \partial W/\partial e_a = g_a - \bar g` (Kirchhoff
    deviator) and :math:`k_{ab} = \partial^2 W/\partial e_a\partial e_b`, the deviatoric
    projection of :math:`h`. Then :math:`S = \sum_a (\tau_a/c_a) M_a` and
    :math:`\mathbb C = 4[\sum_{ab} w_{ab} M_a\otimes M_b + \sum_{a<b}\tfrac12\theta_{ab}
    (M_{ab}+M_{ba})\otimes(M_{ab}+M_{ba})]` with :math:`w_a = \tau_a/(2c_a)`,
    :math:`w_{ab} = k_{ab}/(4c_ac_b) - \delta_{ab}\tau_a/(2c_a^2)` and
    :math:`\theta_{ab} = (w_a - w_b)/(c_a - c_b)` (its limit for :math:`c_a \to c_b`).
    """
    C = np.einsum("kI...,kJ...->IJ...", F, F)
    trailing = C.shape[2:]
    Cm = np.moveaxis(C.reshape(3, 3, -1), -1, 0)  # (n, 3, 3)
    c, N = np.linalg.eigh(Cm)  # (n, 3), (n, 3, 3) columns are eigenvectors
    e = 0.5 * np.log(c)
    ebar = e - e.mean(axis=1, keepdims=True)
    lam = np.exp(ebar).T  # (3, n) isochoric stretches
    g, h = model._gh(lam, p) if tangent else (model._g(lam, p), None)
    g = g.T  # (n, 3)
    tau = g - g.mean(axis=1, keepdims=True)
    M = np.einsum("nIa,nJa->naIJ", N, N)  # (n, a, 3, 3)
    S = np.einsum("na,naIJ->nIJ", tau / c, M, optimize=True)
    CC = None
    if tangent:
        h = np.moveaxis(h, -1, 0)  # (n, 3, 3)
        P = np.eye(3) - 1.0 / 3.0
        k = np.einsum("ac,ncd,bd->nab", P, h, P, optimize=True)
        w = tau / (2.0 * c)
        wab = k / (4.0 * c[:, :, None] * c[:, None, :]) - np.einsum(
            "ab,na->nab", np.eye(3), tau / (2.0 * c**2)
        )
        CC = np.einsum("nab,naIJ,nbKL->nIJKL", wab, M, M, optimize=True)
        for a, b in ((0, 1), (0, 2), (1, 2)):
            dc = c[:, a] - c[:, b]
            near = np.abs(dc) < 1e-6 * (c[:, a] + c[:, b])
            with np.errstate(divide="ignore", invalid="ignore"):
                theta = np.where(
                    near,
                    0.5 * (wab[:, a, a] - wab[:, a, b] + wab[:, b, b] - wab[:, b, a]),
                    (w[:, a] - w[:, b]) / np.where(near, 1.0, dc),
                )
            Mab = np.einsum("nI,nJ->nIJ", N[:, :, a], N[:, :, b])
            G = Mab + np.swapaxes(Mab, 1, 2)
            CC += 0.5 * theta[:, None, None, None, None] * np.einsum("nIJ,nKL->nIJKL", G, G, optimize=True)
        CC = 4.0 * np.moveaxis(CC, 0, -1).reshape((3, 3, 3, 3) + trailing)
    S = np.moveaxis(S, 0, -1).reshape((3, 3) + trailing)
    return S, CC


# The components of a 3×3 tensor that an axisymmetric deformation (z, r in-plane, θ the hoop)
# can make non-zero, in the order 00, 01, 10, 11, 22: their flat indices i·3 + J.
AXI = np.array([0, 1, 3, 4, 8])


def _axisymmetric(F) -> bool:
    """True when F has the block form of an axisymmetric deformation (no in-plane–hoop coupling)."""
    return F.shape[:2] == (3, 3) and not (F[:2, 2].any() or F[2, :2].any())


def _axisymmetric_response(model: HyperelasticModel, p, F, tangent: bool):
    """First Piola–Kirchhoff stress ``P = F S`` or the tangent ``A = ∂P/∂F`` of an axisymmetric F,
    as felupe's full (3, 3, ...) or (3, 3, 3, 3, ...) arrays (:func:`axisymmetric_response`)."""
    trailing = F.shape[2:]
    parts = _axisymmetric_flat(model, p, F.reshape(9, -1)[AXI], tangent)
    if tangent:
        out = np.zeros((81,) + parts.shape[2:])
        out[(9 * AXI[:, None] + AXI[None, :]).ravel()] = parts.reshape((25,) + parts.shape[2:])
        return out.reshape((3, 3, 3, 3) + trailing)
    out = np.zeros((9,) + parts.shape[1:])
    out[AXI] = parts
    return out.reshape((3, 3) + trailing)


def axisymmetric_response(model: HyperelasticModel, p, f, tangent: bool, state: _Principal | None = None):
    r"""P = F S, or the tangent A = ∂P/∂F, on the five components of an axisymmetric F.

    `f` (5, ...) holds F's components 00, 01, 10, 11, 22 (z, r in-plane, θ the hoop); returns
    P in the same order (5, ...) or A (5, 5, ...) (the in-plane–hoop shear entries of F, zero
    in an axisymmetric field, are left out).

    The same spectral formulas as :func:`_second_piola`, on the five components that an
    axisymmetric F has (the in-plane 2×2 block and the hoop stretch): the in-plane eigen-problem
    of C is solved in closed form (angle :math:`\varphi`, :math:`\tan 2\varphi = 2C_{01}/(C_{00}-C_{11})`),
    the hoop direction is an eigenvector, and the tangent is formed only where a test and a trial
    gradient of an axisymmetric field can both be non-zero (the in-plane–hoop shear entries, which
    multiply zeros there, are left zero). About four times faster than the general path.
    """
    shape = np.shape(f)[1:]
    out = _axisymmetric_flat(model, p, np.reshape(f, (5, -1)), tangent, state)
    return out.reshape(out.shape[: 2 if tangent else 1] + shape)


class _Principal(NamedTuple):
    """What the stress and the tangent of :func:`_axisymmetric_flat` share at one f (5, n)."""

    f: np.ndarray
    c: np.ndarray  # (3, n) principal values of C
    lam: np.ndarray  # (3, n) isochoric principal stretches
    tau: np.ndarray  # (3, n) deviatoric principal Kirchhoff stresses
    t: np.ndarray  # (3, n) S's principal values
    h: np.ndarray | None  # (3, 3, n) the model's Hessian, where it was asked for
    cc: np.ndarray  # cos² φ, sin² φ, cos φ sin φ of the in-plane principal angle
    ss: np.ndarray
    cn: np.ndarray


def _principal(model: HyperelasticModel, p, f, hessian: bool) -> _Principal:
    """The principal stretches and stresses of f (5, n) (and the Hessian h if `hessian`)."""
    f00, f01, f10, f11, f22 = f
    c00, c01, c11, c22 = f00**2 + f10**2, f00 * f01 + f10 * f11, f01**2 + f11**2, f22**2
    half, mean = 0.5 * (c00 - c11), 0.5 * (c00 + c11)
    d = np.hypot(half, c01)
    c = np.stack([mean + d, mean - d, c22])  # (3, n)
    phi = 0.5 * np.arctan2(c01, half)
    # the principal directions N_A = (cos φ, sin φ, 0), N_B = (-sin φ, cos φ, 0), N_3 = e_θ;
    # M_a = N_a N_aᵀ: M_A = (c², cs, cs, s²), M_B = (s², -cs, -cs, c²) in-plane, M_3 the hoop
    cs, sn = np.cos(phi), np.sin(phi)
    e = 0.5 * np.log(c)
    lam = np.exp(e - e.mean(axis=0))
    g, h = model._gh(lam, p) if hessian else (model._g(lam, p), None)  # (3, n), (3, 3, n)
    tau = g - g.mean(axis=0)
    return _Principal(f, c, lam, tau, tau / c, h, cs * cs, sn * sn, cs * sn)


def _axisymmetric_flat(model: HyperelasticModel, p, f, tangent: bool, state: _Principal | None = None):
    """:func:`axisymmetric_response` of f (5, n); `state`: its :func:`_principal` if known."""
    if state is None:
        state = _principal(model, p, f, tangent)
    f00, f01, f10, f11, f22 = f
    c, tau, t, cc, ss, cn = state.c, state.tau, state.t, state.cc, state.ss, state.cn
    # S = Σ_a (τ_a / c_a) M_a: S00, S01 (= S10), S11, S22
    s00, s01, s11 = t[0] * cc + t[1] * ss, (t[0] - t[1]) * cn, t[0] * ss + t[1] * cc

    def push(m00, m01, m11):
        """F·M of a symmetric in-plane M: (iJ) = 00, 01, 10, 11, as (4, n)."""
        return np.stack(
            [f00 * m00 + f01 * m01, f00 * m01 + f01 * m11, f10 * m00 + f11 * m01, f10 * m01 + f11 * m11]
        )

    if not tangent:  # P = F S
        return np.concatenate([push(s00, s01, s11), (f22 * t[2])[None]])
    h = state.h if state.h is not None else model._h(state.lam, p)
    # k = P h P with the deviatoric projector P = I - 1/3 (h symmetric)
    rows = h.mean(axis=0)
    k = h - rows[None] - rows[:, None] + rows.mean(axis=0)
    w = tau / (2.0 * c)
    wab = k / (4.0 * c[:, None] * c[None, :]) - np.eye(3)[:, :, None] * (tau / (2.0 * c**2))[None]
    # the in-plane pair's spin term (the pairs with the hoop direction act on zero entries only)
    near = np.abs(c[0] - c[1]) < 1e-6 * (c[0] + c[1])
    theta = np.where(
        near,
        0.5 * (wab[0, 0] - wab[0, 1] + wab[1, 1] - wab[1, 0]),
        (w[0] - w[1]) / np.where(near, 1.0, c[0] - c[1]),
    )
    # The in-plane C = Σ_ab w_ab M_a ⊗ M_b + ½ θ G ⊗ G has rank 3 (M_0, M_1 and G = N_A N_Bᵀ +
    # N_B N_Aᵀ), so its push-forward A_iJkL = 4 F_iI C_IJKL F_kK is a sum of outer products of
    # F·M_0, F·M_1 and F·G; the hoop column is 4 F22 Σ_a w_aθ F·M_a; plus δ_ik S_JL.
    m0, m1 = push(cc, cn, ss), push(ss, -cn, cc)
    gg = push(-2.0 * cn, cc - ss, 2.0 * cn)
    A = np.empty((5, 5) + f00.shape)
    w00, w01, w11 = 4.0 * wab[0, 0], 4.0 * wab[0, 1], 4.0 * wab[1, 1]
    for P in range(4):
        a0, a1 = w00 * m0[P] + w01 * m1[P], w01 * m0[P] + w11 * m1[P]
        for Q in range(P, 4):
            A[P, Q] = A[Q, P] = a0 * m0[Q] + a1 * m1[Q] + 2.0 * theta * gg[P] * gg[Q]
    A[:4, 4] = A[4, :4] = 4.0 * f22 * (wab[0, 2] * m0 + wab[1, 2] * m1)
    A[4, 4] = 4.0 * f22 * f22 * wab[2, 2] + t[2]
    # the geometric part δ_ik S_JL
    for i in (0, 2):
        A[i, i] += s00
        A[i, i + 1] += s01
        A[i + 1, i] += s01
        A[i + 1, i + 1] += s11
    return A
