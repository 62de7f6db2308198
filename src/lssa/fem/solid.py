"""The sleeve's wall as a felupe solid, assembled on the five components of an axisymmetric F.

:class:`AxisymmetricSolid` is felupe's :class:`~felupe.SolidBodyNearlyIncompressible` (the same
fields, state, condensed pressure and volume ratio per cell, checkpoints) whose vector and matrix
are integrated on the components that an axisymmetric deformation gradient can make non-zero:
the in-plane 2×2 block and the hoop stretch (00, 01, 10, 11, 22; z, r in-plane, θ the hoop).
felupe's general axisymmetric form sums four cartesian forms of the full 3×3×3×3 tangent; here
each integration point's tangent is a 5×5 matrix and the integrals are two small contractions.
Same equations, same results to round-off (``tests/fem/test_fem_solid.py`` compares the two),
about half the time of an assembly (``benchmarks/bench_fem.py``).
"""

from __future__ import annotations

import numpy as np

from ..materials.exporters import AXI  # the five components of an axisymmetric 3×3 tensor: 00, 01, 10, 11, 22

__all__ = ["AXI", "ENTRIES", "AxisymmetricSolid", "axisymmetric_gradients", "cofactor", "det_hessian_entries"]


#: For each of the five components of δF (00, 01, 10, 11, 22) the displacement component i (0: z,
#: 1: r) and the shape-function gradient entry s (0: ∂/∂z, 1: ∂/∂r, 2: the hoop N/R) it comes
#: from: δF_iJ = δu_i ∂N/∂X_J, δF_22 = δu_r N/R.
ENTRIES = ((0, 0), (0, 1), (1, 0), (1, 1), (1, 2))


def cofactor(f):
    """∂J/∂F on the five components f (5, ...) of an axisymmetric F, J = F22 (F00 F11 − F01 F10)."""
    f00, f01, f10, f11, f22 = f
    return np.stack([f22 * f11, -f22 * f10, -f22 * f01, f22 * f00, f00 * f11 - f01 * f10])


def det_hessian_entries(f):
    """The non-zero entries ``(P, Q, ∂²J/∂F_P∂F_Q)``, P < Q, of J's Hessian on the five components
    (symmetric, zero diagonal; J = F22 (F00 F11 − F01 F10))."""
    f00, f01, f10, f11, f22 = f
    return ((0, 3, f22), (1, 2, -f22), (0, 4, f11), (3, 4, f00), (1, 4, -f10), (2, 4, -f01))


def axisymmetric_gradients(region, radius) -> np.ndarray:
    """The non-zero entries (a, 3, q, c) of a shape function's gradient in an axisymmetric field:
    ∂N/∂z, ∂N/∂r and the hoop entry N/R, at the region's integration points (`radius` (q, c))."""
    dhdX = region.dhdX  # (a, J, q, c)
    g = np.empty((dhdX.shape[0], 3) + dhdX.shape[2:])
    g[:, :2] = dhdX
    g[:, 2] = region.h / radius  # h: (a, q, 1) or (a, q, c)
    return g


