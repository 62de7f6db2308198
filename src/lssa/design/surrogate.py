"""A stiffness surrogate: FK(y) of designs nobody tested, from FE samples over a design space.

:func:`fe_samples` solves the FE stiffness case (:func:`lssa.fem.solve_case`, ``"stiffness"``) of
each design of a sample, one design a task (in this process, or on a Dask cluster through
:mod:`lssa.design.distributed`); each result is written as it arrives to a JSON file named by the
design's hash (:func:`lssa.fem.runner.cache_key`: the design's geometry, material, ``[fem]``,
``[ties]``, the extensions, lssa's version, a digest of lssa.fem's source and the versions of
felupe, numpy and scipy), so a finished sample is never solved again, and an interrupted run resumes.

:func:`fit` trains one Gaussian process a sampled extension (scikit-learn's
``GaussianProcessRegressor``: a constant times an anisotropic Matern 5/2 kernel plus a white-noise term,
on the parameters scaled to the unit cube by the spec's bounds, targets normalised), so that
:meth:`Surrogate.predict` gives FK at each extension with the GP's own predictive standard
deviation, and says for each design whether it lies inside the sampled space: inside the spec's
bounds, and no farther from its nearest training sample than the farthest any training sample is
from its own nearest neighbour (the sample's largest gap).

The model file (:meth:`Surrogate.save`, :func:`load`) is JSON: the format's name and version, the
spec's parameters and bounds, the extensions, the training inputs and FE forces, and each GP's
fitted kernel hyperparameters. Loading refits the GPs with those hyperparameters held (no
optimiser: the same model to round-off), so no code is ever unpickled: a model file from anyone is
as safe to read as any JSON.

Why FK at a set of extensions, not the Eq. 9 coefficients: the measured held-out error is the
quantity a sweep uses (FK at the operating extension), each GP's standard deviation is directly
that of FK at its extension, and the cubic's four coefficients are strongly correlated (a change
of the linear term is partly undone by the quadratic), so four independent GPs of them would state
an uncertainty of FK that ignores that correlation. docs/surrogate.md gives the measured errors.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..json_format import dumps

__all__ = [
    "EXTENSIONS",
    "RETRIES",
    "Training",
    "adapt",
    "digest",
    "horner",
    "load_cached",
    "polynomials",
    "train",
    "FORMAT",
    "VERSION",
    "FeSample",
    "Prediction",
    "Surrogate",
    "HeldOut",
    "fe_samples",
    "fe_stiffness",
    "fit",
    "held_values",
    "design_held_values",
    "check_held",
    "held_out_error",
    "load",
    "sample_key",
]

#: The extensions FK is sampled at by default: Eq. 10's range, 0 to 40 mm in 5 mm steps. [mm]
EXTENSIONS = tuple(float(v) for v in range(0, 45, 5))
#: Times a failed FE task is run again (a lost worker) before the run fails.
RETRIES = 2
#: The model file's format name and version (a reader refuses any other).
FORMAT = "lssa-stiffness-surrogate"
VERSION = 1


def _sklearn():
    try:
        import sklearn.gaussian_process  # noqa: F401
    except ModuleNotFoundError:
        raise InputError("the stiffness surrogate needs scikit-learn: pip install 'lssa[design]'") from None
    import sklearn.gaussian_process as gp

    return gp


# -- FE samples -----------------------------------------------------------------------------------


@dataclass(frozen=True)
class FeSample:
    """FK(y) of one design by the FE stiffness case.

    Attributes
    ----------
    key : str
        The design's hash (its file name in the sample directory).
    x : numpy.ndarray
        The design's parameter values (internal units, the spec's order).
    extension : numpy.ndarray
        [mm]
    stiffness : numpy.ndarray
        FK at each extension (the force the fixture pulls with: minus the FE's net force); NaN
        past a step that did not converge. [N]
    complete : bool
        Every extension converged.
    message : str
        The FE's own word (``"converged"``, or which step failed).
    seconds : float
        Solve time. [s]
    cached : bool
        Read from the sample directory, not solved by this run.
    """

    key: str
    x: np.ndarray
    extension: np.ndarray
    stiffness: np.ndarray
    complete: bool
    message: str
    seconds: float
    cached: bool = False


def sample_key(space, row, extension) -> str:
    """The hash of design `row` of `space` (parameter values, internal units) for the FE at `extension`.

    :func:`lssa.fem.runner.cache_key` of its actuator (everything that decides the FE result,
    with the versions of lssa, its FE code, felupe, numpy and scipy).
    """
    from ..fem.runner import cache_key

    designs = space.designs(np.asarray(row, dtype=float)[None, :])
    actuator = designs.actuator(0)
    return cache_key(actuator, "stiffness", 0.0, list(extension))


def fe_stiffness(space, row, extension) -> dict:
    """The FE stiffness case of design `row` of `space`: what one task runs (a plain dict back).

    Returns
    -------
    dict
        ``stiffness`` [N] (NaN where the FE did not reach), ``complete``, ``message``, ``seconds``.
    """
    from ..fem import solve_case

    designs = space.designs(np.asarray(row, dtype=float)[None, :])
    actuator = designs.actuator(0)
    extension = np.asarray(extension, dtype=float)
    start = time.perf_counter()
    try:
        curve = solve_case(actuator, "stiffness", extension=extension)
    except InputError as exc:  # e.g. a section lssa.fem cannot build for this design
        return {
            "stiffness": [float("nan")] * extension.size,
            "complete": False,
            "message": str(exc),
            "seconds": 0.0,
        }
    fk = np.full(extension.size, np.nan)
    reached = np.asarray(curve.extension, dtype=float)
    for i, y in enumerate(extension):
        hit = np.flatnonzero(np.isclose(reached, y, rtol=0.0, atol=1e-9))
        if hit.size:
            fk[i] = -float(np.asarray(curve.force)[hit[0]])
    return {
        "stiffness": [float(v) for v in fk],
        "complete": bool(curve.complete and np.all(np.isfinite(fk))),
        "message": str(curve.message),
        "seconds": time.perf_counter() - start,
    }


def _write_json(path: Path, data: dict) -> None:
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_text(dumps(data, indent=1), encoding="utf-8")  # NaN as "NaN" (lssa.json_format)
    os.replace(tmp, path)


def _record(key, row, extension, result, cached) -> FeSample:
    return FeSample(
        key,
        np.asarray(row, dtype=float),
        np.asarray(extension, dtype=float),
        np.asarray(result["stiffness"], dtype=float),
        bool(result["complete"]),
        str(result["message"]),
        float(result["seconds"]),
        cached,
    )


def fe_samples(
    space,
    x,
    directory: str | os.PathLike,
    *,
    extension=EXTENSIONS,
    client=None,
    solve: Callable | None = None,
    key: Callable | None = None,
    progress: Callable[[FeSample], None] | None = None,
    retries: int | None = None,
) -> list[FeSample]:
    """FK(y) of each design of `x` by the FE, one design a task, each kept in `directory` by its hash.

    Parameters
    ----------
    space : DesignSpace
    x : array_like
        ``(n, d)`` parameter values (internal units).
    directory : path-like
        Where each result is written (``<hash>.json``) as it arrives; one already there is read,
        not solved again.
    extension : sequence of float
        [mm]
    client : dask.distributed.Client, optional
        Run the designs as tasks there (retried when a task fails or its worker is lost); None:
        one after the other in this process.
    solve : callable, optional
        ``solve(space, row, extension) -> dict`` in place of :func:`fe_stiffness` (tests: a cheap
        stand-in for the FE).
    key : callable, optional
        ``key(space, row, extension) -> str`` in place of :func:`sample_key`.
    progress : callable, optional
        Called with each :class:`FeSample` as it is had.

    Returns
    -------
    list of FeSample
        In the order of `x`.
    """
    x = np.atleast_2d(np.asarray(x, dtype=float))
    extension = tuple(float(v) for v in extension)
    if not extension or any(b <= a for a, b in zip(extension, extension[1:])) or extension[0] < 0:
        raise InputError(f"extensions {list(extension)}: must be increasing and >= 0 mm")
    solve = fe_stiffness if solve is None else solve
    key = sample_key if key is None else key
    retries = RETRIES if retries is None else retries  # as lssa.design.distributed's (not imported: no cycle)
    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    keys = [key(space, row, extension) for row in x]
    samples: dict[int, FeSample] = {}
    todo = []
    for i, k in enumerate(keys):
        path = out / f"{k}.json"
        if path.is_file():
            try:
                data = json.loads(path.read_text(encoding="utf-8"))
                samples[i] = _record(k, x[i], extension, data, True)
                progress is not None and progress(samples[i])
                continue
            except (OSError, ValueError, KeyError):
                pass  # a broken entry is solved again
        if k not in {keys[j] for j in todo}:
            todo.append(i)

    def keep(i, result):
        data = {**result, "x": [float(v) for v in x[i]], "extension": list(extension)}
        _write_json(out / f"{keys[i]}.json", data)
        samples[i] = _record(keys[i], x[i], extension, result, False)
        progress is not None and progress(samples[i])

    if client is None:
        for i in todo:
            keep(i, solve(space, x[i], extension))
    else:
        try:
            import distributed
        except ModuleNotFoundError:
            raise InputError("running on Dask needs dask.distributed: pip install 'lssa[design]'") from None
        remote = client.scatter(space, broadcast=True, hash=False)
        futures = {
            client.submit(
                solve, remote, x[i], extension, key=f"lssa-fe-{keys[i]}", retries=retries, pure=False
            ): i
            for i in todo
        }
        try:
            for future in distributed.as_completed(futures):
                keep(futures[future], future.result())
                future.release()
        finally:
            client.cancel(list(futures))
    # a design given twice is solved once
    for i, k in enumerate(keys):
        if i not in samples:
            j = next(j for j in samples if keys[j] == k)
            samples[i] = samples[j]
    return [samples[i] for i in range(len(keys))]


# -- the surrogate --------------------------------------------------------------------------------


@dataclass(frozen=True)
class Prediction:
    """The surrogate's FK at its extensions for an array of designs.

    Attributes
    ----------
    extension : numpy.ndarray
        ``(k,)`` [mm]
    mean, std : numpy.ndarray
        ``(n, k)``: FK and the GP's predictive standard deviation. [N]
    inside : numpy.ndarray
        ``(n,)`` bool: inside the spec's bounds and near the samples (see :mod:`lssa.design.surrogate`).
    in_bounds : numpy.ndarray
        ``(n,)`` bool: inside the spec's bounds.
    distance : numpy.ndarray
        ``(n,)`` distance to the nearest training sample in the unit cube of the bounds. [-]
    """

    extension: np.ndarray
    mean: np.ndarray
    std: np.ndarray
    inside: np.ndarray
    in_bounds: np.ndarray
    distance: np.ndarray

    def at(self, y: float) -> tuple[np.ndarray, np.ndarray]:
        """FK and its standard deviation at extension `y` [mm], linear between the sampled
        extensions (the std likewise: an upper bound of the interpolant's own, which is a
        weighted sum of two). Outside the sampled extensions: NaN."""
        e = self.extension
        if not e[0] - 1e-9 <= y <= e[-1] + 1e-9:
            n = self.mean.shape[0]
            return np.full(n, np.nan), np.full(n, np.nan)
        j = int(np.clip(np.searchsorted(e, y) - 1, 0, e.size - 2)) if e.size > 1 else 0
        if e.size == 1:
            return self.mean[:, 0].copy(), self.std[:, 0].copy()
        w = (y - e[j]) / (e[j + 1] - e[j])
        mean = (1 - w) * self.mean[:, j] + w * self.mean[:, j + 1]
        std = (1 - w) * self.std[:, j] + w * self.std[:, j + 1]
        return mean, std


@dataclass(frozen=True)
class HeldOut:
    """The surrogate's error on FE designs it was not trained on.

    Attributes
    ----------
    designs : int
        Held-out designs with a complete FE curve.
    extension : tuple of float
        Where the error is given. [mm]
    rms_percent, max_percent : tuple of float
        RMS and largest ``|surrogate - FE| / |FE|`` at each extension. [%]
    rms, max : tuple of float
        The same in force. [N]
    within_2sd : float
        Share of held-out (design, extension) pairs whose error is within twice the GP's std. [-]
    """

    designs: int
    extension: tuple[float, ...]
    rms_percent: tuple[float, ...]
    max_percent: tuple[float, ...]
    rms: tuple[float, ...]
    max: tuple[float, ...]
    within_2sd: float

    @property
    def message(self) -> str:
        parts = [
            f"at {y:g} mm RMS {r:.2f} % (max {m:.2f} %, {a:.2f} N)"
            for y, r, m, a in zip(self.extension, self.rms_percent, self.max_percent, self.max)
        ]
        return (
            f"held-out error over {self.designs} FE designs: "
            + "; ".join(parts)
            + f"; {100 * self.within_2sd:.0f} % within 2 sd"
        )


def _kernel(d: int):
    from sklearn.gaussian_process.kernels import ConstantKernel, Matern, WhiteKernel

    # Matern 5/2, not the RBF: on the real FE samples (docs/surrogate.md) the RBF's held-out error at
    # 20 mm was 6.0 % RMS (8.5 % max) with 67 % of errors within 2 sd, the Matern's 1.4 % (2.6 %) with
    # 96 %: FK is not infinitely smooth in the geometry (the mesh follows it), which an RBF assumes
    return ConstantKernel(1.0, (1e-3, 1e3)) * Matern(np.full(d, 0.5), (1e-2, 1e2), nu=2.5) + WhiteKernel(
        1e-6, (1e-10, 1e-1)
    )


@dataclass(frozen=True)
class Surrogate:
    """A GP of FK at each of a set of extensions over a design space's parameters (:func:`fit`).

    Attributes
    ----------
    parameters : tuple of str
        The spec's varied keys, in its order.
    low, high : numpy.ndarray
        Their bounds (internal units).
    extension : numpy.ndarray
        [mm]
    x : numpy.ndarray
        ``(m, d)`` training designs (internal units).
    y : numpy.ndarray
        ``(m, k)`` their FE FK. [N]
    theta : tuple of numpy.ndarray
        Each GP's fitted kernel hyperparameters (scikit-learn's log-transformed ``kernel_.theta``).
    reach : float
        The largest distance of a training sample from its nearest neighbour (unit cube): a design
        farther than this from every sample is outside the sampled space. [-]
    spec_key : str
        :meth:`DesignSpace.key` of the spec it was trained on.
    held_out : HeldOut or None
    metadata : dict
        Provenance (lssa's version, FE sample keys, wall times).
    """

    parameters: tuple[str, ...]
    low: np.ndarray
    high: np.ndarray
    extension: np.ndarray
    x: np.ndarray
    y: np.ndarray
    theta: tuple[np.ndarray, ...]
    reach: float
    spec_key: str = ""
    held_out: HeldOut | None = None
    metadata: dict = field(default_factory=dict)
    _models: tuple = field(default=(), repr=False, compare=False)

    def _unit(self, x) -> np.ndarray:
        return (np.asarray(x, dtype=float) - self.low) / np.where(
            self.high > self.low, self.high - self.low, 1.0
        )

    def predict(self, x) -> Prediction:
        """FK at :attr:`extension` for designs `x` (``(n, d)``, internal units), with its std.

        Raises
        ------
        InputError
            If `x` has not one column a parameter.
        """
        x = np.atleast_2d(np.asarray(x, dtype=float))
        if x.shape[1] != len(self.parameters):
            raise InputError(
                f"designs of shape {x.shape}: the surrogate takes (n, {len(self.parameters)}) "
                f"({', '.join(self.parameters)})"
            )
        u = self._unit(x)
        mean = np.empty((x.shape[0], self.extension.size))
        std = np.empty_like(mean)
        for j, model in enumerate(self._models):
            m, s = model.predict(u, return_std=True)
            mean[:, j], std[:, j] = m, s
        in_bounds = np.all((u >= -1e-9) & (u <= 1 + 1e-9), axis=1)
        distance = _nearest(u, self._unit(self.x))
        inside = in_bounds & (distance <= self.reach * (1 + 1e-9))
        return Prediction(self.extension.copy(), mean, std, inside, in_bounds, distance)

    def save(self, path: str | os.PathLike, *, overwrite: bool = False) -> Path:
        """Write the model file (JSON; see the module's docstring). Returns its path."""
        from .. import __version__

        path = Path(path)
        if path.exists() and not overwrite:
            raise InputError("exists; pass --overwrite to replace it", where=str(path))
        data = {
            "format": FORMAT,
            "version": VERSION,
            "lssa": __version__,
            "spec_key": self.spec_key,
            "parameters": list(self.parameters),
            "low": self.low.tolist(),
            "high": self.high.tolist(),
            "extension [mm]": self.extension.tolist(),
            "x": self.x.tolist(),
            "stiffness [N]": self.y.tolist(),
            "kernel": "ConstantKernel * Matern(anisotropic, nu=2.5) + WhiteKernel, inputs on the unit cube, y normalised",
            "theta": [t.tolist() for t in self.theta],
            "reach": self.reach,
            "held_out": None if self.held_out is None else _held_out_dict(self.held_out),
            "metadata": self.metadata,
        }
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
        tmp.write_text(dumps(data, indent=1), encoding="utf-8")
        os.replace(tmp, path)
        return path


def _held_out_dict(h: HeldOut) -> dict:
    return {
        "designs": h.designs,
        "extension [mm]": list(h.extension),
        "rms [%]": list(h.rms_percent),
        "max [%]": list(h.max_percent),
        "rms [N]": list(h.rms),
        "max [N]": list(h.max),
        "within_2sd": h.within_2sd,
    }


def _nearest(u: np.ndarray, train: np.ndarray) -> np.ndarray:
    """Distance of each row of `u` to its nearest row of `train`, in blocks (bounded memory)."""
    out = np.empty(u.shape[0])
    step = max(1, (1 << 20) // max(1, train.shape[0]))
    for a in range(0, u.shape[0], step):
        b = min(u.shape[0], a + step)
        d2 = ((u[a:b, None, :] - train[None, :, :]) ** 2).sum(axis=2)
        out[a:b] = np.sqrt(d2.min(axis=1))
    return out


def _reach(train: np.ndarray) -> float:
    if train.shape[0] < 2:
        return 0.0
    d2 = ((train[:, None, :] - train[None, :, :]) ** 2).sum(axis=2)
    np.fill_diagonal(d2, np.inf)
    return float(np.sqrt(d2.min(axis=1)).max())


def _build(
    parameters, low, high, extension, x, y, theta, *, spec_key="", held_out=None, metadata=None, fitted=None
):
    gp = _sklearn()
    low, high = np.asarray(low, dtype=float), np.asarray(high, dtype=float)
    unit = (x - low) / np.where(high > low, high - low, 1.0)
    models = []
    thetas = []
    for j in range(y.shape[1]):
        if fitted is not None:
            model = fitted[j]
        else:
            kernel = _kernel(x.shape[1]).clone_with_theta(np.asarray(theta[j], dtype=float))
            model = gp.GaussianProcessRegressor(kernel, optimizer=None, normalize_y=True).fit(unit, y[:, j])
        models.append(model)
        thetas.append(np.asarray(model.kernel_.theta, dtype=float))
    return Surrogate(
        tuple(parameters),
        low,
        high,
        np.asarray(extension, dtype=float),
        x,
        y,
        tuple(thetas),
        _reach(unit),
        spec_key,
        held_out,
        dict(metadata or {}),
        tuple(models),
    )


def held_values(space) -> dict[str, float | str]:
    """What every design of `space` shares that decides its FE stiffness: each design-file value the
    spec neither varies nor links to a varied one (internal units), the base design's other
    ``[fem]`` and ``[ties]`` entries, and its material. A model records them (``metadata["held"]``)
    so that it is never used for designs whose fixed values differ (:func:`check_held`)."""
    varied = set(space.names) | {t for t, origin in space.links.items() if origin in space.names}
    return _held(space.base, varied, lambda key: space.base_value(space.links.get(key, key)))


def design_held_values(actuator, varied) -> dict[str, float | str]:
    """:func:`held_values` of one design, `varied` the keys a model varies (``lssa explore``)."""
    from .spec import _base_value

    return _held(actuator, set(varied), lambda key: _base_value(actuator, key, ""))


def _held(base, varied: set, value_of) -> dict[str, float | str]:
    from .spec import KEYS

    out: dict[str, float | str] = {}
    for key in KEYS:
        if key in varied or key == "stiffness.scale":  # the scale multiplies FK outside the FE
            continue
        value = value_of(key)
        if value is not None:
            out[key] = float(value)
    for table, entries in (("fem", base.fem), ("ties", base.ties or {})):
        for name, value in entries.items():
            if f"{table}.{name}" not in KEYS:
                out[f"{table}.{name}"] = str(value)
    out["material"] = repr(base.material)
    return out


def check_held(model: Surrogate, held: dict, where: str) -> None:
    """Refuse `model` for designs that hold `held` (:func:`held_values`) where a value its FE
    samples held differs. A model file without the record (written before lssa recorded it) is
    not checked.

    Raises
    ------
    InputError
        Naming the first value that differs, with both.
    """
    trained = model.metadata.get("held")
    if not trained:
        return
    for key in sorted(set(trained) | set(held)):
        a, b = trained.get(key), held.get(key)
        same = (
            a == b
            if not (isinstance(a, float) and isinstance(b, float))
            else math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12)
        )
        if not same:
            raise InputError(
                f"the surrogate's FE samples held {key} = {a!r}, these designs hold {b!r}: its FK is of "
                "other designs; train one on this space (lssa surrogate)",
                where=where,
            )


def fit(space, samples: list[FeSample], *, restarts: int = 3, seed: int = 0) -> Surrogate:
    """Train the surrogate on the complete FE samples of `space`.

    Parameters
    ----------
    space : DesignSpace
    samples : list of FeSample
        Those not complete (a step that did not converge) are left out.
    restarts : int
        Restarts of each GP's hyperparameter optimiser (scikit-learn's ``n_restarts_optimizer``).
    seed : int

    Raises
    ------
    InputError
        With fewer complete samples than two, or samples at other extensions.
    """
    gp = _sklearn()
    good = [s for s in samples if s.complete]
    if len(good) < 2:
        raise InputError(f"{len(good)} complete FE samples of {len(samples)}: a surrogate needs 2 or more")
    extension = good[0].extension
    if any(not np.array_equal(s.extension, extension) for s in good):
        raise InputError("FE samples at different extensions: train on one set")
    x = np.array([s.x for s in good])
    y = np.array([s.stiffness for s in good])
    low, high = space.bounds
    unit = (x - low) / np.where(high > low, high - low, 1.0)
    fitted = []
    import warnings

    for j in range(y.shape[1]):
        model = gp.GaussianProcessRegressor(
            _kernel(x.shape[1]), normalize_y=True, n_restarts_optimizer=restarts, random_state=seed
        )
        with warnings.catch_warnings():
            # a length scale at its bound (a parameter FK hardly depends on) is a fact, not a fault
            warnings.simplefilter("ignore", category=UserWarning)
            try:
                from sklearn.exceptions import ConvergenceWarning

                warnings.simplefilter("ignore", category=ConvergenceWarning)
            except ImportError:  # pragma: no cover
                pass
            model.fit(unit, y[:, j])
        fitted.append(model)
    from .. import __version__

    metadata = {
        "lssa": __version__,
        "held": held_values(space),
        "samples": [s.key for s in good],
        "left_out": {s.key: s.message for s in samples if not s.complete},
        "fe_seconds": float(sum(s.seconds for s in good if not s.cached)),
    }
    return _build(
        [p.key for p in space.parameters],
        low,
        high,
        extension,
        x,
        y,
        None,
        spec_key=space.key(),
        metadata=metadata,
        fitted=fitted,
    )


def held_out_error(model: Surrogate, samples: list[FeSample], at=(20.0, 40.0)) -> HeldOut:
    """The surrogate's error on FE samples it was not trained on, at extensions `at` [mm].

    Raises
    ------
    InputError
        With no complete sample, or an extension the model does not predict.
    """
    good = [s for s in samples if s.complete]
    if not good:
        raise InputError("no complete held-out FE sample: the error cannot be measured")
    prediction = model.predict(np.array([s.x for s in good]))
    fe = np.array([s.stiffness for s in good])
    rms_p, max_p, rms_n, max_n = [], [], [], []
    for y in at:
        hit = np.flatnonzero(np.isclose(model.extension, y))
        if hit.size == 0:
            raise InputError(f"{y:g} mm: the surrogate predicts FK at {model.extension.tolist()} mm only")
        j = hit[0]
        err = prediction.mean[:, j] - fe[:, j]
        rel = 100.0 * err / np.abs(fe[:, j])
        rms_p.append(float(np.sqrt(np.mean(rel**2))))
        max_p.append(float(np.max(np.abs(rel))))
        rms_n.append(float(np.sqrt(np.mean(err**2))))
        max_n.append(float(np.max(np.abs(err))))
    within = float(np.mean(np.abs(prediction.mean - fe) <= 2.0 * prediction.std))
    return HeldOut(
        len(good), tuple(float(v) for v in at), tuple(rms_p), tuple(max_p), tuple(rms_n), tuple(max_n), within
    )


def load(path: str | os.PathLike) -> Surrogate:
    """Read a model file written by :meth:`Surrogate.save` (JSON; no code is unpickled).

    Raises
    ------
    InputError
        If the file is missing, not JSON, not this format or version, or inconsistent.
    """
    path = Path(path)
    where = str(path)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise InputError("no such surrogate model file", where=where) from None
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        raise InputError(f"not a surrogate model file ({exc})", where=where) from None
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise InputError(f"not a surrogate model file (format {FORMAT!r} expected)", where=where)
    if data.get("version") != VERSION:
        raise InputError(
            f"surrogate model version {data.get('version')!r}: this lssa reads {VERSION}", where=where
        )
    try:
        x = np.asarray(data["x"], dtype=float)
        y = np.asarray(data["stiffness [N]"], dtype=float)
        extension = np.asarray(data["extension [mm]"], dtype=float)
        theta = [np.asarray(t, dtype=float) for t in data["theta"]]
        parameters = [str(p) for p in data["parameters"]]
        low, high = np.asarray(data["low"], dtype=float), np.asarray(data["high"], dtype=float)
        ok = (
            x.ndim == 2
            and x.shape[1] == len(parameters) == low.size == high.size
            and y.shape == (x.shape[0], extension.size)
            and len(theta) == extension.size
            and all(t.shape == (x.shape[1] + 2,) for t in theta)
            and np.all(np.isfinite(x))
            and np.all(np.isfinite(y))
        )
    except (KeyError, TypeError, ValueError) as exc:
        raise InputError(f"a broken surrogate model file ({exc})", where=where) from None
    if not ok:
        raise InputError("a broken surrogate model file (its arrays' shapes do not agree)", where=where)
    held = data.get("held_out")
    held_out = None
    if held:
        held_out = HeldOut(
            int(held["designs"]),
            tuple(held["extension [mm]"]),
            tuple(held["rms [%]"]),
            tuple(held["max [%]"]),
            tuple(held["rms [N]"]),
            tuple(held["max [N]"]),
            float(held["within_2sd"]),
        )
    return _build(
        parameters,
        low,
        high,
        extension,
        x,
        y,
        theta,
        spec_key=str(data.get("spec_key", "")),
        held_out=held_out,
        metadata=dict(data.get("metadata") or {}),
    )


def digest(path: str | os.PathLike) -> str:
    """sha256 of a model file's bytes (what a sweep's metadata names it by)."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


@dataclass(frozen=True)
class Training:
    """What :func:`train` did: the model, and its FE samples.

    Attributes
    ----------
    model : Surrogate
        With its :attr:`Surrogate.held_out` error (None without held-out designs).
    train, test : list of FeSample
    seconds : float
        Wall time. [s]
    """

    model: Surrogate
    train: list
    test: list
    seconds: float

    @property
    def message(self) -> str:
        solved = sum(not s.cached for s in self.train + self.test)
        failed = sum(not s.complete for s in self.train + self.test)
        text = (
            f"{len(self.train)} training and {len(self.test)} held-out FE designs "
            f"({solved} solved, {len(self.train) + len(self.test) - solved} from the sample directory, "
            f"{failed} not converged and left out) in {self.seconds:.1f} s"
        )
        if self.model.held_out is not None:
            text += "; " + self.model.held_out.message
        return text


def train(
    space,
    directory: str | os.PathLike,
    *,
    samples: int = 30,
    held_out: int = 8,
    extension=EXTENSIONS,
    client=None,
    solve: Callable | None = None,
    key: Callable | None = None,
    progress: Callable[[FeSample], None] | None = None,
    seed: int | None = None,
) -> Training:
    """FE samples of `space` (a Sobol sample of `samples` designs, and `held_out` designs of an
    independent Latin hypercube), the surrogate trained on the first, its error measured on the second.

    The FE results are kept in ``directory/samples`` (:func:`fe_samples`): a second run of the
    same spec solves nothing that is there.
    """
    start = time.perf_counter()
    for name, value, minimum in (("samples", samples, 2), ("held_out", held_out, 0)):
        if isinstance(value, bool) or int(value) != value or value < minimum:
            raise InputError(f"{name} = {value!r}: must be a whole number >= {minimum}")
    if space.method == "grid" or any(p.integer for p in space.parameters):
        pass  # a count varies in whole steps: the sample rounds it (spec.sample_rows)
    seed = space.seed if seed is None else seed
    x_train = space.sample(samples, "sobol", seed=seed)
    x_test = (
        space.sample(held_out, "lhs", seed=seed + 1) if held_out else np.empty((0, len(space.parameters)))
    )
    folder = Path(directory) / "samples"
    every = fe_samples(
        space,
        np.vstack([x_train, x_test]),
        folder,
        extension=extension,
        client=client,
        solve=solve,
        key=key,
        progress=progress,
    )
    first, second = every[:samples], every[samples:]
    model = fit(space, first)
    if held_out:
        error = held_out_error(model, second)
        model = Surrogate(
            model.parameters,
            model.low,
            model.high,
            model.extension,
            model.x,
            model.y,
            model.theta,
            model.reach,
            model.spec_key,
            error,
            {**model.metadata, "held_out": [s.key for s in second]},
            model._models,
        )
    return Training(model, first, second, time.perf_counter() - start)


# -- in a sweep -----------------------------------------------------------------------------------

_LOADED: dict[tuple[str, float], Surrogate] = {}


def load_cached(path: str | os.PathLike) -> Surrogate:
    """:func:`load`, kept for the process (a sweep evaluates many chunks with one model); read
    again when the file changes."""
    path = str(path)
    stamp = os.stat(path).st_mtime_ns if os.path.exists(path) else -1
    if (path, stamp) not in _LOADED:
        _LOADED.clear()
        _LOADED[(path, stamp)] = load(path)
    return _LOADED[(path, stamp)]


def polynomials(space, designs, rows, degree: int = 3):
    """Each design's FK(y) as a polynomial (highest power first) fitted by least squares to the
    surrogate's FK at its extensions, with the prediction it came from.

    Parameters
    ----------
    space : DesignSpace
        ``stiffness = "surrogate"``, its model file in ``space.surrogate``.
    designs : Designs
    rows : numpy.ndarray of bool
        The designs to predict (the valid ones).
    degree : int
        Of the polynomial (3: Eq. 9's cubic).

    Returns
    -------
    (numpy.ndarray, Prediction, Surrogate)
        ``(m, degree + 1)`` coefficients, the prediction of the `m` designs, the model.

    Raises
    ------
    InputError
        If the model's parameters are not the spec's.
    """
    model = load_cached(space.surrogate)
    keys = tuple(p.key for p in space.parameters)
    if keys != model.parameters:
        raise InputError(
            f"the surrogate is of {', '.join(model.parameters)}; this spec varies {', '.join(keys)}: "
            "train one on this space (lssa surrogate)",
            where=space.surrogate,
        )
    check_held(model, held_values(space), space.surrogate)
    x = np.column_stack([np.asarray(designs.column(k), dtype=float)[rows] for k in keys])
    prediction = model.predict(x) if x.shape[0] else None
    if prediction is None:
        return np.empty((0, degree + 1)), None, model
    v = np.vander(model.extension, degree + 1)  # (k, degree + 1), highest power first
    coefficients = np.linalg.lstsq(v, prediction.mean.T, rcond=None)[0].T
    return coefficients, prediction, model


def horner(c: np.ndarray, y) -> np.ndarray:
    """Row-wise polynomial values: ``c`` ``(m, p)`` (highest power first) at ``y`` (scalar or ``(m,)``)."""
    out = np.zeros(c.shape[0]) + c[:, 0]
    for j in range(1, c.shape[1]):
        out = out * y + c[:, j]
    return out


def adapt(
    space,
    model: Surrogate,
    directory: str | os.PathLike,
    *,
    add: int,
    batch: int = 2,
    candidates: int = 4096,
    extension=EXTENSIONS,
    client=None,
    solve: Callable | None = None,
    key: Callable | None = None,
    progress: Callable[[FeSample], None] | None = None,
    seed: int | None = None,
) -> tuple[Surrogate, list[FeSample]]:
    """Adaptive sampling: add `add` FE designs where the surrogate is least sure, `batch` at a time.

    Each round predicts a scrambled Sobol sample of `candidates` designs of the space, takes the
    `batch` with the largest relative standard deviation (the largest ``std / |FK|`` over the
    extensions above 0 mm), apart from each other (a design within the sample's smallest gap of one
    already taken is skipped), solves their FE (:func:`fe_samples`: kept by hash) and refits
    on all. Returns the new model (its held-out error is the caller's to measure again) and the
    samples added.
    """
    if isinstance(add, bool) or int(add) != add or add < 0:
        raise InputError(f"add = {add!r}: must be a whole number >= 0")
    if isinstance(batch, bool) or int(batch) != batch or batch < 1:
        raise InputError(f"batch = {batch!r}: must be a whole number >= 1")
    seed = space.seed if seed is None else seed
    pool = space.sample(candidates, "sobol", seed=seed + 2)
    folder = Path(directory) / "samples"
    samples = [
        FeSample(k, x, model.extension, y, True, "", 0.0, True)
        for k, x, y in zip(model.metadata.get("samples", [""] * len(model.x)), model.x, model.y)
    ]
    added: list[FeSample] = []
    while len(added) < add:
        p = model.predict(pool)
        positive = model.extension > 0
        score = (p.std[:, positive] / np.maximum(np.abs(p.mean[:, positive]), 1e-9)).max(axis=1)
        unit = model._unit(pool)
        taken: list[int] = []
        for i in np.argsort(-score, kind="stable"):
            if len(taken) >= min(batch, add - len(added)):
                break
            if taken and _nearest(unit[i : i + 1], unit[taken])[0] < 0.5 * model.reach:
                continue
            taken.append(int(i))
        new = fe_samples(
            space,
            pool[taken],
            folder,
            extension=extension,
            client=client,
            solve=solve,
            key=key,
            progress=progress,
        )
        added.extend(new)
        pool = np.delete(pool, taken, axis=0)
        refit = fit(space, samples + added)
        model = Surrogate(
            refit.parameters,
            refit.low,
            refit.high,
            refit.extension,
            refit.x,
            refit.y,
            refit.theta,
            refit.reach,
            refit.spec_key,
            None,
            {
                **model.metadata,
                "samples": [s.key for s in samples + added if s.complete],
                "adaptive": len(added),
            },
            refit._models,
        )
    return model, added
