"""What the commands share: the parser that errs in one line, the argument types, the
one-line error, the output folder's lock, reading a results file."""
from __future__ import annotations

import argparse
import math
import os
import sys
from pathlib import Path


class Parser(argparse.ArgumentParser):
    """argparse with its errors in one line (no usage block): what is wrong and where to look.

    Subcommands' parsers are of the same class (``add_subparsers`` makes them so).
    """

    def error(self, message):
        from reference_impl.errors import one_line
        self.exit(2, f"conformance: error: {one_line(f'{self.prog}: {message}')} (see "
                     f"`{self.prog} --help`)\n")


def seconds(text: str) -> float:
    """An argparse type: a finite number of seconds, greater than 0.

    >>> seconds("2.5")
    2.5
    >>> seconds("nan")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: expected a finite number of seconds > 0, got 'nan'
    """
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"expected a finite number of seconds > 0, got "
                                         f"{text[:40]!r}")
    return value


def locked(out: Path, work, *arguments) -> int:
    """``work(*arguments)`` with the output folder ``out`` locked: a second command writing into
    the same folder is refused at once (conformance.running.runner.FolderBusy), with its one
    line."""
    from conformance.running.runner import FolderBusy, folder_lock
    try:
        with folder_lock(out):
            return work(*arguments)
    except FolderBusy as exc:
        return error(str(exc))


def count(text: str) -> int:
    """An argparse type: a whole number > 0.

    >>> count("30")
    30
    >>> count("0")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: expected a whole number > 0, got '0'
    """
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value <= 0:
        raise argparse.ArgumentTypeError(f"expected a whole number > 0, got {text[:40]!r}")
    return value


def results_or_error(path: Path):
    """``path``'s results (:class:`conformance.recording.results.Results`), checked; a
    :class:`conformance.recording.records.ResultsError` (one line, naming the file and the
    field) otherwise, which :func:`main` prints."""
    from conformance.recording.results import Results
    return Results.load(path)


def output_file_problem(out: Path) -> str | None:
    """Why ``render`` may not write ``out``, or None: it writes a new or a regular file, in a
    folder that exists already (a typo must not make a tree of folders, nor write onto a
    device or replace a directory).

    >>> output_file_problem(Path("out.png")) is None
    True
    >>> output_file_problem(Path("no/such/folder/out.png"))
    'no/such/folder/out.png: the folder no/such/folder does not exist (from no on); make it first'
    >>> output_file_problem(Path("/dev/null"))
    '/dev/null: not a regular file (a device, a folder or a pipe); choose a file name'
    """
    if out.exists() and not out.is_file():
        return f"{out}: not a regular file (a device, a folder or a pipe); choose a file name"
    parent = out.parent
    if not parent.is_dir():
        if os.path.lexists(parent):
            return f"{out}: {parent} is not a folder; choose another --out"
        missing = parent
        while not os.path.lexists(missing.parent) and missing.parent != missing:
            missing = missing.parent
        since = f" (from {missing} on)" if missing != parent else ""
        return f"{out}: the folder {parent} does not exist{since}; make it first"
    return None


def error(message: str, code: int = 2) -> int:
    """One line on stderr: control characters escaped, the length capped."""
    from reference_impl.errors import one_line
    print(f"conformance: error: {one_line(message)}", file=sys.stderr)
    return code
