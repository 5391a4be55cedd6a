"""FILL-06: seed fill ("remplissage de régions, méthode du germe"), 4- and 8-connected.

The course fills a region from a pixel inside it (the seed, "germe") by propagating the fill
colour to the neighbours until the boundary is reached, first recursively, then scan line by scan
line with a stack. Both are here, neither recursive in Python, so no recursion limit can break a
large region:

- :func:`seed_fill_stack`: the recursive propagation with its call stack made explicit
  (simple, one pixel at a time);
- :func:`seed_fill_scanline`: the course's scan-line seed fill (fill left and right of the
  seed up to the boundary, push the leftmost pixel of every maximal run to fill above and below);
- :func:`flood_fill`: the scan-line fill applied to a copy of the image.

Conventions
-----------
- ``image`` is a 2-D array (row 0 at the top) of numbers or booleans; ``seed`` is ``(row, col)``.
- The region is either the pixels *with the seed's value* (``boundary_value=None``, as
  ``skimage.segmentation.flood_fill`` with no tolerance), or the pixels *not of the boundary
  colour* (``boundary_value=v``: the course's region "définie par une frontière"). A seed on
  the boundary colour gives an empty region.
- ``connectivity=4``: neighbours share an edge; ``8``: an edge or a corner (a region can then
  leak through a diagonal gap of a boundary that is only 4-connected).
- Results are ``rr, cc`` index arrays (row by row, left to right), the same for every method.
- Float images must not hold NaN (NaN equals nothing, not even the seed).
"""
from __future__ import annotations

from bisect import bisect_left, bisect_right

import numpy as np

from reference_impl.errors import InvalidInputError, integer_scalar

_NEIGHBOURS = {4: ((0, 1), (0, -1), (1, 0), (-1, 0)),
               8: ((0, 1), (0, -1), (1, 0), (-1, 0), (1, 1), (1, -1), (-1, 1), (-1, -1))}


def _fillable(image, seed, connectivity, boundary_value) -> tuple[np.ndarray, int, int]:
    """The mask of pixels the region may contain, and the seed; validates every argument."""
    try:
        img = np.asarray(image)
    except (TypeError, ValueError) as exc:           # ragged rows
        raise InvalidInputError(f"image: expected a 2-D array, got {image!r:.80}") from exc
    if img.ndim != 2 or img.size == 0:
        raise InvalidInputError(f"image: expected a non-empty 2-D array, got shape {img.shape}")
    if img.dtype.kind not in "biuf":
        raise InvalidInputError(f"image: expected numbers or booleans, got dtype {img.dtype}")
    if img.dtype.kind == "f" and np.isnan(img).any():
        raise InvalidInputError("image: NaN pixels (NaN equals no value, not even the seed's)")
    if connectivity not in (4, 8):
        raise InvalidInputError(f"connectivity: expected 4 or 8, got {connectivity!r}")
    if np.ndim(seed) != 1 or len(seed) != 2:
        raise InvalidInputError(f"seed: expected (row, col), got {seed!r}")
    row, col = (integer_scalar(v, "seed") for v in seed)
    if not (0 <= row < img.shape[0] and 0 <= col < img.shape[1]):
        raise InvalidInputError(f"seed: {(row, col)} is outside the image of shape {img.shape}")
    if boundary_value is None:
        return img == img[row, col], row, col
    return img != _pixel_value(boundary_value, "boundary_value"), row, col


def _pixel_value(value, name: str):
    """One number or boolean (not NaN): a string or object would compare unequal to every pixel."""
    try:
        array = np.asarray(value)
    except (TypeError, ValueError):                    # ragged sequences
        array = np.asarray(None)
    if array.ndim != 0 or array.dtype.kind not in "biuf" or (array.dtype.kind == "f"
                                                             and np.isnan(array)):
        raise InvalidInputError(f"{name}: expected one number, got {value!r:.80}")
    return array.item()


