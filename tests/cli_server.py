"""Run ``conformance`` command lines, each in a process of its own, forked from this one.

    python -m tests.cli_server

A fresh ``python -m conformance.cli ...`` spends about 1.5 s before its command starts: the
interpreter, numpy and the other imports, and every case module of the registry (``run``,
``mutants``); this server does that once, then forks a child a command line, which runs
``conformance.cli.main(argv)`` as ``python -m conformance.cli`` would: stdin /dev/null, stdout
and stderr into files, an uncaught exception printed with its traceback and exit status 1,
``SystemExit`` read as the interpreter reads it, the threads joined and the ``atexit``
functions run before the process ends. Anything the command starts (the runner's workers, a
spawned interpreter each) starts as it would from a fresh process.

Requests are JSON lines on stdin, ``{"argv": [...], "stdout": PATH, "stderr": PATH}``; each is
answered by one JSON line on stdout, ``{"code": EXIT_STATUS}``, once the child has ended. The
module imports nothing heavy at its top: the runner's workers (spawned) import it again as
their ``__main__``, as they import ``conformance.cli`` under ``python -m conformance.cli``.
"""
from __future__ import annotations

import json
import os
import sys


def _exit_code(code) -> int:
    """The exit status the interpreter gives ``sys.exit(code)``."""
    if code is None:
        return 0
    if isinstance(code, int):
        return code & 0xFF
    print(code, file=sys.stderr)
    return 1


def _child(request: dict) -> int:
    """In the forked child: the command line's exit status."""
    import atexit
    import threading
    import traceback
    null = os.open(os.devnull, os.O_RDONLY)
    os.dup2(null, 0)
    for fd, path in ((1, request["stdout"]), (2, request["stderr"])):
        opened = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
        os.dup2(opened, fd)
        os.close(opened)
    os.close(null)
    sys.argv = [sys.argv[0], *request["argv"]]
    try:
        from conformance.cli import main
        code = _exit_code(main(request["argv"]))
    except SystemExit as exc:
        code = _exit_code(exc.code)
    except BaseException:
        traceback.print_exc()
        code = 1
    shutdown = getattr(threading, "_shutdown", None)
    if shutdown is not None:
        shutdown()
    atexit._run_exitfuncs()
    return code


class Server:
    """The test side: start the server, run command lines through it, close it.

    ``run(argv)`` returns what ``subprocess.run([sys.executable, "-m", "conformance.cli",
    *argv], capture_output=True, text=True, timeout=timeout)`` would; past ``timeout`` the
    server and every process of its group are killed and ``subprocess.TimeoutExpired`` raised.
    """

    def __init__(self, folder, cwd, env, timeout: float = 300):
        import subprocess
        self.folder, self.timeout, self.count = folder, timeout, 0
        self.process = subprocess.Popen([sys.executable, "-m", "tests.cli_server"], cwd=cwd,
                                        env=env, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                        text=True, start_new_session=True)

    def run(self, argv: list[str]):
        import select
        import signal
        import subprocess
        from pathlib import Path
        self.count += 1
        out, err = (Path(self.folder) / f"{self.count}.{name}" for name in ("out", "err"))
        assert self.process.stdin is not None and self.process.stdout is not None
        self.process.stdin.write(json.dumps({"argv": argv, "stdout": str(out),
                                             "stderr": str(err)}) + "\n")
        self.process.stdin.flush()
        ready, _, _ = select.select([self.process.stdout], [], [], self.timeout)
        if not ready:
            os.killpg(self.process.pid, signal.SIGKILL)
            self.process.wait()
            raise subprocess.TimeoutExpired(argv, self.timeout)
        reply = self.process.stdout.readline()
        assert reply, f"the command server ended (exit status {self.process.wait()})"
        return subprocess.CompletedProcess(argv, json.loads(reply)["code"], out.read_text(),
                                           err.read_text())

    def close(self) -> None:
        if self.process.stdin is not None:
            self.process.stdin.close()
        self.process.wait(60)


def serve() -> None:
    import conformance.cli  # noqa: F401  (the command line, imported once)
    from conformance.registry import all_cases
    all_cases()                     # every case module, imported once
    for line in sys.stdin:
        request = json.loads(line)
        sys.stdout.flush()
        sys.stderr.flush()
        pid = os.fork()
        if pid == 0:
            code = 1
            try:
                code = _child(request)
            finally:
                for stream in (sys.stdout, sys.stderr):
                    try:
                        stream.flush()
                    except (OSError, ValueError):
                        pass
                os._exit(code)
        _, status = os.waitpid(pid, 0)
        print(json.dumps({"code": os.waitstatus_to_exitcode(status)}), flush=True)


if __name__ == "__main__":
    serve()
