"""Input validation shared by every algorithm.

Bad input (NaN, infinities, wrong shapes, empty polygons) must fail with a message that names the
argument and says what was expected, never with a traceback from deep inside numpy.
"""
from __future__ import annotations

import numpy as np


class InvalidInputError(ValueError):
    """An argument of a reference algorithm is malformed; the message names it."""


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
        if array.ndim != len(shape) or any(s is not None and s != n for s, n in zip(shape, array.shape)):
            want = "x".join("N" if s is None else str(s) for s in shape)
            raise InvalidInputError(f"{name}: expected shape {want}, got {array.shape}")
    if array.dtype.kind == "f" and not np.all(np.isfinite(array)):
        bad = np.argwhere(~np.isfinite(array))[0]
        raise InvalidInputError(f"{name}: expected finite values, got {array[tuple(bad)]} at index "
                                f"{tuple(int(i) for i in bad)}")
    return array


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
