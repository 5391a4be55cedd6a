"""Shared fixtures: one oracle fixture per backend that skips itself, with the reason, when the
backend is missing here (``conformance.pytest_plugin``); and keeping every cache inside the work
tree."""
from __future__ import annotations

import os
import tempfile
from pathlib import Path

import pytest

# Importing it loads the property tests' profile (dev, ci where CI is set, or thorough) before any
# test module is imported.
from tests.properties import PROFILE

ROOT = Path(__file__).resolve().parent.parent
FAILURES_DIR = ROOT / "tests" / "_failures"

# Nothing a test runs may write outside the work tree: Mesa's shader cache is turned off and any
# other XDG cache is pointed inside it.
os.environ.setdefault("MESA_SHADER_CACHE_DISABLE", "true")
os.environ.setdefault("XDG_CACHE_HOME", str(ROOT / ".cache"))
# Dr.Jit (Mitsuba) keeps its compiled kernels in $DRJIT_CACHE_DIR, else $HOME/.drjit.
os.environ.setdefault("DRJIT_CACHE_DIR", str(ROOT / ".cache" / "drjit"))
# Dask's workers keep their scratch space (and a run's images before they are sent) in its
# temporary-directory, else the system's temporary folder.
os.environ.setdefault("DASK_TEMPORARY_DIRECTORY", str(ROOT / ".cache" / "dask"))
# Every other temporary file (a doctest's tempfile, pip's build folder, a library's scratch
# file) in the work tree too, in this process and the processes it starts; tempfile reads
# TMPDIR once, at its first use.
TEMPORARY = ROOT / ".cache" / "tmp"
TEMPORARY.mkdir(parents=True, exist_ok=True)
os.environ["TMPDIR"] = str(TEMPORARY)
tempfile.tempdir = None


# The oracle fixtures (``<name>_oracle``, session-wide, skipping with the reason where the
# backend is missing) are the pytest plugin's, the same that other projects' tests use.
pytest_plugins = ("conformance.pytest_plugin",)


def shares_renders(oracle: str, scene: str):
    """The mark that keeps a test in the pytest-xdist worker of the cases of ``oracle`` and
    ``scene`` (``make test``'s ``--dist loadgroup``), so that it reuses that worker's renders of
    the scene (``conformance.scenes``' caches) instead of rendering it again."""
    return pytest.mark.xdist_group(f"renders:{oracle}:{scene}")


def pytest_report_header() -> str:
    return f"hypothesis profile: {PROFILE} (tests/properties.py)"


# The tests that run command lines through the shared command server (``cli_server``) stay in
# one pytest-xdist worker, so that the server starts once per test run.
SHARES_CLI_SERVER = pytest.mark.xdist_group("cli_server")


@pytest.fixture(scope="session")
def cli_server(tmp_path_factory):
    """``python -m conformance.cli`` run at the work tree's root with this process's
    environment, each command line forked from one server that imported the command line and
    the registry once (tests/cli_server.py): for the tests that check what a command prints,
    exits with and writes, not how its process starts or ends. Mark them ``SHARES_CLI_SERVER``."""
    from tests.cli_server import Server
    server = Server(tmp_path_factory.mktemp("cli_server"), ROOT,
                    {**os.environ, "PYTHONPATH": str(ROOT)})
    yield server
    server.close()
