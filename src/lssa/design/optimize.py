"""Constrained single- and multi-objective optimisation over a design space (``lssa optimize``).

The design space is a spec (:func:`lssa.design.spec.read_spec`): its ``[vary]`` parameters are the
variables (their ranges the bounds; whole numbers rounded), its ``[constraints]`` the constraints
(each margin of :meth:`~lssa.design.spec.DesignSpace.feasible` must be >= 0), and its operating point
where the outputs of :func:`lssa.design.sweep.evaluate` are computed. The objectives are those outputs,
each to be maximised or minimised (``"max force_at_extension"``, ``"min outer_radius"``).

The optimiser is pymoo's (the ``optimize`` extra): NSGA-II for two or more objectives, a genetic
algorithm for one, on a *vectorised* problem: each generation's population is one array of designs
evaluated in one call. A design whose geometry does not exist, or whose objective is undefined
(a required extension beyond its stroke), is infeasible.

What this does not do (said in every result): with the spec's ``stiffness = "fixed"`` FK(y) is the
base design's for every design, so the optimum is that of the analytical model with that FK; with
``stiffness = "surrogate"`` each design's FK(y) is the trained surrogate's (:mod:`lssa.design.surrogate`,
with its standard deviation and whether the design lies in its sampled space). No design is re-run
in the finite-element model here: :mod:`lssa.design.fe_check` does that for the chosen designs
(``lssa optimize --fe-check``), and :func:`write_result` writes its findings beside the front.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import InputError
from ..json_format import dumps
from .spec import DesignSpace

__all__ = [
    "OBJECTIVES",
    "Objective",
    "parse_objective",
    "OptimizationResult",
    "optimize",
    "choose",
    "chosen_design_toml",
    "chosen_file",
    "fem_section_problem",
    "plot_front",
    "write_result",
    "MARKER",
    "NOT_CHECKED",
]

#: Outputs of :func:`lssa.design.sweep.evaluate` an objective may name -> their column (with unit).
OBJECTIVES = {
    "blocked_force": "blocked_force [N]",
    "extension_limit": "extension_limit [mm]",
    "geometric_stroke": "geometric_stroke [mm]",
    "force_at_extension": "force_at_extension [N]",
    "pressure_for_force": "pressure_for_force [kPa]",
    "work": "work [mJ]",
    "chamber_volume_rest": "chamber_volume_rest [mm^3]",
    "chamber_volume_end": "chamber_volume_end [mm^3]",
    "air_per_stroke": "air_per_stroke [mm^3]",
    "outer_radius": "outer_radius [mm]",
    "wall_gap": "wall_gap [mm]",
    "fold_strain": "fold_strain [-]",
}

#: What every result says it is not.
NOT_CHECKED = (
    'FK(y) is the base design\'s for every design (stiffness = "fixed"; stiffness = "surrogate" with a '
    "model from lssa surrogate gives each design its own), and no design was checked by the FE model; "
    "run `lssa fem DESIGN --case stiffness` on a chosen design"
)

#: What a result with stiffness = "surrogate" says it is not (lssa.design.surrogate).
SURROGATE_NOT_CHECKED = (
    "FK(y) of each design from the spec's stiffness surrogate (a GP of FE samples: the outputs' stiffness_sd_* "
    "columns are its predictive standard deviation, in_sampled_space whether the design lies inside the sampled "
    "space), and no design was checked by the FE model here; run `lssa fem DESIGN --case stiffness` on a chosen "
    "design beside the surrogate's prediction"
)

_INVALID = 1.0e6  # the constraint violation of a design without a geometry or an objective


@dataclass(frozen=True)
class Objective:
    """One objective: an output to maximise or minimise.

    Parameters
    ----------
    name : str
        A key of :data:`OBJECTIVES`.
    sense : str
        ``"max"`` or ``"min"``.
    """

    name: str
    sense: str

    @property
    def column(self) -> str:
        """The output's column, with its unit (``force_at_extension [N]``)."""
        return OBJECTIVES[self.name]

    @property
    def sign(self) -> float:
        """+1 to minimise, -1 to maximise (pymoo minimises)."""
        return -1.0 if self.sense == "max" else 1.0

    def __str__(self) -> str:
        return f"{self.sense} {self.name}"


