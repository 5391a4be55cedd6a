"""Triangulation in a run: the renders of one scene meet in its output folder, not in a process.

Each oracle's cases run in a worker process of its own (``conformance.running.runner``), so no
process ever holds every renderer's render of a scene. A case whose measurement compares renders of
a scene (``Measurement.renders``: the suite's geometry cases, the real-scene cases) has them saved,
by the worker, as what triangulation needs and no more: per pixel the visible instance and, where
the renderer gives them, the triangle (:func:`save_renders`; coverage is where an instance is
seen), one small ``.npz`` a scene and renderer under ``<out>/agreement/<scene>/``, the reference's
once a scene. After the run (and after ``conformance merge``, from the union of the shards'
files) :func:`run_agreement` reads them back and gives per scene the renderer x renderer matrix
and the splits of :mod:`conformance.judging.triangulation`, which ``results.json`` keeps under
``agreement`` and the report draws a page a scene.

A scene's agreement holds the renderers whose cases of that scene the results judged (a file
left by a renderer whose case then crashed, or from before a resume of another selection, is
not read), so the agreement always speaks of the run's own cases.
"""
from __future__ import annotations

import contextlib
import os
import zipfile
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import numpy as np

from conformance.judging.statuses import JUDGED
from conformance.judging.triangulation import describe, key_matrix, key_splits
from conformance.recording.records import case_slug
from conformance.recording.results import CaseResult, as_case
from reference_impl.framebuffer import RenderResult

FOLDER = "agreement"            # under the run's output folder
REFERENCE = "reference"
# The rows' order after the reference: the three Mesa renderers, then the ray tracer, so that
# a split reads the same in every scene; a renderer added later comes after them, by name.
ORDER = ("pyrender", "vtk", "opengl", "mitsuba")

# (folder, scene, renderer) this process has saved: a scene's cases share one measurement, and
# its renders are looked for once.
_saved: set[tuple[str, str, str]] = set()


def render_path(folder: Path, scene: str, renderer: str) -> Path:
    """Where ``renderer``'s render of ``scene`` is saved under ``folder``.

    >>> render_path(Path("out/agreement"), "ties/coplanar_decals", "vtk").as_posix()
    'out/agreement/ties-coplanar_decals-37e23c33/vtk.npz'
    """
    return Path(folder) / case_slug(scene) / f"{case_slug(renderer)}.npz"


def save_renders(folder: Path, renders: dict[str, dict[str, RenderResult]]) -> None:
    """Save each render of ``renders`` (scene -> renderer -> render) under ``folder``: its
    instance ids, its triangle ids where it has them, and the scene's and renderer's names.

    A render whose file is there already is not written again: the run clears the folder
    when it starts (a resume keeps what the run it resumes saved, at the same commit), so the
    reference's render of a scene is written by the first worker that measures the scene.
    Written through a temporary file and :func:`os.replace`: two workers may write the
    reference's render of one scene at once, both write the same, and a reader sees a whole
    file.

    >>> import tempfile
    >>> seen = RenderResult(np.zeros((1, 2, 3)), np.ones((1, 2)), np.array([[0, -1]], np.int32))
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     save_renders(Path(folder), {"cube": {"reference": seen}})
    ...     {scene: list(found) for scene, found in load_renders(Path(folder)).items()}
    {'cube': ['reference']}
    """
    for scene, by_renderer in renders.items():
        for renderer, render in by_renderer.items():
            done = (str(folder), scene, renderer)
            path = render_path(folder, scene, renderer)
            if done in _saved or path.is_file():
                continue
            path.parent.mkdir(parents=True, exist_ok=True)
            arrays: dict[str, Any] = {"scene": np.array(scene),
                                      "renderer": np.array(renderer),
                                      "ids": np.asarray(render.ids, np.int32)}
            if render.triangle_ids is not None:
                arrays["triangle_ids"] = np.asarray(render.triangle_ids, np.int32)
            temporary = path.with_name(f".{path.name}.{os.getpid()}.tmp")
            try:
                with open(temporary, "wb") as stream:
                    np.savez_compressed(stream, **arrays)
                os.replace(temporary, path)
            finally:
                with contextlib.suppress(FileNotFoundError):
                    temporary.unlink()
            _saved.add(done)


def load_renders(folder: Path) -> dict[str, dict[str, RenderResult]]:
    """Every render saved under ``folder`` by :func:`save_renders`, scene -> renderer -> a
    render holding ids and triangle ids (no colour, depth 0 where seen): all triangulation
    reads. A file that cannot be read is left out (a run killed while writing leaves none: the
    write is atomic)."""
    found: dict[str, dict[str, RenderResult]] = {}
    for path in sorted(Path(folder).glob("*/*.npz")):
        try:
            with np.load(path, allow_pickle=False) as saved:
                scene, renderer = str(saved["scene"]), str(saved["renderer"])
                ids = saved["ids"]
                triangles = saved["triangle_ids"] if "triangle_ids" in saved else None
        except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile):
            continue
        depth = np.where(ids >= 0, 0.0, np.inf)
        found.setdefault(scene, {})[renderer] = RenderResult(
            np.zeros(ids.shape + (0,), np.float32), depth, ids, triangle_ids=triangles)
    return found


