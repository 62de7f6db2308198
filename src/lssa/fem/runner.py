"""Solve FE load cases for a caller that has other work to do meanwhile: a cache on disk and a pool
of worker processes.

:func:`start_cases` reads what the cache holds at once and starts the other cases in forked worker
processes (on Linux; elsewhere they are solved in this process when asked for);
:meth:`PendingCases.results` waits for them and writes new ones to the cache. A cached result is keyed
(:func:`cache_key`) by the case, the design's geometry, the FE material, the ``[fem]`` and ``[ties]``
tables, the lssa version, a digest of lssa.fem's own source and the versions of felupe, numpy and
scipy, so that a result is never read back for another model or other numerics. The report
(:mod:`lssa.report`) runs its FE section through this module.
"""

from __future__ import annotations

import hashlib
import json
import os
import pickle
from dataclasses import fields
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["PendingCases", "cache_key", "can_fork", "default_cache_dir", "solve_cases", "start_cases"]


def default_cache_dir() -> Path:
    """Where ``lssa report``/``reproduce`` keep FE results: ``$XDG_CACHE_HOME/lssa/fem``."""
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "lssa" / "fem"


def _fem_code() -> str:
    """A digest of lssa.fem's own source and of its felupe adapter: a cached result is stale once the
    FE code changes, whatever the version."""
    from .. import felupe_compat

    digest = hashlib.sha256()
    for path in [*sorted(Path(__file__).parent.glob("*.py")), Path(felupe_compat.__file__)]:
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def cache_key(actuator, case: str, pressure: float, extension) -> str:
    """The cache's name for one job (32 hex digits; see the module's docstring for what it covers).

    Parameters
    ----------
    actuator : Actuator
    case : str
        A load case of :data:`lssa.fem.model.CASES`, ``"pressure"`` or ``"ramp"`` (see :func:`start_cases`).
    pressure : float
        [MPa]
    extension : array_like or None
        [mm]
    """
    from .. import __version__
    from ..provenance import package_versions
    from .model import fem_material

    g = actuator.geometry
    material = fem_material(actuator)
    payload = {
        "version": __version__,
        "fem code": _fem_code(),
        "case": case,
        "pressure": round(float(pressure), 12),
        # another felupe, numpy or scipy solves the same model to other round-off (or, untested, otherwise)
        "numerics": package_versions(("felupe", "numpy", "scipy")),
        "extension": [round(float(v), 9) for v in (extension if extension is not None else [])],
        "geometry": [round(float(getattr(g, f.name)), 12) for f in fields(g)],  # R1o, R1i, R2i, R3i, S, θ0, n
        "material": [
            material.model,
            sorted((k, round(v, 12)) for k, v in dict(material.parameters).items()),
        ],
        "fem": sorted((str(k), str(v)) for k, v in dict(actuator.fem).items()),
        "ties": str(getattr(actuator, "ties", None)),
    }
    return hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest()[:32]


def can_fork() -> bool:
    """Worker processes by fork: on Linux only (macOS's system libraries are not fork-safe; Windows has no fork)."""
    import multiprocessing
    import sys

    return sys.platform.startswith("linux") and "fork" in multiprocessing.get_all_start_methods()


_PENDING: dict[str, tuple] = {}  # the jobs a forked worker reads (an Actuator does not pickle)


def one_blas_thread():
    """A context in which BLAS and OpenMP run one thread (threadpoolctl): for each of several FE
    worker processes, which with a thread per core each oversubscribe the machine. Measured on the
    2-core machine, the paper design's three cases in two workers: 11.0 s with the libraries'
    threads, 6.0 s with one each (the longer case alone: 5.9 s)."""
    from threadpoolctl import threadpool_limits

    return threadpool_limits(limits=1)


def _solve_pending(name: str):
    with one_blas_thread():
        return _solve(_PENDING[name])


def _solve(args):
    """One job: a load case's FemCurve, for ``"pressure"`` the (blocked, extension) pair of one ramp,
    for ``"ramp"`` the blocked case to `pressure` in steps of ``extension[0]`` (those of the ramp
    to the reference pressure, so that the two share their points)."""
    actuator, case, pressure, extension = args
    from .model import solve_case, solve_pressure_cases

    if case == "pressure":
        return solve_pressure_cases(actuator, pressure, extension)
    if case == "pressure, stable material":  # the material bracket's other end (lssa.fem.bracket)
        from .bracket import stable_counterpart
        from .model import fem_material

        # one ramp, as given (no re-solve from rest in substeps): the bracket's other end must not
        # cost the report more than its own ramp where the softer solid struggles (a wide 8-fold sleeve:
        # 35 s once against 124 s with the refinements, and no further)
        return solve_pressure_cases(
            actuator, pressure, extension, material=stable_counterpart(fem_material(actuator)), adaptive=False
        )
    if case.startswith("sector, "):
        # the discrete-tie study (lssa.fem.sector): "sector, ring" or "sector, discrete"
        from .sector import solve_tie_study

        return solve_tie_study(actuator, pressure, extension, case.removeprefix("sector, "))
    if case == "ramp":
        return solve_case(
            actuator,
            "blocked",
            pressure=pressure,
            pressure_steps=int(np.ceil(pressure / extension[0] - 1e-9)),
        )
    kwargs = {"pressure": pressure}
    if extension is not None:
        kwargs["extension"] = extension
    return solve_case(actuator, case, **kwargs)


