"""The chamber's follower pressure as a felupe item, on the five components of an axisymmetric F.

:class:`AxisymmetricPressure` is felupe's :class:`~felupe.SolidBodyPressure` (the same field,
update and sign: δW = −p ∫ δu · J F⁻ᵀ N dA, assembled with the multiplier −1) whose vector and
matrix are integrated directly: with F block-diagonal (in-plane 2×2 and the hoop stretch) and the
normal N in the (z, r) plane, J F⁻ᵀ N has two components and its derivative by F ten non-zero
entries. felupe's general form builds the full 3×3×3 area-change gradient and four cartesian forms
at every call. Same results to round-off (``tests/fem/test_fem_solid.py``), in a fifth of the time
of a tangent (``benchmarks/bench_fem.py``).
"""

from __future__ import annotations

import numpy as np

__all__ = ["AxisymmetricPressure"]

_CLASS = None


def _pressure_class():
    import felupe as fem

    from .solid import AXI, ENTRIES, axisymmetric_gradients, det_hessian_entries

    class _AxisymmetricPressure(fem.SolidBodyPressure):
        __doc__ = AxisymmetricPressure.__doc__

        def __init__(self, field, pressure=None):
            region = field.region
            R = field[0].radius  # (q, c)
            self._w = 2.0 * np.pi * R * region.dV  # (q, c) [mm²]
            self._h = np.broadcast_to(region.h, (region.h.shape[0],) + R.shape)  # (a, q, c)
            self._g = axisymmetric_gradients(region, R)  # the trial's gradient entries (a, s, q, c)
            super().__init__(field, pressure)
            # felupe's forms of the field, for their assembly of the integrated values
            self._linear = fem.IntegralForm(fun=[np.zeros((3, 1, 1))], v=field, dV=region.dV, grad_v=[False])
            self._bilinear = fem.IntegralForm(
                fun=[np.zeros((3, 3, 3, 1, 1))], v=field, u=field, dV=region.dV, grad_v=[False], grad_u=[True]
            )

        def _state(self, field, pressure):
            """F's five components (5, q, c), the normal's two and -p times the weights, after an update."""
            if field is not None:
                self._update(field)
            if pressure is not None:
                self.results.pressure = pressure
            F = self.results.kinematics[0]
            return (
                F.reshape((9,) + F.shape[2:])[AXI],
                self._normals[0],
                self._normals[1],
                -self.results.pressure * self._w,
            )

        def _vector(self, field=None, pressure=None, parallel=False, resize=None):
            (f00, f01, f10, f11, f22), n0, n1, scale = self._state(field, pressure)
            # J F⁻ᵀ N: the cofactor of F on N (its hoop component is zero: N has none)
            a = np.stack(
                [(f22 * (f11 * n0 - f10 * n1)) * scale, (f22 * (f00 * n1 - f01 * n0)) * scale]
            )  # (i, q, c)
            values = np.einsum("aqc,iqc->aic", self._h, a)
            self.results.force = self._linear.assemble(values=[values])
            if resize is not None:
                self.results.force.resize(*resize.shape)
            return self.results.force

        def _matrix(self, field=None, pressure=None, parallel=False, resize=None):
            f, n0, n1, scale = self._state(field, pressure)
            n = (n0, n1)
            # ∂(J F⁻ᵀ N)_i / ∂F_kL = Σ_J ∂²J/∂F_iJ∂F_kL N_J, by the trial's (k, s) (ENTRIES); the hoop
            # row (i, J) = (θ, θ) meets N_θ = 0
            D = np.zeros((2, 2, 3) + f.shape[1:])  # (i, k, s, q, c)
            for P, Q, value in det_hessian_entries(f):
                for row, column in ((P, Q), (Q, P)):
                    if row < 4:
                        i, J = divmod(row, 2)
                        D[(i, *ENTRIES[column])] += value * n[J]
            D *= scale
            values = np.einsum("aqc,iksqc,bsqc->aibkc", self._h, D, self._g, optimize=True)
            self.results.stiffness = self._bilinear.assemble(values=[values])
            if resize is not None:
                self.results.stiffness.resize(*resize.shape)
            return self.results.stiffness

    return _AxisymmetricPressure


def AxisymmetricPressure(field, pressure=None):  # noqa: N802 - a class made on first use (felupe is an extra)
    """felupe's follower pressure on an axisymmetric boundary, assembled on F's five components.

    Parameters
    ----------
    field : felupe.FieldContainer
        One :class:`~felupe.FieldAxisymmetric` field on a boundary region (``ensure_3d=True``).
    pressure : float, optional
        The pressure [MPa] (default 0; set it with ``update``).
    """
    global _CLASS
    if _CLASS is None:
        _CLASS = _pressure_class()
    return _CLASS(field, pressure)