def parse_objective(text: str, *, where: str = "--objective") -> Objective:
    """``"max force_at_extension"`` (or ``"min outer_radius"``) as an :class:`Objective`.

    Examples
    --------
    >>> parse_objective("max force_at_extension").column
    'force_at_extension [N]'
    >>> parse_objective("biggest force")
    Traceback (most recent call last):
    ...
    lssa.errors.InputError: --objective: 'biggest force': expected 'max NAME' or 'min NAME'
    """
    parts = str(text).split()
    if len(parts) != 2 or parts[0] not in ("max", "min"):
        raise InputError(f"{text!r}: expected 'max NAME' or 'min NAME'", where=where)
    sense, name = parts
    if name not in OBJECTIVES:
        raise InputError(f"{text!r}: unknown output {name!r} (one of {', '.join(OBJECTIVES)})", where=where)
    return Objective(name, sense)


@dataclass(frozen=True, eq=False)
class OptimizationResult:
    """The designs an optimisation ends with: the Pareto set (one design for one objective).

    Attributes
    ----------
    space : DesignSpace
    objectives : tuple of Objective
    x : numpy.ndarray
        ``(m, d)`` parameter values of the Pareto set, internal units (mm, rad), whole numbers
        rounded; sorted by the first objective, best first.
    outputs : dict
        Column (with unit) -> ``(m,)`` outputs of :func:`lssa.design.sweep.evaluate` for them.
    margins : dict
        Constraint name -> ``(m,)`` margins (>= 0: met) in the constraint's unit.
    evaluations : int
        Designs evaluated in all.
    generations : int
    feasible : bool
        Whether any design met every constraint; if not, `x` holds the least infeasible ones.
    message : str
        One line: what was found, over how many evaluations.
    notes : tuple of str
        What the result is not (:data:`NOT_CHECKED`).
    """

    space: DesignSpace
    objectives: tuple[Objective, ...]
    x: np.ndarray
    outputs: dict[str, np.ndarray]
    margins: dict[str, np.ndarray]
    evaluations: int
    generations: int
    feasible: bool
    message: str
    notes: tuple[str, ...] = field(default=(NOT_CHECKED,))

    def __len__(self) -> int:
        return int(self.x.shape[0])

    def table(self) -> dict[str, np.ndarray]:
        """The Pareto set as columns: ``design``, the parameters (shown units), the outputs, the
        margins (``margin <name> [unit]``)."""
        columns: dict[str, Any] = {"design": np.arange(1, len(self) + 1)}
        for j, p in enumerate(self.space.parameters):
            values = np.degrees(self.x[:, j]) if p.kind == "angle" else self.x[:, j]
            columns[p.column] = values.astype(np.int64) if p.integer else values
        for name, values in self.outputs.items():
            if name == "limited_by":
                from .sweep import LIMITS

                columns[name] = np.array([LIMITS[int(v)] for v in values])
            else:
                columns[name] = values
        units = {
            "max_outer_radius": "mm",
            "min_wall_thickness": "mm",
            "min_wall_gap": "mm",
            "max_pressure": "kPa",
        }
        for name, margin in self.margins.items():
            unit = units.get(name, "-")
            columns[f"margin {name} [{unit}]"] = margin * 1000.0 if unit == "kPa" else margin
        return columns

    def actuator(self, index: int):
        """Design `index` of the Pareto set as an :class:`~lssa.model.actuator.Actuator` (for a design file)."""
        designs = self.space.designs(self.x[index : index + 1])
        return designs.actuator(0)


def _evaluate(space: DesignSpace, objectives: tuple[Objective, ...], x: np.ndarray):
    """Objectives F (to minimise), constraints G (<= 0 met), outputs and margins of designs `x`."""
    from .sweep import evaluate

    designs = space.designs(x)
    outputs = evaluate(designs)
    missing = [o for o in objectives if o.column not in outputs]
    if missing:
        needs = "[operating] extension" + (" and force" if missing[0].name == "pressure_for_force" else "")
        raise InputError(f"objective {missing[0]} needs {needs} in the spec", where=space.source)
    pressure = outputs.get("pressure_for_force [kPa]")
    feasibility = space.feasible(
        designs,
        extension=outputs["extension_limit [mm]"],
        pressure=None if pressure is None else pressure / 1000.0,
    )
    F = np.column_stack([o.sign * outputs[o.column] for o in objectives])
    margins = dict(feasibility.margins)
    G = -np.column_stack(list(margins.values())) if margins else np.zeros((len(x), 0))
    undefined = ~np.all(np.isfinite(F), axis=1) | ~designs.valid
    G = np.where(np.isfinite(G), G, _INVALID)
    G = np.column_stack([G, np.where(undefined, _INVALID, -1.0)])  # the geometry and objectives exist
    F = np.where(np.isfinite(F), F, _INVALID)
    return F, G, outputs, margins


