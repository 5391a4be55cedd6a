"""Triangulation across renderers: at a pixel where the reference and an oracle disagree, which
of the other renderers side with which.

Every render of one scene (the reference's and each oracle's) names at each pixel the primitive
it shows (:func:`conformance.pixel_classes.primitive_keys`: instance and triangle where every
render gives triangle ids, else the instance). Renders that name the same primitive at a pixel
form one camp. A disagreement that every renderer built on one rasteriser shares (pyrender, VTK
and fixed-function GL all run on Mesa's llvmpipe) reads as that rasteriser's convention; one
renderer alone against all the others reads as that renderer's bug.
"""
from __future__ import annotations

from collections import Counter

import numpy as np

from conformance.pixel_classes import primitive_keys
from reference_impl.framebuffer import RenderResult


def _keys(renders: dict[str, RenderResult]) -> dict[str, np.ndarray]:
    """Each render's primitive keys, at the triangle level where every render has triangle ids."""
    triangles = all(r.triangle_ids is not None for r in renders.values())
    return {name: primitive_keys(render, triangles) for name, render in renders.items()}


def agreement_matrix(renders: dict[str, RenderResult]) -> tuple[list[str], np.ndarray]:
    """Renderer x renderer: how many pixels each pair sees differently (another primitive, or
    coverage on one side only); 0 on the diagonal.

    Parameters
    ----------
    renders : dict
        Name -> render of one scene (same size), the reference among them.

    Returns
    -------
    names : list of str
        The rows' and columns' order (``renders``' order).
    counts : (N, N) int array
        ``counts[i, j]``: pixels where renders i and j differ.

    Examples
    --------
    >>> one = RenderResult(np.zeros((1, 2, 3)), np.ones((1, 2)), np.array([[0, 0]], np.int32))
    >>> two = RenderResult(np.zeros((1, 2, 3)), np.ones((1, 2)), np.array([[0, 1]], np.int32))
    >>> agreement_matrix({"reference": one, "a": one, "b": two})[1].tolist()
    [[0, 0, 1], [0, 0, 1], [1, 1, 0]]
    """
    keys = _keys(renders)
    names = list(renders)
    counts = np.zeros((len(names), len(names)), np.int64)
    for i, a in enumerate(names):
        for j, b in enumerate(names):
            counts[i, j] = int(np.count_nonzero(keys[a] != keys[b]))
    return names, counts


def camps(renders: dict[str, RenderResult], row: int, col: int) -> list[tuple[str, ...]]:
    """The renderers grouped by the primitive they show at pixel (row, col): each group's names
    in ``renders``' order, the group holding the first render (the reference) first.

    >>> one = RenderResult(np.zeros((1, 1, 3)), np.ones((1, 1)), np.array([[0]], np.int32))
    >>> two = RenderResult(np.zeros((1, 1, 3)), np.ones((1, 1)), np.array([[1]], np.int32))
    >>> camps({"reference": one, "a": two, "b": one}, 0, 0)
    [('reference', 'b'), ('a',)]
    """
    return _camps(_keys(renders), row, col)


def _camps(keys: dict[str, np.ndarray], row: int, col: int) -> list[tuple[str, ...]]:
    groups: dict[int, list[str]] = {}
    for name, key in keys.items():
        groups.setdefault(int(key[row, col]), []).append(name)
    return [tuple(group) for group in groups.values()]


def disagreements(renders: dict[str, RenderResult], reference: str = "reference"
                  ) -> Counter:
    """Every pixel where some render differs from ``reference``, counted by its camps: a
    Counter from the camps (as :func:`camps` gives them) to the number of pixels split so.

    >>> one = RenderResult(np.zeros((1, 2, 3)), np.ones((1, 2)), np.array([[0, 0]], np.int32))
    >>> two = RenderResult(np.zeros((1, 2, 3)), np.ones((1, 2)), np.array([[0, 1]], np.int32))
    >>> dict(disagreements({"reference": one, "a": two, "b": two}))
    {(('reference',), ('a', 'b')): 1}
    """
    keys = _keys(renders)
    mine = keys[reference]
    differ = np.zeros(mine.shape, bool)
    for key in keys.values():
        differ |= key != mine
    found: Counter = Counter()
    for row, col in zip(*np.nonzero(differ)):
        found[tuple(_camps(keys, int(row), int(col)))] += 1
    return found


def describe(split: tuple[tuple[str, ...], ...], pixels: int) -> str:
    """One line for a split of :func:`disagreements`: the camps against the reference's.

    >>> describe((("reference", "mitsuba"), ("pyrender", "vtk", "opengl")), 1)
    'pyrender, vtk and opengl against reference and mitsuba, 1 px'
    """
    def names(group):
        return group[0] if len(group) == 1 else f"{', '.join(group[:-1])} and {group[-1]}"
    others = "; ".join(names(group) for group in split[1:])
    return f"{others} against {names(split[0])}, {pixels} px"
