"""The Dask back-end (conformance.running.dask_executor) on a real cluster: a ``dask scheduler`` and
two ``dask worker`` processes on localhost, started once for the module. A run and a mutation run
through them give the local executor's results (timings aside); a worker killed in the middle of
a group leaves every case measured; a worker at another commit is refused; a hanging oracle opens
its circuit as it does locally."""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

pytest.importorskip("distributed", reason="the dask extra is not installed")

from distributed import Client  # noqa: E402

from conformance.mutation.mutants import catalogue, run_mutants  # noqa: E402
from conformance.running.dask_executor import DaskExecutor, refusal  # noqa: E402
from conformance.running.runner import run_all  # noqa: E402
from tests.conformance import runner_cases  # noqa: E402

pytestmark = pytest.mark.xdist_group("dask")
ROOT = Path(__file__).resolve().parents[2]
CASES = "tests.conformance.runner_cases"
# Fields that differ between two runs of one commit whatever the executor: see
# scripts/compare_results.py.
RUN_DEPENDENT = ("seconds", "checksum", "oracle_cache")


class Cluster:
    """A scheduler and its workers, each a process of the ``dask`` command line."""

    def __init__(self, folder: Path):
        self.folder, self.workers = folder, {}
        self.hold = folder / "hold"            # runner_cases' steady_2 waits for this file
        self.hold.touch()
        self.scheduler_file = folder / "scheduler.json"
        self.scheduler = self._start(["scheduler", "--scheduler-file", str(self.scheduler_file),
                                      "--port", "0", "--no-dashboard"])
        for name in ("w1", "w2"):
            self.start_worker(name)
        self.address = json.loads(self.scheduler_file.read_text())["address"]
        self.client = Client(self.address, timeout="60s")
        self.client.wait_for_workers(2, timeout=60)

    def _start(self, arguments, root: Path = ROOT):
        environment = {**os.environ, "PYTHONPATH": str(root), runner_cases.HOLD: str(self.hold),
                       "DASK_DISTRIBUTED__WORKER__DAEMON": "False"}
        process = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_" + arguments[0],
                                    *arguments[1:]], cwd=root, env=environment,
                                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        if arguments[0] == "scheduler":
            waited = time.monotonic()
            while not self.scheduler_file.is_file() and time.monotonic() - waited < 60:
                time.sleep(0.1)
        return process

    def start_worker(self, name: str, root: Path = ROOT):
        self.workers[name] = self._start(
            ["worker", "--scheduler-file", str(self.scheduler_file), "--nthreads", "1",
             "--no-nanny", "--no-dashboard", "--name", name,
             "--local-directory", str(self.folder / name)], root)

    def pid_of(self) -> dict[str, int]:
        return self.client.run(os.getpid)

    def close(self):
        self.client.close()
        for process in [*self.workers.values(), self.scheduler]:
            process.kill()
            process.wait()


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    running = Cluster(tmp_path_factory.mktemp("dask"))
    yield running
    running.close()


def _same(records: list[dict]) -> list[dict]:
    return [{k: v for k, v in r.items() if k not in RUN_DEPENDENT} for r in records]


def _run(out, scheduler=None, **options):
    options = {"oracle_names": ["skimage", "shapely"], "case_modules": [CASES],
               "progress": lambda *line: None, "oracle_cache": None, **options}
    return run_all(out, scheduler=scheduler, **options)


def test_dask_run_gives_the_local_results(cluster, tmp_path):
    """The steady cases (a value, an infinite PSNR, an image, a refusal, a crash) and the
    LINE-02 cases, through two Dask workers and through the local executor: the same records,
    the same image files."""
    local = _run(tmp_path / "local", algorithms=["MATH-02", "LINE-02"])
    remote = _run(tmp_path / "dask", cluster.address, algorithms=["MATH-02", "LINE-02"])
    assert len(remote["cases"]) == len(local["cases"]) > runner_cases.STEADY_CASES
    assert _same(remote["cases"]) == _same(local["cases"])
    images = sorted(p.relative_to(tmp_path / "local").as_posix()
                    for p in (tmp_path / "local" / "images").rglob("*.png"))
    assert images and images == sorted(p.relative_to(tmp_path / "dask").as_posix()
                                       for p in (tmp_path / "dask" / "images").rglob("*.png"))


