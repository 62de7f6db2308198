r"""Incompressible hyperelastic strain-energy functions with analytic derivatives.

Every model is an object of :class:`HyperelasticModel` with the literature's symbols as keyword
parameters [MPa unless dimensionless], e.g.

>>> from lssa.materials import MODELS, TPU85A_MR5
>>> mr5 = MODELS["mooney_rivlin_5"]
>>> mr5.parameter_names
('C10', 'C01', 'C20', 'C11', 'C02')
>>> round(float(mr5.stress("uniaxial", 7.6, **TPU85A_MR5)), 2)   # 660 % strain, Table 1 [MPa]
35.11
>>> round(mr5.initial_shear_modulus(**TPU85A_MR5), 4)             # 2 (C10 + C01) [MPa]
7.5556

How the derivatives are organized
---------------------------------
Each model is a symmetric function :math:`\Psi(\lambda_1, \lambda_2, \lambda_3)` of the principal
stretches, evaluated on an isochoric (:math:`\lambda_1\lambda_2\lambda_3 = 1`) state. With the
logarithmic strains :math:`e_a = \ln\lambda_a`, each model provides

.. math::

    g_a = \frac{\partial\Psi}{\partial e_a} = \lambda_a\frac{\partial\Psi}{\partial\lambda_a},
    \qquad h_{ab} = \frac{\partial^2\Psi}{\partial e_a\,\partial e_b},
    \qquad \frac{\partial g_a}{\partial p_k},

all in closed form. The principal Cauchy stresses of the incompressible material are
:math:`\sigma_a = g_a - p`; with a stress-free third direction the nominal stress in direction 1
is :math:`P = (g_1 - g_3)/\lambda_1`, which gives the formulas of :mod:`lssa.materials.loadcases`.
The Drucker stability check (:mod:`lssa.materials.stability`) and the finite-element material
(:func:`lssa.materials.to_felupe`) use :math:`g` and :math:`h`; the fits use
:math:`\partial g/\partial p`.

For the invariant models :math:`W(I_1, I_2)` the first and second derivatives
:math:`W_1, W_2, W_{11}, W_{12}, W_{22}` are public (:meth:`InvariantModel.dW`,
:meth:`InvariantModel.d2W`), and :math:`g, h` follow by the chain rule with
:math:`\partial I_1/\partial e_a = 2\lambda_a^2` and
:math:`\partial I_2/\partial e_a = 2\lambda_a^2 (I_1 - \lambda_a^2)`.

The 5-parameter Mooney–Rivlin model is
:math:`W = C_{10}(I_1-3) + C_{01}(I_2-3) + C_{20}(I_1-3)^2 + C_{11}(I_1-3)(I_2-3) + C_{02}(I_2-3)^2`.
The paper's Eq. 1 misprints it (it repeats the :math:`C_{10}` term and writes :math:`C_{02}` with
:math:`(I_1-3)^2`); with Table 1's constants the misprinted form would give about 1.5 GPa at
660 % strain instead of about 35 MPa.

References
----------
.. [1] R. S. Rivlin, D. W. Saunders, "Large elastic deformations of isotropic materials VII",
   Phil. Trans. R. Soc. A 243 (1951) 251-288 (polynomial / Mooney-Rivlin series).
.. [2] O. H. Yeoh, "Some forms of the strain energy function for rubber", Rubber Chem.
   Technol. 66 (1993) 754-771.
.. [3] R. W. Ogden, "Large deformation isotropic elasticity - on the correlation of theory and
   experiment for incompressible rubberlike solids", Proc. R. Soc. A 326 (1972) 565-584.
.. [4] E. M. Arruda, M. C. Boyce, "A three-dimensional constitutive model for the large stretch
   behavior of rubber elastic materials", J. Mech. Phys. Solids 41 (1993) 389-412.
.. [5] A. N. Gent, "A new constitutive relation for rubber", Rubber Chem. Technol. 69 (1996) 59-61.
.. [6] M. Mooney, "A theory of large elastic deformation", J. Appl. Phys. 11 (1940) 582-592.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from .loadcases import check_loadcase, principal_stretches

__all__ = [
    "HyperelasticModel",
    "InvariantModel",
    "PolynomialModel",
    "ArrudaBoyce",
    "Gent",
    "Ogden",
    "MODELS",
    "TPU85A_MR5",
    "get_model",
    "ogden_convert",
]

#: Table 1 of the paper: TPU 85A (NinjaTek) fitted in ANSYS Workbench 2022 with the 5-parameter
#: Mooney-Rivlin model [MPa], incompressible (D1 = 0). Abboodi, "Analytical and Experimental
#: Force Analysis of a Soft Linear Pneumatic Actuator", Sect. 2.1, Table 1.
TPU85A_MR5: dict[str, float] = {"C10": -3.1992, "C01": 6.977, "C20": 0.0281, "C11": -0.074972, "C02": 0.92155}


class HyperelasticModel:
    """Base class: an incompressible isotropic strain-energy function of the principal stretches.

    Attributes
    ----------
    name : str
        Name in :data:`MODELS`, e.g. ``"mooney_rivlin_5"``.
    parameter_names : tuple of str
        Keyword arguments of :meth:`stress`, in the order of fit vectors and exports.
    linear : bool
        True if the stresses are linear in the parameters (then a fit is a linear least-squares
        problem, solved exactly).
    formula, reference : str
        The strain-energy function and where it is from.
    """

    name: str = ""
    parameter_names: tuple[str, ...] = ()
    #: The parameters without a unit (exponents, limits); every other one is a modulus [MPa].
    dimensionless: frozenset[str] = frozenset()
    linear: bool = False
    formula: str = ""
    reference: str = ""

    def __repr__(self) -> str:
        return f"<{type(self).__name__} {self.name}({', '.join(self.parameter_names)})>"

    def parameter_unit(self, name: str) -> str:
        """The unit of parameter `name`: ``"MPa"`` for a modulus, ``"-"`` for an exponent or a limit.

        >>> from lssa.materials import get_model
        >>> [get_model("ogden_1").parameter_unit(k) for k in ("mu1", "alpha1")]
        ['MPa', '-']
        """
        return "-" if name in self.dimensionless else "MPa"

    # -- parameters ------------------------------------------------------------------------
    def vector(self, parameters: dict) -> np.ndarray:
        """The parameters as a vector in :attr:`parameter_names` order, checked."""
        missing = [k for k in self.parameter_names if k not in parameters]
        extra = [k for k in parameters if k not in self.parameter_names]
        if missing or extra:
            what = (f"missing {', '.join(missing)}" if missing else "") + (
                ("; " if missing and extra else "") + f"unknown {', '.join(extra)}" if extra else ""
            )
            raise InputError(
                f"parameters {what}; expected {', '.join(self.parameter_names)}", where=self.name
            )
        values = []
        for k in self.parameter_names:
            v = parameters[k]
            try:
                v = float(v)
            except (TypeError, ValueError):
                raise InputError(f"parameter {k} must be a number, got {v!r}", where=self.name) from None
            if not np.isfinite(v):
                raise InputError(f"parameter {k} must be finite, got {v!r}", where=self.name)
            values.append(v)
        return np.array(values)

    def parameters(self, vector) -> dict[str, float]:
        """The parameter dict of a vector in :attr:`parameter_names` order."""
        return {k: float(v) for k, v in zip(self.parameter_names, vector)}

    # -- to be provided by each model -------------------------------------------------------
    def _energy(self, lam, p):  # pragma: no cover - abstract
        raise NotImplementedError

    def _g(self, lam, p):  # pragma: no cover - abstract
        raise NotImplementedError

    def _h(self, lam, p):  # pragma: no cover - abstract
        raise NotImplementedError

    def _gh(self, lam, p):
        """``(_g, _h)`` at the same stretches (a model may share their common terms)."""
        return self._g(lam, p), self._h(lam, p)

    def _dg(self, lam, p):  # pragma: no cover - abstract
        raise NotImplementedError

    def initial_shear_modulus(self, **parameters) -> float:  # pragma: no cover - abstract
        raise NotImplementedError

    def canonical(self, p):
        """Parameters in a canonical order where a model has symmetries (Ogden: terms by exponent)."""
        return p

    #: Indices of the parameters the stress is linear in (the moduli), for separable fits.
    linear_indices: tuple[int, ...] = ()

    #: True if the stress is a sum of terms, modulus j times a function of nonlinear parameter j
    #: only (Ogden), so that a separable fit needs one Jacobian per evaluation.
    paired_terms: bool = False

    def start(self, lam, stress) -> list[np.ndarray]:
        """Starting points for a nonlinear fit.

        `lam` holds the principal stretches of the data points (3, n), `stress` their nominal
        stresses [MPa].
        """
        return [np.ones(len(self.parameter_names))]

    def degenerate_terms(self, p) -> list[str]:
        """Reasons why parameters `p` are a degenerate fit (e.g. an Ogden term that does nothing
        at small strain but a spike at large strain); empty if none."""
        return []

    def bounds(self, lam) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper bounds of the parameters for a fit (the model's domain at stretches `lam`)."""
        n = len(self.parameter_names)
        return np.full(n, -np.inf), np.full(n, np.inf)

    # -- public evaluation ----------------------------------------------------------------
    def energy(self, loadcase: str, stretch, **parameters):
        r"""Strain energy per undeformed volume :math:`W` [MPa = mJ/mm³] in a load case.

        Parameters
        ----------
        loadcase : {"uniaxial", "equibiaxial", "planar"}
        stretch : float or array_like
            Stretch :math:`\lambda` [-], > 0.
        **parameters : float
            The model's parameters (:attr:`parameter_names`) [MPa].
        """
        p = self.vector(parameters)
        return self._energy(_stack(principal_stretches(loadcase, _stretch(stretch))), p)

    def stress(self, loadcase: str, stretch, **parameters):
        r"""Nominal stress (force per undeformed area) :math:`P` [MPa] in a load case.

        .. math:: P = \frac{g_1 - g_3}{\lambda_1}

        with the third principal direction free of stress (see the module docstring).

        Parameters
        ----------
        loadcase : {"uniaxial", "equibiaxial", "planar"}
        stretch : float or array_like
            Stretch :math:`\lambda` [-], > 0.
        **parameters : float
            The model's parameters (:attr:`parameter_names`) [MPa].

        Returns
        -------
        float or numpy.ndarray
            :math:`P` [MPa], the shape of `stretch`.
        """
        p = self.vector(parameters)
        return self._stress(check_loadcase(loadcase), _stretch(stretch), p)

    def stress_jacobian(self, loadcase: str, stretch, **parameters) -> np.ndarray:
        r"""Derivatives of the nominal stress with respect to the parameters, :math:`\partial P/\partial p_k`.

        Returns
        -------
        numpy.ndarray of shape (n, len(parameter_names))
            [MPa per unit of each parameter], one row per stretch.
        """
        p = self.vector(parameters)
        return self._stress_jacobian(check_loadcase(loadcase), np.atleast_1d(_stretch(stretch)), p)

    def log_strain_derivatives(self, stretches, **parameters):
        r"""First and second derivatives of :math:`\Psi` in the logarithmic principal strains.

        Parameters
        ----------
        stretches : array_like of shape (3, ...)
            Principal stretches with :math:`\lambda_1\lambda_2\lambda_3 = 1` [-].

        Returns
        -------
        g : numpy.ndarray of shape (3, ...)
            :math:`g_a = \partial\Psi/\partial\ln\lambda_a` [MPa].
        h : numpy.ndarray of shape (3, 3, ...)
            :math:`h_{ab} = \partial^2\Psi/\partial\ln\lambda_a\partial\ln\lambda_b` [MPa].
        """
        p = self.vector(parameters)
        lam = np.asarray(stretches, dtype=float)
        return self._g(lam, p), self._h(lam, p)

    # -- internals used by fit, stability and the felupe material --------------------------
    def _stress(self, loadcase, stretch, p):
        return self._stress_lam(_stack(principal_stretches(loadcase, stretch)), p)

    def _stress_jacobian(self, loadcase, stretch, p):
        return self._jacobian_lam(_stack(principal_stretches(loadcase, stretch)), p)

    def _stress_lam(self, lam, p):
        """Nominal stress in direction 1 at principal stretches `lam` (3, ...), direction 3 free."""
        g = self._g(lam, p)
        return (g[0] - g[2]) / lam[0]

    def _jacobian_lam(self, lam, p):
        dg = self._dg(lam, p)  # (k, 3, n)
        return ((dg[:, 0] - dg[:, 2]) / lam[0]).T


