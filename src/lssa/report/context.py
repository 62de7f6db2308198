"""What every section builder reads: the design, the tests, what the report is about, and the
calibration (computed once, shared).

A builder reads the :class:`Context` and returns a :class:`~lssa.report.blocks.SectionResult`; it
never writes into the context, and it reads what an earlier builder made only as
:attr:`Context.done`, those builders' results (the closing note gathers their findings).
"""

from __future__ import annotations

import math
import os
import warnings
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from ..units import convert

if TYPE_CHECKING:  # pragma: no cover
    from ..fem.runner import PendingCases
    from ..identify.calibrate import Calibration
    from ..io.experiments import Experiment
    from ..model.actuator import Actuator
    from .blocks import SectionResult

__all__ = ["Context", "DEFAULT_MAX_PRESSURE"]

#: The default pressure range of a design without test data (the paper's 0-200 kPa). [MPa]
DEFAULT_MAX_PRESSURE = 0.2

_UNSET = object()


@dataclass
class Context:
    """What builders read: the design, the tests, the options, and what the builders before made.

    Attributes
    ----------
    actuator : Actuator
    experiments : list of Experiment
    paper : bool
        True for the paper's own report (its values table, its remarks).
    free : tuple of str
        Parameters to calibrate (empty: no calibration section).
    fem : bool or None
        Add the finite-element section; None: when felupe is installed (else a note says how).
    fem_cache : path or None
        Directory of the on-disk FE cache (None: no cache).
    fem_full_ramp : bool
        The FE blocked ramp goes on past the reference pressure to :attr:`max_pressure`, so that
        the static-load tests up to it are predicted (the paper's Fig. 6: to 200 kPa).
    fem_sector : bool
        Run the 3D sector's discrete-tie study at the reference pressure (minutes; ``--fe-sector``).
    started : PendingCases or None
        The FE cases started before the builders ran (:func:`lssa.report.build.build_report`), so
        that they solve while the other sections are built; the FE section takes them.
    done : list of SectionResult
        What the builders before this one returned, in order (the orchestrator appends to it).
    """

    actuator: "Actuator"
    experiments: list["Experiment"]
    paper: bool = False
    free: tuple[str, ...] = ()
    fem: bool | None = False
    fem_cache: str | os.PathLike | None = None
    fem_full_ramp: bool = False
    fem_sector: bool = False
    started: "PendingCases | None" = field(default=None, repr=False)
    done: list["SectionResult"] = field(default_factory=list, repr=False)
    _calibration: Any = field(default=_UNSET, repr=False, compare=False)

    def of_kind(self, kind: str) -> list["Experiment"]:
        """The experiments of one kind."""
        return [e for e in self.experiments if e.kind == kind]

    # -- what the design and the data say the report is about -------------------------------
    @property
    def test_pressures(self) -> np.ndarray:
        """Every positive pressure of the actuator tests, sorted, unique. [MPa]"""
        values = [
            float(p)
            for t in self.experiments
            if t.kind in {"prescribed_extension", "static_load"}
            for p in t.data["pressure"]
            if p > 0
        ]
        return np.unique(np.round(values, 9)) if values else np.zeros(0)

    @property
    def reference_pressure(self) -> tuple[float, str]:
        """The pressure the summary quotes, and where it comes from. ([MPa], text)"""
        if self.paper:
            return 0.125, "the pressure of the paper's prescribed-extension test (Fig. 5, §3.1)"
        prescribed = [
            float(p) for t in self.of_kind("prescribed_extension") for p in t.data["pressure"] if p > 0
        ]
        if prescribed:
            return max(prescribed), "the highest pressure of the prescribed-extension tests"
        static = [float(p) for t in self.of_kind("static_load") for p in t.data["pressure"] if p > 0]
        if static:
            return max(static), "the highest pressure of the static-load tests"
        return DEFAULT_MAX_PRESSURE, "the top of the default range (no test pressure was given)"

    @property
    def max_pressure(self) -> tuple[float, str]:
        """The top of the pressure ranges drawn, and where it comes from. ([MPa], text)"""
        if self.paper:
            return 0.2, "the top of the paper's 0–200 kPa, Fig. 6"
        p = self.test_pressures
        if p.size:
            return float(p.max()), "the highest pressure of the tests"
        return (
            DEFAULT_MAX_PRESSURE,
            f"no test data: a default {convert(DEFAULT_MAX_PRESSURE, 'pressure', 'kPa'):g} kPa",
        )

    @property
    def masses(self) -> np.ndarray:
        """Hung masses of the static-load tests (the paper's four for the paper). [kg]"""
        from ..model.static_load import PAPER_LOADS
        from ..units import STANDARD_GRAVITY

        loads = [float(w) for t in self.of_kind("static_load") for w in np.unique(t.data["load"])]
        masses = np.unique(np.round(np.array(loads) / STANDARD_GRAVITY, 6)) if loads else np.zeros(0)
        if self.paper:
            masses = np.union1d(np.array(PAPER_LOADS), masses)
        return masses

    @property
    def extensions(self) -> np.ndarray:
        """Five extensions from rest to the stroke, for tables. [mm]"""
        return np.linspace(0.0, self.actuator.geometry.stroke, 5)

    def calibration(self) -> "Calibration | None":
        """The calibration of :attr:`free` on the actuator tests (computed once), or None."""
        if self._calibration is _UNSET:
            from ..identify.calibrate import CalibrationWarning, calibrate

            tests = [e for e in self.experiments if e.kind in {"prescribed_extension", "static_load"}]
            fit = None
            if self.free and tests:
                with warnings.catch_warnings():
                    # kept in fit.warnings, shown in the report
                    warnings.simplefilter("ignore", CalibrationWarning)
                    fit = calibrate(self.actuator, tests, self.free)
            self._calibration = fit
        return self._calibration

    def unidentified(self) -> list[str]:
        """The calibrated parameters the fit itself flags: no finite standard error, not identifiable
        or not significant by :mod:`lssa.identifiability` (which includes a correlation beyond
        0.99), or on (or within one standard error of) a bound (``Calibration.bounded``)."""
        fit = self.calibration()
        if fit is None:
            return []
        ident = fit.identifiability
        flagged = set(fit.bounded)
        if ident is not None:
            flagged |= set(ident.not_identifiable) | set(ident.not_significant)
        return [
            n for n in fit.names if not math.isfinite(fit.standard_errors.get(n, math.nan)) or n in flagged
        ]

    def not_identified(self) -> list[str]:
        """The calibrated parameters the data do not pin: not identifiable by the one criterion
        (:mod:`lssa.identifiability`), or on (or within one standard error of) a bound. A parameter
        that is merely not significant (indistinguishable from zero) is not among them."""
        fit = self.calibration()
        if fit is None:
            return []
        if fit.identifiability is None:
            return self.unidentified()
        return [n for n in fit.names if n in fit.identifiability.not_identifiable or n in fit.bounded]

    def not_significant(self) -> list[str]:
        """The calibrated parameters indistinguishable from zero but small on the fit's scale."""
        fit = self.calibration()
        if fit is None or fit.identifiability is None:
            return []
        shaky = self.not_identified()
        return [n for n in fit.identifiability.not_significant if n not in shaky]

    def calibrated_label(self) -> str:
        """'calibrated', marked † where the fit has unidentified parameters or did not converge."""
        fit = self.calibration()
        doubtful = fit is not None and not (fit.converged and fit.identifiable)
        return "calibrated†" if self.unidentified() or doubtful else "calibrated"
