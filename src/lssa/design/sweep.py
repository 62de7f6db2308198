"""Sweeps of a design space: each design's outputs at the operating point, streamed to Parquet.

:func:`evaluate` gives the outputs of an array of designs (pure numpy, on the model's functions);
:func:`run_sweep` draws a spec's sample chunk by chunk, evaluates each chunk and writes it as one
part file of a Parquet dataset (a directory ``pandas.read_parquet`` and pyarrow read as one table),
so that 10⁷ designs never sit in memory. The dataset is keyed: each part's name holds the hash of
the spec and its rows, and a manifest says which spec the directory holds and whether it is
complete, so an interrupted sweep resumes without recomputing a finished chunk. Chunks run in this
process by default, or as tasks on a Dask cluster (:mod:`lssa.design.distributed`).

Outputs (columns, units in the names), at the operating pressure P of the spec:

* ``blocked_force [N]``: ``Fy(P, 0) = P A(0) - s FK(0)`` (Eq. 14 with ``s`` = ``stiffness.scale``).
* ``extension_limit [mm]``: the first root of ``Fy(P, y) = 0`` from rest (:func:`lssa.extension_limit`),
  bracketed on ``points`` extensions over the stroke and refined by :func:`lssa.model.roots.find_root`;
  ``limited_by``: ``balance``, ``rest`` (no force at rest), ``stroke`` (force left at the geometric
  stroke, where the walls stand straight), ``failed``. ``geometric_stroke [mm]``: ``n S (1 - sin θ0)``.
* ``force_at_extension [N]``: ``Fy(P, y_req)``; ``pressure_for_force [kPa]``: ``(F_req + s FK(y_req)) / A(y_req)``
  (NaN where the required extension lies beyond the stroke).
* ``work [mJ]``: ``∫ Fy dy`` from rest to the extension limit, in closed form:
  ``P A1 y* + P 2π S (R2i - R3i) (n S / 2) [u sqrt(1 - u²) + asin u]`` between ``u0 = sin θ0`` and
  ``u* = sin θ0 + y*/(n S)``, less ``s ∫ FK``. The work a load that follows the force curve takes.
* ``chamber_volume_rest [mm^3]``, ``chamber_volume_end [mm^3]``: :func:`lssa.chamber_volume` at rest
  and at the extension limit (the folded part of the chamber; no dead volume).
* ``air_per_stroke [mm^3]``: free air (at 101.325 kPa) one stroke takes, isothermal, from the chamber
  at atmosphere at rest to P at the extension limit: ``((P + p_atm) V_end - p_atm V_rest) / p_atm``.
* ``outer_radius [mm]``, ``wall_gap [mm]``, ``fold_strain [-]`` (at the extension limit),
  ``valid``, ``feasible``: :meth:`lssa.design.spec.DesignSpace.feasible`.

With ``stiffness = "fixed"`` FK(y) is the base design's for every design; the dataset's metadata and
the command's output say so. With ``stiffness = "surrogate"`` (and ``surrogate = "MODEL.json"``, a
model of ``lssa surrogate``) each design's FK(y) is a cubic fitted to the surrogate's FK at its
sampled extensions (:func:`lssa.design.surrogate.polynomials`), and four columns more say how far
to trust it: ``stiffness_at_extension [N]`` and ``stiffness_sd_at_extension [N]`` (the GP's FK and
predictive standard deviation at the required extension), ``stiffness_sd_max [N]`` (its largest
std over the sampled extensions) and ``in_sampled_space`` (inside the sampled space, and the
extension limit and the required extension within the sampled extensions).
"""

from __future__ import annotations

import json
import os
import shutil
import time
from collections.abc import Callable
from dataclasses import dataclass, fields
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..json_format import jsonable
from ..model.force import cap_area
from ..model.geometry import SleeveGeometry, fold_cosine
from .spec import Designs, DesignSpace

__all__ = [
    "evaluate",
    "run_sweep",
    "read_sweep",
    "SweepResult",
    "OUTPUTS",
    "chunk_key",
    "compute_part",
    "write_part",
    "STIFFNESS_NOTE",
]

