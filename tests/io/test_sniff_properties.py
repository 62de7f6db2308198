"""Invariants of the layout sniffer and the plateau finder (hypothesis)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from lssa.io.daq import find_plateaus
from lssa.io.sniff import sniff

numbers = st.floats(min_value=-1e6, max_value=1e6, allow_nan=False, allow_infinity=False)


@settings(max_examples=60, deadline=None)
@given(
    table=st.integers(2, 5).flatmap(
        lambda n: st.lists(st.lists(numbers, min_size=n, max_size=n), min_size=1, max_size=12)
    ),
    style=st.sampled_from([(",", "."), (";", "."), (";", ","), ("\t", "."), ("\t", ",")]),
    metadata=st.booleans(),
)
@example(table=[[1e-05, 1e-05]], style=(";", ","), metadata=False)  # no decimal mark written
def test_a_table_written_any_way_reads_back(table, style, metadata):
    delimiter, decimal = style
    n = len(table[0])
    head = ["Width (mm)" + delimiter + "6", ""] if metadata else []
    header = delimiter.join(f"c{i} (mm)" for i in range(n))
    body = [delimiter.join(repr(v).replace(".", decimal) for v in row) for row in table]
    layout = sniff("\n".join([*head, header, *body]) + "\n")
    # a table whose written numbers hold no decimal mark (integers, or 1e-05 written as such) is the
    # same with either mark: any answer is right there (hypothesis found [[1e-05, 1e-05]])
    marked = any("." in repr(v) for row in table for v in row)
    if marked:
        assert (layout.delimiter, layout.decimal) == (delimiter, decimal)
    else:
        assert layout.delimiter == delimiter
    (block,) = layout.blocks
    assert [[float(c) for c in row] for row in block.rows] == table
    if metadata:
        assert layout.metadata == {"width": "6 mm"}


@settings(max_examples=40, deadline=None)
@given(levels=st.lists(st.floats(0.0, 100.0), min_size=1, max_size=6), hold=st.integers(20, 60))
def test_noise_free_steps_are_found_exactly(levels, hold):
    # distinct levels held `hold` samples each (0.1 s apart), steps of at least 1 mm between them
    levels = np.cumsum(np.abs(levels) + 1.0)
    y = np.repeat(levels, hold)
    t = np.arange(y.size) * 0.1
    found = find_plateaus(t, {"extension": y}, min_duration=1.0)
    assert [round(p.mean["extension"], 9) for p in found] == [round(v, 9) for v in levels]
    assert all(p.samples == hold for p in found)


def test_noise_estimate_of_white_noise_with_steps():
    # white noise of s = 0.5 on a staircase: the successive differences are N(0, 2 s²) except at the
    # 9 steps, so the median absolute deviation / 0.6745 / √2 gives s; 20 000 samples: ~1 % scatter
    from lssa.io.daq import noise

    rng = np.random.default_rng(3)
    signal = np.repeat(np.arange(10) * 7.0, 2000) + rng.normal(0.0, 0.5, 20000)
    assert noise(signal) == pytest.approx(0.5, rel=0.03)
