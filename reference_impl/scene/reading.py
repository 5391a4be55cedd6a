"""Reading a scene document: typed access to its fields, its files, and the errors it raises.

What every section of the scene loader shares (``reference_impl.scene.loader`` reads the
sections themselves):

- :class:`SceneError`, the one error of a malformed scene, in one line that names the file, the
  field and what was expected::

      scenes/bad.toml: meshes.tri.vertices[1][2]: expected a finite number, got nan

- :class:`Reader`, the typed access to a parsed document (tables, lists, finite numbers within a
  range, vectors, choices, known keys), which raises that error;
- :func:`read_regular_file`, the bytes of a scene, mesh or texture file, checked for its kind and
  size before it is read;
- :func:`confined_path`, the place of a file that a scene names, kept inside the scene's folder.
"""
from __future__ import annotations

import math
import os
import reprlib
import stat
from pathlib import Path
from typing import NoReturn

import numpy as np

from reference_impl import limits
from reference_impl.errors import one_line
from reference_impl.limits import MAX_COORDINATE

# Coordinates in the file (positions, vertices, translations, matrix entries) lie in this range.
COORDINATE = dict(low=-MAX_COORDINATE, high=MAX_COORDINATE)


class SceneError(ValueError):
    """A scene file is malformed; the message names the file, the field and the expectation.

    The message is one line, capped in length, with control characters escaped.
    """

    def __init__(self, message=""):
        super().__init__(one_line(message))


class Reader:
    """Typed access to a parsed document, remembering the file for error messages.

    Each method returns the value of one field, checked, or raises a :class:`SceneError` that
    names ``source``, the field and what was expected.

    Parameters
    ----------
    source : str
        The file the document was read from, as the error messages name it.

    Examples
    --------
    >>> read = Reader("scene.toml")
    >>> read.vector3([0, 1, 2], "camera.up")
    (0.0, 1.0, 2.0)
    >>> try:
    ...     read.integer(4.5, "image.width")
    ... except SceneError as error:
    ...     print(error)
    scene.toml: image.width: expected an integer, got 4.5
    """

    def __init__(self, source: str):
        self.source = source

    def fail(self, field: str, expected: str, got=None) -> NoReturn:
        shown = "" if got is None else f", got {_show(got)}"
        raise SceneError(f"{self.source}: {one_line(field, 120)}: expected {expected}{shown}")

    def table(self, data, field: str) -> dict:
        if not isinstance(data, dict):
            self.fail(field, "a table", data)
        return data

    def list_of_tables(self, data, field: str) -> list:
        """``data`` if it is a list; its items are checked as tables where they are read."""
        if not isinstance(data, list):
            self.fail(field, "a list of tables", data)
        return data

    def number(self, data, field: str, *, low=-math.inf, high=math.inf) -> float:
        return float(self._checked(data, field, low, high, integer=False))

    def integer(self, data, field: str, *, low=-math.inf, high=math.inf) -> int:
        return int(self._checked(data, field, low, high, integer=True))

    def _checked(self, data, field: str, low: float, high: float, integer: bool) -> int | float:
        """``data`` if it is a finite number (an integer where asked) within [low, high]."""
        ok = isinstance(data, (int, float)) and not isinstance(data, bool)
        if ok and isinstance(data, int) and abs(data) > 2 ** 62:
            ok = False       # beyond int64 and beyond any range below: refused without float()
        if not ok or not math.isfinite(data):
            self.fail(field, "an integer" if integer else "a finite number", data)
        if integer and (abs(data) > 2 ** 62 or data != int(data)):   # 2**62: fits int64
            self.fail(field, "an integer", data)
        if not low <= data <= high:
            self.fail(field, f"a number in [{low}, {high}]", data)
        return int(data) if integer else float(data)

    def vector(self, data, field: str, size: int, **bounds) -> tuple[float, ...]:
        self._sized(data, field, size)
        return tuple(self.number(x, f"{field}[{i}]", **bounds) for i, x in enumerate(data))

    def vector3(self, data, field: str, **bounds) -> tuple[float, float, float]:
        x, y, z = self.vector(data, field, 3, **bounds)
        return x, y, z

    def integers(self, data, field: str, size: int, **bounds) -> tuple[int, ...]:
        self._sized(data, field, size)
        return tuple(self.integer(x, f"{field}[{i}]", **bounds) for i, x in enumerate(data))

    def _sized(self, data, field: str, size: int) -> None:
        if not isinstance(data, (list, tuple)) or len(data) != size:
            self.fail(field, f"a list of {size} numbers", data)

    def direction(self, data, field: str, what: str = "direction") -> tuple[float, float, float]:
        """A non-zero 3-vector, rescaled so that its largest component is +-1.

        Only the direction matters: rescaling by the largest component is exact in its sign and
        ratios, and keeps a vector of length 1e-170 from underflowing to zero when normalised.
        """
        vector = np.array(self.vector(data, field, 3, **COORDINATE))
        largest = np.max(np.abs(vector))
        if largest == 0:
            self.fail(field, f"a non-zero {what}", [float(x) for x in vector])
        x, y, z = (float(x) for x in vector / largest)
        return x, y, z

    def array(self, data, field: str, columns: int, *, integer=False) -> np.ndarray:
        if not isinstance(data, (list, tuple)) or not data:
            self.fail(field, f"a non-empty list of {columns}-number lists", data)
        row_of = self.integers if integer else self.vector
        rows = [row_of(row, f"{field}[{i}]", columns) for i, row in enumerate(data)]
        return np.array(rows, dtype=np.int64 if integer else np.float64)

    def choice(self, data, field: str, options) -> str:
        if data not in options:
            self.fail(field, "one of " + ", ".join(repr(o) for o in options), data)
        return data

    def string(self, data, field: str) -> str:
        if not isinstance(data, str) or not data:
            self.fail(field, "a non-empty string", data)
        return data

    def known_keys(self, data: dict, field: str, allowed):
        unknown = sorted(set(data) - set(allowed))
        if unknown:
            self.fail(f"{field}.{unknown[0]}" if field else unknown[0],
                      "a known key (" + ", ".join(sorted(allowed)) + ")")