def ordered(names) -> list[str]:
    """The reference first, then :data:`ORDER`, then any other renderer by name.

    >>> ordered(["mitsuba", "zed", "vtk", "reference"])
    ['reference', 'vtk', 'mitsuba', 'zed']
    """
    rank = {name: i for i, name in enumerate((REFERENCE, *ORDER))}
    return sorted(names, key=lambda name: (rank.get(name, len(rank)), name))


def scene_agreement(renders: dict[str, RenderResult]) -> dict:
    """One scene's agreement: ``names`` (:func:`ordered`), ``counts`` (the matrix of
    :func:`conformance.judging.triangulation.agreement_matrix`), ``level`` ("triangle" where every
    render has triangle ids, else "instance"), ``pixels`` (where any render differs from the
    reference's) and ``splits``: each way the renderers split at those pixels, most pixels
    first, with its ``camps``, ``pixels`` and ``line``
    (:func:`conformance.judging.triangulation.describe`).

    >>> one = RenderResult(np.zeros((1, 2, 3)), np.ones((1, 2)), np.array([[0, 0]], np.int32))
    >>> two = RenderResult(np.zeros((1, 2, 3)), np.ones((1, 2)), np.array([[0, 1]], np.int32))
    >>> scene_agreement({"vtk": two, "reference": one, "mitsuba": one})["splits"]
    [{'camps': [['reference', 'mitsuba'], ['vtk']], 'pixels': 1, 'line': 'vtk against \
reference and mitsuba, 1 px'}]
    """
    from conformance.judging.triangulation import render_keys
    names = ordered(renders)
    keys = render_keys({name: renders[name] for name in names})
    _, counts = key_matrix(keys)
    splits = sorted(key_splits(keys, REFERENCE).items(), key=lambda item: (-item[1], item[0]))
    return {"names": names, "counts": counts.tolist(),
            "level": "triangle" if all(r.triangle_ids is not None for r in renders.values())
            else "instance",
            "pixels": sum(pixels for _, pixels in splits),
            "splits": [{"camps": [list(camp) for camp in camps], "pixels": int(pixels),
                        "line": describe(camps, int(pixels))} for camps, pixels in splits]}


def oracle_sides(agreement: dict, oracle: str) -> list[dict]:
    """The splits of a scene's agreement (:func:`scene_agreement`) where ``oracle`` is not in
    the reference's camp: at those pixels, which renderers side with it and which with the
    reference.

    >>> one = RenderResult(np.zeros((1, 2, 3)), np.ones((1, 2)), np.array([[0, 0]], np.int32))
    >>> two = RenderResult(np.zeros((1, 2, 3)), np.ones((1, 2)), np.array([[0, 1]], np.int32))
    >>> agreement = scene_agreement({"reference": one, "vtk": two, "opengl": two})
    >>> [side["line"] for side in oracle_sides(agreement, "vtk")], oracle_sides(agreement, "x")
    (['vtk and opengl against reference, 1 px'], [])
    """
    return [split for split in agreement["splits"]
            if any(oracle in camp for camp in split["camps"][1:])]


def run_agreement(folder: Path, cases: Iterable[CaseResult | dict]) -> dict[str, dict]:
    """Per scene, :func:`scene_agreement` of the renders saved under ``folder`` whose oracle's
    cases of that scene ``cases`` (a run's records, :class:`CaseResult` or their JSON) judged,
    with the reference's; a scene with no such oracle, or without the reference's render, is
    left out. A render of another size
    than the reference's is left out and named under ``left_out``.

    >>> run_agreement(Path("no/such/folder"), [])
    {}
    """
    judged = {(c.scene, c.oracle) for c in map(as_case, cases) if c.status in JUDGED}
    found = {}
    for scene, by_renderer in sorted(load_renders(folder).items()):
        reference = by_renderer.get(REFERENCE)
        chosen = {name: render for name, render in by_renderer.items()
                  if name != REFERENCE and (scene, name) in judged}
        if reference is None or not chosen:
            continue
        left_out = {name: f"{render.ids.shape[1]}x{render.ids.shape[0]} px, the reference's "
                          f"{reference.ids.shape[1]}x{reference.ids.shape[0]}"
                    for name, render in chosen.items() if render.ids.shape != reference.ids.shape}
        same = {name: render for name, render in chosen.items() if name not in left_out}
        if not same:
            continue
        found[scene] = scene_agreement({REFERENCE: reference, **same})
        if left_out:
            found[scene]["left_out"] = left_out
    return found
