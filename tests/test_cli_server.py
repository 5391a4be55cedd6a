"""tests/cli_server.py: a command line run through the server gives what a fresh
``python -m conformance.cli`` gives: the exit status, stdout and stderr. The server is the one
the tests share (``cli_server``, tests/conftest.py), started as the fresh process is here: at
the work tree's root, with this process's environment and the work tree on PYTHONPATH."""
from __future__ import annotations

import os
import subprocess
import sys

import pytest

from tests.conftest import ROOT, SHARES_CLI_SERVER

ENV = {**os.environ, "PYTHONPATH": str(ROOT)}


@SHARES_CLI_SERVER
@pytest.mark.parametrize("argv", [["report", "--bogus"], ["report", "--out", "{tmp}"],
                                  ["run", "--help"]],
                         ids=["argparse_error", "error_line", "stdout_and_exit_0"])
def test_server_run_same_as_a_fresh_process(tmp_path, cli_server, argv):
    argv = [part.replace("{tmp}", str(tmp_path / "out")) for part in argv]
    fresh = subprocess.run([sys.executable, "-m", "conformance.cli", *argv],
                           capture_output=True, text=True, cwd=ROOT, env=ENV, timeout=300)
    served = cli_server.run(argv)
    assert (served.returncode, served.stdout, served.stderr) == (
        fresh.returncode, fresh.stdout, fresh.stderr)
    assert fresh.stdout or fresh.stderr
