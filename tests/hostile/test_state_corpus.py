"""The damaged-state corpus (tests/hostile/state_corpus.py): every damage gives its expected
outcome through the command line, in a process of its own, on a copy of a folder one real run
filled. The processes are forked from one server (tests/cli_server.py) that imported the command
line and the registry once: a command costs its own work, not 1.5 s of start-up; a command
that runs with its folder read-only is a fresh ``python -m conformance.cli`` behind ``unshare``.

A read-only folder is a read-only bind mount in a user namespace of its own (``unshare``), so
that root is refused too (chmod does not stop root); where user namespaces are not allowed the
folder is made read-only with chmod for a non-root user, and the test skips, with the reason,
for root.
"""
from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from tests.cli_server import Server
from tests.conftest import ROOT
from tests.hostile.state_corpus import RUN, damage_corpus

CASES = damage_corpus()
ENV = {**os.environ, "MESA_SHADER_CACHE_DISABLE": "true", "PYTHONPATH": str(ROOT),
       "OPENBLAS_NUM_THREADS": "1"}
BIND_READ_ONLY = ('mount --bind "$1" "$1" && mount -o remount,bind,ro "$1" "$1" && shift && '
                  'exec "$@"')


def _cli(argv, prefix):
    return subprocess.run([*prefix, sys.executable, "-m", "conformance.cli", *argv],
                          capture_output=True, text=True, cwd=ROOT, env=ENV, timeout=300)


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    server = Server(tmp_path_factory.mktemp("server"), ROOT, ENV)
    yield server
    server.close()


@pytest.fixture(scope="module")
def filled(tmp_path_factory, server):
    """A folder one real run of the corpus's cases filled: results.json, the store, the log."""
    folder = tmp_path_factory.mktemp("filled")
    completed = server.run([part.replace("{out}", str(folder)) for part in RUN])
    assert completed.returncode == 0, completed.stderr
    return folder


def _read_only_prefix(folder: Path) -> list[str]:
    """The command prefix that runs a command with ``folder`` read-only, or a skip."""
    if os.geteuid() != 0:
        folder.chmod(0o555)
        return []
    probe = subprocess.run(["unshare", "--user", "--map-root-user", "--mount", "sh", "-c",
                            BIND_READ_ONLY, "sh", str(folder), "true"], capture_output=True,
                           text=True)
    if probe.returncode != 0:
        pytest.skip(f"root writes through chmod, and no read-only bind mount here "
                    f"(unshare: {probe.stderr.strip()[:200]})")
    return ["unshare", "--user", "--map-root-user", "--mount", "sh", "-c", BIND_READ_ONLY,
            "sh", str(folder)]


@pytest.mark.parametrize("damage", CASES, ids=[c.name for c in CASES])
def test_damaged_state_gives_its_expected_outcome(request, tmp_path, server, damage):
    folder = tmp_path / "out"
    if damage.fresh:
        folder.mkdir()
    else:
        shutil.copytree(request.getfixturevalue("filled"), folder, symlinks=True)
    damage.build(folder)
    prefix = _read_only_prefix(folder) if damage.read_only else []
    before = sorted(p.name for p in folder.iterdir()) if damage.read_only else None
    argv = [part.replace("{out}", str(folder)) for part in damage.argv]
    completed = _cli(argv, prefix) if prefix else server.run(argv)
    if damage.read_only:
        folder.chmod(0o755)
        assert sorted(p.name for p in folder.iterdir()) == before, "nothing was written"
    lines = completed.stderr.splitlines()
    assert "Traceback" not in completed.stderr, completed.stderr
    assert completed.returncode == damage.code, (completed.stdout[-2000:], completed.stderr)
    assert len(lines) == len(damage.stderr), lines
    for line, pattern in zip(lines, damage.stderr):
        assert line.isprintable() and len(line) <= 420, line
        assert re.fullmatch(pattern.replace("{out}", re.escape(str(folder))), line), \
            (pattern, line)
    if damage.check is not None:
        damage.check(folder, completed.stdout)


def test_damaged_state_corpus_covers_every_category():
    assert {c.category for c in CASES} == {"store", "log", "folder", "resume", "report",
                                           "commands"}
    assert len({c.name for c in CASES}) == len(CASES)
