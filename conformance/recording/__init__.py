"""Recording: what a run leaves behind, and keeps usable.

``results.json`` (its typed records, a case result, a run and the results, in ``results``; its
checked shape and seals in ``records``; strict JSON by ``jsonsafe``), the SQLite history
(``store``), the one history, with a run's changes read from it (``changes``) and the
``history.jsonl`` of older versions imported into it (``history``), JUnit XML, the renders saved
for the agreement across oracles (``agreement``), the render times, and the healing of damaged
state (``healing``).
"""
