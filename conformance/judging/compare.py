"""One scene, two renders: every metric, the verdict and the pictures that explain them.

:func:`measure` gives the numbers and :func:`judge` the verdict, with the checks the suite
holds the scene's content to (``conformance.judging.scene_checks``) and the judge of the run
(``conformance.judging.verdict``): ``conformance compare``, ``assert_conforms`` and the run's cases
agree on every scene.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from conformance.judging import metrics, pixel_classes
from conformance.judging.lit_colour import blend_errors, lit_errors, per_fragment_errors
from conformance.judging.measurement import Measurement
from conformance.judging.scene_checks import (
    DEPTH_ALONG_NORMAL,
    Check,
    at_instance_level,
    blends,
    checks_for,
)
from conformance.judging.verdict import Judgement, judge_checks
from conformance.reporting.images import depth_to_rgb, difference_to_rgb, flip_to_rgb, signed_to_rgb
from reference_impl.framebuffer import RenderResult
from reference_impl.pipeline import camera_matrices
from reference_impl.scene.model import Scene
from reference_impl.visibility.raycast import camera_rays


def measure(scene: Scene, oracle: str | None, reference: RenderResult, theirs: RenderResult,
            unlit_reference: RenderResult | None = None) -> Measurement:
    """Every metric the checks of ``conformance.judging.scene_checks`` judge for ``oracle``'s render
    of ``scene``: :func:`compare_renders`, and the oracle's own colour and depth measures (VTK's
    lit colour per fragment, OpenGL's lit colour, Mitsuba's depth along the normal).

    ``unlit_reference`` is the reference's unlit render, compared with an oracle that draws base
    colours; None compares the lit colour.

    >>> from reference_impl.pipeline import render
    >>> from reference_impl.scene.examples import one_triangle
    >>> image = render(one_triangle())
    >>> measure(one_triangle(), None, image, image).value("depth.max_rel")
    0.0
    """
    measured: dict[str, float] = dict(compare_renders(reference, theirs, unlit_reference))
    if oracle == "vtk":
        measured.update(per_fragment_errors(scene, reference, theirs)[0])
    elif oracle == "opengl":
        measured.update(lit_errors(reference.color, reference, theirs)[0])
        if blends(scene):
            measured.update(blend_errors(scene, reference, theirs)[0])
    elif oracle == "mitsuba":
        measured[DEPTH_ALONG_NORMAL] = depth_along_normal(scene, reference, theirs)
    return Measurement(measured, notes=f"{scene.name} against {oracle or 'the renderer'}")


def judge(scene: Scene, oracle: str | None, measurement: Measurement,
          checks: tuple[Check, ...] | None = None) -> Judgement:
    """The verdict on ``measurement`` (from :func:`measure`): the suite's checks for ``scene``'s
    content and ``oracle`` (``conformance.judging.scene_checks.checks_for``), or the ``checks``
    given, judged by ``conformance.judging.verdict``, as the run judges its cases.

    At the instance level (``pixels.triangle_level`` = 0: a render without triangle ids) the
    edge band's depth is not judged (``conformance.judging.scene_checks.at_instance_level``): no
    triangle is known to measure the oracle's depth against. That weaker judgement is named by
    :func:`visibility_level` and ``pixels.triangle_level``.

    >>> from reference_impl.pipeline import render
    >>> from reference_impl.scene.examples import one_triangle
    >>> image = render(one_triangle())
    >>> judge(one_triangle(), "vtk", measure(one_triangle(), "vtk", image, image)).status
    'pass'
    """
    chosen = checks_for(scene, oracle) if checks is None else checks
    if measurement.metrics.get("pixels.triangle_level") == 0:
        chosen = at_instance_level(chosen)
    return judge_checks(chosen, measurement)


def depth_along_normal(scene: Scene, reference: RenderResult, theirs: RenderResult) -> float:
    """Max over the pixels where both see the same object of the relative depth error times
    ``|cos|`` of the angle between the pixel's ray and the oracle's surface normal: the error of
    the hit point along the normal, relative to depth (what float32 positions displace); NaN
    where nothing is compared or the oracle gives no normals."""
    same = (reference.ids == theirs.ids) & np.isfinite(reference.depth) & \
        np.isfinite(theirs.depth)
    if theirs.normals is None or not same.any():
        return float("nan")
    camera_from_world, ndc_from_camera = camera_matrices(scene.camera, scene.width, scene.height)
    rows, cols = np.nonzero(same)
    _, directions, _ = camera_rays(camera_from_world, ndc_from_camera,
                                   np.stack([cols + 0.5, rows + 0.5], axis=1).astype(float),
                                   scene.width, scene.height)
    cosine = np.abs(np.einsum("ij,ij->i", directions, theirs.normals[same].astype(np.float64)))
    ref = reference.depth[same].astype(np.float64)
    return float((np.abs(theirs.depth[same] - ref) / ref * cosine).max())


def unlit(scene: Scene) -> Scene:
    """The same scene with every node drawn in its unlit base colour (what pyrender's FLAT does).

    The graph is copied with an explicit stack (no recursion: a 10,000-deep chain is fine); a
    node shared by several parents (instancing, SCENE-02) is copied once and stays shared.
    """
    flat, edges = flat_tree(scene)
    nodes = [dataclasses.replace(node, shading="unlit" if node.mesh else node.shading)
             for node in flat]
    return rebuild_tree(scene, (nodes, edges))


def flat_tree(scene: Scene) -> tuple[list, list]:
    """The graph as data that pickles without recursion: each distinct node once (childless
    copies, the root first) and, for each, the indices of its children in order."""
    index: dict[int, int] = {id(scene.root): 0}
    order, stack = [scene.root], [scene.root]
    while stack:
        for child in stack.pop().children:
            if id(child) not in index:
                index[id(child)] = len(order)
                order.append(child)
                stack.append(child)
    return ([dataclasses.replace(node, children=[]) for node in order],
            [[index[id(child)] for child in node.children] for node in order])


def rebuild_tree(scene: Scene, flat: tuple[list, list]) -> Scene:
    """Inverse of :func:`flat_tree`: ``scene`` with the graph rebuilt, sharing preserved."""
    nodes, edges = flat
    for node, children in zip(nodes, edges):
        node.children = [nodes[i] for i in children]
    return dataclasses.replace(scene, root=nodes[0])


def compare_renders(reference: RenderResult, oracle: RenderResult,
                    unlit_reference: RenderResult | None = None) -> dict[str, float]:
    """Silhouette, ids, depth and (unlit) colour metrics of an oracle render against the
    reference, all over one classification of the pixels (:mod:`conformance.judging.pixel_classes`).

    Each pixel where the two renders see something different (coverage, instance or triangle)
    is in the edge band of either primitive shown, a depth tie, or unexplained; the counts are
    ``pixels.*``, and each metric reads them: ``silhouette.*`` the pixels covered by one render
    only, ``ids.*`` those both cover (``ids.mismatch`` counts another instance,
    ``ids.triangle_mismatch`` another triangle of the same instance (``_on_edge``: of them, those
    in the edge band), ``ids.mismatch_on_edge``,
    ``_depth_tie`` and ``_unexplained`` both kinds). Depth is compared where both renders see the
    same primitive: where they see different ones the classification explains the pixel (or
    fails it), and a depth difference there measures nothing about depth. At the triangle level
    (both renders give triangle ids; ``pixels.triangle_level`` = 1) that is the same triangle,
    else the same instance.

    >>> from reference_impl.pipeline import render
    >>> from reference_impl.scene.examples import one_triangle
    >>> mine = render(one_triangle())
    >>> measured = compare_renders(mine, mine)
    >>> measured["pixels.unexplained"], measured["pixels.triangle_level"], measured["depth.pixels"]
    (0, 1, 1)
    """
    classes = pixel_classes.classify(reference, oracle)
    ref_cover, ora_cover = reference.coverage, oracle.coverage
    result = metrics.silhouette(ref_cover, ora_cover)
    on_edge = int((classes.coverage_differs & classes.edge_band).sum())
    result.update({"silhouette.mismatch_on_edge": on_edge,
                   "silhouette.mismatch_outside_edge": result["silhouette.mismatch"] - on_edge})
    result.update(metrics.band_against_geometry(ref_cover, ora_cover, reference.edges,
                                                reference.triangles,
                                                band=classes.coverage_differs
                                                & classes.edge_band))
    both = ref_cover & ora_cover & ~classes.same
    result.update({"ids.mismatch": int(classes.instance_differs.sum()),
                   "ids.triangle_mismatch": int((both & ~classes.instance_differs).sum()),
                   "ids.triangle_mismatch_on_edge": int((both & ~classes.instance_differs
                                                         & classes.edge_band).sum()),
                   "ids.mismatch_on_edge": int((both & classes.edge_band).sum()),
                   "ids.mismatch_depth_tie": int((both & classes.depth_tie).sum()),
                   "ids.mismatch_unexplained": int((both & classes.unexplained).sum())})
    result.update(classes.counts())
    result.update(metrics.depth(reference.depth, oracle.depth, classes.same))
    result.update(pixel_classes.edge_band_depth(reference, oracle, classes))
    # Colour is judged where both renders see the same thing. At the pixels whose coverage or
    # primitive differs for an explained reason (an edge through the pixel centre, a depth
    # tie), which surface wins is not a colour question and the counts above already judge
    # them: there the oracle's colour is replaced by the reference's. color.ssim_raw keeps the
    # unmasked value.
    mine = (unlit_reference or reference).color
    explained = classes.edge_band | classes.depth_tie
    theirs = np.where(explained[..., None], mine, oracle.color)
    result.update(metrics.color(mine, theirs))
    flip = metrics.flip(mine, theirs)        # judged by no criterion: shown beside SSIM
    if flip is not None:
        result["color.flip_mean"] = flip[0]
    if metrics.reported():                   # judged by no criterion either
        result["color.ssim_raw"] = metrics.ssim(mine, oracle.color)
    result["color.explained_pixels"] = int(explained.sum())
    return result


def visibility_level(reference: RenderResult, oracle: RenderResult) -> str:
    """The level at which :func:`compare_renders` judged visibility, in words: ``triangle`` or
    ``instance`` (the weaker judgement) with what was missing.

    >>> from reference_impl.pipeline import render
    >>> from reference_impl.scene.examples import one_triangle
    >>> mine = render(one_triangle())
    >>> visibility_level(mine, mine)
    'triangle'
    >>> visibility_level(mine, RenderResult(mine.color, mine.depth, mine.ids))
    "instance (instance ids: the oracle's render has no triangle ids)"
    """
    at_triangles, reason = pixel_classes.triangle_level(reference, oracle)
    return "triangle" if at_triangles else f"instance ({reason})"


def comparison_images(reference: RenderResult, oracle: RenderResult,
                      unlit_reference: RenderResult | None = None) -> dict[str, np.ndarray]:
    """Reference and oracle colour and depth, and maps of where they differ.

    ``difference`` is the signed colour difference on the fixed scale of
    :data:`conformance.reporting.images.DIFFERENCE_SCALE` with its colour bar; ``coverage`` is grey
    where both cover, red the reference only, cyan the oracle only, yellow a different instance;
    ``flip`` is FLIP's error map (magma, 0 to 1, with its bar) where flip-evaluator is installed.
    """
    both = np.isfinite(reference.depth) & np.isfinite(oracle.depth)
    near = float(np.min(reference.depth[both])) if both.any() else None
    far = float(np.max(reference.depth[both])) if both.any() else None
    coverage = np.zeros(reference.depth.shape + (3,), np.float32)
    coverage[reference.coverage & oracle.coverage] = 0.35
    coverage[reference.coverage & ~oracle.coverage] = (1.0, 0.2, 0.2)
    coverage[~reference.coverage & oracle.coverage] = (0.2, 0.9, 0.9)
    coverage[(reference.ids != oracle.ids) & reference.coverage & oracle.coverage] = (1.0, 1.0, 0.0)
    relative = np.zeros(reference.depth.shape)
    relative[both] = (oracle.depth[both] - reference.depth[both]) / reference.depth[both]
    mine = (unlit_reference or reference).color
    images = {"reference": mine, "oracle": oracle.color,
              "difference": difference_to_rgb(mine, oracle.color),
              "coverage": coverage,
              "depth_reference": depth_to_rgb(reference.depth, near, far),
              "depth_oracle": depth_to_rgb(oracle.depth, near, far),
              "depth_error_vs_threshold": signed_to_rgb(relative, 1e-4)}
    # FLIP's error map of the images color.flip_mean compares (explained pixels masked).
    classes = pixel_classes.classify(reference, oracle)
    explained = classes.edge_band | classes.depth_tie
    flip = metrics.flip(mine, np.where(explained[..., None], mine, oracle.color))
    if flip is not None:
        images["flip"] = flip_to_rgb(flip[1])
    return images
