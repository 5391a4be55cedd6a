"""State the tool keeps between runs, kept usable: damaged files moved aside, unwritable folders
named.

An output folder holds state that later runs read: ``history.sqlite``
(:mod:`conformance.recording.store`), ``results.json`` and, from older versions, ``history.jsonl``
(:mod:`conformance.recording.history`). A file of it that cannot be read (truncated, zeroed, random
bytes, a link to a device) must not block every later run into that folder. :func:`move_aside`
renames it with the time (``history.sqlite.damaged-20250101T120000Z``), says so in one line on
stderr, and the caller starts a fresh one, rebuilt from what can still be read. Nothing is deleted:
the damaged file stays beside the fresh one for whoever wants to look at it.

A folder the tool cannot write into (a read-only mount, a folder without write permission) is
refused before anything is written, in one line naming the folder and what to do
(:func:`check_writable`, :class:`FolderNotWritable`).
"""
from __future__ import annotations

import contextlib
import errno
import os
import sys
import tempfile
from datetime import datetime, timezone
from pathlib import Path


class FolderNotWritable(RuntimeError):
    """The output folder (or the place it would be made) cannot be written; the message names
    it, why, and what to do."""


def warn(message: str) -> None:
    """One line on stderr, control characters escaped (how the tool reports what it healed).

    >>> import contextlib, io
    >>> stream = io.StringIO()
    >>> with contextlib.redirect_stderr(stream):
    ...     warn("reports/history.jsonl: line 2\\x1b[31m")
    >>> stream.getvalue()
    'conformance: warning: reports/history.jsonl: line 2\\\\x1b[31m\\n'
    """
    from reference_impl.errors import one_line
    print(f"conformance: warning: {one_line(message)}", file=sys.stderr, flush=True)


def _stamp() -> str:
    return datetime.now(timezone.utc).strftime("%Y%m%dT%H%M%S.%fZ")


def move_aside(path: Path, why: str, report=warn, siblings: tuple[str, ...] = ()) -> Path:
    """Rename the damaged file ``path`` to ``<name>.damaged-<UTC time>`` and say so in one line.

    ``siblings`` are suffixes of files that belong to it (SQLite's ``-wal`` and ``-shm``),
    moved with it under the same stamp. A link is renamed itself, never its target (a link to
    ``/dev/zero`` stays a link, under the new name). Returns the new path.

    >>> import tempfile
    >>> scratch = Path(__file__).resolve().parents[2] / ".cache"   # inside the work tree
    >>> scratch.mkdir(exist_ok=True)
    >>> with tempfile.TemporaryDirectory(dir=scratch) as folder:
    ...     _ = (Path(folder) / "history.jsonl").write_text("{")
    ...     moved = move_aside(Path(folder) / "history.jsonl", "line 1 is not JSON",
    ...                        report=lambda message: None)
    ...     moved.name.startswith("history.jsonl.damaged-"), moved.read_text()
    (True, '{')
    """
    path = Path(path)
    stamp = _stamp()
    target = path.with_name(f"{path.name}.damaged-{stamp}")
    os.replace(path, target)
    for suffix in siblings:
        sibling = path.with_name(path.name + suffix)
        if os.path.lexists(sibling):
            os.replace(sibling, target.with_name(target.name + suffix))
    report(f"{path}: {why}; moved aside to {target.name}, starting a fresh one")
    return target


def check_writable(folder: Path) -> None:
    """Raise :class:`FolderNotWritable` unless ``folder`` (or, when it does not exist yet, its
    nearest existing parent, where it would be made) can be written.

    ``os.access`` asks the kernel with the caller's real rights: a read-only mount refuses
    even root (EROFS), and a folder without write permission refuses any other user.

    >>> check_writable(Path(__file__) / "out")   # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    conformance.recording.healing.FolderNotWritable: .../healing.py/out: .../healing.py is not \
a folder; choose another --out
    """
    folder = Path(folder)
    existing = folder
    while not existing.exists() and existing != existing.parent:
        existing = existing.parent
    if not existing.is_dir():
        raise FolderNotWritable(f"{folder}: {existing} is not a folder; choose another --out")
    if os.access(existing, os.W_OK | os.X_OK):
        return
    code = errno.EROFS if _read_only_mount(existing) else errno.EACCES
    where = "" if existing == folder else f" (its parent {existing} is not writable)"
    raise FolderNotWritable(f"{folder}: cannot write into this folder{where} "
                            f"({os.strerror(code)}); choose another --out or make it writable")


def _read_only_mount(folder: Path) -> bool:
    try:
        return bool(os.statvfs(folder).f_flag & os.ST_RDONLY)
    except OSError:
        return False


def not_writable(folder: Path, exc: OSError) -> FolderNotWritable:
    """The one-line error for an ``OSError`` met writing into ``folder`` (a race with a
    remount, a full disk), naming the folder and what to do.

    >>> str(not_writable(Path("out"), OSError(errno.ENOSPC, "No space left on device")))
    'out: cannot write into this folder (No space left on device); free space or choose \
another --out'
    """
    reason = exc.strerror or type(exc).__name__
    todo = ("free space or choose another --out" if exc.errno == errno.ENOSPC
            else "choose another --out or make it writable")
    return FolderNotWritable(f"{folder}: cannot write into this folder ({reason}); {todo}")


def write_atomically(text: str, path: Path) -> None:
    """Write ``text`` (UTF-8) to ``path`` atomically (:func:`write_bytes_atomically`).

    >>> import tempfile
    >>> scratch = Path(__file__).resolve().parents[2] / ".cache"   # inside the work tree
    >>> scratch.mkdir(exist_ok=True)
    >>> with tempfile.TemporaryDirectory(dir=scratch) as folder:
    ...     write_atomically("é", Path(folder) / "a.txt")
    ...     (Path(folder) / "a.txt").read_bytes(), sorted(p.name for p in Path(folder).iterdir())
    (b'\\xc3\\xa9', ['a.txt'])
    """
    write_bytes_atomically(text.encode("utf-8"), path)


def write_bytes_atomically(data: bytes, path: Path) -> None:
    """Write ``data`` to ``path`` through a temporary file of its own in the same folder and
    :func:`os.replace`: concurrent writers never share one, readers see a whole file.

    No fsync: what this guards against is a killed or concurrent process, for which
    :func:`os.replace` is atomic; a power cut may lose the latest write.

    >>> write_bytes_atomically(b"x", Path("/proc/no-such-file"))  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    FileNotFoundError: [Errno 2] No such file or directory: '/proc/.no-such-file...tmp'
    """
    path = Path(path)
    fd, temporary = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        os.fchmod(fd, 0o644)            # mkstemp's 0600 would hide the file from others
        with os.fdopen(fd, "wb") as stream:
            stream.write(data)
        os.replace(temporary, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(temporary)
        raise