def _as_indices(mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    rr, cc = np.nonzero(mask)
    return rr.astype(np.intp), cc.astype(np.intp)


def seed_fill_stack(image, seed, connectivity: int = 4, boundary_value=None):
    """FILL-06: the recursive seed fill, with an explicit stack instead of recursion.

    Parameters
    ----------
    image : (H, W) array_like
        Numbers or booleans.
    seed : (int, int)
        ``(row, col)`` of a pixel inside the region.
    connectivity : {4, 8}
        Neighbourhood of the propagation.
    boundary_value : scalar, optional
        Boundary colour; None (default) fills the pixels of the seed's value instead.

    Returns
    -------
    rr, cc : ndarray of intp
        The region's pixels, row by row.

    Raises
    ------
    InvalidInputError
        Not a 2-D numeric image, NaN pixels, a seed outside the image, a connectivity other
        than 4 or 8.

    Notes
    -----
    The course: "à partir d'un pixel intérieur à la région, on propage récursivement la couleur
    de remplissage au voisinage de ce pixel jusqu'à atteindre la frontière". The recursive call
    ``remplir(voisin)`` becomes a push on a list used as a stack, so the region's size is limited
    by memory, not by Python's recursion limit (1000 nested calls by default).
    Pixels are marked when pushed, so each is pushed at most once.

    Examples
    --------
    >>> image = np.array([[0, 0, 1, 0],
    ...                   [1, 0, 1, 0],
    ...                   [0, 1, 0, 0]])
    >>> seed_fill_stack(image, (0, 0))
    (array([0, 0, 1]), array([0, 1, 1]))
    >>> region = np.zeros(image.shape, int)
    >>> region[seed_fill_stack(image, (0, 0), connectivity=8)] = 1
    >>> region
    array([[1, 1, 0, 1],
           [0, 1, 0, 1],
           [1, 0, 1, 1]])
    """
    fillable, row, col = _fillable(image, seed, connectivity, boundary_value)
    height, width = fillable.shape
    inside = fillable.ravel().tolist()        # plain lists: fast indexing one pixel at a time
    filled = bytearray(height * width)
    steps = _NEIGHBOURS[connectivity]
    stack = [(row, col)] if inside[row * width + col] else []
    if stack:
        filled[row * width + col] = 1
    while stack:
        r, c = stack.pop()
        for dr, dc in steps:
            nr, nc = r + dr, c + dc
            if 0 <= nr < height and 0 <= nc < width:
                index = nr * width + nc
                if inside[index] and not filled[index]:
                    filled[index] = 1
                    stack.append((nr, nc))
    return _as_indices(np.frombuffer(bytes(filled), np.uint8).reshape(height, width) != 0)


def _runs(fillable: np.ndarray) -> tuple[list[list[int]], list[list[int]], list[int]]:
    """Every row's maximal runs of fillable pixels: starts, inclusive ends, first run id."""
    height, width = fillable.shape
    padded = np.zeros((height, width + 2), np.int8)
    padded[:, 1:-1] = fillable
    change = np.diff(padded, axis=1)
    start_r, start_c = np.nonzero(change == 1)
    _, end_c = np.nonzero(change == -1)
    counts = np.bincount(start_r, minlength=height)
    split = np.cumsum(counts)[:-1]
    starts = [part.tolist() for part in np.split(start_c, split)]
    ends = [(part - 1).tolist() for part in np.split(end_c, split)]
    return starts, ends, np.concatenate([[0], np.cumsum(counts)]).tolist()


def seed_fill_scanline(image, seed, connectivity: int = 4, boundary_value=None):
    """FILL-06: the course's scan-line seed fill with a stack of seeds.

    Parameters, returns and errors as :func:`seed_fill_stack` (the same pixels).

    Notes
    -----
    At each iteration the course pops a seed, fills every pixel left and right of it up to the
    boundary, then looks above and below the filled pixels for the leftmost pixel of every
    maximal horizontal run still to fill and pushes it as a new seed. "Up to the boundary" is a
    maximal run of fillable pixels, so the runs of every row are found once with numpy; a run is
    then filled whole or not at all, and the search above and below becomes a binary search
    among the runs of the next row that overlap ``[left, right]`` (``[left - 1, right + 1]``
    when 8-connected). The pushed pixel is the run's leftmost, as the course says.

    Examples
    --------
    >>> image = np.array([[0, 0, 1, 0],
    ...                   [1, 0, 1, 0],
    ...                   [0, 1, 0, 0]])
    >>> seed_fill_scanline(image, (0, 3), boundary_value=1)
    (array([0, 1, 2, 2]), array([3, 3, 2, 3]))
    """
    fillable, row, col = _fillable(image, seed, connectivity, boundary_value)
    height, width = fillable.shape
    if not fillable[row, col]:
        return np.zeros(0, np.intp), np.zeros(0, np.intp)
    starts, ends, first_run = _runs(fillable)
    reach = 1 if connectivity == 8 else 0
    filled = bytearray(first_run[-1])                    # one flag per run
    mask = np.zeros((height, width), bool)
    stack = [(row, bisect_right(starts[row], col) - 1)]  # the run holding the seed
    while stack:
        r, k = stack.pop()
        if filled[first_run[r] + k]:
            continue
        filled[first_run[r] + k] = 1
        left, right = starts[r][k], ends[r][k]           # filled left and right to the boundary
        mask[r, left:right + 1] = True
        for nr in (r - 1, r + 1):
            if 0 <= nr < height:
                # Runs of row nr overlapping [left - reach, right + reach]: push their leftmost.
                lo = bisect_left(ends[nr], left - reach)
                hi = bisect_right(starts[nr], right + reach)
                stack.extend((nr, j) for j in range(lo, hi) if not filled[first_run[nr] + j])
    return _as_indices(mask)


def flood_fill(image, seed, new_value, connectivity: int = 4, boundary_value=None) -> np.ndarray:
    """FILL-06: a copy of ``image`` with the seed's region set to ``new_value``.

    Parameters
    ----------
    image : (H, W) array_like
        Numbers or booleans.
    seed : (int, int)
        ``(row, col)``.
    new_value : scalar
        Fill colour: a number that the image's dtype holds exactly (cast for a float image).
    connectivity : {4, 8}
        Neighbourhood.
    boundary_value : scalar, optional
        Boundary colour; None (default) fills the pixels of the seed's value, as
        ``skimage.segmentation.flood_fill``.

    Returns
    -------
    filled : (H, W) ndarray
        A new array; ``image`` is left unchanged.

    Examples
    --------
    >>> flood_fill(np.array([[0, 0, 1], [1, 0, 1], [0, 1, 1]]), (0, 0), 5)
    array([[5, 5, 1],
           [1, 5, 1],
           [0, 1, 1]])
    """
    rr, cc = seed_fill_scanline(image, seed, connectivity, boundary_value)
    result = np.array(image, copy=True)
    value = _pixel_value(new_value, "new_value")
    if result.dtype.kind in "biu" and np.array(value).astype(result.dtype) != value:
        raise InvalidInputError(f"new_value: {new_value!r} does not fit the image's dtype "
                                f"{result.dtype}")
    result[rr, cc] = value
    return result