def _pymoo():
    try:
        import pymoo  # noqa: F401
    except ModuleNotFoundError:
        raise ModuleNotFoundError("pymoo", name="pymoo") from None


def optimize(
    space: DesignSpace,
    objectives,
    *,
    population: int = 64,
    generations: int = 60,
    seed: int | None = None,
) -> OptimizationResult:
    """Optimise `space` for `objectives` under its constraints.

    Parameters
    ----------
    space : DesignSpace
        The variables (``[vary]``), constraints and operating point; ``stiffness = "fixed"``.
    objectives : sequence of Objective or str
        ``"max force_at_extension"``, ``"min outer_radius"``, ...: one (a genetic algorithm) or more
        (NSGA-II).
    population : int
        Designs a generation.
    generations : int
        Generations (the run ends after them; a fixed budget of ``population x generations``).
    seed : int, optional
        The random seed (default: the spec's).

    Returns
    -------
    OptimizationResult

    Raises
    ------
    InputError
        For an unknown objective, one given twice, an objective the spec's operating point does not
        define, a space without ``stiffness = "fixed"``, or a population or generation count < 1.
    """
    _pymoo()
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.algorithms.soo.nonconvex.ga import GA
    from pymoo.core.problem import Problem
    from pymoo.core.repair import Repair
    from pymoo.optimize import minimize

    objectives = tuple(o if isinstance(o, Objective) else parse_objective(o) for o in objectives)
    if not objectives:
        raise InputError("no objective: give one or more, e.g. 'max force_at_extension'", where="--objective")
    names = [o.name for o in objectives]
    if len(set(names)) != len(names):
        raise InputError(f"an output given twice: {', '.join(names)}", where="--objective")
    for what, value, least in (("population", population, 4), ("generations", generations, 1)):
        if isinstance(value, bool) or int(value) != value or value < least:
            raise InputError(f"{value!r}: must be a whole number >= {least}", where=f"--{what}")
    seed = space.seed if seed is None else int(seed)
    low, high = space.bounds
    whole = np.array([p.integer for p in space.parameters])
    # one evaluation up front: a spec that cannot be evaluated fails here, with its own message
    probe_f, probe_g, _, margins = _evaluate(space, objectives, ((low + high) / 2)[None, :].round(12))
    n_constraints = probe_g.shape[1]

    class Whole(Repair):  # whole-number parameters (fold_walls, ties.count) rounded, inside the bounds
        def _do(self, problem, X, **kwargs):
            X = np.asarray(X, dtype=float).copy()
            X[:, whole] = np.clip(np.round(X[:, whole]), low[whole], high[whole])
            return X

    counter = {"n": 0}

    class SpaceProblem(Problem):
        def __init__(self):
            super().__init__(
                n_var=len(low), n_obj=len(objectives), n_ieq_constr=n_constraints, xl=low, xu=high
            )

        def _evaluate(self, X, out, *args, **kwargs):
            X = np.asarray(X, dtype=float).copy()
            X[:, whole] = np.round(X[:, whole])
            F, G, _, _ = _evaluate(space, objectives, X)
            counter["n"] += len(X)
            out["F"] = F
            out["G"] = G

    algorithm = (
        GA(pop_size=int(population), repair=Whole(), eliminate_duplicates=True)
        if len(objectives) == 1
        else NSGA2(pop_size=int(population), repair=Whole(), eliminate_duplicates=True)
    )
    result = minimize(SpaceProblem(), algorithm, ("n_gen", int(generations)), seed=seed, verbose=False)
    final = result.algorithm.pop if result.X is None else result.opt
    X = np.atleast_2d(np.asarray(final.get("X"), dtype=float)).copy()
    X[:, whole] = np.round(X[:, whole])
    F, G, outputs, margins = _evaluate(space, objectives, X)
    feasible = result.X is not None
    if not feasible:  # the least infeasible few, flagged
        violation = np.maximum(G, 0.0).sum(axis=1)
        keep = np.argsort(violation, kind="stable")[: min(5, len(X))]
        X, F = X[keep], F[keep]
        outputs = {k: v[keep] for k, v in outputs.items()}
        margins = {k: v[keep] for k, v in margins.items()}
    else:
        X, unique = np.unique(X, axis=0, return_index=True)
        F = F[unique]
        outputs = {k: v[unique] for k, v in outputs.items()}
        margins = {k: v[unique] for k, v in margins.items()}
    order = np.lexsort(F.T[::-1])  # by the first objective (best first), ties by the next
    X, F = X[order], F[order]
    outputs = {k: v[order] for k, v in outputs.items()}
    margins = {k: v[order] for k, v in margins.items()}
    what = (
        "1 optimum"
        if len(objectives) == 1
        else f"{len(X)} non-dominated designs (the final population's Pareto front, at most its {int(population)})"
    )
    message = (
        f"{what} of {', '.join(map(str, objectives))} after {counter['n']} evaluations ({int(generations)} generations)"
        if feasible
        else f"NO design met every constraint in {counter['n']} evaluations: the {len(X)} least infeasible are shown, not optima"
    )
    notes = (SURROGATE_NOT_CHECKED if space.stiffness == "surrogate" else NOT_CHECKED,)
    return OptimizationResult(
        space, objectives, X, outputs, margins, counter["n"], int(generations), feasible, message, notes
    )


