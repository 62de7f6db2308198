"""The one record of a test read from a file: :class:`TestData` (also named ``Experiment``).

Every reader of test data returns it: :func:`lssa.read_test` (the file as measured: each
specimen, a log's plateaus and its time series) and :func:`lssa.io.experiments.read_experiment`
(the same reading made ready for the models: a tensile test's mean curve, a hung mass as its
weight), and the paper's embedded data (:mod:`lssa.io.paper`). Like the readers of pvlib's
``iotools`` it carries the data and the file's metadata together, with where each came from.

>>> import pandas as pd
>>> test = TestData("stiffness", pd.DataFrame({"extension": [0.0, 10.0], "force": [0.0, 21.0]}), source="fk.csv")
>>> test.kind, len(test), test.where(1, "force"), test.path
('stiffness', 2, "fk.csv, row 2, column 'force'", 'fk.csv')

This module imports nothing else of :mod:`lssa.io`.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

from ..errors import InputError

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

__all__ = ["KINDS", "TestData", "Experiment", "plot_log", "kind_name"]

#: The kinds of test, and what each measures.
KINDS: dict[str, str] = {
    "tensile": "tensile coupon: stretch and nominal stress (§2.1, Fig. 1)",
    "stiffness": "axial stiffness: force at zero pressure against extension (Fig. 4, Eq. 10)",
    "prescribed_extension": "force at prescribed extensions and a pressure (§3.1, Fig. 5)",
    "static_load": "force against pressure under a hung load (§3.2, Fig. 6)",
    "cyclic": "force against extension over several loading-unloading cycles (hysteresis, §4-5 future work)",
}


def kind_name(text: str) -> str:
    """A kind of test as written (``'Prescribed extension'``, ``static-load``) in the form of :data:`KINDS`.

    >>> kind_name(" Prescribed extension"), kind_name("static-load")
    ('prescribed_extension', 'static_load')
    """
    return text.strip().lower().replace(" ", "_").replace("-", "_")


@dataclass(frozen=True)
class TestData:
    """A test read into the unit system (mm, N, MPa, s).

    Attributes
    ----------
    kind : str
        A key of :data:`KINDS`.
    data : pandas.DataFrame
        Tensile: ``stretch`` [-], ``nominal stress`` [MPa] (and ``specimen`` from
        :func:`lssa.read_test` when the file has several; ``loadcase`` from ``read_experiment``).
        Actuator tests: ``extension`` [mm], ``force`` [N], ``pressure`` [MPa]; ``mass`` [t] or
        ``external load`` [N] as the file has them (``read_test``), ``load``, the external load W
        opposing extension [N] (``read_experiment``); from a log, one row per plateau with
        ``<signal> std`` columns, ``start`` and ``end`` [s] and ``samples``. Cyclic: ``time`` [s],
        ``extension``, ``force``, ``pressure`` as the file has them.
    metadata : dict
        The file's metadata block (``# key: value`` lines, or an instrument's ``key;value`` lines
        with their units joined to the values) and the caller's overrides.
    source : str
        The file, or the paper's section for embedded data.
    label : str
        A short name for legends (default: the file's name).
    lines : tuple of int
        The file's line of each row of `data` (from a log: the plateau's first line; empty for
        embedded data and mean curves).
    units : dict
        The unit of each column of `data`.
    columns : dict
        Which file column each quantity was taken from.
    notes : tuple of str
        What was assumed or done (columns taken, conversions, a failure cut, plateaus found).
    specimens : tuple of str
        The specimens' labels, in the file's order.
    series : pandas.DataFrame or None
        A log's time series (unit system), when the data are its plateaus.
    plateaus : tuple of Plateau
    """

    __test__ = False  # not a pytest test class, despite its name

    kind: str
    data: "pd.DataFrame" = field(repr=False)
    metadata: Mapping[str, str] = field(default_factory=dict)
    source: str = ""
    label: str = ""
    lines: tuple[int, ...] = field(default=(), repr=False)
    units: dict = field(default_factory=dict)
    columns: dict = field(default_factory=dict)
    notes: tuple[str, ...] = ()
    specimens: tuple[str, ...] = ()
    series: "pd.DataFrame | None" = field(default=None, repr=False)
    plateaus: tuple = field(default=(), repr=False)

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise InputError(
                f"unknown kind of test {self.kind!r} (expected one of {', '.join(KINDS)})",
                where=self.source or None,
            )

    @property
    def path(self) -> str:
        """The file read (the same as `source`)."""
        return self.source

    def where(self, row: int, column: str | None = None) -> str:
        """'file, line N, column C' for row `row` (for messages)."""
        text = f"{self.source}, line {self.lines[row]}" if self.lines else f"{self.source}, row {row + 1}"
        return f"{text}, column {column!r}" if column else text

    def __len__(self) -> int:
        return len(self.data)

    def to_frame(self) -> "pd.DataFrame":
        """`data` with the units in the headers (``'force [N]'``)."""
        return self.data.rename(columns={c: f"{c} [{u}]" for c, u in self.units.items() if c in self.data})

    def plot(self, ax=None):
        """A log with its plateaus shaded (or the tensile curves); returns the Axes (a list for a log)."""
        import matplotlib.pyplot as plt

        if self.series is not None:
            return plot_log(self, ax)
        if ax is None:
            _, ax = plt.subplots()
        groups = (
            self.data.groupby("specimen", sort=False)
            if "specimen" in self.data
            else [(self.source, self.data)]
        )
        for name, frame in groups:
            ax.plot(frame["stretch"], frame["nominal stress"], ".", ms=3, label=str(name))
        ax.set_xlabel("stretch λ [-]")
        ax.set_ylabel("nominal stress P [MPa]")
        ax.legend(fontsize="small")
        return ax


#: The same record, under the name the analyses use (``compare``, ``calibrate``, the report).
Experiment = TestData


def plot_log(test: TestData, axes=None):
    """The log's signals against time, each plateau shaded and its mean drawn; list of Axes."""
    import matplotlib.pyplot as plt

    series = test.series
    shown = [c for c in ("pressure", "extension", "force", "load") if c in series]
    if axes is None:
        fig, axes = plt.subplots(
            len(shown), 1, sharex=True, figsize=(7, 1.9 * len(shown) + 0.6), squeeze=False
        )
        axes = list(axes[:, 0])
    scale = {"pressure": 1000.0}
    unit = {"pressure": "kPa", "extension": "mm", "force": "N", "load": "N"}
    for ax, name in zip(axes, shown):
        ax.plot(series["time"], series[name] * scale.get(name, 1.0), lw=0.7, color="0.35")
        for k, p in enumerate(test.plateaus):
            ax.axvspan(p.start, p.end, color="C1", alpha=0.18, lw=0)
            ax.hlines(p.mean[name] * scale.get(name, 1.0), p.start, p.end, color="C3", lw=1.6)
            if name == shown[0]:
                ax.annotate(
                    str(k + 1),
                    ((p.start + p.end) / 2, 1.0),
                    xycoords=("data", "axes fraction"),
                    ha="center",
                    va="bottom",
                    fontsize="x-small",
                )
        ax.set_ylabel(f"{name} [{unit[name]}]")
    axes[-1].set_xlabel("time [s]")
    axes[0].set_title(
        f"{Path(test.source).name}: {len(test.plateaus)} plateaus (shaded, their means in red)",
        fontsize="small",
        pad=12,
    )
    return axes