def _stack(lams) -> np.ndarray:
    return np.stack([np.asarray(x, dtype=float) for x in np.broadcast_arrays(*lams)])


def _stretch(stretch):
    lam = np.asarray(stretch, dtype=float)
    return float(lam) if lam.ndim == 0 else lam


# ---------------------------------------------------------------------------------------------
# invariant models
# ---------------------------------------------------------------------------------------------
class InvariantModel(HyperelasticModel):
    r"""A strain-energy function of the invariants :math:`W(I_1, I_2)`, isochoric and incompressible.

    :math:`I_1 = \lambda_1^2+\lambda_2^2+\lambda_3^2`,
    :math:`I_2 = \lambda_1^2\lambda_2^2+\lambda_2^2\lambda_3^2+\lambda_3^2\lambda_1^2`.
    The initial shear modulus is :math:`\mu_0 = 2(W_1 + W_2)` at :math:`I_1 = I_2 = 3`.
    """

    def W(self, I1, I2, **parameters):
        """Strain energy :math:`W(I_1, I_2)` [MPa]."""
        return self._W(np.asarray(I1, float), np.asarray(I2, float), self.vector(parameters))

    def dW(self, I1, I2, **parameters):
        r"""First derivatives :math:`(W_1, W_2) = (\partial W/\partial I_1, \partial W/\partial I_2)` [MPa]."""
        return self._dW(np.asarray(I1, float), np.asarray(I2, float), self.vector(parameters))

    def d2W(self, I1, I2, **parameters):
        r"""Second derivatives :math:`(W_{11}, W_{12}, W_{22})` [MPa]."""
        return self._d2W(np.asarray(I1, float), np.asarray(I2, float), self.vector(parameters))

    def initial_shear_modulus(self, **parameters) -> float:
        r""":math:`\mu_0 = 2(W_1 + W_2)` in the undeformed state [MPa]."""
        W1, W2 = self.dW(3.0, 3.0, **parameters)
        return float(2.0 * (W1 + W2))

    # model-specific: _W, _dW, _d2W, _dWdp (derivatives of W1, W2 by the parameters)

    @staticmethod
    def _invariants(lam):
        l2 = lam**2
        I1 = l2.sum(axis=0)
        I2 = 0.5 * (I1**2 - (l2**2).sum(axis=0))
        return l2, I1, I2

    def _energy(self, lam, p):
        _, I1, I2 = self._invariants(lam)
        return self._W(I1, I2, p)

    def _g(self, lam, p):
        return self._gh(lam, p, hessian=False)[0]

    def _h(self, lam, p):
        return self._gh(lam, p)[1]

    def _gh(self, lam, p, *, hessian: bool = True):
        """``(g, h)``, the invariants and W's first derivatives computed once (h None if not `hessian`)."""
        l2, I1, I2 = self._invariants(lam)
        W1, W2 = self._dW(I1, I2, p)
        g = 2.0 * l2 * (W1 + W2 * (I1 - l2))
        if not hessian:
            return g, None
        W11, W12, W22 = self._d2W(I1, I2, p)
        a = 2.0 * l2  # dI1/de_a
        b = 2.0 * l2 * (I1 - l2)  # dI2/de_a
        # d2I1/de_a de_b = 4 l_a^2 delta_ab = 2 a_a delta_ab; d2I2 = 4 l_a^2 l_b^2 = a_a a_b (a != b),
        # 4 l_a^2 (I1 - l_a^2) = 2 b_a (a = b); h = W1 d2I1 + W2 d2I2 + W11 a a + W12 (a b + b a) + W22 b b,
        # formed entry by entry (symmetric: six of them)
        h = np.empty((3, 3) + np.shape(I1))
        off = W11 + W2
        for i in range(3):
            h[i, i] = a[i] * (W11 * a[i] + 2.0 * (W12 * b[i] + W1)) + b[i] * (W22 * b[i] + 2.0 * W2)
            for j in range(i + 1, 3):
                h[i, j] = h[j, i] = off * a[i] * a[j] + W12 * (a[i] * b[j] + b[i] * a[j]) + W22 * b[i] * b[j]
        return g, h

    def _dg(self, lam, p):
        l2, I1, I2 = self._invariants(lam)
        dW1, dW2 = self._dWdp(I1, I2, p)  # (k, ...)
        return 2.0 * l2[None] * (dW1[:, None] + dW2[:, None] * (I1 - l2)[None])


