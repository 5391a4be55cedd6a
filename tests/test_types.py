"""mypy over the public API: the annotated functions of reference_impl, conformance and oracles.

The settings and their reasons are in ``pyproject.toml`` (``[tool.mypy]``): the three packages,
every annotated function's body checked against its signature, the untyped optional libraries
taken as Any. The test fails with mypy's own report, one line a finding, and skips where mypy
is not installed (it comes with the ``test`` extra). mypy's cache is ``.cache/mypy`` in the
tree (ignored by git): a run after a small change takes a few seconds.
"""
from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def mypy_command() -> list[str] | None:
    """How to run mypy here: the module of this interpreter's environment, if it has one.

    >>> command = mypy_command()
    >>> command is None or command[-1] == "mypy"
    True
    """
    if importlib.util.find_spec("mypy") is None:
        return None
    return [sys.executable, "-m", "mypy"]


def test_mypy_clean():
    command = mypy_command()
    if command is None:
        pytest.skip("mypy is not installed (pip install -e '.[test]' brings it)")
    # The packages and the cache folder come from pyproject.toml; no colour, one line a finding.
    completed = subprocess.run([*command, "--config-file", "pyproject.toml", "--no-pretty",
                                "--no-color-output", "--no-error-summary"],
                               cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert completed.returncode == 0, completed.stdout + completed.stderr