def choose(result: OptimizationResult, count: int) -> np.ndarray:
    """Indices of `count` designs spread along the front (its two ends included), sorted.

    For one objective, the optimum. For more, evenly spaced along the front ordered by the first
    objective, so that the extremes of the first objective are both in.
    """
    m = len(result)
    if isinstance(count, bool) or int(count) != count or count < 1:
        raise InputError(f"{count!r}: must be a whole number >= 1", where="--designs")
    if len(result.objectives) == 1 or m == 1:
        return np.array([0])
    k = min(int(count), m)
    return np.unique(np.round(np.linspace(0, m - 1, k)).astype(int))


def chosen_file(rank: int) -> str:
    """The design file of the `rank`-th chosen design (from 1), relative to the result directory."""
    return f"designs/design-{rank:02d}.toml"


#: The file that marks a directory as an ``lssa optimize`` result (so that --overwrite may replace it).
MARKER = "_lssa_optimize.json"


def fem_section_problem(actuator) -> str | None:
    """Why ``lssa fem`` cannot build the FE section of `actuator`, or None where it can.

    The spec's constraints are the analytical model's; the FE section has its own (a fold's fillet
    must fit the fold pitch, the plates and collars their fillets): :func:`lssa.fem.section.build_section`
    is tried (numpy only, no FE solve).
    """
    from ..fem.section import build_section, section_settings

    try:
        build_section(actuator.geometry, section_settings(actuator.fem))
    except InputError as exc:
        return str(exc)
    return None