@dataclass(frozen=True)
class _Term:
    parameter: str
    i: int  # power of (I1 - 3)
    j: int  # power of (I2 - 3)
    scale: float = 1.0


class PolynomialModel(InvariantModel):
    r"""A polynomial in :math:`(I_1-3)` and :math:`(I_2-3)`: :math:`W = \sum s_{ij} C_{ij} (I_1-3)^i (I_2-3)^j`.

    Neo-Hookean, Mooney-Rivlin (2, 3, 5, 9), Yeoh, the general polynomial of order N and the
    reduced polynomial are all of this form; their stresses are linear in the parameters.
    """

    linear = True

    def __init__(self, name: str, terms: list[_Term], formula: str, reference: str):
        self.name = name
        self.terms = tuple(terms)
        self.parameter_names = tuple(t.parameter for t in terms)
        self.formula = formula
        self.reference = reference
        self._i = np.array([t.i for t in terms])
        self._j = np.array([t.j for t in terms])
        self._s = np.array([t.scale for t in terms])

    def _basis(self, x, y, di, dj):
        """(k, ...) array: d^(di+dj)/dx^di dy^dj of s_k x^i y^j."""
        out = []
        for i, j, s in zip(self._i, self._j, self._s):
            c = s
            for m in range(di):
                c *= i - m
            for m in range(dj):
                c *= j - m
            if c == 0:
                out.append(np.zeros(np.broadcast(x, y).shape))
            else:
                out.append(c * x ** (i - di) * y ** (j - dj))
        return np.stack(out)

    def _W(self, I1, I2, p):
        return np.tensordot(p, self._basis(I1 - 3.0, I2 - 3.0, 0, 0), axes=1)

    def _dWdp(self, I1, I2, p):
        x, y = I1 - 3.0, I2 - 3.0
        return self._basis(x, y, 1, 0), self._basis(x, y, 0, 1)

    def _dW(self, I1, I2, p):
        dW1, dW2 = self._dWdp(I1, I2, p)
        return np.tensordot(p, dW1, axes=1), np.tensordot(p, dW2, axes=1)

    def _d2W(self, I1, I2, p):
        x, y = I1 - 3.0, I2 - 3.0
        return tuple(
            np.tensordot(p, self._basis(x, y, di, dj), axes=1) for di, dj in ((2, 0), (1, 1), (0, 2))
        )


