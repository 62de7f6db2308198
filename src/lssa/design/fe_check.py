"""The FE check of chosen designs: each one's FE stiffness case beside the FK(y) it was chosen with.

An optimisation (:mod:`lssa.design.optimize`) ranks designs by FK(y) from the spec: the stiffness
surrogate's prediction (``stiffness = "surrogate"``: the GP's mean with its standard deviation) or
the base design's FK held for every design (``"fixed"``: no uncertainty stated). :func:`fe_check`
solves the FE stiffness case (:func:`lssa.design.surrogate.fe_samples`, so each design is one task,
kept by its hash and never solved twice) of the chosen designs and sets the FE's FK beside that
prediction at each sampled extension: the error, its size in predictive standard deviations, and
whether every error lies within :data:`WITHIN` standard deviations (the surrogate's stated
uncertainty). y = 0 is left out of the verdict: FK(0) = 0 in the FE by construction.

Both FKs are multiplied by the design's ``stiffness.scale`` (1 unless the spec varies it), as the
optimisation's outputs are. Because ``F(P, y) = P A(y) - FK(y)`` (Eq. 14), the error of FK is, with
the opposite sign, the error of the force at each extension.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

__all__ = ["WITHIN", "FeCheck", "fe_check", "summary", "check_table", "read_checks", "plot_checks"]

#: A prediction agrees with the FE when every error is within this many predictive standard
#: deviations (the share of held-out FE pairs within 2 sd is what ``lssa surrogate`` reports).
WITHIN = 2.0


@dataclass(frozen=True)
class FeCheck:
    """One design's FE FK(y) beside the FK(y) the optimisation used.

    Attributes
    ----------
    name : str
        The design (its file, ``designs/design-NN.toml``).
    extension : numpy.ndarray
        ``(k,)`` [mm]
    fe : numpy.ndarray
        ``(k,)`` the FE's FK; NaN where a step did not converge. [N]
    predicted : numpy.ndarray
        ``(k,)`` the FK the optimisation used (the surrogate's mean, or the base design's FK). [N]
    sd : numpy.ndarray
        ``(k,)`` its predictive standard deviation; NaN when none is stated (``stiffness = "fixed"``). [N]
    inside : bool or None
        Whether the design lies inside the surrogate's sampled space, as a sweep says it
        (``in_sampled_space``: its geometry near the samples and its stroke within the sampled
        extensions); None without a surrogate.
    complete : bool
        The FE converged at every extension.
    message : str
        The FE's own word.
    """

    name: str
    extension: np.ndarray
    fe: np.ndarray
    predicted: np.ndarray
    sd: np.ndarray
    inside: bool | None
    complete: bool
    message: str

    @property
    def error(self) -> np.ndarray:
        """``predicted - fe`` at each extension. [N]"""
        return self.predicted - self.fe

    @property
    def z(self) -> np.ndarray:
        """The error in predictive standard deviations (NaN without one). [-]"""
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(self.sd > 0, self.error / self.sd, np.nan)

    @property
    def within(self) -> bool | None:
        """Every error at y > 0 within :data:`WITHIN` sd; None when that cannot be said (no sd stated,
        or the FE did not converge everywhere)."""
        used = self.extension > 0
        if not self.complete or not np.all(np.isfinite(self.sd[used])) or not np.any(used):
            return None
        return bool(np.all(np.abs(self.error[used]) <= WITHIN * self.sd[used]))

    def verdict(self) -> str:
        """One line: agrees, does not, or why it cannot be said."""
        if not self.complete:
            return f"not checked: the FE did not reach every extension ({self.message})"
        used = self.extension > 0
        # the worst point: in sd where one is stated, else in N
        size = np.abs(self.z) if self.within is not None else np.abs(self.error)
        worst = int(np.argmax(np.where(used, size, -1.0)))
        at = f"at {self.extension[worst]:g} mm, predicted - FE = {self.error[worst]:+.2f} N"
        if self.within is None:
            return f"no uncertainty stated (the base design's FK held); largest error {at}"
        outside = (
            ""
            if self.inside
            else " (OUTSIDE the sampled space, by its geometry or a stroke beyond the sampled extensions: "
            "its FK there is extrapolated)"
        )
        word = f"within {WITHIN:g} sd" if self.within else f"NOT within {WITHIN:g} sd"
        return f"{word}: worst {at} = {abs(self.z[worst]):.2f} sd{outside}"


def fe_check(
    space,
    x,
    names,
    directory: str | os.PathLike | None = None,
    *,
    client=None,
    solve: Callable | None = None,
    key: Callable | None = None,
    progress: Callable | None = None,
) -> list[FeCheck]:
    """The FE stiffness case of designs `x` of `space` beside the FK(y) the spec gives them.

    Parameters
    ----------
    space : DesignSpace
    x : array_like
        ``(n, d)`` parameter values (internal units).
    names : sequence of str
        Each design's name (its file).
    directory : path-like, optional
        Where the FE results are kept by hash (default: ``$XDG_CACHE_HOME/lssa/fem/stiffness``, so a
        design already solved by any run is read back, not solved again).
    client : dask.distributed.Client, optional
        Run the designs as tasks there; None: one after the other in this process.
    solve, key, progress
        As :func:`lssa.design.surrogate.fe_samples` (tests: a cheap stand-in for the FE).

    Returns
    -------
    list of FeCheck
    """
    from ..fem.runner import default_cache_dir
    from .surrogate import EXTENSIONS, fe_samples

    x = np.atleast_2d(np.asarray(x, dtype=float))
    designs = space.designs(x)
    if space.stiffness == "surrogate":
        from .surrogate import polynomials
        from .sweep import evaluate

        _, prediction, model = polynomials(space, designs, np.ones(len(x), dtype=bool))
        extension = model.extension
        mean, sd = prediction.mean, prediction.std
        # the sweep's flag: the geometry near the samples and the stroke within the sampled extensions
        inside = np.asarray(evaluate(designs)["in_sampled_space"], dtype=bool)
    else:
        extension = np.asarray(EXTENSIONS, dtype=float)
        mean = np.tile(space.base.stiffness.force(extension), (len(x), 1))  # the base design's, unscaled
        sd = np.full_like(mean, np.nan)
        inside = [None] * len(x)
    folder = default_cache_dir() / "stiffness" if directory is None else directory
    samples = fe_samples(
        space, x, folder, extension=extension, client=client, solve=solve, key=key, progress=progress
    )
    scales = np.broadcast_to(np.asarray(designs.get("stiffness.scale", 1.0), dtype=float), (len(x),))
    out = []
    for i, (name, sample, s) in enumerate(zip(names, samples, scales)):
        out.append(
            FeCheck(
                str(name),
                np.asarray(extension, dtype=float),
                s * sample.stiffness,
                s * np.asarray(mean[i], dtype=float),
                s * np.asarray(sd[i], dtype=float),
                None if inside[i] is None else bool(inside[i]),
                sample.complete,
                sample.message,
            )
        )
    return out


def summary(checks: list[FeCheck]) -> str:
    """One line for a result whose chosen designs were re-run in the FE (in place of its note that
    no design was checked)."""
    judged = [c for c in checks if c.within is not None]
    head = f"the {len(checks)} chosen designs re-run in the FE stiffness case (fe_check.csv)"
    if not judged:
        return (
            f"{head}: no uncertainty was stated for the FK(y) they were chosen with (the base design's, "
            "held), so none is judged; each design's error is in fe_check.csv"
        )
    agree = sum(c.within for c in judged)
    rest = len(checks) - len(judged)
    return f"{head}: {agree} of {len(judged)} within {WITHIN:g} sd of the FK(y) they were chosen with" + (
        f"; {rest} not judged (the FE did not reach every extension)" if rest else ""
    )


def is_summary(note: str) -> bool:
    """Whether a result's note is :func:`summary`'s line (what the FE check found, not a note of what
    was left unchecked)."""
    return note.startswith("the ") and "re-run in the FE" in note


def check_table(checks: list[FeCheck]) -> dict[str, list]:
    """The checks as columns (a row per design and extension), units in the names."""
    rows: dict[str, list] = {
        k: []
        for k in (
            "design",
            "extension [mm]",
            "FK FE [N]",
            "FK predicted [N]",
            "FK sd [N]",
            "error [N]",
            "error [sd]",
            f"within {WITHIN:g} sd",
        )
    }
    for c in checks:
        for j, y in enumerate(c.extension):
            rows["design"].append(c.name)
            rows["extension [mm]"].append(float(y))
            rows["FK FE [N]"].append(float(c.fe[j]))
            rows["FK predicted [N]"].append(float(c.predicted[j]))
            rows["FK sd [N]"].append(float(c.sd[j]))
            rows["error [N]"].append(float(c.error[j]))
            rows["error [sd]"].append(float(c.z[j]))
            ok = "" if y == 0 or not np.isfinite(c.z[j]) else bool(abs(c.error[j]) <= WITHIN * c.sd[j])
            rows[f"within {WITHIN:g} sd"].append(ok)
    return rows


def read_checks(path: str | os.PathLike, inside: dict | None = None) -> list[FeCheck]:
    """The checks of a ``fe_check.csv`` that :func:`check_table` wrote (``lssa report`` of an
    optimisation); `inside` maps a design to whether it lies in the sampled space.

    Raises
    ------
    InputError
        If the file cannot be read or lacks a column.
    """
    import pandas as pd

    from ..errors import InputError

    try:
        frame = pd.read_csv(path)
        out = []
        for name, rows in frame.groupby("design", sort=False):
            fe = rows["FK FE [N]"].to_numpy(float)
            sd = rows["FK sd [N]"].to_numpy(float)
            extension = rows["extension [mm]"].to_numpy(float)
            out.append(
                FeCheck(
                    str(name),
                    extension,
                    fe,
                    rows["FK predicted [N]"].to_numpy(float),
                    sd,
                    (inside or {}).get(str(name)),
                    bool(np.all(np.isfinite(fe))),
                    "read from the check's table",
                )
            )
    except (OSError, ValueError, KeyError) as exc:
        raise InputError(f"an FE check that cannot be read ({exc})", where=str(path)) from None
    return out


def plot_checks(checks: list[FeCheck]):
    """FK(y) of each checked design: the FE's points over the prediction and its ±2 sd band."""
    from matplotlib.figure import Figure

    n = len(checks)
    cols = min(n, 3)
    rows = -(-n // cols)
    fig = Figure(figsize=(3.6 * cols, 3.0 * rows), layout="constrained")
    axes = np.atleast_1d(fig.subplots(rows, cols, squeeze=False).ravel())
    for ax, c in zip(axes, checks):
        if np.all(np.isfinite(c.sd)):
            ax.fill_between(
                c.extension,
                c.predicted - WITHIN * c.sd,
                c.predicted + WITHIN * c.sd,
                color="#1f5fa8",
                alpha=0.25,
                label=f"predicted ± {WITHIN:g} sd",
            )
        ax.plot(c.extension, c.predicted, color="#1f5fa8", label="predicted FK")
        ax.plot(c.extension, c.fe, "o", color="#c0392b", ms=4, label="FE FK")
        ax.set_title(
            c.name.rsplit("/", 1)[-1] + ("" if c.within is not False else ": NOT within"), fontsize=9
        )
        ax.set_xlabel("extension y [mm]")
        ax.set_ylabel("FK [N]")
        ax.grid(True, alpha=0.3)
    for ax in axes[n:]:
        ax.set_visible(False)
    axes[0].legend(fontsize=7)
    return fig
