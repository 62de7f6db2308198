r"""Least-squares fits of hyperelastic models to stretch–stress data of one or more load cases.

The objective is the sum of squared, weighted residuals over all data sets :math:`d`

.. math::

    \Phi(p) = \sum_d w_d \sum_i r_{di}^2, \qquad
    r_{di} = P_d(\lambda_{di}; p) - P_{di} \;\text{(absolute)} \quad\text{or}\quad
    r_{di} = \frac{P_d(\lambda_{di}; p) - P_{di}}{|P_{di}|} \;\text{(relative)}

with the nominal stress :math:`P` [MPa]. Points with zero stress carry no relative information
and are left out of a relative objective (they still count in RMS and R²). The Jacobian is
analytic (:meth:`HyperelasticModel.stress_jacobian`). For the models whose stress is linear in
the parameters (neo-Hookean, Mooney–Rivlin, Yeoh, polynomial) the fit is a linear least-squares
problem, solved exactly (:func:`numpy.linalg.lstsq`, or :func:`scipy.optimize.lsq_linear` with
bounds); the others use :func:`scipy.optimize.least_squares` from several starts (Ogden: 12),
keeping the best and counting how many starts reached it.

Standard errors come from the Jacobian at the optimum,
:math:`\mathrm{cov} = s^2 (J^T J)^{-1}` with :math:`s^2 = \Phi/(m - n)` (m points, n parameters),
and each parameter is judged by the one criterion of :mod:`lssa.identifiability` (not
identifiable, not significant, identified; the scale of a modulus is the fit's initial shear
modulus): a fit with a parameter the data cannot pin has status ``"not identifiable"``.

>>> import numpy as np
>>> from lssa.materials import fit, MODELS, TPU85A_MR5
>>> stretch = np.linspace(1.0, 7.6, 34)
>>> stress = MODELS["mooney_rivlin_5"].stress("uniaxial", stretch, **TPU85A_MR5)
>>> result = fit("mooney_rivlin_5", {"uniaxial": (stretch, stress)})
>>> result.converged, round(result.parameters["C10"], 6)
(True, -3.1992)
"""

from __future__ import annotations

from typing import Mapping

import numpy as np

from ..errors import InputError
from ..identifiability import IDENTIFIABLE_COND  # noqa: F401 (IDENTIFIABLE_COND: the rank test's limit, kept here)
from ..identifiability import uncertainty as _uncertainty
from .data import _ERRORS, LoadCaseData, _check_range, _fit_mask, as_data
from .loadcases import check_loadcase, principal_stretches
from .models import HyperelasticModel, _stack, get_model  # noqa: F401 (HyperelasticModel: type in docs)
from .results import MaterialFit, ModelComparison, material_identifiability

__all__ = ["LoadCaseData", "MaterialFit", "ModelComparison", "fit", "fit_models", "as_data"]