_AB_C = np.array([1 / 2, 1 / 20, 11 / 1050, 19 / 7000, 519 / 673750])
_AB_K = np.arange(1, 6)


class ArrudaBoyce(InvariantModel):
    r"""Arruda–Boyce eight-chain model, the five-term series used by ANSYS and Abaqus.

    Arruda and Boyce (1993) [4]_:

    .. math::

        W = \mu \sum_{k=1}^{5} \frac{c_k}{\lambda_m^{2k-2}} (I_1^k - 3^k),\quad
        c = \tfrac12, \tfrac1{20}, \tfrac{11}{1050}, \tfrac{19}{7000}, \tfrac{519}{673750}

    Parameters: ``mu`` [MPa] and the locking stretch ``lambda_m`` [-] (:math:`\sqrt N`, N the
    number of chain segments). Initial shear modulus
    :math:`\mu_0 = \mu(1 + \tfrac{3}{5\lambda_m^2} + \tfrac{99}{175\lambda_m^4} +
    \tfrac{513}{875\lambda_m^6} + \tfrac{42039}{67375\lambda_m^8})`.

    References
    ----------
    .. [4] E. M. Arruda, M. C. Boyce, "A three-dimensional constitutive model for the large stretch
       behavior of rubber elastic materials", J. Mech. Phys. Solids 41 (1993) 389-412.
    """

    name = "arruda_boyce"
    parameter_names = ("mu", "lambda_m")
    dimensionless = frozenset({"lambda_m"})
    formula = "W = mu sum_k c_k lambda_m^(2-2k) (I1^k - 3^k), k = 1..5"
    reference = "Arruda & Boyce, J. Mech. Phys. Solids 41 (1993) 389"

    def _series(self, I1, lm, order):
        # sum_k c_k k (k-1).. lm^(2-2k) I1^(k-1-order) for the W1 (order 0) or W11 (order 1) term
        k = _AB_K.reshape((-1,) + (1,) * np.ndim(I1))
        c = _AB_C.reshape(k.shape)
        fac = k * (k - 1) if order == 1 else k
        return (c * fac * lm ** (2.0 - 2.0 * k) * np.asarray(I1)[None] ** np.maximum(k - 1 - order, 0)).sum(0)

    def _W(self, I1, I2, p):
        mu, lm = p
        k = _AB_K.reshape((-1,) + (1,) * np.ndim(I1))
        c = _AB_C.reshape(k.shape)
        return mu * (c * lm ** (2.0 - 2.0 * k) * (np.asarray(I1)[None] ** k - 3.0**k)).sum(0)

    def _dW(self, I1, I2, p):
        mu, lm = p
        return mu * self._series(I1, lm, 0), np.zeros(np.shape(I1))

    def _d2W(self, I1, I2, p):
        mu, lm = p
        z = np.zeros(np.shape(I1))
        return mu * self._series(I1, lm, 1), z, z

    def _dWdp(self, I1, I2, p):
        mu, lm = p
        k = _AB_K.reshape((-1,) + (1,) * np.ndim(I1))
        c = _AB_C.reshape(k.shape)
        dlm = mu * (c * k * (2.0 - 2.0 * k) * lm ** (1.0 - 2.0 * k) * np.asarray(I1)[None] ** (k - 1)).sum(0)
        z = np.zeros((2,) + np.shape(I1))
        return np.stack([self._series(I1, lm, 0), dlm]), z

    linear_indices = (0,)

    def start(self, lam, stress):
        mu = _neo_hooke_start(lam, stress)
        return [np.array([mu, lm]) for lm in (2.0, 4.0, 8.0)]

    def bounds(self, lam):
        return np.array([-np.inf, 1.0]), np.array([np.inf, np.inf])


