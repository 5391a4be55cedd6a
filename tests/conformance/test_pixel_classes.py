"""The classification of differing pixels by the geometry (conformance.judging.pixel_classes) and
the comparison read off it: literal renders of two triangles, then pyvista's airplane, whose one
failing depth pixel against pyrender is a triangle of the same mesh winning in the edge band."""
from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from conformance.judging import pixel_classes
from conformance.judging.compare import compare_renders, judge, unlit, visibility_level
from conformance.judging.measurement import Measurement
from conformance.judging.statuses import FAIL
from reference_impl.framebuffer import RenderResult
from reference_impl.pipeline import render
from reference_impl.scene.mesh_files import read_mesh
from reference_impl.scene.model import Camera, Light, Material, Mesh, Node, Scene


def _failed(scene: Scene, measured: dict) -> set[str]:
    """The metrics (a check's own or a condition's) that the one judge fails on ``measured``
    (from compare_renders) for ``scene``, a renderer unknown here (``conformance compare``'s
    geometry of a depth buffer and colour SSIM)."""
    failed = set()
    for check, verdict in judge(scene, None, Measurement(measured)).verdicts:
        if check.criterion.judge(verdict.value)[0] == FAIL:
            failed.add(check.metric)
        failed.update(c["metric"] for c in verdict.conditions if c["status"] == FAIL)
    return failed


def _square(size: int = 8, depth: float = 5.0) -> Scene:
    """A square of two triangles (faces 0 and 1) filling most of a size x size orthographic
    view; their shared edge is the diagonal from the bottom left to the top right corner."""
    vertices = np.array([[-0.9, -0.9, 0], [0.9, -0.9, 0], [0.9, 0.9, 0], [-0.9, 0.9, 0]])
    return Scene(size, size, Camera("orthographic", (0.0, 0.0, depth), (0.0, 0.0, 0.0), near=1.0,
                                    far=10.0, ymag=1.0),
                 Node("<root>", children=[Node("square", mesh="square", shading="unlit")]),
                 {"square": Mesh("square", vertices, np.array([[0, 1, 2], [0, 2, 3]]))},
                 {"default": Material()}, name="square")


def _copy(result: RenderResult, **changes) -> RenderResult:
    """A render with the same arrays (copied) except ``changes``; no triangle tables (an oracle's
    render has none)."""
    fields = {"color": result.color.copy(), "depth": result.depth.copy(),
              "ids": result.ids.copy(), "triangle_ids": result.triangle_ids.copy()}
    fields.update(changes)
    return RenderResult(**fields)


def test_classify_identical_renders_all_same():
    mine = render(_square())
    classes = pixel_classes.classify(mine, _copy(mine))
    assert classes.level == "triangle" and classes.same.all()
    assert classes.counts()["pixels.differing"] == 0


def test_classify_other_triangle_on_the_shared_edge_is_edge_band():
    mine = render(_square())
    # Pixel (4, 3): centre (3.5, 4.5), on the line y = 8 - x, the shared diagonal: its distance
    # to that edge is 0, whichever triangle the top-left rule gave it.
    theirs = mine.triangle_ids.copy()
    assert theirs[4, 3] >= 0
    theirs[4, 3] = 1 - theirs[4, 3]
    classes = pixel_classes.classify(mine, _copy(mine, triangle_ids=theirs))
    assert classes.edge_band[4, 3] and classes.counts()["pixels.edge_band"] == 1
    assert classes.counts()["pixels.unexplained"] == 0


def test_classify_other_triangle_away_from_edges_is_unexplained():
    mine = render(_square())
    theirs = mine.triangle_ids.copy()
    # Pixel (2, 2): centre (2.5, 2.5), 2.1 px from the diagonal and from the square's border.
    theirs[2, 2] = 1 - theirs[2, 2]
    classes = pixel_classes.classify(mine, _copy(mine, triangle_ids=theirs))
    assert classes.unexplained[2, 2] and classes.counts()["pixels.unexplained"] == 1
    measured = compare_renders(mine, _copy(mine, triangle_ids=theirs))
    assert measured["ids.triangle_mismatch"] == 1 and measured["ids.mismatch_unexplained"] == 1
    assert measured["ids.mismatch"] == 0            # the instance is the same


def test_classify_instance_level_without_triangle_ids_names_it():
    mine = render(_square())
    theirs = RenderResult(mine.color, mine.depth, mine.ids)
    classes = pixel_classes.classify(mine, theirs)
    assert classes.level == "instance" and "oracle's render has no triangle ids" in \
        classes.level_reason
    assert visibility_level(mine, theirs).startswith("instance (")
    measured = compare_renders(mine, theirs)
    assert measured["pixels.triangle_level"] == 0
    assert np.isnan(measured["depth.edge_band_max_rel"])
    assert _failed(_square(), measured) == set()     # the band's depth is not judged there
    judged = judge(_square(), None, Measurement(measured))
    depth = [check for check, _ in judged.verdicts if check.name == "depth"][0]
    assert "depth.edge_band_max_rel" not in dict(depth.expect)


