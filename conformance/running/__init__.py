"""Running: where cases and mutants are computed, with their faults contained.

The executor interface and its back-ends (``executor``, ``dask_executor``), the worker
processes (``workers``), one case measured (``execution``), the run around them (``runner``,
``resume``, ``scheduling``), what it shows while it works (``progress``), the oracle cache and
clock, and the renderer under test in the reference's place (``subject``).
"""