class Gent(InvariantModel):
    r"""Gent model: :math:`W = -\frac{\mu J_m}{2}\ln\left(1 - \frac{I_1 - 3}{J_m}\right)`.

    Gent (1996) [5]_. Parameters: initial shear modulus ``mu`` [MPa] and the limit ``Jm`` [-] of :math:`I_1 - 3`.
    Defined for :math:`I_1 - 3 < J_m` only (NaN beyond: the chains are locked).

    References
    ----------
    .. [5] A. N. Gent, "A new constitutive relation for rubber", Rubber Chem. Technol. 69 (1996) 59-61.
    """

    name = "gent"
    parameter_names = ("mu", "Jm")
    dimensionless = frozenset({"Jm"})
    formula = "W = -mu Jm / 2 ln(1 - (I1 - 3) / Jm)"
    reference = "Gent, Rubber Chem. Technol. 69 (1996) 59"

    @staticmethod
    def _q(I1, Jm):
        """1 / (Jm - (I1 - 3)), NaN outside the domain."""
        d = Jm - (np.asarray(I1) - 3.0)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(d > 0, 1.0 / np.where(d > 0, d, 1.0), np.nan)

    def _W(self, I1, I2, p):
        mu, Jm = p
        x = np.asarray(I1) - 3.0
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(x < Jm, -0.5 * mu * Jm * np.log(np.where(x < Jm, 1.0 - x / Jm, 1.0)), np.nan)

    def _dW(self, I1, I2, p):
        mu, Jm = p
        return 0.5 * mu * Jm * self._q(I1, Jm), np.zeros(np.shape(I1))

    def _d2W(self, I1, I2, p):
        mu, Jm = p
        z = np.zeros(np.shape(I1))
        return 0.5 * mu * Jm * self._q(I1, Jm) ** 2, z, z

    def _dWdp(self, I1, I2, p):
        mu, Jm = p
        q = self._q(I1, Jm)
        x = np.asarray(I1) - 3.0
        z = np.zeros((2,) + np.shape(I1))
        return np.stack([0.5 * Jm * q, -0.5 * mu * x * q**2]), z

    linear_indices = (0,)

    def start(self, lam, stress):
        mu = _neo_hooke_start(lam, stress)
        xmax = float(np.max(np.sum(lam**2, axis=0))) - 3.0
        return [np.array([mu, f * xmax + 1.0]) for f in (1.5, 4.0, 20.0)]

    def bounds(self, lam):
        # the model is only defined for Jm > max(I1 - 3) over the data
        xmax = float(np.max(np.sum(lam**2, axis=0))) - 3.0
        return np.array([-np.inf, xmax * (1 + 1e-9) + 1e-12]), np.array([np.inf, np.inf])


