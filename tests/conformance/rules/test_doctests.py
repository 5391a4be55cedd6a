"""The doctests of the harness's rules, inputs and pictures (and of the helpers shared with the
3D cases: metrics, compare, the adapters' id colours), which pytest's ``--doctest-modules`` does
not collect outside ``testpaths``."""
from __future__ import annotations

import doctest
import importlib

import pytest

MODULES = ("conformance.rules.clipping", "conformance.rules.fill", "conformance.rules.lines",
           "conformance.rules.antialiasing", "conformance.inputs", "conformance.images",
           "oracles.id_colours", "conformance.metrics", "conformance.compare")


@pytest.mark.parametrize("name", MODULES)
def test_doctests_pass(name):
    result = doctest.testmod(importlib.import_module(name), optionflags=doctest.ELLIPSIS)
    assert result.attempted > 0 and result.failed == 0
