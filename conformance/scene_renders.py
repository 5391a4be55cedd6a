"""The suite scenes' renders, made once per process: the reference's (or a subject's), each
oracle's, and their comparison, which the cases of one scene share.

The cases of a scene judge different keys of the same numbers, so the renders and the metrics
are kept here by (oracle, scene, colour, subject); the seconds of each render go to the run's
speed records (:mod:`conformance.recording.render_timing`).
"""
from __future__ import annotations

import functools
from collections.abc import Callable

from conformance.scenes import scene
from reference_impl.framebuffer import RenderResult
from reference_impl.pipeline import render

# Seconds of the renders made in this process: the reference's by scene, each oracle's by
# (oracle, scene) (conformance.recording.render_timing).
_render_seconds: dict[tuple[str | None, str], float | None] = {}


def reference_render(name: str) -> RenderResult:
    """The render the oracles' renders of a scene are compared with: the reference's, or in a
    subject run (``conformance.running.subject``) the subject's, with the scene's geometry."""
    from conformance.running.subject import subject_name
    return _judged_render(name, subject_name(), lit=True)


def unlit_reference_render(name: str) -> RenderResult:
    """The reference render with every node unlit: what pyrender's FLAT colour shows (the
    subject's, in a subject run)."""
    from conformance.running.subject import subject_name
    return _judged_render(name, subject_name(), lit=False)


@functools.lru_cache(maxsize=32)
def _judged_render(name: str, subject: str | None, lit: bool) -> RenderResult:
    from conformance.judging.compare import unlit
    from conformance.recording.render_timing import timed
    shown = scene(name) if lit else unlit(scene(name))
    reference, seconds = timed(lambda: render(shown))
    if subject is None:
        if lit:                     # the render the speed records hold (the reference's)
            _render_seconds[None, name] = seconds
        return reference
    from conformance.running.subject import subject_render
    return subject_render(subject, shown, reference)


_oracle_renders: dict[tuple[str, str], RenderResult] = {}


def oracle_render(oracle, name: str) -> RenderResult:
    """The oracle's render of a scene, cached per process (cases share them)."""
    from conformance.recording.render_timing import timed
    key = (oracle.name, name)
    if key not in _oracle_renders:
        _oracle_renders[key], _render_seconds[key] = timed(lambda: oracle.render(scene(name)),
                                                           oracle)
    return _oracle_renders[key]


def render_seconds(oracle, name: str) -> dict[str, float]:
    """The seconds of the reference's and the oracle's renders of a scene made in this
    process (those the comparison read), for the run's speed records."""
    found = {"reference": _render_seconds.get((None, name)),
             "oracle": _render_seconds.get((oracle.name, name))}
    return {side: seconds for side, seconds in found.items() if seconds is not None}


_comparisons: dict[tuple, tuple[dict, Callable[[], dict]]] = {}


def comparison(oracle, name: str, unlit_colour: bool) -> tuple[dict, Callable[[], dict]]:
    """Every metric of the oracle's render of a scene against the reference, computed once per
    process (the cases of one scene judge different keys of the same numbers), and a function
    that makes the pictures when first asked (only the cases whose images are written ask).

    ``unlit_colour`` compares colour with the unlit reference (an oracle that draws base
    colours, such as pyrender's FLAT), else with the lit one. Metrics measured within
    ``metrics.judged_only`` are kept apart from those measured with the report's.
    """
    from conformance.judging import metrics
    from conformance.judging.compare import compare_renders, comparison_images
    from conformance.running.subject import subject_name
    key = (oracle.name, name, unlit_colour, subject_name(), metrics.reported())
    if key not in _comparisons:
        reference, theirs = reference_render(name), oracle_render(oracle, name)
        colour = unlit_reference_render(name) if unlit_colour else None
        _comparisons[key] = (compare_renders(reference, theirs, colour),
                             functools.cache(functools.partial(comparison_images, reference,
                                                               theirs, colour)))
    return _comparisons[key]


_histograms: dict[tuple[str, str, bool, str | None], dict] = {}


def error_histograms(oracle, name: str, unlit_colour: bool) -> dict:
    """The per-pixel error's histograms of the oracle's render of a scene
    (``conformance.judging.error_histograms``), computed once per process as :func:`comparison`."""
    from conformance.judging.error_histograms import error_histograms as histograms
    from conformance.running.subject import subject_name
    key = (oracle.name, name, unlit_colour, subject_name())
    if key not in _histograms:
        colour = unlit_reference_render(name) if unlit_colour else None
        _histograms[key] = histograms(reference_render(name), oracle_render(oracle, name),
                                      colour)
    return _histograms[key]


def visibility_level(oracle, name: str) -> str:
    """The level at which :func:`comparison` judged the oracle's render of a scene: "triangle",
    or "instance (why)" where a render has no triangle ids."""
    from conformance.judging.compare import visibility_level as level
    return level(reference_render(name), oracle_render(oracle, name))