def _neo_hooke_start(lam, stress) -> float:
    """Shear modulus of the neo-Hookean model fitted (linear least squares) to the data [MPa]."""
    A = MODELS["neo_hookean"]._jacobian_lam(lam, np.ones(1))[:, 0]
    mu = float(A @ stress / (A @ A)) if A @ A > 0 else 1.0
    return mu if mu > 0 else 1.0


# ---------------------------------------------------------------------------------------------
# Ogden
# ---------------------------------------------------------------------------------------------
_OGDEN_CONVENTIONS = ("ogden", "abaqus")


def ogden_convert(parameters: dict, *, source: str = "ogden", target: str = "abaqus") -> dict[str, float]:
    r"""Convert Ogden constants between the two conventions of the literature.

    ``"ogden"`` (Ogden 1972, ANSYS): :math:`W = \sum_p \frac{\mu_p}{\alpha_p}(\lambda_1^{\alpha_p}+\lambda_2^{\alpha_p}+\lambda_3^{\alpha_p}-3)`,
    initial shear modulus :math:`\mu_0 = \frac12\sum\mu_p\alpha_p`.

    ``"abaqus"`` (Abaqus, felupe): :math:`W = \sum_p \frac{2\mu_p}{\alpha_p^2}(\ldots)`,
    :math:`\mu_0 = \sum\mu_p`. So :math:`\mu_p^\text{abaqus} = \mu_p^\text{ogden}\,\alpha_p/2`;
    the exponents :math:`\alpha_p` are the same.

    Parameters
    ----------
    parameters : dict
        ``mu1, alpha1, ...`` [MPa, -].
    source, target : {"ogden", "abaqus"}
        The conventions converted from and to.

    >>> ogden_convert({"mu1": 0.63, "alpha1": 1.3})
    {'mu1': 0.4095, 'alpha1': 1.3}
    """
    for c in (source, target):
        if c not in _OGDEN_CONVENTIONS:
            raise InputError(
                f"unknown Ogden convention {c!r}; expected one of {', '.join(_OGDEN_CONVENTIONS)}"
            )
    out = {}
    for key, value in parameters.items():
        m = re.fullmatch(r"mu(\d+)", key)
        if m and source != target:
            alpha = parameters[f"alpha{m.group(1)}"]
            value = value * alpha / 2.0 if target == "abaqus" else value * 2.0 / alpha
        out[key] = float(value)
    return out


def _away_from_zero(alpha, least: float):
    """Exponents `alpha` [-] of magnitude under `least` raised to `least`, each keeping its sign
    (0 becomes +`least`): an Ogden term of exponent 0 does nothing."""
    return np.where(np.abs(alpha) < least, np.copysign(least, alpha + 1e-300), alpha)


