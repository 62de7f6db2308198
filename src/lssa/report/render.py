"""Figures to PNG: in this process, or in two forked worker processes where there are two or more
figures and cores (Linux; :func:`lssa.fem.runner.can_fork`)."""

from __future__ import annotations

import os
from collections.abc import Sequence

from .blocks import ReportFigure

__all__ = ["prerender", "render_figures"]

_TO_RENDER: list = []  # the figures a forked worker renders


def _render(index: int) -> bytes:
    from .style import to_png

    return to_png(_TO_RENDER[index].figure)


def prerender(figures: Sequence[ReportFigure]) -> None:
    """Render the figures not rendered yet now, in this process (kept in ``figure.png``)."""
    from .style import to_png

    for f in figures:
        if f.png is None:
            f.png = to_png(f.figure)


def render_figures(figures: Sequence[ReportFigure]) -> dict[str, bytes]:
    """PNG bytes of each figure; those not rendered yet are rendered now, in two forked worker
    processes where there are two or more."""
    import multiprocessing

    todo = [f for f in figures if f.png is None]
    workers = min(2, os.cpu_count() or 1)
    from ..fem.runner import can_fork

    if len(todo) < 2 or workers < 2 or not can_fork():
        prerender(todo)
    else:
        from concurrent.futures import ProcessPoolExecutor

        _TO_RENDER[:] = todo
        try:
            with ProcessPoolExecutor(
                max_workers=workers, mp_context=multiprocessing.get_context("fork")
            ) as pool:
                for f, png in zip(todo, pool.map(_render, range(len(todo)))):
                    f.png = png
        finally:
            _TO_RENDER.clear()
    return {f.name: f.png for f in figures}
