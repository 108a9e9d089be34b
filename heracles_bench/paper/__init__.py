"""``heracles bench paper``: the paper's experiments on this program's own model.

:mod:`~heracles_bench.paper.protocol` draws the scenarios and runs the missions,
:mod:`~heracles_bench.paper.rates` turns outcomes into success and help rates averaged over
calibration draws, the granularity distributions of :mod:`core.truth.distributions` and
:mod:`~heracles_bench.paper.spec_length` give the predicate-granularity and
specification-length experiments' missions, and :mod:`~heracles_bench.paper.report` and
:mod:`~heracles_bench.paper.plots` write the tables, ``results.json`` and the figures. The
protocol and its choices are in ``docs/benchmarks/paper.md``.
"""