class Ogden(HyperelasticModel):
    r"""Ogden model of N terms, in Ogden's (and ANSYS's) convention by default.

    Ogden (1972) [3]_:

    .. math::

        W = \sum_{p=1}^{N} \frac{\mu_p}{\alpha_p}\left(\lambda_1^{\alpha_p}+\lambda_2^{\alpha_p}
        +\lambda_3^{\alpha_p}-3\right), \qquad \mu_0 = \tfrac12\sum_p \mu_p\alpha_p

    With ``convention="abaqus"`` the terms are :math:`2\mu_p/\alpha_p^2(\ldots)` (Abaqus, felupe)
    and :math:`\mu_0 = \sum\mu_p`; :func:`ogden_convert` converts. Parameters ``mu1, alpha1,
    mu2, alpha2, ...`` [MPa, -]. The optimum of a fit is not unique; fits use several starts.

    References
    ----------
    .. [3] R. W. Ogden, "Large deformation isotropic elasticity - on the correlation of theory and
       experiment for incompressible rubberlike solids", Proc. R. Soc. A 326 (1972) 565-584.
    """

    def __init__(self, n: int, convention: str = "ogden"):
        if convention not in _OGDEN_CONVENTIONS:
            raise InputError(
                f"unknown Ogden convention {convention!r}; expected one of {', '.join(_OGDEN_CONVENTIONS)}"
            )
        self.n = int(n)
        self.convention = convention
        self.name = f"ogden_{n}" + ("" if convention == "ogden" else "_abaqus")
        self.parameter_names = tuple(x for p in range(1, n + 1) for x in (f"mu{p}", f"alpha{p}"))
        self.dimensionless = frozenset(f"alpha{p}" for p in range(1, n + 1))
        self.formula = (
            "W = sum_p mu_p / alpha_p (l1^alpha_p + l2^alpha_p + l3^alpha_p - 3)"
            if convention == "ogden"
            else "W = sum_p 2 mu_p / alpha_p^2 (l1^alpha_p + l2^alpha_p + l3^alpha_p - 3)"
        )
        self.reference = "Ogden, Proc. R. Soc. A 326 (1972) 565"

    def _split(self, p):
        mu, alpha = np.asarray(p[0::2]), np.asarray(p[1::2])
        # g_a = sum_p m_p lam_a^alpha_p with m_p = mu_p (ogden) or 2 mu_p / alpha_p (abaqus)
        m = mu if self.convention == "ogden" else 2.0 * mu / alpha
        return mu, alpha, m

    def _pow(self, lam, alpha):
        return lam[None] ** alpha.reshape((-1,) + (1,) * lam.ndim)

    def _energy(self, lam, p):
        _, alpha, m = self._split(p)
        la = self._pow(lam, alpha).sum(axis=1)  # (N, ...)
        return np.tensordot(m / alpha, la - 3.0, axes=1)

    def _g(self, lam, p):
        _, alpha, m = self._split(p)
        return np.tensordot(m, self._pow(lam, alpha), axes=1)

    def _h(self, lam, p):
        _, alpha, m = self._split(p)
        diag = np.tensordot(m * alpha, self._pow(lam, alpha), axes=1)  # (3, ...)
        eye = np.eye(3).reshape((3, 3) + (1,) * (lam.ndim - 1))
        return eye * diag[:, None]

    def _dg(self, lam, p):
        mu, alpha, m = self._split(p)
        la = self._pow(lam, alpha)  # (N, 3, ...)
        dla = la * np.log(lam)[None]  # d lam^alpha / d alpha
        shape = (-1,) + (1,) * lam.ndim
        if self.convention == "ogden":
            dmu, dalpha = la, mu.reshape(shape) * dla
        else:
            mm = m.reshape(shape)
            dmu = (2.0 / alpha).reshape(shape) * la
            dalpha = mm * dla - (mm / alpha.reshape(shape)) * la
        out = np.empty((2 * self.n,) + la.shape[1:])
        out[0::2], out[1::2] = dmu, dalpha
        return out

    def canonical(self, p):
        """The same parameters with the terms ordered by falling exponent (fits are reproducible)."""
        order = np.argsort(-np.asarray(p[1::2]), kind="stable")
        q = np.empty_like(p)
        q[0::2], q[1::2] = np.asarray(p[0::2])[order], np.asarray(p[1::2])[order]
        return q

    def initial_shear_modulus(self, **parameters) -> float:
        mu, alpha, m = self._split(self.vector(parameters))
        return float(0.5 * np.sum(m * alpha))

    def start(self, lam, stress):
        """Starting points: exponents spread over [-8, 8] (seeded, reproducible), moduli by linear
        least squares on the relative residuals. The first start's exponents are 2, -2, 5, 1, 8,
        -4, 3, -6, 6, as many as there are terms."""
        rng = np.random.default_rng(20240601 + self.n)
        grid = [np.array([2.0, -2.0, 5.0, 1.0, 8.0, -4.0, 3.0, -6.0, 6.0][: self.n])]
        grid += [np.sort(rng.uniform(-8.0, 8.0, self.n))[::-1] for _ in range(self.nstarts - 1)]
        starts = []
        w = 1.0 / np.maximum(np.abs(stress), 1e-3 * np.abs(stress).max())
        for alpha in grid:
            alpha = _away_from_zero(alpha, 0.3)
            p = np.ones(2 * self.n)
            p[1::2] = alpha
            A = self._jacobian_lam(lam, p)[:, 0::2]
            p[0::2] = np.linalg.lstsq(A * w[:, None], stress * w, rcond=None)[0]
            starts.append(p)
        return starts

    #: Number of starting points of a fit.
    nstarts = 12

    def degenerate_terms(self, p) -> list[str]:
        """Terms whose share ``|m_p alpha_p|`` of the initial shear modulus is at most 1e-6 of the total
        (every term, where all moduli are 0): they do nothing at small strain, and unless alpha_p
        is large they do nothing at all."""
        _, alpha, m = self._split(np.asarray(p, dtype=float))
        share = np.abs(m * alpha)
        total = share.sum()
        out = []
        for k in range(self.n):
            if not np.isfinite(share[k]) or share[k] <= 1e-6 * total:
                out.append(
                    f"term {k + 1} has negligible mu*alpha ({m[k]:.3g} * {alpha[k]:.4g}); "
                    f"its exponent is not determined by the data"
                )
        return out

    @property
    def linear_indices(self):
        return tuple(range(0, 2 * self.n, 2))

    #: mu_p's column depends only on alpha_p (both conventions)
    paired_terms = True


