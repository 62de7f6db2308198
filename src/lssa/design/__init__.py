"""Designing a sleeve nobody has built: design spaces, sweeps, tolerance and sensitivity.

:mod:`~lssa.design.spec` reads a design space (a TOML spec: the parameters to vary with their
ranges, fixed values, links, constraints and the operating point) into a
:class:`~lssa.design.spec.DesignSpace`, which samples it, turns samples into array designs the
force model takes, and judges their feasibility. The sweep (:mod:`~lssa.design.sweep`) and the
tolerance analysis (:mod:`~lssa.design.tolerance`) build on it.

This package sits above :mod:`lssa.model` and :mod:`lssa.io` and below :mod:`lssa.report` and
:mod:`lssa.cli`. Its optional dependencies (pyarrow, dask.distributed) are in the ``design`` extra
and are imported only where they are used.
"""

from __future__ import annotations

from .spec import Constraints, Designs, DesignSpace, Feasibility, Operating, Parameter, read_spec

__all__ = ["Constraints", "Designs", "DesignSpace", "Feasibility", "Operating", "Parameter", "read_spec"]