def fit(
    model,
    data,
    *,
    error: str = "relative",
    weights: Mapping[str, float] | None = None,
    strain_range=None,
    bounds: Mapping[str, tuple[float, float]] | None = None,
    x0: Mapping[str, float] | None = None,
    starts: int | None = None,
    max_nfev: int | None = None,
) -> MaterialFit:
    """Fit a hyperelastic model to stretch–stress data by least squares.

    Parameters
    ----------
    model : str or HyperelasticModel
        A model name (:func:`lssa.materials.get_model`), e.g. ``"mooney_rivlin_5"``.
    data : LoadCaseData, list of LoadCaseData, or dict
        The data; a dict maps a load case to ``(stretch [-], nominal stress [MPa])``.
    error : {"relative", "absolute"}, default "relative"
        Residuals divided by the measured stress (normalized, like ANSYS's default) or not.
    weights : dict, optional
        Load case -> weight multiplying its squared residuals (default 1; a data set's own
        ``weight`` multiplies this).
    strain_range : (float, float) or dict, optional
        Engineering strain range :math:`[\\varepsilon_0, \\varepsilon_1]` of the points fitted,
        for all data sets or per load case (a data set's own ``strain_range`` wins).
    bounds : dict, optional
        Parameter -> (lower, upper) [MPa, or - for exponents]; others are free (within the
        model's domain). No default bounds: for Ogden the unbounded least-squares optimum is
        returned, and if it is degenerate (:attr:`MaterialFit.degenerate`) the status says so;
        ``bounds={"alpha1": (-20, 20), ...}`` gives a bounded fit (``docs/materials.md``).
    x0 : dict, optional
        One starting point instead of the model's own starts (nonlinear models only).
    starts : int, optional
        Use only the first `starts` of the model's starting points (Ogden: 12).
    max_nfev : int, optional
        Limit of residual evaluations per start (passed to ``least_squares``).

    Returns
    -------
    MaterialFit
        With ``converged=False`` (and the best point found) if the optimizer did not converge.

    Raises
    ------
    InputError
        Unknown model, load case or error kind; fewer fitted points than parameters; bad bounds.
    """
    model = get_model(model)
    datasets = as_data(data)
    if error not in _ERRORS:
        raise InputError(f"unknown error kind {error!r}; expected relative or absolute", where="error")
    if isinstance(strain_range, Mapping):
        strain_range = {check_loadcase(k): _check_range(v, "strain range") for k, v in strain_range.items()}
    elif strain_range is not None:
        strain_range = _check_range(strain_range, "strain range")
    weights = {check_loadcase(k): float(v) for k, v in (weights or {}).items()}
    for lc, w in weights.items():
        if not (np.isfinite(w) and w > 0):
            raise InputError(f"weight of {lc} must be a positive number, got {w!r}", where="weights")

    # the points fitted, all load cases together: principal stretches (3, m), stress, residual scale
    lams, stresses, scales = [], [], []
    for d in datasets:
        m = _fit_mask(d, strain_range)
        lam, P = d.stretch[m], d.stress[m]
        if error == "relative":
            keep = P != 0
            lam, P = lam[keep], P[keep]
            scale = 1.0 / np.abs(P)
        else:
            scale = np.ones_like(P)
        if lam.size:
            lams.append(_stack(principal_stretches(d.loadcase, lam)))
            stresses.append(P)
            scales.append(scale * np.sqrt(d.weight * weights.get(d.loadcase, 1.0)))
    npar = len(model.parameter_names)
    npts = sum(P.size for P in stresses)
    if npts < npar:
        if isinstance(strain_range, (tuple, list)):
            within = f"within the strain range {strain_range[0]:g} to {strain_range[1]:g} (--strain-range)"
        else:
            within = "within the strain ranges" if strain_range is not None else "in the data"
        raise InputError(
            f"{npts} data points to fit {within} ({error} error), but {model.name} has "
            f"{npar} parameters; give at least {npar} points",
            where=model.name,
        )
    lam_all, P_all, s_all = np.concatenate(lams, axis=1), np.concatenate(stresses), np.concatenate(scales)
    if not np.any(P_all != 0):
        raise InputError(
            f"all {npts} stresses fitted are zero: the data carry no stiffness to fit", where=model.name
        )
    lower, upper = model.bounds(lam_all)
    if bounds:
        lower, upper = lower.copy(), upper.copy()
        for k, (lo, hi) in bounds.items():
            if k not in model.parameter_names:
                raise InputError(
                    f"bound on unknown parameter {k!r}; expected one of {', '.join(model.parameter_names)}",
                    where="bounds",
                )
            i = model.parameter_names.index(k)
            lower[i], upper[i] = max(lower[i], float(lo)), min(upper[i], float(hi))
            if not lower[i] < upper[i]:
                raise InputError(f"empty range for {k}: {lo!r} to {hi!r}", where="bounds")
    target = P_all * s_all

    def residuals(p):
        return model._stress_lam(lam_all, p) * s_all - target

    def jacobian(p):
        return model._jacobian_lam(lam_all, p) * s_all[:, None]

    if model.linear:
        bounded = bool(np.isfinite(lower).any() or np.isfinite(upper).any())
        p, converged, message, nfev, nstarts, at_best = _solve_linear(
            jacobian(np.ones(npar)), target, lower, upper, bounded
        )
    else:
        if x0 is not None:
            start_points = [model.vector(dict(x0))]
        else:
            start_points = model.start(lam_all, P_all)
            if starts is not None:
                start_points = start_points[: max(1, int(starts))]
        p, converged, message, nfev, nstarts, at_best = _solve_nonlinear(
            model, residuals, jacobian, target, start_points, lower, upper, max_nfev
        )

    r = residuals(p)
    objective = float(r @ r)
    with np.errstate(over="ignore", invalid="ignore"):
        J_opt = jacobian(p)
    se, corr, rank, null = _uncertainty(J_opt, objective, npts, npar)
    structural = bool(rank == npar and np.all(np.isfinite(se)))
    verdict = material_identifiability(model, model.parameters(p), model.parameters(se), corr)
    identifiable = structural and verdict.identifiable
    if not structural:
        unidentified = (
            f"rank {rank} of {npar}: the data determine " + _describe_null(model.parameter_names, null)
            if rank < npar
            else _describe_null(model.parameter_names, null)
        )
    else:  # the one criterion (lssa.identifiability): what it flags, and why
        unidentified = verdict.describe()
    rms, r2_lc, ss_res, ss_all = {}, {}, 0.0, []
    for d in datasets:
        m = _fit_mask(d, strain_range)
        if not m.any():
            continue
        e = model._stress(d.loadcase, d.stretch[m], p) - d.stress[m]
        lc = d.loadcase
        rms[lc] = float(np.sqrt(np.mean(e**2)))
        ss = float(e @ e)
        ss_res += ss
        ss_all.append(d.stress[m])
        dev = d.stress[m] - d.stress[m].mean()
        r2_lc[lc] = float(1.0 - ss / (dev @ dev)) if dev @ dev > 0 else float("nan")
    allP = np.concatenate(ss_all)
    dev = allP - allP.mean()
    r2 = float(1.0 - ss_res / (dev @ dev)) if dev @ dev > 0 else float("nan")
    return MaterialFit(
        model=model.name,
        parameters=model.parameters(p),
        standard_errors=model.parameters(se),
        correlation=corr,
        error=error,
        objective=objective,
        rms=rms,
        r2=r2,
        r2_by_loadcase=r2_lc,
        converged=bool(converged and np.isfinite(objective)),
        message=message if np.isfinite(objective) else f"{message}; objective not finite",
        starts=nstarts,
        starts_at_best=at_best,
        nfev=nfev,
        data=datasets,
        strain_range=strain_range,
        identifiable=identifiable,
        unidentified=unidentified,
        rank=rank,
    )