# ---------------------------------------------------------------------------------------------
# the catalogue
# ---------------------------------------------------------------------------------------------
_POLY_REF = "Rivlin & Saunders, Phil. Trans. R. Soc. A 243 (1951) 251; Mooney, J. Appl. Phys. 11 (1940) 582"


def _poly_terms(order: int) -> list[_Term]:
    """C10, C01, C20, C11, C02, C30, ...: by total degree, then by falling power of (I1 - 3)."""
    return [_Term(f"C{i}{n - i}", i, n - i) for n in range(1, order + 1) for i in range(n, -1, -1)]


def _poly_formula(terms) -> str:
    parts = []
    for t in terms:
        f = [f"(I1 - 3)^{t.i}" if t.i > 1 else "(I1 - 3)" if t.i == 1 else ""]
        f += [f"(I2 - 3)^{t.j}" if t.j > 1 else "(I2 - 3)" if t.j == 1 else ""]
        parts.append(" ".join([t.parameter] + [x for x in f if x]))
    return "W = " + " + ".join(parts)


def _polynomial(name: str, terms: list[_Term], reference: str = _POLY_REF) -> PolynomialModel:
    return PolynomialModel(name, terms, _poly_formula(terms), reference)


def _build() -> dict[str, HyperelasticModel]:
    models: dict[str, HyperelasticModel] = {}
    nh = PolynomialModel(
        "neo_hookean",
        [_Term("mu", 1, 0, 0.5)],
        "W = mu / 2 (I1 - 3)",
        "Treloar, Trans. Faraday Soc. 39 (1943) 241",
    )
    models["neo_hookean"] = nh
    models["mooney_rivlin_2"] = _polynomial("mooney_rivlin_2", _poly_terms(1))
    models["mooney_rivlin_3"] = _polynomial(
        "mooney_rivlin_3", [_Term("C10", 1, 0), _Term("C01", 0, 1), _Term("C11", 1, 1)]
    )
    models["mooney_rivlin_5"] = _polynomial("mooney_rivlin_5", _poly_terms(2))
    models["mooney_rivlin_9"] = _polynomial("mooney_rivlin_9", _poly_terms(3))
    for n in (1, 2, 3):
        models[f"yeoh_{n}"] = _polynomial(
            f"yeoh_{n}",
            [_Term(f"C{i}0", i, 0) for i in range(1, n + 1)],
            "Yeoh, Rubber Chem. Technol. 66 (1993) 754",
        )
    models["yeoh"] = models["yeoh_3"]
    for n in (1, 2, 3):
        models[f"ogden_{n}"] = Ogden(n)
    models["arruda_boyce"] = ArrudaBoyce()
    models["gent"] = Gent()
    return models


#: The models by name. ``polynomial_N``, ``reduced_polynomial_N`` and ``ogden_N_abaqus`` (any N)
#: are made by :func:`get_model`.
MODELS: dict[str, HyperelasticModel] = _build()

#: Other spellings accepted by :func:`get_model`.
_ALIASES = {"neo_hooke": "neo_hookean", "neohookean": "neo_hookean", "mooney_rivlin": "mooney_rivlin_2"}

_PATTERNS = {
    "polynomial": lambda n: _polynomial(f"polynomial_{n}", _poly_terms(n)),
    "reduced_polynomial": lambda n: _polynomial(
        f"reduced_polynomial_{n}", [_Term(f"C{i}0", i, 0) for i in range(1, n + 1)]
    ),
    "ogden": lambda n: Ogden(n),
}


def get_model(name: str | HyperelasticModel) -> HyperelasticModel:
    """The model of a name: a key of :data:`MODELS`, or ``polynomial_N``, ``reduced_polynomial_N``,
    ``ogden_N`` and ``ogden_N_abaqus`` for an order N from 1 to 9.

    Parameters
    ----------
    name : str or HyperelasticModel
        The model's name (a model is returned as it is).

    Raises
    ------
    InputError
        For an unknown name, listing the valid ones.

    >>> get_model("polynomial_3").parameter_names
    ('C10', 'C01', 'C20', 'C11', 'C02', 'C30', 'C21', 'C12', 'C03')
    >>> get_model("ogden_2_abaqus").name
    'ogden_2_abaqus'
    """
    if isinstance(name, HyperelasticModel):
        return name
    key = str(name).strip().lower().replace("-", "_")
    key = _ALIASES.get(key, key)
    if key in MODELS:
        return MODELS[key]
    m = re.fullmatch(r"(polynomial|reduced_polynomial|ogden)_(\d+)(_abaqus)?", key)
    if m and 1 <= int(m.group(2)) <= 9 and (m.group(3) is None or m.group(1) == "ogden"):
        n = int(m.group(2))
        return Ogden(n, "abaqus") if m.group(3) else _PATTERNS[m.group(1)](n)
    raise InputError(
        f"unknown model {name!r}; expected one of {', '.join(MODELS)}, polynomial_N, "
        "reduced_polynomial_N, ogden_N or ogden_N_abaqus (N = 1..9)"
    )