#: Free air is counted at this absolute pressure [MPa] (the standard atmosphere, as lssa.dynamics).
ATMOSPHERE = 0.101325

#: Output columns (after the parameters), in order.
OUTPUTS = (
    "valid",
    "feasible",
    "blocked_force [N]",
    "extension_limit [mm]",
    "limited_by",
    "geometric_stroke [mm]",
    "force_at_extension [N]",
    "pressure_for_force [kPa]",
    "work [mJ]",
    "chamber_volume_rest [mm^3]",
    "chamber_volume_end [mm^3]",
    "air_per_stroke [mm^3]",
    "outer_radius [mm]",
    "wall_gap [mm]",
    "fold_strain [-]",
    # with stiffness = "surrogate" only (lssa.design.surrogate)
    "stiffness_at_extension [N]",
    "stiffness_sd_at_extension [N]",
    "stiffness_sd_max [N]",
    "in_sampled_space",
)
LIMITS = ("balance", "rest", "stroke", "failed")

STIFFNESS_NOTE = (
    "FK(y) held fixed: every design has the base design's stiffness polynomial ({source}) times "
    'stiffness.scale, as the spec asks (stiffness = "fixed"); it does not follow the varied geometry'
)

SURROGATE_NOTE = (
    "FK(y) of each design from the stiffness surrogate {path} (sha256 {digest}; a GP of FE samples, "
    "lssa.design.surrogate): a cubic fitted to its FK at {extensions} mm, times stiffness.scale. "
    "stiffness_sd_* is the GP's predictive standard deviation; in_sampled_space is False where a design lies "
    "outside the sampled space or an extension used lies beyond {top:g} mm"
)


def _note(space) -> str:
    """How FK(y) was had, for the dataset's metadata and the command's output."""
    if space.stiffness == "surrogate":
        from .surrogate import digest, load_cached

        model = load_cached(space.surrogate)
        e = model.extension
        return SURROGATE_NOTE.format(
            path=space.surrogate,
            digest=digest(space.surrogate)[:16],
            extensions=f"{e[0]:g}, {e[1]:g}, ..., {e[-1]:g}"
            if e.size > 2
            else ", ".join(f"{v:g}" for v in e),
            top=float(e[-1]),
        )
    return STIFFNESS_NOTE.format(source=space.base.stiffness.source or "the base design's [stiffness]")


_MANIFEST = "_lssa_sweep.json"
#: Rows of a chunk by default: a multiple of the LHS block, and ~26 MB a (rows x 50) float array.
CHUNK = 1 << 16


def _integral(cs, y):
    """``∫_0^y FK`` row-wise for coefficients `cs` ``(m, p)`` (highest power first)."""
    p = cs.shape[1]
    out = np.zeros(cs.shape[0])
    for j in range(p):
        out = out * y + cs[:, j] / (p - j)
    return out * y


def _fold_area_integral(u):
    """``∫ sqrt(1 - u²) du = (u sqrt(1 - u²) + asin u) / 2``."""
    return 0.5 * (u * np.sqrt(np.maximum(1.0 - u * u, 0.0)) + np.arcsin(np.minimum(u, 1.0)))


#: Elements of one block of the force grid (512 kB of float64: in cache, as lssa.net_force's blocks).
_BLOCK = 1 << 16

#: The extension limit's tolerance: the root is bracketed to within this much [mm].
XTOL = 1e-9