def _solve_linear(A, b, lower, upper, bounded):
    if not bounded:
        p, _, rank, sv = np.linalg.lstsq(A, b, rcond=None)
        n = A.shape[1]
        msg = "linear least squares, exact solution"
        if rank < n:
            msg += f"; rank {rank} < {n} parameters: not all parameters identifiable, minimum-norm solution"
        return p, True, msg, 1, 1, 1
    from scipy.optimize import lsq_linear

    res = lsq_linear(A, b, bounds=(lower, upper), method="bvls")
    return res.x, bool(res.success), f"bounded linear least squares: {res.message}", int(res.nit or 1), 1, 1


def _solve_nonlinear(model, residuals, jacobian, target, starts, lower, upper, max_nfev):
    """Least squares from each start; the best is kept.

    If the bounds leave the model's moduli free, the moduli are eliminated (variable projection,
    Golub & Pereyra, SIAM J. Numer. Anal. 10 (1973) 413): for given exponents they follow by
    linear least squares, and only the exponents are iterated on, with the exact Jacobian of the
    projected residuals. This is far better conditioned than iterating on all parameters.
    """
    from scipy.optimize import least_squares

    n = len(starts[0])
    lin = np.array(model.linear_indices, dtype=int)
    nl = np.array([i for i in range(n) if i not in set(lin)], dtype=int)
    separable = (
        lin.size > 0 and nl.size > 0 and not (np.isfinite(lower[lin]).any() or np.isfinite(upper[lin]).any())
    )
    if separable:
        fun, jac, moduli = _projected(jacobian, target, lin, nl, n, getattr(model, "paired_terms", False))
        lo, hi = lower[nl], upper[nl]
    else:
        fun, jac, lo, hi = residuals, jacobian, lower, upper
    bounded = bool(np.isfinite(lo).any() or np.isfinite(hi).any())

    best, costs, nfev = None, [], 0
    best_start = (np.inf, None)  # the best start point itself (full parameters), objective
    for x0 in starts:
        x0 = np.asarray(x0, dtype=float)
        with np.errstate(all="ignore"):
            p0 = np.clip(x0, lower, upper)
            r0 = residuals(p0)
            c0 = float(r0 @ r0)
        if np.isfinite(c0) and c0 < best_start[0]:
            best_start = (c0, p0)
        x0 = x0[nl] if separable else x0
        if bounded:  # strictly inside the bounds: 1e-6 (1 + |bound|) in, at most a quarter of the range
            with np.errstate(invalid="ignore"):
                quarter = 0.25 * (hi - lo)  # inf where a side is open
                x0 = np.minimum(
                    np.maximum(
                        x0, np.where(np.isfinite(lo), lo + np.minimum(1e-6 * (1 + np.abs(lo)), quarter), x0)
                    ),
                    np.where(np.isfinite(hi), hi - np.minimum(1e-6 * (1 + np.abs(hi)), quarter), x0),
                )
        with np.errstate(all="ignore"):
            f0 = fun(x0)
            if not np.all(np.isfinite(f0)) or np.max(np.abs(f0)) >= 1e100:
                continue
            try:
                res = least_squares(
                    fun,
                    x0,
                    jac=jac,
                    bounds=(lo, hi) if bounded else (-np.inf, np.inf),
                    method="trf" if bounded else "lm",
                    max_nfev=max_nfev,
                    ftol=1e-10,
                    xtol=1e-10,
                    gtol=1e-10,
                )
            except (ValueError, np.linalg.LinAlgError):
                continue
        nfev += int(res.nfev)
        cost = 2.0 * float(res.cost)
        if not np.isfinite(cost):
            continue
        costs.append(cost)
        if best is None or cost < best[0]:
            best = (cost, res)
    if best is None:
        return np.asarray(starts[0], float), False, "no start gave finite residuals", nfev, len(starts), 0
    cost, res = best
    at_best = sum(1 for c in costs if c <= cost * (1 + 1e-6) + 1e-14)
    if separable:
        p = np.zeros(n)
        p[nl], p[lin] = res.x, moduli(res.x)
    else:
        p = res.x
    converged = res.status > 0
    msg = res.message if converged else f"did not converge: {res.message}"
    with np.errstate(all="ignore"):
        r = residuals(p)
        final = float(r @ r)
    if not final <= best_start[0]:
        # never worse than a start: the projected objective at a start is at most the full one
        # there and the optimizer only accepts descent, so this is a safeguard against rounding
        p, converged = best_start[1], False
        msg = f"the optimizer ended above its best start ({final:.6g} > {best_start[0]:.6g}); returned the start"
    p = model.canonical(p)
    if len(starts) > 1:
        msg += f"; {at_best} of {len(starts)} starts reached the best objective"
    return p, converged, msg, nfev, len(starts), at_best