def test_dask_hanging_oracle_opens_the_circuit(cluster, tmp_path):
    """As locally (test_runner): two timeouts of skimage's hanging cases open its circuit, the
    rest are skipped with the reason; the other oracle's cases pass."""
    results = _run(tmp_path / "out", cluster.address, algorithms=["MATH-03"], timeout=1)
    by_oracle = {name: [r for r in results["cases"] if r["oracle"] == name]
                 for name in ("skimage", "shapely")}
    statuses = [r["status"] for r in by_oracle["skimage"]]
    after = runner_cases.CIRCUIT_BREAKER_AFTER
    assert statuses == ["timeout"] * after + ["skipped"] * (runner_cases.HANGING_CASES - after)
    opened = results["run"]["oracles"]["skimage"]["circuit"]
    assert opened == f"skimage: {after} consecutive timeouts; circuit open"
    assert {r["reason"] for r in by_oracle["skimage"][after:]} == {opened}
    assert [r["status"] for r in by_oracle["shapely"]] == ["pass", "pass"]


def test_dask_mutants_give_the_local_outcomes(cluster, tmp_path):
    chosen = [m for m in catalogue() if m.algorithm == "LINE-02"][:2]
    local = run_mutants(chosen, tmp_path / "local", timeout=60, jobs=2, progress=lambda line: None)
    remote = run_mutants(chosen, tmp_path / "dask", timeout=60, progress=lambda line: None,
                         scheduler=cluster.address)
    outcome = [(r["id"], r["status"], r["killed_by"]) for r in local["mutants"]]
    assert outcome == [(r["id"], r["status"], r["killed_by"]) for r in remote["mutants"]]
    assert remote["summary"] == local["summary"]


def test_dask_worker_at_another_commit_is_refused(cluster, tmp_path):
    clone = tmp_path / "clone"
    subprocess.run(["git", "clone", "-q", "--local", str(ROOT), str(clone)], check=True)
    subprocess.run(["git", "-c", "user.name=t", "-c", "user.email=t@t", "commit", "-q",
                    "--allow-empty", "-m", "another commit"], cwd=clone, check=True)
    cluster.start_worker("other", root=clone)
    try:
        cluster.client.wait_for_workers(3, timeout=60)
        said: list[str] = []
        with DaskExecutor(cluster.address, progress=said.append) as executor:
            names = cluster.client.run(lambda dask_worker: dask_worker.name)
            other = [address for address, name in names.items() if name == "other"]
            assert len(said) == 1 and said[0].startswith(f"dask worker {other[0]} refused: "
                                                         f"at commit ")
            assert other[0] not in executor.workers and len(executor.workers) == 2
    finally:
        cluster.workers.pop("other").kill()


def test_refusal_names_what_differs():
    me = {"commit": "a", "changes": "", "versions": {"vtk": "9.7.2"}, "daemon": False}
    assert refusal(me, dict(me, changes="f00")) == ("its uncommitted changes (f00) are not the "
                                                    "client's (none)")
    assert refusal(me, dict(me, daemon=True)).startswith("it is a daemonic process")
    assert refusal(me, ImportError("No module named conformance")) == (
        "it cannot run this project's code (ImportError: No module named conformance)")


@pytest.mark.parametrize("arguments, line", [
    (["--scheduler", "local:0"],
     "--scheduler local:0: expected local:N with N >= 1 workers, got 'local:0'"),
    (["--scheduler", "local:2", "--in-process"],
     "--scheduler runs the cases on a Dask cluster: leave out --in-process and --workers"),
])
def test_cli_scheduler_misuse_is_one_line(arguments, line, tmp_path, capsys):
    from conformance.cli import main
    code = main(["run", "--oracle", "skimage", "--algorithm", "LINE-02", "--out", str(tmp_path),
                 "--quiet", *arguments])
    assert code == 2 and capsys.readouterr().err.strip() == f"conformance: error: {line}"


def test_dask_killed_worker_leaves_every_case_measured(cluster, tmp_path):
    """The steady group is held at its third case; its worker is killed there: the scheduler
    runs the group again on the other worker, and the run ends with the local records."""
    local = _run(tmp_path / "local", algorithms=["MATH-02"])
    cluster.hold.unlink()
    finished: list[dict] = []
    run = threading.Thread(target=lambda: finished.append(
        _run(tmp_path / "dask", cluster.address, algorithms=["MATH-02"])))
    run.start()
    try:
        waited = time.monotonic()
        while time.monotonic() - waited < 60 and not any(cluster.client.processing().values()):
            time.sleep(0.1)
        busy = [address for address, keys in cluster.client.processing().items() if keys]
        assert busy, "the group never started"
        time.sleep(2 * runner_cases.STEP_S + 1)      # past the first two cases, held at the third
        os.kill(cluster.pid_of()[busy[0]], signal.SIGKILL)
    finally:
        cluster.hold.touch()
        run.join(180)
    assert finished, "the run did not end"
    assert _same(finished[0]["cases"]) == _same(local["cases"])
