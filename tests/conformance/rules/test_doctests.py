"""The doctests of every module of the harness and the adapters, which pytest's
``--doctest-modules`` does not collect outside ``testpaths`` (``tests``, ``reference_impl``).
A module's examples run in its own namespace, with ELLIPSIS, from the project's root."""
from __future__ import annotations

import doctest
import importlib
import pkgutil
from pathlib import Path

import pytest

import conformance
import oracles

ROOT = Path(__file__).resolve().parents[3]


def _modules() -> list[str]:
    """The modules of the two packages whose source holds an example (``>>> ``)."""
    found = []
    for package in (conformance, oracles):
        for info in pkgutil.walk_packages(package.__path__, package.__name__ + "."):
            path = ROOT / Path(*info.name.split("."))
            source = path / "__init__.py" if info.ispkg else path.with_suffix(".py")
            if ">>> " in source.read_text():
                found.append(info.name)
    return sorted(found)


@pytest.mark.parametrize("name", _modules())
def test_doctests_pass(name, monkeypatch):
    monkeypatch.chdir(ROOT)
    result = doctest.testmod(importlib.import_module(name), optionflags=doctest.ELLIPSIS,
                             report=False)
    assert result.attempted > 0 and result.failed == 0, \
        f"{result.failed} of {result.attempted} examples failed"
