"""Triangulation across renderers: at a pixel where the reference and an oracle disagree, which
of the other renderers side with which.

Every render of one scene (the reference's and each oracle's) names at each pixel the primitive
it shows (:func:`conformance.judging.pixel_classes.primitive_keys`: instance and triangle where
every render gives triangle ids, else the instance). Renders that name the same primitive at a pixel
form one camp. A disagreement that every renderer built on one rasteriser shares (pyrender, VTK
and fixed-function GL all run on Mesa's llvmpipe) reads as that rasteriser's convention; one
renderer alone against all the others reads as that renderer's bug.
"""
from __future__ import annotations

from collections import Counter

import numpy as np

from conformance.judging.pixel_classes import primitive_keys
from reference_impl.framebuffer import RenderResult


def render_keys(renders: dict[str, RenderResult]) -> dict[str, np.ndarray]:
    """Each render's primitive keys (:func:`conformance.judging.pixel_classes.primitive_keys`), at
    the triangle level where every render has triangle ids, else at the instance level: one level
    for all, or a triangle key would never equal an instance key.

    >>> one = RenderResult(np.zeros((1, 1, 3)), np.ones((1, 1)), np.array([[2]], np.int32))
    >>> render_keys({"reference": one})["reference"].tolist()
    [[2]]
    """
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
    return key_matrix(render_keys(renders))


def key_matrix(keys: dict[str, np.ndarray]) -> tuple[list[str], np.ndarray]:
    """:func:`agreement_matrix` of primitive keys (:func:`render_keys`, or keys saved by a run:
    ``conformance.recording.agreement``): name -> (H, W) int64 key image, -1 where nothing is seen.

    >>> key_matrix({"reference": np.array([[0, -1]]), "a": np.array([[0, 1]])})[1].tolist()
    [[0, 1], [1, 0]]
    """
    names = list(keys)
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
    return _camps(render_keys(renders), row, col)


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
    return key_splits(render_keys(renders), reference)


def key_splits(keys: dict[str, np.ndarray], reference: str = "reference") -> Counter:
    """:func:`disagreements` of primitive keys (as :func:`key_matrix` takes them), every
    differing pixel at once: the camps of a pixel are the renders grouped by equal keys, each
    group in ``keys``' order, the groups in the order of their first render, the reference's
    group moved first.

    >>> sorted(key_splits({"reference": np.array([[0, 0, 5]]), "a": np.array([[0, 1, 6]]),
    ...                    "b": np.array([[0, 1, 5]])}).items())
    [((('reference',), ('a', 'b')), 1), ((('reference', 'b'), ('a',)), 1)]
    """
    names = list(keys)
    stack = np.stack([np.asarray(keys[name], np.int64) for name in names])
    seen = stack[:, (stack != stack[names.index(reference)]).any(axis=0)]
    # Each render's label at a pixel: the index of the first render showing the same key, so
    # that two pixels split alike get the same column of labels whatever the keys are.
    labels = np.empty(seen.shape, np.int64)
    for i in range(len(names)):
        labels[i] = i
        for j in range(i - 1, -1, -1):
            labels[i] = np.where(seen[j] == seen[i], j, labels[i])
    found: Counter = Counter()
    if not seen.shape[1]:
        return found
    columns, pixels = np.unique(labels.T, axis=0, return_counts=True)
    first = names.index(reference)
    for column, count in zip(columns, pixels):
        groups: dict[int, list[str]] = {}
        for name, label in zip(names, column):
            groups.setdefault(int(label), []).append(name)
        ordered = sorted(groups.values(), key=lambda group: names[first] not in group)
        found[tuple(tuple(group) for group in ordered)] += int(count)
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