def _fast_solid_class():
    import felupe as fem

    class _AxisymmetricSolid(fem.SolidBodyNearlyIncompressible):
        __doc__ = AxisymmetricSolid.__doc__

        def __init__(self, umat, field, bulk):
            region = field.region
            R = field[0].radius  # (q, c)
            self._g = axisymmetric_gradients(region, R)  # g[a, s, q, c]
            self._w = 2.0 * np.pi * R * region.dV  # (q, c) [mm³]
            # the integrands' (i, s) arrays: the entries no component fills ((0, 2): the axial
            # displacement has no hoop strain) stay zero, the others are overwritten at each use
            self._Pt = np.zeros((2, 3) + R.shape)
            self._D = np.zeros((2, 3, 2, 3) + R.shape)
            self._last_shape = None  # (f, its _shape_gradient)
            super().__init__(umat, field, bulk)
            # felupe's forms of the field, for their assembly of the integrated values
            self._linear = fem.IntegralForm(fun=[np.zeros((3, 3, 1, 1))], v=field, dV=region.dV)
            self._bilinear = fem.IntegralForm(
                fun=[np.zeros((3, 3, 3, 3, 1, 1))], v=field, u=field, dV=region.dV
            )

        # --- five-component kinematics and integrals -------------------------------------------

        @staticmethod
        def _parts(F):
            """The five components (5, q, c) of F (3, 3, q, c)."""
            return F.reshape((9,) + F.shape[2:])[AXI]

        def _integrate(self, P):
            """∫ δF : P dV on each cell, P (5, q, c) → (a, i, c) as felupe's linear forms."""
            Pw = P * self._w
            Pt = self._Pt
            for component, (i, s) in enumerate(ENTRIES):
                Pt[i, s] = Pw[component]
            return np.einsum("asqc,isqc->aic", self._g, Pt)

        def _shape_gradient(self, f):
            """(h, v, ∂J/∂F): ∫ δF : ∂J/∂F dV (a, i, c), the deformed cell volumes ∫ J dV (c) and the
            cofactor (5, q, c). The last f's are kept: the residual, the tangent and the next
            linearization of the volume ratio ask for them at the same F."""
            last = self._last_shape
            if last is not None and np.array_equal(last[0], f):
                return last[1]
            f00, f01, f10, f11, f22 = f
            cof = cofactor(f)
            out = self._integrate(cof), np.einsum("qc,qc->c", f22 * (f00 * f11 - f01 * f10), self._w), cof
            self._last_shape = (f.copy(), out)
            return out

        def _deformation_gradient(self, field):
            """F (3, 3, q, c) of the displacement field, as felupe's ``field.extract()`` (the same
            contractions, so the same values) without its padded copies."""
            u = field[0]
            values = u.values[u.region.mesh.cells]
            F = np.zeros((3, 3) + u.radius.shape)
            F[:2, :2] = np.einsum("ca...,aJqc->...Jqc", values, u.region.dhdX, order="C")
            F[2, 2] = np.einsum("ca...,aqc->...qc", values, u.region.h, order="C")[1] / u.radius
            return (np.add(F, np.eye(3).reshape(3, 3, 1, 1), out=F),)

        def _response(self, f, tangent=False):
            """The material's P (5, q, c) or A (5, 5, q, c): its own five-component response where
            it has one (:func:`lssa.materials.to_felupe`), else felupe's full one, sliced."""
            if hasattr(self.umat, "axisymmetric"):
                return self.umat.axisymmetric(f, tangent=tangent)
            x = [self.results.kinematics[0], self.results.statevars]
            if tangent:
                A = self.umat.hessian(x)[0]
                return A.reshape((9, 9) + A.shape[4:])[AXI][:, AXI]
            P, self.results._statevars = self.umat.gradient(x)
            return P.reshape((9,) + P.shape[2:])[AXI]

        # --- felupe's item protocol ------------------------------------------------------------

        def restore(self, checkpoint, restore_statevars=True, restore_state=True):
            """felupe's restore of a checkpoint, without its evaluation of the full 3×3 material
            stress and tangent (25 ms on the sleeve's default mesh; this solid's vector and
            matrix ask the material themselves)."""
            if not restore_state:  # felupe's re-initialization of the internal fields
                return super().restore(checkpoint, restore_statevars, restore_state)
            self.field.restore(checkpoint)
            state = self.results.state
            self.results.kinematics = state.F = self._deformation_gradient(self.field)
            state.u[:] = checkpoint["results.state.u"]
            state.p[:] = checkpoint["results.state.p"]
            state.J[:] = checkpoint["results.state.J"]
            if restore_statevars:
                self.results.statevars[:] = checkpoint["results.statevars"]
            self.results.force = None
            self.results.stiffness = None

        def _extract(self, field, parallel=False):
            state = self.results.state
            u, u0 = field[0].values, state.u
            # the volume ratio is linearized about the last evaluated state (felupe's _extract)
            h, v, _ = self._shape_gradient(self._parts(state.F[0]))
            du = (u - u0)[field.region.mesh.cells].transpose([1, 2, 0])
            self.field = field
            self.results.kinematics = state.F = self._deformation_gradient(field)
            state.J[:] = (np.einsum("aic,aic->c", du, h) + v) / self.V
            state.p[:] = self.bulk * (state.J - 1)
            state.u[:] = u
            return self.results.kinematics

        def _current(self, field):
            """F's five components (5, q, c) at `field` (None: the last extracted state)."""
            if field is not None:
                self._extract(field)
            return self._parts(self.results.kinematics[0])

        def _vector(self, field=None, parallel=False, items=None, args=(), kwargs=None, block=True):
            f = self._current(field)
            state = self.results.state
            h, v, cof = self._shape_gradient(f)
            P = self._response(f) + state.p * cof
            values = self._integrate(P) + h * (self.bulk * (v / self.V - 1) - state.p)
            self.results.force = self._linear.assemble(values=[values])
            return self.results.force

        def _matrix(self, field=None, parallel=False, items=None, args=(), kwargs=None, block=True):
            f = self._current(field)
            A = self._response(f, tangent=True)  # (5, 5, q, c)
            p = self.results.state.p
            for P, Q, value in det_hessian_entries(f):  # + p ∂²J/∂F∂F
                A[P, Q] += p * value
                A[Q, P] += p * value
            Aw = A * self._w
            D = self._D
            for P, (i, s) in enumerate(ENTRIES):
                for Q, (k, t) in enumerate(ENTRIES):
                    D[i, s, k, t] = Aw[P, Q]
            g = self._g
            values = np.einsum("asqc,iskbqc->aibkc", g, np.einsum("isktqc,btqc->iskbqc", D, g))
            h, _, _ = self._shape_gradient(f)
            values += (self.bulk / self.V) * h[:, :, None, None] * h[None, None]
            self.results.stiffness = self._bilinear.assemble(values=[values])
            return self.results.stiffness

    return _AxisymmetricSolid


_CLASS = None


def AxisymmetricSolid(umat, field, bulk):  # noqa: N802 - a class made on first use (felupe is an extra)
    """felupe's nearly-incompressible solid of an axisymmetric field, assembled on five components.

    Parameters
    ----------
    umat : felupe material
        The isochoric material. lssa's (:func:`lssa.materials.to_felupe`) give P (5, ...) and
        A (5, 5, ...) of F's five components directly; any other felupe material's full response
        is sliced to them.
    field : felupe.FieldContainer
        One :class:`~felupe.FieldAxisymmetric` displacement field.
    bulk : float
        Bulk modulus of the condensed volumetric part. [MPa]
    """
    global _CLASS
    if _CLASS is None:
        _CLASS = _fast_solid_class()
    return _CLASS(umat, field, bulk)
