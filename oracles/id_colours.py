"""Ids as flat colours: how the GL-based adapters (pyrender, VTK, fixed-function GL) read which
instance, and which triangle of its mesh, covers each pixel.

Each triangle is drawn unlit in the colour that encodes ``id + 1`` in the 24 bits of RGB (red
the low byte), on a black background; reading the framebuffer back and decoding gives the ids,
black decoding to -1 (no triangle), the framebuffer contract's "nothing here".
"""
from __future__ import annotations

import numpy as np


def id_to_rgb(index: int) -> tuple[int, int, int]:
    """The 8-bit (red, green, blue) colour that encodes triangle ``index`` (``index + 1``).

    Parameters
    ----------
    index : int
        A triangle id, 0 to 2**24 - 2.

    Returns
    -------
    tuple of three ints in 0..255, red the low byte of ``index + 1``.

    Examples
    --------
    >>> id_to_rgb(0), id_to_rgb(255), id_to_rgb(70000)
    ((1, 0, 0), (0, 1, 0), (113, 17, 1))
    """
    code = index + 1
    return code & 0xFF, (code >> 8) & 0xFF, (code >> 16) & 0xFF


def ids_to_rgb(indices) -> np.ndarray:
    """:func:`id_to_rgb` of many ids at once: an (N, 3) uint8 array.

    Parameters
    ----------
    indices : (N,) array_like of int
        Ids, 0 to 2**24 - 2 each.

    Returns
    -------
    (N, 3) uint8 array, red the low byte of ``index + 1``.

    Examples
    --------
    >>> ids_to_rgb([0, 255, 70000]).tolist()
    [[1, 0, 0], [0, 1, 0], [113, 17, 1]]
    """
    code = np.asarray(indices, np.int64).reshape(-1, 1) + 1
    return ((code >> np.array([0, 8, 16])) & 0xFF).astype(np.uint8)


def rgb_to_id(rgb: np.ndarray) -> np.ndarray:
    """The triangle ids of an (..., 3 or 4) 8-bit image drawn with :func:`id_to_rgb`.

    Parameters
    ----------
    rgb : (..., C) integer array, C >= 3
        The framebuffer read back; a fourth channel (alpha) is ignored.

    Returns
    -------
    (...) int32 array: the ids, -1 where the pixel is black (the background).

    Examples
    --------
    >>> rgb_to_id(np.array([[1, 0, 0], [113, 17, 1], [0, 0, 0]], np.uint8)).tolist()
    [0, 70000, -1]
    """
    rgb = np.asarray(rgb)[..., :3].astype(np.int64)
    return (rgb[..., 0] + (rgb[..., 1] << 8) + (rgb[..., 2] << 16) - 1).astype(np.int32)
