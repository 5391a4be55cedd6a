"""A renderer adapter that cannot import its renderer says so, with the import's own error,
rather than raising: ``available() -> (False, why)``, the reason a skipped oracle gives."""
from __future__ import annotations

import pytest

from oracles import get_oracle

# oracle -> (the adapter's method that imports the renderer, the renderer's module)
IMPORTERS = {"pyrender": ("_import", "pyrender"), "vtk": ("_import", "vtk"),
             "opengl": ("_gl", "OpenGL")}


@pytest.mark.parametrize("name", list(IMPORTERS))
def test_available_says_why_the_renderer_cannot_be_imported(monkeypatch, name):
    method, module = IMPORTERS[name]
    oracle = get_oracle(name)

    def broken():
        raise ImportError(f"no module named {module}")
    monkeypatch.setattr(oracle, method, broken)
    ok, why = oracle.available()
    assert not ok and f"ImportError: no module named {module}" in why
