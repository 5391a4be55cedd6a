"""One scene, two renders: every metric and the pictures that explain them."""
from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any, cast

import numpy as np

from conformance import metrics, pixel_classes
from conformance.criteria import AtLeast, AtMost, Criterion
from conformance.images import depth_to_rgb, difference_to_rgb, flip_to_rgb, signed_to_rgb
from reference_impl.framebuffer import RenderResult
from reference_impl.scene.model import Node, Scene

# What `conformance compare` and the pytest plugin's `assert_conforms` hold a render to: the
# geometry criteria of the 3D cases (conformance/cases/geometry_3d.py, where each is measured and
# justified: no coverage or id mismatch that an edge or a depth tie does not explain, depth
# within 1e-4 relative) and the colour one of VIEW-01 (conformance/cases/pipeline_pyrender.py:
# SSIM >= 0.99 over the pixels both see alike; measured above 0.999 on every suite scene).
# At the triangle level the edge band is bounded by depth: where another triangle wins a pixel
# of the band, the oracle's depth is that triangle's own at the pixel centre (the reference's
# geometry), within the depth bound: measured at most 8.7e-6 on pyvista's airplane against
# pyrender, VTK and OpenGL (tests/conformance/test_pixel_classes.py), 2.4e-5 on the suite
# (near_plane; conformance/cases/geometry_3d.py); a band pixel 1 % off fails (the same test).
COMPARE_CRITERIA: dict[str, Criterion] = {"silhouette.mismatch_outside_edge": AtMost(0),
                    "ids.mismatch_unexplained": AtMost(0),
                    "depth.max_rel": AtMost(1e-4),
                    "depth.edge_band_max_rel": AtMost(1e-4),
                    "color.ssim": AtLeast(0.99)}


def comparison_failures(measured: dict,
                        criteria: Mapping[str, Criterion] | None = None) -> list[str]:
    """The criteria that ``measured`` (from :func:`compare_renders`) misses, one line each.

    ``criteria`` maps metric keys to :mod:`conformance.criteria` objects (default
    :data:`COMPARE_CRITERIA`). Depth is not judged where no pixel shows the same surface in both
    renders (``depth.pixels`` = 0): coverage and ids already judge those pixels; nor is the edge
    band's depth at the instance level (``pixels.triangle_level`` = 0: the weaker judgement,
    with no triangle to measure the oracle's depth against).

    >>> comparison_failures({"silhouette.mismatch_outside_edge": 0, "ids.mismatch_unexplained": 2,
    ...                      "depth.max_rel": 2e-5, "depth.pixels": 9, "color.ssim": 0.999,
    ...                      "depth.edge_band_max_rel": 0.0, "pixels.triangle_level": 1})
    ['ids.mismatch_unexplained = 2 (criterion <= 0): value 2 > 0']
    """
    failures = []
    for key, criterion in (COMPARE_CRITERIA if criteria is None else criteria).items():
        if key == "depth.max_rel" and measured.get("depth.pixels") == 0:
            continue
        if key == "depth.edge_band_max_rel" and measured.get("pixels.triangle_level") == 0:
            continue
        if key not in measured:
            failures.append(f"{key}: not measured (known: {', '.join(sorted(measured))})")
            continue
        status, reason = criterion.judge(measured[key])
        if status != "pass":
            failures.append(f"{key} = {measured[key]:.6g} (criterion {criterion.text()}): "
                            f"{reason}")
    return failures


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


def die_with_parent() -> None:
    """Ask Linux to kill this process when its parent dies (prctl PR_SET_PDEATHSIG, SIGKILL).

    Called first thing in a worker process (an oracle render here, a case in the runner), so
    that a killed run leaves no orphan holding a GL context; elsewhere than Linux it does
    nothing, and the timeout still holds.

    >>> die_with_parent()            # in this process too: it returns, and does nothing visible
    """
    try:
        import ctypes
        import signal
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, int(signal.SIGKILL), 0, 0, 0)          # 1 = PR_SET_PDEATHSIG
    except (OSError, AttributeError):                         # not Linux: the timeout still holds
        pass


def _oracle_worker(name: str, scene: Scene, flat: tuple, connection):
    """In the worker: the oracle's render of ``scene``, or why not, sent as (kind, value)."""
    die_with_parent()
    try:
        scene = rebuild_tree(scene, flat)
        from oracles import NotSupported, get_oracle
        from oracles.base import SceneOracle
        # A 3D oracle's name: the callers send only those (a 2D one fails at .render, below).
        oracle = cast(SceneOracle, get_oracle(name))
        ok, why = oracle.available()
        if not ok:
            connection.send(("unavailable", why))
            return
        try:
            connection.send(("ok", oracle.render(scene)))
        except NotSupported as exc:
            connection.send(("not-supported", str(exc)))
    except BaseException as exc:    # anything the renderer raises ends as one line
        connection.send(("error", f"render failed: {type(exc).__name__}: {exc}"))
    finally:
        connection.close()


def render_in_worker(name: str, scene: Scene, timeout: float) -> tuple[str, Any]:
    """The oracle ``name``'s render of ``scene`` in a worker process, within ``timeout`` s.

    Returns ``("ok", RenderResult)``, or ``(kind, message)`` with kind one of "unavailable",
    "not-supported", "error" (an exception, a crash, or no result within the timeout). The worker
    is a new interpreter (the tree is sent flat: pickling a 10,000-deep tree would exceed
    pickle's recursion), killed when the time is up, and dies with its parent.
    """
    import multiprocessing
    # spawn, not fork: a parent that already holds a GL context (llvmpipe's threads) would
    # leave the forked child waiting on a lock no thread will release.
    context = multiprocessing.get_context("spawn")
    receiver, sender = context.Pipe(duplex=False)
    bare = dataclasses.replace(scene, root=Node("<root>"))
    worker = context.Process(target=_oracle_worker, args=(name, bare, flat_tree(scene), sender),
                             daemon=True)
    worker.start()
    sender.close()
    try:
        if not receiver.poll(timeout):
            return "error", f"no render within --timeout {timeout:g} s (the worker was stopped)"
        try:
            return receiver.recv()
        except (EOFError, OSError):
            worker.join(5)
            return "error", f"the worker crashed (exit status {worker.exitcode})"
        except Exception as exc:   # a result that cannot be unpickled
            return "error", f"unreadable result ({type(exc).__name__}: {exc})"
    finally:
        receiver.close()
        if worker.is_alive():
            worker.kill()
        worker.join(5)


def compare_renders(reference: RenderResult, oracle: RenderResult,
                    unlit_reference: RenderResult | None = None) -> dict[str, float]:
    """Silhouette, ids, depth and (unlit) colour metrics of an oracle render against the
    reference, all over one classification of the pixels (:mod:`conformance.pixel_classes`).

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
    :data:`conformance.images.DIFFERENCE_SCALE` with its colour bar; ``coverage`` is grey where
    both cover, red the reference only, cyan the oracle only, yellow a different instance;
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
