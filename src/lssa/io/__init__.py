"""Files in and out: design files, tables with units, test data, the paper's values, safe writes.

:mod:`~lssa.io.design` (TOML design files), :mod:`~lssa.io.tables` (CSV tables with units in the
headers), :mod:`~lssa.io.experiments` (test files as :class:`~lssa.io.experiments.Experiment`),
:mod:`~lssa.io.tensile` (tensile coupon files for the material fits), :mod:`~lssa.io.paper` (the
paper's published values, package data) and :mod:`~lssa.io.files` (atomic writes, no overwrite
unless asked).

Test data as instruments write them: :func:`lssa.io.reader.read_test` is the one reader behind
every command (tensile exports, lssa's own CSV, actuator logs, ``.xlsx``), and every reader returns
the one record, :class:`~lssa.io.record.TestData` (``Experiment`` is the same class); :mod:`~lssa.io.sniff`
finds a file's layout, :mod:`~lssa.io.columns` recognises its columns and :mod:`~lssa.io.daq`
turns an actuator log into test points.
"""