def chosen_design_toml(
    result: OptimizationResult, index: int, rank: int, fem_problem: str | None = None, check=None
) -> str:
    """Design `index` of the front as a design file, saying how it was chosen and what it is not
    (and, with `check`, a :class:`lssa.design.fe_check.FeCheck` of it, what the FE found)."""
    from types import MappingProxyType

    from ..io.design import design_toml
    from ..model.actuator import Actuator

    a = result.actuator(index)
    space = result.space
    values = "; ".join(f"{o.column} = {result.outputs[o.column][index]:.6g}" for o in result.objectives)
    metadata = {
        "name": f"optimized-{rank:02d}",
        "description": f"design {rank} chosen by lssa optimize from {space.source}",
        "derived_from": space.base.name or "the spec's base design",
        "design_space": space.source,
        "objectives": ", ".join(map(str, result.objectives)),
        "predicted": f"{values} (the analytical model at the spec's operating point)",
        "status": (
            "chosen by the analytical model: not measured, not built"
            + ("" if result.feasible else "; INFEASIBLE: it does not meet every constraint of the spec")
        ),
        "not_checked": result.notes[0],
    }
    if check is not None:
        del metadata["not_checked"]
        metadata["fe_check"] = f"FE stiffness case beside the FK(y) it was chosen with: {check.verdict()}"
    stiffness = a.stiffness
    comment = 'the base design\'s FK(y), NOT re-derived for this geometry (stiffness = "fixed")'
    if space.stiffness == "surrogate":
        from ..model.stiffness import StiffnessPolynomial
        from .surrogate import polynomials

        designs = space.designs(result.x[index][None, :])
        cs, prediction, _ = polynomials(space, designs, np.ones(1, dtype=bool))
        scale = float(np.asarray(designs.get("stiffness.scale", 1.0)).ravel()[0])
        stiffness = StiffnessPolynomial(
            tuple(scale * float(v) for v in cs[0]),
            source=f"the stiffness surrogate {space.surrogate} (a cubic fitted to its FK at 0-40 mm)",
        )
        metadata["stiffness_sd"] = (
            f"{scale * prediction.std[0].max():.4g} N (the GP's largest std over 0-40 mm)"
        )
        metadata["in_sampled_space"] = (
            "yes" if prediction.inside[0] else "NO: outside the surrogate's sampled space"
        )
        comment = (
            "FK(y) of this design from the stiffness surrogate ([metadata] stiffness_sd: its uncertainty)"
        )
    if fem_problem is not None:
        metadata["fem_section"] = f"lssa fem cannot build this section: {fem_problem}"
    out = Actuator(
        a.geometry, stiffness, a.material, a.name, MappingProxyType(metadata), a.fem, a.ties, a.pneumatics
    )
    return design_toml(
        out,
        comments={"stiffness.coefficients": comment},
    )


def plot_front(result: OptimizationResult, chosen: np.ndarray | None = None):
    """The front: the first objective against the second (coloured by the third, if any), the
    chosen designs numbered. Returns the matplotlib Figure (None for one objective: no front)."""
    if len(result.objectives) < 2:
        return None
    from matplotlib.figure import Figure

    first, second = result.objectives[:2]
    x, y = result.outputs[first.column], result.outputs[second.column]
    fig = Figure(figsize=(6.4, 4.6), layout="constrained")
    ax = fig.subplots()
    if len(result.objectives) > 2:
        third = result.objectives[2]
        points = ax.scatter(x, y, c=result.outputs[third.column], cmap="viridis", s=22)
        fig.colorbar(points, ax=ax, label=f"{third.column} ({third.sense})")
    else:
        ax.scatter(x, y, s=22, color="#1f5fa8")
    for rank, i in enumerate(chosen if chosen is not None else [], start=1):
        ax.annotate(str(rank), (x[i], y[i]), xytext=(4, 4), textcoords="offset points", fontsize=8)
        ax.scatter([x[i]], [y[i]], s=60, facecolors="none", edgecolors="#c0392b")
    ax.set_xlabel(f"{first.column} ({first.sense})")
    ax.set_ylabel(f"{second.column} ({second.sense})")
    title = "Pareto front" if result.feasible else "NO FEASIBLE DESIGN: the least infeasible"
    ax.set_title(f"{title}: {len(result)} designs, {result.evaluations} evaluated", fontsize=9)
    ax.grid(True, alpha=0.3)
    return fig