def _linear_part(jacobian, lin, nl, n, x, paired=False):
    """A (columns of the moduli) and D (m, n_lin, n_nl): d column j / d exponent k, at exponents x.

    With `paired` (the model's ``paired_terms``: modulus j's column depends only on exponent j,
    as in Ogden's model) one Jacobian at unit moduli gives both, D being diagonal in (j, k).
    """
    p = np.zeros(n)
    p[nl] = x
    if paired:
        p[lin] = 1.0
        J = jacobian(p)
        D = np.zeros((J.shape[0], lin.size, nl.size))
        k = np.arange(lin.size)
        D[:, k, k] = J[:, nl]
        return J[:, lin], D
    A, D = [], []
    for j in lin:
        p[lin] = 0.0
        p[j] = 1.0
        J = jacobian(p)
        A.append(J[:, j])
        D.append(J[:, nl])
    return np.array(A).T, np.stack(D, axis=1)


def _projected(jacobian, target, lin, nl, n, paired=False):
    """The projected residuals r(x) = A(x) mu(x) - b, mu(x) = A(x)^+ b, and their exact Jacobian.

    The columns of A are scaled to unit norm before the SVD: Ogden's columns lam^alpha differ by
    many orders of magnitude (1e14 at alpha = 17 against 1 at alpha = 1 on Treloar's data), and a
    rank cut-off relative to the largest singular value of the unscaled A would drop the small
    columns, so that the optimizer would minimize a different, discontinuous function than the
    true residual. The moduli reported (`moduli`) come from the same solve as the objective.

    The Jacobian is Golub & Pereyra's full form, -(P_perp D_k A^+ + (P_perp D_k A^+)^T) b with
    D_k = dA/dx_k, evaluated as P_perp D_k mu - (A^+)^T D_k^T r.
    """
    cache = {}

    def solve(x):
        key = x.tobytes()
        if key not in cache:
            cache.clear()
            A, D = _linear_part(jacobian, lin, nl, n, x, paired)
            if not (np.all(np.isfinite(A)) and np.all(np.isfinite(D))):
                # outside the model's numerical range (overflow): a huge residual makes the
                # optimizer reject the step (and keeps LAPACK away from non-finite input)
                cache[key] = None
                return None
            c = np.sqrt(np.einsum("mj,mj->j", A, A))
            c[c == 0] = 1.0
            U, S, Vt = np.linalg.svd(A / c, full_matrices=False)
            # the cut-off of numpy.linalg.lstsq, on the scaled columns
            tol = np.finfo(float).eps * max(A.shape) * (S[0] if S.size else 0.0)
            keep = S > tol if S.size and S[0] > 0 else np.zeros(S.size, bool)
            U, S, Vt = U[:, keep], S[keep], Vt[keep]
            mu = (Vt.T @ ((U.T @ target) / S)) / c
            r = U @ (U.T @ target) - target  # -P_perp b, = A mu - b
            cache[key] = (U, S, Vt, c, mu, r, D)
        return cache[key]

    def fun(x):
        sol = solve(np.asarray(x, dtype=float))
        return np.full(target.size, 1e100) if sol is None else sol[5].copy()

    def jac(x):
        sol = solve(np.asarray(x, dtype=float))
        if sol is None:
            return np.zeros((target.size, nl.size))
        U, S, Vt, c, mu, r, D = sol
        Dmu = np.einsum("mjk,j->mk", D, mu)  # D_k mu
        term1 = Dmu - U @ (U.T @ Dmu)  # P_perp D_k mu
        DTr = np.einsum("mjk,m->jk", D, r) / c[:, None]  # C^-1 D_k^T r
        term2 = U @ ((Vt @ DTr) / S[:, None])  # (A^+)^T D_k^T r, A^+ = C^-1 V S^-1 U^T
        return term1 - term2

    def moduli(x):
        sol = solve(np.asarray(x, dtype=float))
        return None if sol is None else sol[4]

    return fun, jac, moduli