def _illinois(f, lo, hi, args, flo=None, fhi=None, *, maxiter: int = 60):
    """Roots of ``f(y, *args)`` in brackets ``[lo, hi]`` with ``f(lo) > 0 >= f(hi)``, elementwise.

    Regula falsi with the Illinois modification (M. Dowell and P. Jarratt, BIT 11 (1971) 168-174):
    superlinear, and the bracket always holds the sign change. An element stops once its bracket is
    within :data:`XTOL` (or it hits an exact zero); those still open after `maxiter` steps are
    reported as not converged.

    Parameters
    ----------
    f : callable
    lo, hi : numpy.ndarray
        The brackets. [mm]
    args : tuple of numpy.ndarray
        Further arguments of `f`, one value an element.
    flo, fhi : numpy.ndarray, optional
        ``f`` at the brackets' ends, where already known.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray of bool)
        The roots [mm] and where they converged.
    """
    a, b = lo.copy(), hi.copy()
    fa = f(a, *args) if flo is None else flo.copy()
    fb = f(b, *args) if fhi is None else fhi.copy()
    ok = fb == 0.0
    active = np.flatnonzero(~ok & (np.abs(b - a) > XTOL))
    ok[np.abs(b - a) <= XTOL] = True
    for _ in range(maxiter):
        if active.size == 0:
            break
        aa, bb, ga, gb = a[active], b[active], fa[active], fb[active]
        with np.errstate(invalid="ignore", divide="ignore"):
            x = bb - gb * (bb - aa) / (gb - ga)
        x = np.where(np.isfinite(x), x, 0.5 * (aa + bb))
        gx = f(x, *(v[active] for v in args))
        crossed = gx * gb < 0.0
        # the end kept: where the sign changed, the old b becomes a; else a stays and its value halves
        aa = np.where(crossed, bb, aa)
        ga = np.where(crossed, gb, 0.5 * ga)
        a[active], fa[active], b[active], fb[active] = aa, ga, x, gx
        finished = (np.abs(x - aa) <= XTOL) | (gx == 0.0)
        ok[active[finished]] = True
        active = active[~finished]
    return b, ok & np.isfinite(b)


