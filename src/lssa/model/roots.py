"""Bracketed scalar roots, elementwise over arrays, in numpy alone (no scipy import at start-up).

:func:`find_root` has the call and the result of :func:`scipy.optimize.elementwise.find_root`
(``x``, ``f_x``, ``success``, ``status``, ``nit``, ``nfev``, ``bracket``, ``f_bracket``, with
scipy's status codes), so that the solvers can use either; importing ``scipy.optimize`` takes
longer than importing numpy, and ``lssa limits`` should start about as fast as numpy does.

The method is Chandrupatla's (T. R. Chandrupatla, "A new hybrid quadratic/bisection algorithm
for finding the zero of a nonlinear function without using derivatives", Advances in
Engineering Software 28 (1997) 145-149), the one scipy uses: each step either interpolates
inverse-quadratically through the last three points, when that is safe (the criterion of the
paper), or bisects, and the bracket always holds a sign change, so it converges whenever the
function is continuous on the bracket. Ours adds one safeguard: after two steps that did not halve
the bracket, a bisection.

>>> import numpy as np
>>> r = find_root(lambda x, c: x**2 - c, (np.zeros(3), np.full(3, 3.0)), args=(np.array([1.0, 2.0, 4.0]),))
>>> r.x.round(12).tolist(), r.success.tolist(), r.status.tolist()
([1.0, 1.414213562373, 2.0], [True, True, True], [0, 0, 0])
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["RootResult", "find_root", "CONVERGED", "SIGN_ERROR", "MAX_ITERATIONS", "VALUE_ERROR"]

#: Status codes, as scipy.optimize.elementwise's.
CONVERGED, SIGN_ERROR, MAX_ITERATIONS, VALUE_ERROR = 0, -1, -2, -3


@dataclass(frozen=True)
class RootResult:
    """What :func:`find_root` found, elementwise (the fields of scipy's result)."""

    x: np.ndarray
    f_x: np.ndarray
    success: np.ndarray
    status: np.ndarray
    nit: np.ndarray
    nfev: np.ndarray
    bracket: tuple[np.ndarray, np.ndarray]
    f_bracket: tuple[np.ndarray, np.ndarray]


def find_root(f, init, *, args=(), tolerances=None, maxiter: int = 2500) -> RootResult:
    """The root of ``f(x, *args)`` inside the bracket ``init = (a, b)``, elementwise.

    Parameters
    ----------
    f : callable
        ``f(x, *args)``, elementwise over arrays broadcast like `x` and `args`.
    init : (array_like, array_like)
        Ends of the bracket; ``f(a)`` and ``f(b)`` must not have the same sign.
    args : tuple of array_like
        Further arguments, broadcast with the bracket.
    tolerances : dict, optional
        ``xatol``, ``xrtol``, ``fatol``, ``frtol`` as in scipy (defaults: 4 × the smallest normal
        float, 4 × machine epsilon, the smallest normal float, 0).
    maxiter : int
        Iterations at most (bisection alone halves the range of doubles in about 2100 steps).

    Returns
    -------
    RootResult
        ``status`` 0 where converged, -1 where the bracket has no sign change, -2 where
        `maxiter` was reached, -3 where f was not finite; ``x`` is NaN where not converged.
    """
    tol = {
        "xatol": 4 * np.finfo(float).tiny,
        "xrtol": 4 * np.finfo(float).eps,
        "fatol": np.finfo(float).tiny,
        "frtol": 0.0,
        **(tolerances or {}),
    }
    a, b, *rest = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (*init, *args)))
    shape = a.shape
    a, b = a.ravel().copy(), b.ravel().copy()
    rest = [r.ravel() for r in rest]

    def evaluate(x, active):
        out = np.full(x.shape, np.nan)
        if active.any():
            out[active] = np.asarray(f(x[active], *(r[active] for r in rest)), dtype=float)
        return out

    every = np.ones(a.shape, bool)
    fa, fb = evaluate(a, every), evaluate(b, every)
    nfev = np.full(a.shape, 2)
    nit = np.zeros(a.shape, int)
    status = np.full(a.shape, MAX_ITERATIONS)
    x = np.full(a.shape, np.nan)
    fx = np.full(a.shape, np.nan)

    bad = ~(np.isfinite(fa) & np.isfinite(fb))
    status[bad] = VALUE_ERROR
    exact_a, exact_b = ~bad & (fa == 0), ~bad & (fb == 0) & (fa != 0)
    for mask, end, fend in ((exact_a, a, fa), (exact_b, b, fb)):
        x[mask], fx[mask], status[mask] = end[mask], 0.0, CONVERGED
    same = ~bad & ~exact_a & ~exact_b & (np.sign(fa) == np.sign(fb))
    status[same] = SIGN_ERROR
    active = status == MAX_ITERATIONS
    # x1: newest point, x2: the other end of the bracket, x3: the point before; t: step fraction
    x1, f1, x2, f2 = b.copy(), fb.copy(), a.copy(), fa.copy()
    x3, f3 = a.copy(), fa.copy()
    t = np.full(a.shape, 0.5)
    width = np.abs(x2 - x1)
    slow = np.zeros(a.shape, int)
    fa_tol = np.maximum(tol["fatol"], tol["frtol"] * np.minimum(np.abs(fa), np.abs(fb)))
    for _ in range(maxiter):
        if not active.any():
            break
        xt = np.where(active, x1 + t * (x2 - x1), x1)
        ft = evaluate(xt, active)
        nfev += active
        nit += active
        nonfinite = active & ~np.isfinite(ft)
        status[nonfinite] = VALUE_ERROR
        active &= ~nonfinite
        keep = active & (np.sign(ft) == np.sign(f1))  # the root stays between x2 and xt
        swap = active & ~keep  # the root is between x1 and xt: x1 becomes the far end
        x3 = np.where(keep, x1, np.where(swap, x2, x3))
        f3 = np.where(keep, f1, np.where(swap, f2, f3))
        x2 = np.where(swap, x1, x2)
        f2 = np.where(swap, f1, f2)
        x1 = np.where(active, xt, x1)
        f1 = np.where(active, ft, f1)
        best_is_1 = np.abs(f1) < np.abs(f2)
        xm = np.where(best_is_1, x1, x2)
        fm = np.where(best_is_1, f1, f2)
        xtol = 2 * tol["xrtol"] * np.abs(xm) + tol["xatol"]
        previous, width = width, np.abs(x2 - x1)
        slow = np.where(width > 0.5 * previous, slow + 1, 0)
        with np.errstate(divide="ignore", invalid="ignore"):
            tl = np.where(width > 0, xtol / width, np.inf)
        done = active & ((tl > 0.5) | (np.abs(fm) <= fa_tol))
        x[done], fx[done], status[done] = xm[done], fm[done], CONVERGED
        active &= ~done
        with np.errstate(divide="ignore", invalid="ignore"):
            xi = (x1 - x2) / (x3 - x2)
            phi = (f1 - f2) / (f3 - f2)
            quadratic = (phi**2 < xi) & ((1 - phi) ** 2 < 1 - xi)
            t_iqi = f1 / (f2 - f1) * f3 / (f2 - f3) + (x3 - x1) / (x2 - x1) * f1 / (f3 - f1) * f2 / (f3 - f2)
        # a safeguard of ours (as in Brent's method): after two steps that did not halve the
        # bracket, bisect, so that a root near 0 with an absolute tolerance of a few denormals
        # is still reached in about as many steps as bisection takes
        t = np.where(quadratic & np.isfinite(t_iqi) & (slow < 2), t_iqi, 0.5)
        t = np.clip(t, np.minimum(tl, 0.5), np.maximum(1 - tl, 0.5))
    lo, hi = np.minimum(x1, x2), np.maximum(x1, x2)
    flo, fhi = np.where(x1 < x2, f1, f2), np.where(x1 < x2, f2, f1)

    def shaped(v):
        return v.reshape(shape)

    return RootResult(
        shaped(x),
        shaped(fx),
        shaped(status == CONVERGED),
        shaped(status),
        shaped(nit),
        shaped(nfev),
        (shaped(lo), shaped(hi)),
        (shaped(flo), shaped(fhi)),
    )