_REPR = reprlib.Repr()    # Python 3.11's Repr takes no keyword arguments
_REPR.maxlevel, _REPR.maxlist, _REPR.maxtuple, _REPR.maxdict = 2, 4, 4, 3
_REPR.maxstring = _REPR.maxother = _REPR.maxlong = 40


def _show(value) -> str:
    """A short repr: a deeply nested or huge value is abbreviated, never printed whole."""
    text = _REPR.repr(value)
    return one_line(text if len(text) <= 60 else text[:57] + "...", 80)


def read_regular_file(path: Path, limit: int, limit_name: str) -> bytes:
    """The bytes of a regular file of at most ``limit`` bytes, else a SceneError naming why.

    Parameters
    ----------
    path : Path
        The file: a scene, a mesh or a texture file.
    limit : int
        The most bytes it may hold (a limit of ``reference_impl.limits``).
    limit_name : str
        The limit's name, for the error message.

    Returns
    -------
    bytes
        The file's contents.

    Notes
    -----
    The file is checked with ``os.stat`` before it is opened, so that a directory, a FIFO or a
    device (``/dev/zero``) is refused at once without reading; it is opened with ``O_NONBLOCK``
    so that a FIFO swapped in after the check cannot hang the open, checked again on the open
    descriptor, and read up to ``limit + 1`` bytes at most.

    Examples
    --------
    >>> len(read_regular_file(Path(__file__), limits.MiB, "1 MiB")) == Path(__file__).stat().st_size
    True
    >>> try:
    ...     read_regular_file(Path("/dev/zero"), limits.MiB, "1 MiB")
    ... except SceneError as error:
    ...     print(error)
    /dev/zero: expected a regular file, got a character device
    """
    where = one_line(os.fspath(path), 200)
    try:
        info = os.stat(path)
    except (OSError, ValueError) as exc:          # ValueError: a NUL byte in the path
        raise SceneError(f"{where}: cannot read the file "
                         f"({getattr(exc, 'strerror', None) or exc})") from None
    kinds = ((stat.S_ISDIR, "a directory"), (stat.S_ISFIFO, "a FIFO"),
             (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
             (stat.S_ISSOCK, "a socket"))

    def check(mode: int, size: int):
        if not stat.S_ISREG(mode):
            kind = next((name for test, name in kinds if test(mode)), "not a regular file")
            raise SceneError(f"{where}: expected a regular file, got {kind}")
        if size > limit:
            raise SceneError(f"{where}: the file is {size / limits.MiB:.1f} MiB, over "
                             f"{limit_name} ({limit // limits.MiB} MiB)")

    check(info.st_mode, info.st_size)
    try:
        descriptor = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    except OSError as exc:
        raise SceneError(f"{where}: cannot read the file ({exc.strerror})") from None
    with os.fdopen(descriptor, "rb") as stream:
        info = os.fstat(stream.fileno())
        check(info.st_mode, info.st_size)
        data = stream.read(limit + 1)
    check(stat.S_IFREG, len(data))                # a file that grew after the check
    return data


def confined_path(read: Reader, base_dir: Path, relative: str, field: str) -> Path:
    """``relative`` resolved inside the scene's folder, or a SceneError.

    Parameters
    ----------
    read : Reader
        The reader of the scene document, for the error message.
    base_dir : Path
        The scene file's folder.
    relative : str
        The path the scene gives (a mesh file's, a texture's).
    field : str
        The field that gives it, for the error message.

    Returns
    -------
    Path
        The file's resolved path, inside ``base_dir``.

    Notes
    -----
    A file that a scene names must lie in the scene file's folder or below it: no absolute path,
    no ``..`` component, and no symbolic link that leads out of the folder once resolved.

    Examples
    --------
    >>> folder = Path(__file__).resolve().parent
    >>> confined_path(Reader("s.toml"), folder, "model.py", "m.path") == folder / "model.py"
    True
    >>> try:
    ...     confined_path(Reader("s.toml"), folder, "../b.obj", "m.path")
    ... except SceneError as error:
    ...     print(error)
    s.toml: m.path: expected a path inside the scene's folder (no '..'), got '../b.obj'
    """
    candidate = Path(relative)
    if candidate.is_absolute() or candidate.drive:
        read.fail(field, "a path relative to the scene's folder (not an absolute path)", relative)
    if ".." in candidate.parts:
        read.fail(field, "a path inside the scene's folder (no '..')", relative)
    try:
        folder = base_dir.resolve()
        resolved = (folder / candidate).resolve()
    except (OSError, RuntimeError, ValueError) as exc:   # a symlink loop, a NUL byte
        read.fail(field, f"a path that resolves ({type(exc).__name__})", relative)
    if not resolved.is_relative_to(folder):
        read.fail(field, "a path inside the scene's folder (a symbolic link leads out of it)",
                  relative)
    return resolved