def _describe_null(names, null) -> str:
    """'C10 and C01 only as C10 + C01' style text for the undetermined directions `null` (rows)."""
    if null.shape[0] == 0:
        return "standard errors not finite"
    parts = []
    for v in null:
        if not (np.all(np.isfinite(v)) and np.abs(v).max() > 0):
            parts.append("parameters of very different magnitude only in combination")
            continue
        v = v / np.abs(v).max()
        involved = [k for k in range(v.size) if abs(v[k]) > 1e-6]
        names_v = [names[k] for k in involved]
        if len(involved) == 1:
            parts.append(f"{names_v[0]} (no effect on the fitted stresses)")
        elif len(involved) == 2:
            a, b = involved
            # determined: the combination orthogonal to the null direction, w·p with w ⟂ v
            wa, wb = v[b], -v[a]
            wb, wa = wb / wa, 1.0
            sign = "+" if wb >= 0 else "-"
            parts.append(f"{names[a]} and {names[b]} only as {names[a]} {sign} {abs(wb):.4g}·{names[b]}")
        else:
            dirs = ", ".join(f"{v[k]:+.3g}·{names[k]}" for k in involved)
            parts.append(f"{', '.join(names_v)} only in combination (undetermined direction {dirs})")
    return "; ".join(parts)


def fit_models(models, data, **kwargs) -> ModelComparison:
    """Fit several models to the same data (``models="all"`` for every model in MODELS).

    Parameters
    ----------
    models : str or list of str
        Model names, or ``"all"``.
    data : LoadCaseData, list of LoadCaseData, or dict
        As for :func:`fit`.
    **kwargs
        Keyword arguments of :func:`fit` (error, weights, strain_range ...).

    Returns
    -------
    ModelComparison
    """
    from .models import MODELS

    if isinstance(models, str):
        models = [models]
    names = []
    for m in models:
        if m == "all":
            names += [k for k in MODELS if k != "yeoh"]
        else:
            names.append(get_model(m).name)
    names = list(dict.fromkeys(names))
    return ModelComparison({name: fit(name, data, **kwargs) for name in names})
