"""Input validation shared by every algorithm.

Bad input (NaN, infinities, wrong shapes, empty polygons) must fail with a message that names the
argument and says what was expected, never with a traceback from deep inside numpy.
"""
from __future__ import annotations

import unicodedata

import numpy as np

from reference_impl.limits import MAX_MESSAGE_CHARS


def one_line(text, limit: int = MAX_MESSAGE_CHARS) -> str:
    r"""``text`` made safe for a terminal: one line, control characters escaped, length capped.

    Every character that is not printable (ESC, newlines, NUL, the surrogates of a non-UTF-8
    file name) is written as its Python escape, so that nothing in an input reaches the terminal
    raw; a message longer than ``limit`` keeps its start and end around " ... ".

    >>> one_line("node \x1b[31mred\nline")
    'node \\x1b[31mred\\nline'
    >>> len(one_line("x" * 10_000, limit=50))
    50
    """
    text = str(text)
    if len(text) > 2 * limit:        # escaping only what can be shown keeps a huge text cheap
        text = text[:limit] + " ... " + text[-limit:]
    text = "".join(c if c == " " or not unicodedata.category(c).startswith(("C", "Z"))
                   else c.encode("unicode_escape", "backslashreplace").decode("ascii")
                   for c in text)
    if len(text) <= limit:
        return text
    head = (limit - 5) * 3 // 4
    return text[:head] + " ... " + text[len(text) - (limit - 5 - head):]


class InvalidInputError(ValueError):
    """An argument of a reference algorithm is malformed; the message names it (one line)."""

    def __init__(self, message=""):
        super().__init__(one_line(message))


def finite_array(value, name: str, shape: tuple[int | None, ...] | None = None,
                 dtype=np.float64) -> np.ndarray:
    """Return ``value`` as a finite array of ``dtype``, checking its shape.

    ``shape`` may hold ``None`` for a free dimension, e.g. ``(None, 2)`` for a list of 2D points.
    """
    try:
        array = np.asarray(value, dtype=dtype)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"{name}: expected numbers, got {value!r:.80}") from exc
    if shape is not None:
        if array.ndim != len(shape) or any(s is not None and s != n
                                           for s, n in zip(shape, array.shape)):
            want = "x".join("N" if s is None else str(s) for s in shape)
            raise InvalidInputError(f"{name}: expected shape {want}, got {array.shape}")
    if array.dtype.kind == "f" and not np.all(np.isfinite(array)):
        bad = np.argwhere(~np.isfinite(array))[0]
        raise InvalidInputError(f"{name}: expected finite values, got {array[tuple(bad)]} at index "
                                f"{tuple(int(i) for i in bad)}")
    return array


def check_faces(faces, vertex_count: int, name: str = "faces") -> np.ndarray:
    """Return ``faces`` as an array, checked: (T, 3) integers, each a vertex index in
    [0, ``vertex_count``).

    >>> check_faces([[0, 1, 3]], 3)
    Traceback (most recent call last):
    ...
    reference_impl.errors.InvalidInputError: faces: expected a Tx3 array of vertex indices in ...
    """
    faces = np.asarray(faces)
    if faces.ndim != 2 or faces.shape[1] != 3 or faces.dtype.kind not in "iu" or (
            faces.size and not (faces.min() >= 0 and faces.max() < vertex_count)):
        raise InvalidInputError(f"{name}: expected a Tx3 array of vertex indices in [0, "
                                f"{vertex_count}), got {faces.dtype} {faces.shape}")
    return faces


def finite_scalar(value, name: str) -> float:
    """Return ``value`` as a finite float."""
    return float(finite_array(value, name, shape=()))


def integer_scalar(value, name: str) -> int:
    """Return ``value`` as an int, rejecting NaN, infinities and non-integral floats.

    Integers are taken as they are (a float could not hold one above 2**53 exactly).
    """
    if isinstance(value, (int, np.integer)) and not isinstance(value, bool):
        return int(value)
    number = finite_scalar(value, name)
    if number != int(number):
        raise InvalidInputError(f"{name}: expected an integer, got {value!r}")
    return int(number)