class PendingCases:
    """FE cases being solved in worker processes (or already read from the cache).

    Made by :func:`start_cases`; :meth:`results` waits for them and writes new ones to the cache.
    """

    def __init__(self, actuator, jobs, cache, parallel: bool = True):
        import multiprocessing

        self.actuator, self.jobs = actuator, jobs
        self.folder = Path(cache) if cache is not None else None
        self.done: dict[str, Any] = {}
        self.cached: dict[str, bool] = {}
        self.todo: dict[str, tuple] = {}
        self.futures: dict[str, Any] = {}
        self.pool = None
        for name, (case, pressure, extension) in jobs.items():
            path = self._path(case, pressure, extension)
            if path is not None and path.is_file():
                try:
                    self.done[name] = pickle.loads(path.read_bytes())  # noqa: S301 - lssa's own cache, written below
                    self.cached[name] = True
                    continue
                except Exception:  # noqa: BLE001 - a stale or broken entry is solved again
                    pass
            self.todo[name] = (actuator, case, pressure, extension)
        workers = min(len(self.todo), os.cpu_count() or 1)
        if self.todo and parallel and workers > 1 and can_fork():
            from concurrent.futures import ProcessPoolExecutor

            _PENDING.clear()
            _PENDING.update(self.todo)
            self.pool = ProcessPoolExecutor(
                max_workers=workers, mp_context=multiprocessing.get_context("fork")
            )
            # the slowest first, so that the short stiffness case fills a free worker
            for name in sorted(self.todo, key=lambda n: self.todo[n][1] == "stiffness"):
                self.futures[name] = self.pool.submit(_solve_pending, name)

    def waiting(self) -> bool:
        """Whether some case is still being solved."""
        return any(not future.done() for future in self.futures.values())

    def _path(self, case, pressure, extension):
        return (
            self.folder / f"{cache_key(self.actuator, case, pressure, extension)}.pickle"
            if self.folder
            else None
        )

    def results(self) -> tuple[dict[str, Any], dict[str, bool]]:
        """(dict name -> FemCurve, dict name -> whether it came from the cache), waiting if need be."""
        try:
            for name, args in self.todo.items():
                if name in self.done:
                    continue
                self.done[name] = self.futures[name].result() if name in self.futures else _solve(args)
                self.cached[name] = False
                self._store(name)
        finally:
            self.close()
        return dict(self.done), dict(self.cached)

    def _store(self, name: str) -> None:
        if self.folder is None:
            return
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
            target = self._path(*self.jobs[name])
            tmp = target.with_suffix(f".{os.getpid()}.tmp")
            tmp.write_bytes(pickle.dumps(self.done[name]))
            os.replace(tmp, target)
        except OSError:
            pass  # a cache that cannot be written is no cache

    def close(self, *, terminate: bool = False) -> None:
        """Stop the workers (cancels what has not started; `terminate`: also what is running)."""
        if self.pool is not None:
            if terminate:
                for process in list(
                    getattr(self.pool, "_processes", {}).values()
                ):  # no public way before Python 3.14
                    process.terminate()
            self.pool.shutdown(wait=True, cancel_futures=True)
            self.pool = None
            _PENDING.clear()


def start_cases(
    actuator,
    jobs: dict[str, tuple[str, float, Any]],
    *,
    cache: str | os.PathLike | None = None,
    parallel: bool = True,
) -> PendingCases:
    """Start solving FE load cases in parallel processes (cached ones are read at once).

    Parameters
    ----------
    actuator : Actuator
    jobs : dict
        name -> (case, pressure [MPa], extensions [mm] or None); case ``"pressure"`` solves the
        blocked and the extension case from one pressure ramp (:func:`lssa.fem.model.solve_pressure_cases`),
        ``"pressure, stable material"`` the same with the material's Drucker-stable counterpart
        (:func:`lssa.fem.bracket.stable_counterpart`), case ``"ramp"`` the blocked case to the
        pressure in steps of ``extensions[0]`` [MPa].
    cache : path, optional
        Cache directory (None: none).
    parallel : bool
        Solve in forked worker processes where there are two cores or more (Linux).
    """
    return PendingCases(actuator, jobs, cache, parallel)


def solve_cases(
    actuator,
    jobs: dict[str, tuple[str, float, Any]],
    *,
    cache: str | os.PathLike | None = None,
    parallel: bool = True,
) -> tuple[dict[str, Any], dict[str, bool]]:
    """Solve FE load cases (see :func:`start_cases`) and wait for them. Returns (curves, cached)."""
    return start_cases(actuator, jobs, cache=cache, parallel=parallel).results()
