"""tests/cli_server.py: a command line run through the server gives what a fresh
``python -m conformance.cli`` gives: the exit status, stdout and stderr."""
from __future__ import annotations

import os
import subprocess
import sys

import pytest

from tests.cli_server import Server
from tests.conftest import ROOT

ENV = {**os.environ, "PYTHONPATH": str(ROOT)}


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    server = Server(tmp_path_factory.mktemp("server"), ROOT, ENV)
    yield server
    server.close()


@pytest.mark.parametrize("argv", [["report", "--bogus"], ["report", "--out", "{tmp}"],
                                  ["run", "--help"]],
                         ids=["argparse_error", "error_line", "stdout_and_exit_0"])
def test_server_run_same_as_a_fresh_process(tmp_path, server, argv):
    argv = [part.replace("{tmp}", str(tmp_path / "out")) for part in argv]
    fresh = subprocess.run([sys.executable, "-m", "conformance.cli", *argv],
                           capture_output=True, text=True, cwd=ROOT, env=ENV, timeout=300)
    served = server.run(argv)
    assert (served.returncode, served.stdout, served.stderr) == (
        fresh.returncode, fresh.stdout, fresh.stderr)
    assert fresh.stdout or fresh.stderr
