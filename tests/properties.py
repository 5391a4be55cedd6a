"""The property tests' profiles (Hypothesis), chosen with ``HYPOTHESIS_PROFILE``.

- ``dev``, the default: each test's own example count (its ``settings(max_examples=...)``, the
  count that fits ``make test``), new random examples on every run, the failing ones kept in
  ``.hypothesis/`` and replayed first;
- ``ci``, loaded where ``CI`` is set: the same counts on a fixed sequence (derandomised, no
  database), so that a submission's verdict does not depend on the draw;
- ``thorough``, on demand: ten times each test's count, random, for a search deeper than a test
  run affords (``HYPOTHESIS_PROFILE=thorough .venv/bin/python -m pytest tests/reference_impl``).

A test names its count through :func:`examples`, which scales it by the profile's factor.
"""
from __future__ import annotations

import os

from hypothesis import settings

SCALE = {"dev": 1, "ci": 1, "thorough": 10}
PROFILE = os.environ.get("HYPOTHESIS_PROFILE") or ("ci" if os.environ.get("CI") else "dev")
if PROFILE not in SCALE:
    raise SystemExit(f"HYPOTHESIS_PROFILE={PROFILE!r}: choose one of {', '.join(SCALE)}")

settings.register_profile("dev")
settings.register_profile("ci", derandomize=True, database=None)
# Tests without a count of their own: Hypothesis's 100, times ten.
settings.register_profile("thorough", max_examples=1000)
settings.load_profile(PROFILE)


def examples(count: int) -> int:
    """A property test's example count under the loaded profile.

    >>> examples(40) == 40 * SCALE[PROFILE]
    True
    """
    return count * SCALE[PROFILE]