def evaluate(designs: Designs, *, points: int | None = None) -> dict[str, np.ndarray]:
    """The outputs of `designs` at the spec's operating point (see the module's list).

    Parameters
    ----------
    designs : Designs
        From :meth:`DesignSpace.designs`; its space gives the operating point and the stiffness.
    points : int, optional
        Extensions sampled over each design's stroke to bracket the extension limit (default:
        the spec's ``[operating] points``).

    Returns
    -------
    dict
        Column name (with its unit) -> array of shape ``(n,)``; NaN where a design is invalid.

    Raises
    ------
    InputError
        Where the spec does not say how FK(y) of a design is had (``stiffness = "fixed"`` or
        ``"surrogate"``), or its surrogate is of other parameters.
    """
    space = designs.space
    if space.stiffness not in ("fixed", "surrogate"):
        raise InputError(
            'a sweep needs FK(y) of each design: set [space] stiffness = "fixed" to hold the base design\'s '
            'FK(y) for every design (the results then say so), or stiffness = "surrogate" with surrogate = '
            '"MODEL.json" (a model of lssa surrogate)',
            where=space.source,
        )
    op = space.operating
    k = op.points if points is None else int(points)
    n_all = len(designs)
    rows = designs.valid
    m = int(rows.sum())
    col = designs.column

    every = bool(rows.all())  # the common case: no copies through the mask

    def pick(key):
        return col(key) if every else col(key)[rows]

    r1o, r1i, r2i, r3i, s, theta0, n = (pick(f"geometry.{f.name}") for f in fields(SleeveGeometry))
    scale = pick("stiffness.scale")
    c = np.asarray(space.base.stiffness.coefficients, dtype=float)
    cs = None  # each design's FK(y) coefficients (m, 4), with the surrogate
    if space.stiffness == "surrogate":
        from .surrogate import horner, polynomials

        cs, prediction, model = polynomials(space, designs, rows)
        c = cs[0] if m else np.zeros(4)
    p = op.pressure
    a1 = cap_area(r1o, r1i)
    ring = 2.0 * np.pi * s * (r2i - r3i)
    ns = n * s
    sin0 = np.sin(theta0)
    stroke = ns * (1.0 - sin0)

    def force(y, a1, ring, theta0, s, n, scale, cc=None):
        fk = np.polyval(c, y) if cc is None else horner(cc, y)
        return p * (a1 + ring * fold_cosine(y, theta0, s, n)) - scale * fk

    # the force over each design's stroke, on k extensions y = stroke t (t = 0 .. 1), in blocks of
    # rows that stay in cache. sin θ = sin θ0 + t (1 - sin θ0); the polynomial part
    # P A1 - s FK(stroke t) = Σ_j d_j t^j, with each design's d_j (d_0 = P A1 - s c_deg,
    # d_j = -s c_(deg-j) stroke^j), is one matrix product with the powers of t, as is sin θ.
    # Only where the force is positive is kept.
    t = np.linspace(0.0, 1.0, k)
    degree = c.size - 1
    powers = t ** np.arange(degree + 1)[:, None]  # (deg + 1, k)
    d = -scale[:, None] * (c[::-1] if cs is None else cs[:, ::-1]) * stroke[:, None] ** np.arange(degree + 1)
    d[:, 0] += p * a1
    sines = np.column_stack([sin0, 1.0 - sin0])
    blocked = p * (a1 + ring * np.sqrt(np.maximum(1.0 - sin0 * sin0, 0.0))) - scale * (
        c[-1] if cs is None else cs[:, -1]
    )
    first = np.zeros(m, dtype=np.int64)
    moves = np.zeros(m, dtype=bool)
    f_lo, f_hi = np.empty(m), np.empty(m)
    step = max(1, _BLOCK // k)
    for lo_ in range(0, m, step):
        r = slice(lo_, min(m, lo_ + step))
        f = sines[r] @ powers[:2]
        np.multiply(f, f, out=f)
        np.subtract(1.0, f, out=f)
        np.maximum(f, 0.0, out=f)
        np.sqrt(f, out=f)
        f *= (p * ring[r])[:, None]
        f += d[r] @ powers
        # the first extension where the force is no longer positive (0 where it is positive throughout)
        positive = f > 0.0
        moves[r] = positive[:, 0]
        j = np.argmin(positive, axis=1)
        first[r] = j
        idx = np.arange(f.shape[0])
        f_hi[r] = f[idx, j]
        f_lo[r] = f[idx, np.maximum(j - 1, 0)]
    # where every sample is positive argmin is 0, as where none is: sample 0 tells them apart
    crosses = moves & (first > 0)
    limit = np.where(moves, stroke, 0.0)
    why = np.where(crosses, 0, np.where(moves, 2, 1)).astype(np.int8)
    if crosses.any():
        i = np.flatnonzero(crosses)
        lo = stroke[i] * t[first[i] - 1]
        hi = stroke[i] * t[first[i]]
        args = (a1[i], ring[i], theta0[i], s[i], n[i], scale[i]) + (() if cs is None else (cs[i],))
        x, ok = _illinois(force, lo, hi, args, f_lo[i], f_hi[i])
        limit[i] = np.where(ok, x, np.nan)
        why[i[~ok]] = 3

    # work from rest to the limit, in closed form
    u0 = sin0
    u1 = np.minimum(sin0 + limit / ns, 1.0)
    integral_c = np.polyint(c)
    work = (
        p * a1 * limit
        + p * ring * ns * (_fold_area_integral(u1) - _fold_area_integral(u0))
        - scale * (np.polyval(integral_c, limit) if cs is None else _integral(cs, limit))
    )

    # chamber volume V = n S sin θ [π (R2i² - R3i²) + π S cos θ (R2i - R3i)] (lssa.chamber_volume)
    core = cap_area(r2i, r3i)

    def volume(sine):
        return ns * sine * (core + np.pi * s * np.sqrt(np.maximum(1.0 - sine * sine, 0.0)) * (r2i - r3i))

    v_rest, v_end = volume(u0), volume(u1)
    air = ((p + ATMOSPHERE) * v_end - ATMOSPHERE * v_rest) / ATMOSPHERE

    out: dict[str, np.ndarray] = {}

    def put(name, values, fill=np.nan, dtype=float):
        if every:
            out[name] = np.asarray(values, dtype=dtype)
            return
        full = np.full(n_all, fill, dtype=dtype)
        full[rows] = values
        out[name] = full

    put("blocked_force [N]", blocked)
    put("extension_limit [mm]", limit)
    put("limited_by", why, fill=3, dtype=np.int8)
    put("geometric_stroke [mm]", stroke)
    needed = None
    if op.extension is not None:
        ye = op.extension
        with np.errstate(invalid="ignore"):
            area_e = a1 + ring * fold_cosine(np.full(m, ye), theta0, s, n)
            fk_e = scale * (np.polyval(c, ye) if cs is None else horner(cs, ye))
            put("force_at_extension [N]", p * area_e - fk_e)
            if op.force is not None:
                needed = (op.force + fk_e) / area_e
                put("pressure_for_force [kPa]", needed * 1000.0)  # MPa -> kPa
    put("work [mJ]", work)  # N mm = mJ
    if cs is not None:
        top = float(model.extension[-1])
        reach = prediction.inside & (limit <= top + 1e-9) if m else np.zeros(0, dtype=bool)
        if op.extension is not None:
            fk_y, sd_y = prediction.at(op.extension) if m else (np.zeros(0), np.zeros(0))
            put("stiffness_at_extension [N]", scale * fk_y)
            put("stiffness_sd_at_extension [N]", scale * sd_y)
            reach = reach & (op.extension <= top + 1e-9)
        put("stiffness_sd_max [N]", scale * prediction.std.max(axis=1) if m else np.zeros(0))
        put("in_sampled_space", reach, fill=False, dtype=bool)
    put("chamber_volume_rest [mm^3]", v_rest)
    put("chamber_volume_end [mm^3]", v_end)
    put("air_per_stroke [mm^3]", air)
    extension_all = np.full(n_all, np.nan)
    extension_all[rows] = limit
    pressure_all = None
    if needed is not None:
        pressure_all = np.full(n_all, np.nan)
        pressure_all[rows] = needed
    feas = space.feasible(designs, extension=extension_all, pressure=pressure_all)
    out["valid"] = designs.valid.copy()
    out["feasible"] = feas.ok & np.isfinite(extension_all)
    out["outer_radius [mm]"] = np.asarray(feas.values["outer_radius"], dtype=float)
    out["wall_gap [mm]"] = np.asarray(feas.values["wall_gap"], dtype=float)
    out["fold_strain [-]"] = np.asarray(feas.values["fold_strain"], dtype=float)
    return {name: out[name] for name in OUTPUTS if name in out}


# -- the dataset ----------------------------------------------------------------------------------


def chunk_key(space_key: str, start: int, stop: int) -> str:
    """The key of rows ``start:stop`` of a sweep of the spec whose key is `space_key`."""
    import hashlib

    return hashlib.sha256(f"{space_key}:{start}:{stop}".encode()).hexdigest()[:16]


def _part_name(index: int, key: str) -> str:
    return f"part-{index:06d}-{key}.parquet"


def chunks(total: int, chunk: int) -> list[tuple[int, int]]:
    """``(start, stop)`` of each chunk of `total` rows."""
    return [(a, min(total, a + chunk)) for a in range(0, total, chunk)]


def _table(space: DesignSpace, x: np.ndarray, start: int, points: int | None):
    """One chunk as a pyarrow Table: the parameters' columns, then the outputs."""
    pa = _pyarrow()
    designs = space.designs(x)
    outputs = evaluate(designs, points=points)
    columns: dict[str, object] = {"design": pa.array(np.arange(start, start + len(x), dtype=np.int64))}
    for j, p in enumerate(space.parameters):
        values = np.degrees(x[:, j]) if p.kind == "angle" else x[:, j]
        columns[p.column] = pa.array(values.astype(np.int64) if p.integer else values)
    for name, values in outputs.items():
        if name == "limited_by":
            columns[name] = pa.DictionaryArray.from_arrays(pa.array(values), pa.array(LIMITS))
        else:
            columns[name] = pa.array(values)
    table = pa.table(columns)
    # every part says how FK(y) was had, and which spec it is of, in its own metadata
    note = _note(space)
    return table.replace_schema_metadata({"lssa.stiffness": note, "lssa.spec": space.source})


def _pyarrow():
    try:
        import pyarrow as pa
        import pyarrow.parquet  # noqa: F401
    except ModuleNotFoundError:
        raise InputError("a sweep writes Parquet, which needs pyarrow: pip install 'lssa[design]'") from None
    return pa


def compute_part(space: DesignSpace, total: int, start: int, stop: int, points: int | None = None):
    """Rows ``start:stop`` of the `total`-design sample, evaluated, as a pyarrow Table (one part).

    What a Dask task runs: it needs the spec only (no file), and returns the table to the client,
    which writes it (so a cluster needs no file system shared with the client).
    """
    x = space.sample_rows(total, start, stop)
    return _table(space, x, start, points)


def write_part(table, directory: str | os.PathLike, name: str) -> None:
    """Write one part atomically: a temporary name in the same directory, then a rename."""
    import pyarrow.parquet as pq

    path = Path(directory) / name
    tmp = path.with_name(f".{name}.{os.getpid()}.tmp")
    # no dictionary encoding of the float columns (random floats: it costs 8x the write and saves
    # nothing), no compression (they do not compress); limited_by is a dictionary column already
    pq.write_table(table, tmp, compression="none", use_dictionary=["limited_by"])
    os.replace(tmp, path)


@dataclass(frozen=True)
class SweepResult:
    """What :func:`run_sweep` did.

    Attributes
    ----------
    path : pathlib.Path
        The dataset (a directory of Parquet parts and its manifest).
    designs : int
        Rows in it.
    chunks : int
        Part files.
    computed, reused : int
        Chunks computed by this run, and finished chunks of an earlier run kept.
    seconds : float
        Wall time of the run.
    stiffness : str
        How FK(y) was had (the note every output carries).
    """

    path: Path
    designs: int
    chunks: int
    computed: int
    reused: int
    seconds: float
    stiffness: str

    @property
    def message(self) -> str:
        return (
            f"{self.designs} designs in {self.chunks} chunks ({self.computed} computed, {self.reused} resumed) "
            f"in {self.seconds:.2f} s -> {self.path}"
        )


def _manifest(space: DesignSpace, total: int, chunk: int, complete: bool, note: str) -> dict:
    from .. import __version__

    return {
        "lssa": __version__,
        "spec": space.source,
        "spec_key": space.key(),
        "designs": total,
        "chunk": chunk,
        "method": space.method,
        "seed": space.seed,
        "parameters": [p.column for p in space.parameters],
        "stiffness": note,
        "complete": complete,
    }


def run_sweep(
    space: DesignSpace,
    output: str | os.PathLike,
    *,
    samples: int | None = None,
    chunk: int = CHUNK,
    overwrite: bool = False,
    progress: Callable[[int], None] | None = None,
    executor=None,
) -> SweepResult:
    """Sweep `space`: its sample in chunks, each chunk's outputs written as a Parquet part.

    Parameters
    ----------
    space : DesignSpace
    output : path-like
        The dataset's directory. An incomplete sweep of the same spec there is resumed; anything
        else there is replaced only with `overwrite`.
    samples : int, optional
        Designs (default: the spec's; a grid: the whole grid).
    chunk : int
        Rows a chunk (a multiple of the LHS block for an LHS, so that chunks draw whole blocks).
    overwrite : bool
        Replace an existing, different or complete dataset.
    progress : callable, optional
        Called with the number of rows of each chunk as it finishes.
    executor : optional
        A ``dask.distributed.Client`` to run the chunks as tasks (:mod:`lssa.design.distributed`);
        None: in this process.

    Returns
    -------
    SweepResult
    """
    _pyarrow()
    from .spec import LHS_BLOCK

    start_time = time.perf_counter()
    total = space.grid_size if space.method == "grid" else (space.samples if samples is None else samples)
    if isinstance(total, bool) or int(total) != total or total < 1:
        raise InputError(f"samples = {total!r}: must be a whole number >= 1")
    if isinstance(chunk, bool) or int(chunk) != chunk or chunk < 1:
        raise InputError(f"chunk = {chunk!r}: must be a whole number >= 1")
    if space.method == "lhs" and chunk % LHS_BLOCK and chunk < total:
        raise InputError(f"chunk = {chunk}: an LHS sweep's chunks are multiples of {LHS_BLOCK} rows")
    evaluate(space.designs(space.sample_rows(total, 0, 1)), points=2)  # the spec's errors first
    note = _note(space)
    out = Path(output)
    manifest = _manifest(space, total, chunk, False, note)
    if out.exists():
        old = _read_manifest(out)
        same = old is not None and all(old.get(k) == manifest[k] for k in ("spec_key", "designs", "chunk"))
        if same and not old.get("complete"):
            pass  # resume
        elif not overwrite:
            what = "a complete sweep of this spec" if same else "another file or sweep"
            raise InputError(f"exists ({what}); give --overwrite to replace it", where=str(out))
        else:
            if out.is_dir() and old is None and any(out.iterdir()):
                raise InputError("exists and is not a sweep dataset: not replaced", where=str(out))
            shutil.rmtree(out) if out.is_dir() else out.unlink()
    out.mkdir(parents=True, exist_ok=True)
    _write_manifest(out, manifest)
    work = chunks(total, chunk)
    names = [_part_name(i, chunk_key(manifest["spec_key"], a, b)) for i, (a, b) in enumerate(work)]
    done = {i for i, name in enumerate(names) if (out / name).exists()}
    todo = [i for i in range(len(work)) if i not in done]
    if progress is not None and done:
        progress(sum(work[i][1] - work[i][0] for i in done))
    if executor is None:
        # each part is written by a second thread while the next chunk is computed (pyarrow lets go
        # of the GIL while it writes); one write at most is pending, so memory stays one chunk's
        from concurrent.futures import ThreadPoolExecutor

        with ThreadPoolExecutor(max_workers=1) as writer:
            pending = None
            for i in todo:
                a, b = work[i]
                table = compute_part(space, total, a, b)
                if pending is not None:
                    pending.result()
                    progress is not None and progress(pending.rows)
                pending = writer.submit(write_part, table, out, names[i])
                pending.rows = b - a
                del table
            if pending is not None:
                pending.result()
                progress is not None and progress(pending.rows)
    else:
        from .distributed import run_chunks

        run_chunks(
            executor, space, total, work, todo, names, out, progress, task=compute_part, write=write_part
        )
    for stale in out.glob("part-*.parquet"):
        if stale.name not in names:
            stale.unlink()
    manifest["complete"] = True
    _write_manifest(out, manifest)
    return SweepResult(out, total, len(work), len(todo), len(done), time.perf_counter() - start_time, note)


def _read_manifest(path: Path) -> dict | None:
    try:
        return json.loads((path / _MANIFEST).read_text(encoding="utf-8"))
    except (OSError, ValueError, NotADirectoryError):
        return None


def _write_manifest(path: Path, manifest: dict) -> None:
    tmp = path / f".{_MANIFEST}.tmp"
    tmp.write_text(json.dumps(jsonable(manifest), indent=1, allow_nan=False), encoding="utf-8")
    os.replace(tmp, path / _MANIFEST)


def read_sweep(path: str | os.PathLike, columns: list[str] | None = None):
    """A finished sweep's dataset as a pandas DataFrame (only `columns`, if given).

    Raises
    ------
    InputError
        If `path` is not a sweep dataset, or an interrupted one (run the sweep again to finish it).
    """
    _pyarrow()
    import pyarrow.parquet as pq

    path = Path(path)
    manifest = _read_manifest(path)
    if manifest is None:
        raise InputError("not a sweep dataset (no manifest)", where=str(path))
    if not manifest.get("complete"):
        raise InputError(
            "an interrupted sweep: run `lssa sweep` on its spec again to finish it", where=str(path)
        )
    parts = sorted(path.glob("part-*.parquet"))
    table = pq.ParquetDataset([str(p) for p in parts]).read(columns=columns)
    return table.to_pandas()


def column_name(path: str | os.PathLike, name: str) -> str:
    """The dataset's column that `name` means: the exact name, or the name without its unit."""
    _pyarrow()
    import pyarrow.parquet as pq

    parts = sorted(Path(path).glob("part-*.parquet"))
    if not parts:
        raise InputError("no part files", where=str(path))
    names = pq.read_schema(parts[0]).names
    if name in names:
        return name
    matches = [c for c in names if c.split(" [", 1)[0] == name]
    if len(matches) == 1:
        return matches[0]
    raise InputError(f"no column {name!r} (columns: {', '.join(names)})", where=str(path))