def write_result(
    result: OptimizationResult, directory, *, count: int = 5, overwrite: bool = False, checks=None
) -> dict:
    """Write `result` to `directory`: ``front.csv`` (and ``front.parquet`` with pyarrow), ``front.png``
    (two or more objectives, with matplotlib), ``designs/design-NN.toml`` for the `count` chosen
    designs (:func:`choose`), and the marker ``_lssa_optimize.json`` (what was run and found).

    With `checks` (:func:`lssa.design.fe_check.fe_check` of the chosen designs, in their order) also
    ``fe_check.csv`` and ``fe_check.png``: each design's FE FK(y) beside the FK(y) it was chosen with,
    and the verdict in its design file and the marker.

    The directory is built beside the target and renamed into place: a failure leaves nothing. An
    existing directory is replaced only with `overwrite`, and only if it is an earlier result
    (it holds the marker); never the working directory or one above it.

    Each chosen design is tried in :func:`fem_section_problem`: where ``lssa fem`` cannot build its
    section, its file and the marker say why.

    Returns
    -------
    dict
        ``"directory"``, ``"front"`` (the CSV), ``"designs"`` (paths), ``"figure"`` (or None),
        ``"chosen"`` (front indices), ``"fem_problems"`` (design file -> why lssa fem refuses it).
    """
    import os
    import shutil
    import tempfile
    from pathlib import Path

    import pandas as pd

    from .. import __version__
    from ..io.files import write_atomic

    target = Path(directory)
    where = str(target)
    here = Path.cwd().resolve()
    if not where.strip():
        raise InputError("an output directory name must not be empty")
    if target.resolve() in (here, *here.parents):
        raise InputError("is the working directory or one above it: give a new directory", where=where)
    if target.exists():
        if not target.is_dir():
            raise InputError("exists and is not a directory", where=where)
        if not overwrite:
            raise InputError("exists; pass --overwrite to replace it", where=where)
        if not (target / MARKER).is_file():
            raise InputError(
                f"is not an lssa optimize result (no {MARKER}): not replaced, even with --overwrite",
                where=where,
            )
    if not target.parent.is_dir():
        raise InputError(f"directory {str(target.parent)!r} does not exist", where=where)
    chosen = choose(result, count)
    build = Path(tempfile.mkdtemp(dir=target.parent, prefix=f".{target.name}.build."))
    try:
        frame = pd.DataFrame(result.table())
        frame.insert(
            1,
            "chosen",
            [
                chosen_file(list(chosen).index(i) + 1).split("/")[-1] if i in chosen else ""
                for i in range(len(result))
            ],
        )
        frame.to_csv(build / "front.csv", index=False)
        files = ["front.csv"]
        try:
            import pyarrow  # noqa: F401
        except ModuleNotFoundError:
            pass
        else:
            frame.to_parquet(build / "front.parquet", index=False)
            files.append("front.parquet")
        figure = None
        try:
            fig = plot_front(result, chosen)
        except ModuleNotFoundError:
            fig = None
        if fig is not None:
            fig.savefig(build / "front.png", dpi=150)
            figure = "front.png"
            files.append(figure)
        (build / "designs").mkdir()
        names, fem_problems = [], {}
        if checks is not None and len(checks) != len(chosen):
            raise ValueError(f"{len(checks)} FE checks for {len(chosen)} chosen designs")
        for rank, i in enumerate(chosen, start=1):
            name = chosen_file(rank)
            problem = fem_section_problem(result.actuator(int(i)))
            check = None if checks is None else checks[rank - 1]
            write_atomic(build / name, chosen_design_toml(result, int(i), rank, problem, check))
            names.append(name)
            if problem is not None:
                fem_problems[name] = problem
        notes = list(result.notes)
        verdicts = {}
        if checks is not None:
            from .fe_check import check_table, plot_checks, summary

            pd.DataFrame(check_table(checks)).to_csv(build / "fe_check.csv", index=False)
            files.append("fe_check.csv")
            try:
                fig = plot_checks(checks)
            except ModuleNotFoundError:
                fig = None
            if fig is not None:
                fig.savefig(build / "fe_check.png", dpi=150)
                files.append("fe_check.png")
            verdicts = {c.name: c.verdict() for c in checks}
            notes = [summary(checks)]
        marker = {
            "lssa version": __version__,
            "spec": result.space.source,
            "spec key": result.space.key(),
            "objectives": [str(o) for o in result.objectives],
            "generations": result.generations,
            "evaluations": result.evaluations,
            "feasible": result.feasible,
            "message": result.message,
            "notes": notes,
            "designs": names,
            "fe_check": verdicts,
            "fem_section": fem_problems,
            "files": files + names,
        }
        write_atomic(build / MARKER, dumps(marker) + "\n")  # lssa's one JSON policy
        if target.exists():
            old = Path(tempfile.mkdtemp(dir=target.parent, prefix=f".{target.name}.old."))
            os.replace(target, old / target.name)
            os.replace(build, target)
            shutil.rmtree(old, ignore_errors=True)
        else:
            os.replace(build, target)
    except BaseException:
        shutil.rmtree(build, ignore_errors=True)
        raise
    return {
        "directory": target,
        "notes": notes,
        "front": target / "front.csv",
        "designs": [target / n for n in names],
        "figure": None if figure is None else target / figure,
        "chosen": chosen,
        "fem_problems": fem_problems,
    }
