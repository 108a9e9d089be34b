"""``heracles bench paper``: the paper's experiments on this program's own model.

:mod:`~benchmarks.paper.protocol` draws the scenarios and runs the missions,
:mod:`~benchmarks.paper.rates` turns outcomes into success and help rates averaged over
calibration draws, :mod:`~benchmarks.paper.granularity` and
:mod:`~benchmarks.paper.spec_length` build the predicate-granularity and
specification-length experiments, and :mod:`~benchmarks.paper.report` and
:mod:`~benchmarks.paper.plots` write the tables, ``results.json`` and the figures. The
protocol and its choices are in ``docs/benchmarks/paper.md``.
"""
