"""What a long command (``run``, ``mutants``) shows while it works.

On a terminal, a progress bar (rich): the cases (or mutants) in hand, how many are done, the
time spent and an estimate of the time left; the lines of what went wrong (a failing case, a
surviving mutant) are printed above the bar as they come, so nothing that matters scrolls away.
Elsewhere (output piped to a file, a CI log, ``CI`` set), one plain line per case, as before;
with ``quiet``, nothing: the command prints its summary alone.

The runner and the mutation run call the object they are given as ``progress``: ``begin(total)``
once, ``started(item)`` when a case or mutant is taken in hand (several may be in hand at once
with ``--workers`` or ``--jobs``), and ``finished(item, line)`` when one is done, with its line
(``"[i/n] status ..."``, the status its first word after the count). A plain function
(``print``) serves too: it is called with the line alone.
"""
from __future__ import annotations

import os
import sys
import threading

# The statuses worth a line above the bar: a verdict someone must read now.
NEWS = frozenset({"fail", "crash", "timeout", "quality-warning", "survived", "stale"})


def on_a_terminal(stream) -> bool:
    """Whether ``stream`` is a person's terminal: a tty, not a dumb one, and not CI's.

    >>> import io
    >>> on_a_terminal(io.StringIO())
    False
    """
    isatty = getattr(stream, "isatty", None)
    return bool(isatty and isatty() and not os.environ.get("CI")
                and os.environ.get("TERM") != "dumb")


def line_status(line: str) -> str:
    """The status of a progress line ``"[i/n] status ..."``.

    >>> line_status("[ 3/40] fail             HSR-07   vtk ...")
    'fail'
    """
    return line.split("]", 1)[-1].split(maxsplit=1)[0] if "]" in line else ""


class Progress:
    """The ``progress`` of a long command: a bar on a terminal, plain lines elsewhere, or nothing.

    ``what`` names the items counted ("cases", "mutants"); ``terminal`` forces the choice (by
    default :func:`on_a_terminal` of ``stream``). Use it as a context manager around the run.

    >>> import io
    >>> out = io.StringIO()
    >>> with Progress(stream=out) as progress:
    ...     progress.begin(2)
    ...     progress("[1/2] pass  MATH-01 trimesh ...")
    >>> out.getvalue()
    '[1/2] pass  MATH-01 trimesh ...\\n'
    """

    def __init__(self, what: str = "cases", quiet: bool = False, stream=None,
                 terminal: bool | None = None):
        self.what, self.quiet = what, quiet
        self.stream = stream or sys.stdout
        self.terminal = (on_a_terminal(self.stream) if terminal is None else terminal) \
            and not quiet
        self.in_hand: list[str] = []
        self.lock = threading.Lock()
        self.bar = self.task = None

    def __enter__(self):
        if self.terminal:
            from rich.console import Console
            from rich.progress import (
                BarColumn,
                MofNCompleteColumn,
                SpinnerColumn,
                TextColumn,
                TimeElapsedColumn,
                TimeRemainingColumn,
            )
            from rich.progress import Progress as Bar
            console = Console(file=self.stream, force_terminal=True)
            self.bar = Bar(SpinnerColumn(), BarColumn(), MofNCompleteColumn(),
                           TextColumn(self.what), TimeElapsedColumn(), TextColumn("ETA"),
                           TimeRemainingColumn(),
                           TextColumn("{task.description}"), console=console,
                           transient=False)
            self.task = self.bar.add_task("starting the workers", total=None)
            self.bar.start()
        return self

    def __exit__(self, *exc):
        if self.bar is not None:
            self.bar.stop()
        return False

    def begin(self, total: int) -> None:
        """The number of items the run will hold."""
        if self.bar is not None:
            self.bar.update(self.task, total=total)

    def started(self, item) -> None:
        """An item (a Case, a Mutant, or its name) taken in hand."""
        with self.lock:
            self.in_hand.append(_name(item))
            self._describe()

    def __call__(self, line: str) -> None:
        """One item done, with its line ``"[i/n] ..."`` (the oldest in hand, when it is not
        said which); any other line is a note (a resume, a circuit opened), printed as it is,
        control characters escaped (:func:`_safe`)."""
        line = _safe(line)
        if line.startswith("["):
            self.finished(None, line)
        elif not self.quiet:
            if self.bar is None:
                print(line, file=self.stream, flush=True)
            else:
                self.bar.console.print(line, markup=False, highlight=False)

    def finished(self, item, line: str) -> None:
        """``item`` done, with its line (control characters escaped, :func:`_safe`)."""
        if self.quiet:
            return
        line = _safe(line)
        if self.bar is None:
            print(line, file=self.stream, flush=True)
            return
        with self.lock:
            name = _name(item) if item is not None else None
            if name in self.in_hand:
                self.in_hand.remove(name)
            elif self.in_hand:
                self.in_hand.pop(0)
            if line_status(line) in NEWS:
                self.bar.console.print(line, markup=False, highlight=False)
            self.bar.advance(self.task)
            self._describe()

    def _describe(self):
        if self.bar is not None:
            shown = ", ".join(self.in_hand[:3]) + (" ..." if len(self.in_hand) > 3 else "")
            self.bar.update(self.task, description=shown or "")


def _name(item) -> str:
    return getattr(item, "key", None) or getattr(item, "id", None) or str(item)


def _safe(line: str) -> str:
    r"""``line`` with every control character escaped, as the report and the errors escape
    them: an exception's ESC or NUL never reaches the terminal raw.

    >>> _safe("[1/2] crash  OSError: \x1b[2J\x00")
    '[1/2] crash  OSError: \\x1b[2J\\x00'
    """
    from reference_impl.errors import one_line
    return one_line(line, limit=2000)


def finished_callback(progress):
    """``progress.finished``, or for a plain function (``print``) one that passes the line."""
    return getattr(progress, "finished", None) or (lambda item, line: progress(line))


def call_if_any(progress, method: str, *args) -> None:
    """``progress.<method>(*args)`` when ``progress`` has it (a plain function has none)."""
    hook = getattr(progress, method, None)
    if hook is not None:
        hook(*args)