def test_classify_depth_tie_where_both_triangles_cover_the_centre():
    # Two instances of the square in one plane: the reference's strict depth test gives every
    # pixel to the first drawn (instance 0); an oracle giving them to instance 1 breaks the tie
    # the other way, and the geometry says both cover each centre at one depth.
    scene = _square()
    scene.root.children.append(Node("copy", mesh="square", shading="unlit"))
    mine = render(scene)
    assert set(np.unique(mine.ids).tolist()) == {0}          # (the square covers every centre)
    covered = mine.ids >= 0
    theirs = _copy(mine, ids=np.where(covered, 1, -1).astype(np.int32))
    classes = pixel_classes.classify(mine, theirs)
    counts = classes.counts()
    assert counts["pixels.unexplained"] == 0 and counts["pixels.depth_tie"] > 0
    assert counts["pixels.depth_tie"] + counts["pixels.edge_band"] == covered.sum()
    # The same, 1 % deeper: no longer a tie.
    deeper = _copy(mine, ids=theirs.ids, depth=(mine.depth * np.float32(1.01)))
    assert pixel_classes.classify(mine, deeper).counts()["pixels.depth_tie"] == 0


def test_classify_relabelled_triangle_that_does_not_cover_the_centre_is_unexplained():
    mine = render(_square())
    # Face 0 holds the centres with x + y > 8, face 1 those with x + y < 8, both at depth 5.
    # Pixel (2, 6): centre (6.5, 2.5), 0.71 px inside face 0 (outside the band), with face 1
    # at (1, 5) beside it: shown as face 1 at the same depth, it is still a triangle that does
    # not reach the centre.
    theirs = mine.triangle_ids.copy()
    assert theirs[2, 6] == 0 and theirs[1, 5] == 1
    theirs[2, 6] = 1
    classes = pixel_classes.classify(mine, _copy(mine, triangle_ids=theirs))
    assert classes.unexplained[2, 6] and classes.counts()["pixels.depth_tie"] == 0


def test_edge_band_depth_bounds_the_band():
    mine = render(_square())
    theirs = mine.triangle_ids.copy()
    theirs[4, 3] = 1 - theirs[4, 3]         # in the band (above); both faces at depth 5
    right = _copy(mine, triangle_ids=theirs)
    classes = pixel_classes.classify(mine, right)
    assert pixel_classes.edge_band_depth(mine, right, classes) == {
        "depth.edge_band_pixels": 1, "depth.edge_band_max_rel": 0.0}
    depth = mine.depth.copy()
    depth[4, 3] *= 1.01                     # the other triangle, but not at its own depth
    wrong = _copy(mine, triangle_ids=theirs, depth=depth)
    measured = compare_renders(mine, wrong)
    assert measured["pixels.edge_band"] == 1
    assert measured["depth.edge_band_max_rel"] == pytest.approx(0.01, rel=1e-5)   # float32
    assert _failed(_square(), measured) == {"depth.edge_band_max_rel"}


# pyvista's airplane (2,452 triangles), the issue's first viewpoint: camera at the bounds'
# centre + 1.3 x diagonal x normalise(0.6, 0.9, 1.4), looking at the centre, flat shading,
# 256 x 256 px. Against pyrender one pixel, (67, 129), showed triangle 775 where the reference
# shows 303 (its centre 0.00045 px from an edge), 9 units deeper (0.37 % of the depth), which
# depth.max_rel failed at the instance level.
AIRPLANE_PIXEL = (67, 129)


def airplane_scene(size: int = 256) -> Scene:
    import pyvista
    vertices, faces = read_mesh(Path(pyvista.__file__).parent / "examples" / "airplane.ply")
    low, high = vertices.min(axis=0), vertices.max(axis=0)
    centre, diagonal = (low + high) / 2, float(np.linalg.norm(high - low))
    direction = np.array([0.6, 0.9, 1.4]) / np.linalg.norm([0.6, 0.9, 1.4])
    camera = Camera("perspective", tuple(centre + 1.3 * diagonal * direction), tuple(centre),
                    near=0.01 * diagonal, far=10 * diagonal)
    return Scene(size, size, camera,
                 Node("<root>", children=[Node("airplane", mesh="airplane", shading="flat")]),
                 {"airplane": Mesh("airplane", vertices, faces)}, {"default": Material()},
                 [Light("directional", direction=(-0.3, -1.0, -0.5))], name="airplane")


@pytest.fixture(scope="module")
def airplane(pyrender_oracle):
    scene = airplane_scene()
    return render(scene), render(unlit(scene)), pyrender_oracle.render(scene)


def test_compare_renders_airplane_pixel_is_edge_band_at_triangle_level(airplane):
    reference, unlit_reference, theirs = airplane
    row, col = AIRPLANE_PIXEL
    assert reference.ids[row, col] == theirs.ids[row, col] == 0
    assert reference.triangle_ids[row, col] != theirs.triangle_ids[row, col]
    assert abs(theirs.depth[row, col] / reference.depth[row, col] - 1) > 1e-3
    classes = pixel_classes.classify(reference, theirs)
    assert classes.level == "triangle" and classes.edge_band[row, col]
    measured = compare_renders(reference, theirs, unlit_reference)
    assert measured["pixels.unexplained"] == 0 and measured["ids.mismatch_unexplained"] == 0
    assert measured["ids.triangle_mismatch"] >= 1 and measured["pixels.edge_band"] >= 1
    # Bounded: the oracle's depth at the band's pixels is its own triangle's (measured 8.3e-6).
    assert measured["depth.edge_band_max_rel"] <= 1e-4
    assert _failed(airplane_scene(), measured) == set()
    # The same render judged by instance alone (no triangle ids) fails depth, as it did.
    by_instance = compare_renders(reference, RenderResult(theirs.color, theirs.depth, theirs.ids),
                                  unlit_reference)
    assert by_instance["depth.max_rel"] > 1e-3
    assert "depth.max_rel" in _failed(airplane_scene(), by_instance)


def test_compare_renders_airplane_one_triangle_deeper_by_one_percent_fails(airplane):
    reference, unlit_reference, theirs = airplane
    row, col = AIRPLANE_PIXEL
    for face in (int(theirs.triangle_ids[row, col]),                  # the band's triangle
                 int(np.bincount(theirs.triangle_ids[theirs.ids >= 0]).argmax())):  # the largest
        planted = theirs.triangle_ids == face
        depth = np.where(planted, theirs.depth * np.float32(1.01), theirs.depth)
        wrong = dataclasses.replace(theirs, depth=depth.astype(np.float32))
        measured = compare_renders(reference, wrong, unlit_reference)
        failures = _failed(airplane_scene(), measured)
        assert failures & {"depth.max_rel", "depth.edge_band_max_rel"}, (face, failures)
        assert measured["depth.max_rel"] == pytest.approx(0.01, rel=1e-3) or \
            measured["depth.edge_band_max_rel"] == pytest.approx(0.01, rel=1e-2)
    # Only the band's one pixel 1 % deeper: the band's own bound catches it.
    depth = theirs.depth.copy()
    depth[row, col] *= np.float32(1.01)
    measured = compare_renders(reference, dataclasses.replace(theirs, depth=depth),
                               unlit_reference)
    assert measured["depth.max_rel"] <= 1e-4
    assert measured["depth.edge_band_max_rel"] == pytest.approx(0.01, rel=1e-2)
    assert _failed(airplane_scene(), measured) == {"depth.edge_band_max_rel"}


def test_disagreements_airplane_the_three_mesa_renderers_against_the_reference_and_mitsuba(
        airplane, vtk_oracle, opengl_oracle, mitsuba_oracle):
    from conformance.judging import triangulation
    reference, _, theirs = airplane
    scene = airplane_scene()
    renders = {"reference": reference, "mitsuba": mitsuba_oracle.render(scene),
               "pyrender": theirs, "vtk": vtk_oracle.render(scene),
               "opengl": opengl_oracle.render(scene)}
    assert triangulation.camps(renders, *AIRPLANE_PIXEL) == [("reference", "mitsuba"),
                                                            ("pyrender", "vtk", "opengl")]
    split = triangulation.disagreements(renders)
    mesa = (("reference", "mitsuba"), ("pyrender", "vtk", "opengl"))
    assert split[mesa] >= 1 and split[mesa] == sum(split.values())   # measured: 7 pixels
    assert triangulation.describe(mesa, split[mesa]).startswith(
        "pyrender, vtk and opengl against reference and mitsuba")
    names, counts = triangulation.agreement_matrix(renders)
    mesa_rows = [names.index(n) for n in ("pyrender", "vtk", "opengl")]
    assert counts[names.index("reference"), names.index("mitsuba")] == 0
    assert all(counts[i, j] == 0 for i in mesa_rows for j in mesa_rows)
    assert all(counts[names.index("reference"), i] == split[mesa] for i in mesa_rows)
