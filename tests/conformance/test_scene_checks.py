"""One judge: the checks of a scene from its content, shared by the run, compare and the plugin."""
from __future__ import annotations

import dataclasses
import shutil

import pytest

from conformance import scene_renders, scenes
from conformance.cases.pipeline_vtk import FLAT_CASES
from conformance.judging.compare import judge, measure
from conformance.judging.criteria import AtMost, KnownDivergence, PredictedDivergence
from conformance.judging.measurement import Measurement
from conformance.judging.scene_checks import (
    EDGE_BAND_DEPTH,
    FINITE_VIEWER,
    GOURAUD,
    PER_FRAGMENT,
    checks_for,
    geometry_checks,
    measured_divergence,
    scene_digest,
    vtk_divergences,
)
from conformance.judging.verdict import judge_checks
from conformance.registry import all_cases
from reference_impl.framebuffer import RenderResult
from reference_impl.pipeline import render
from reference_impl.scene.loader import load_scene


def _run_case(algorithm: str, scene: str):
    found, = [c for c in all_cases()
              if c.algorithm == algorithm and c.oracle == "vtk" and c.scene == scene
              and isinstance(c.criterion, KnownDivergence)]
    return found


def test_checks_for_lit_gouraud_vtk_is_the_run_shade_02_case():
    colour = checks_for(scenes.scene("lit_gouraud"), "vtk")[-1]
    run = _run_case("SHADE-02", "lit_gouraud")
    assert (colour.metric, colour.criterion, colour.expect) == \
        (run.metric, run.criterion, run.expect)
    assert colour.criterion.low == pytest.approx(115.831) and colour.criterion.reason == GOURAUD


@pytest.mark.parametrize("algorithm, scene, reason", [("SHADE-01", "lit_point", PER_FRAGMENT),
                                                      ("LIGHT-05", "lit_specular",
                                                       FINITE_VIEWER)])
def test_checks_for_every_vtk_divergence_is_its_run_case(algorithm, scene, reason):
    colour = checks_for(scenes.scene(scene), "vtk")[-1]
    assert colour.criterion == _run_case(algorithm, scene).criterion
    assert vtk_divergences(scenes.scene(scene)) == (reason,)


@pytest.mark.parametrize("scene", sorted({row[1] for row in FLAT_CASES}))
def test_vtk_divergences_none_where_the_run_judges_one_step(scene):
    # The run judges these scenes' flat render within one step of VTK: compare must too.
    assert vtk_divergences(scenes.scene(scene)) == ()
    assert checks_for(scenes.scene(scene), "vtk")[-1].criterion == AtMost(1.0)


def test_measured_divergence_by_content_not_by_file_name(tmp_path):
    copy = tmp_path / "my_ball.toml"
    shutil.copy(scenes.scene_path("lit_gouraud"), copy)
    assert measured_divergence(load_scene(copy)) == (116.831, 4.151)
    changed = tmp_path / "my_brighter_ball.toml"
    changed.write_text(copy.read_text().replace("intensity = 1.0\n\n[[lights]]",
                                                "intensity = 0.9\n\n[[lights]]", 1))
    scene = load_scene(changed)
    assert scene_digest(scene) != scene_digest(load_scene(copy))
    assert measured_divergence(scene) is None
    colour = checks_for(scene, "vtk")[-1]
    assert isinstance(colour.criterion, PredictedDivergence)
    assert dict(colour.expect) == {"per_pixel.max_abs_255": AtMost(1.0)}


def test_checks_for_pyrender_textured_scene_allows_two_steps():
    bound = {c.name: c.criterion for c in checks_for(scenes.scene("gl_texture_bilinear"),
                                                     "pyrender")}["colour_max_abs"]
    assert bound == AtMost(2.0 / 255)


def test_judge_checks_predicted_band_fails_a_renderer_off_the_model():
    # The band follows the prediction; the renderer must still agree with the model per pixel.
    checks = checks_for(load_scene(scenes.scene_path("cube")), "vtk")
    base = {"silhouette.mismatch_outside_edge": 0, "silhouette.band_against_geometry": 0,
            "ids.mismatch_unexplained": 0, "depth.max_rel": 1e-6, "depth.edge_band_max_rel": 0.0,
            "per_pixel.predicted_divergence_255": 16.2, "flat.max_abs_255": 16.5}
    agreeing = judge_checks(checks, Measurement({**base, "per_pixel.max_abs_255": 0.5}))
    assert agreeing.status == "known-divergence"
    assert "bound [15.2, 17.2], predicted" in agreeing.verdicts[-1][1].reason
    off = judge_checks(checks, Measurement({**base, "per_pixel.max_abs_255": 3.0}))
    assert off.status == "fail" and off.failures()[0].startswith("colour: flat.max_abs_255")
    outside = judge_checks(checks, Measurement({**base, "per_pixel.max_abs_255": 0.5,
                                                "flat.max_abs_255": 19.0}))
    assert outside.status == "fail"


def test_judge_a_planted_depth_error_fails_and_the_same_render_passes():
    scene = scenes.scene("icosphere")
    reference = render(scene)
    same = judge(scene, "pyrender", measure(scene, "pyrender", reference, reference, reference))
    assert same.status == "pass"
    far = dataclasses.replace(reference, depth=reference.depth * 1.01)
    planted = judge(scene, "pyrender", measure(scene, "pyrender", reference, far, reference))
    assert planted.status == "fail"
    assert [line.split(":")[0] for line in planted.failures()] == ["depth"]


def test_geometry_checks_edge_band_depth_is_every_3d_case_s():
    # The run's depth cases and compare's depth check bound the edge band alike, at the
    # oracle's depth bound.
    for oracle in ("pyrender", "vtk", "opengl", "mitsuba"):
        depth = {c.name: c for c in geometry_checks(oracle)}["depth"]
        assert dict(depth.expect)[EDGE_BAND_DEPTH] == depth.criterion
    depth_cases = [c for c in all_cases()
                   if c.algorithm == "HSR-07" and c.metric == "depth.max_rel"]
    assert depth_cases and all(EDGE_BAND_DEPTH in dict(c.expect) for c in depth_cases)


def test_judge_edge_band_judged_at_the_triangle_level_only():
    scene = scenes.scene("icosphere")
    reference = render(scene)
    # Without triangle ids: the instance level, the band's depth (NaN) not judged.
    bare = RenderResult(reference.color, reference.depth, reference.ids)
    measured = measure(scene, "pyrender", reference, bare, reference)
    assert measured.value("pixels.triangle_level") == 0
    judged = judge(scene, "pyrender", measured)
    assert judged.status == "pass"
    depth = [verdict for check, verdict in judged.verdicts if check.name == "depth"][0]
    assert EDGE_BAND_DEPTH not in [c["metric"] for c in depth.conditions]
    # With them, an unmeasured band (NaN) fails the depth check.
    unmeasured = Measurement({**measure(scene, "pyrender", reference, reference,
                                        reference).metrics, EDGE_BAND_DEPTH: float("nan")})
    failed = judge(scene, "pyrender", unmeasured)
    assert failed.status == "fail" and failed.failures()[0].startswith("depth:")


def test_checks_for_opengl_blending_is_the_run_light_08_bound():
    # Transparent panes: GL's 8-bit blending judged per pixel against the rounding of its
    # layers, as the run's LIGHT-08 case; an opaque scene: one step.
    run, = [c for c in all_cases() if c.algorithm == "LIGHT-08" and c.oracle == "opengl"]
    colour = checks_for(scenes.scene("gl_transparency"), "opengl")[-1]
    assert (colour.metric, colour.criterion) == (run.metric, run.criterion)
    assert checks_for(scenes.scene("gl_emission"), "opengl")[-1].metric == "lit.max_abs_255"


def test_compare_opengl_transparency_measures_the_excess_and_fails_a_wrong_blend(opengl_oracle):
    scene = scenes.scene("gl_transparency")
    reference = scene_renders.reference_render("gl_transparency")
    theirs = opengl_oracle.render(scene)
    judged = judge(scene, "opengl", measure(scene, "opengl", reference, theirs))
    assert judged.status == "pass"
    # GL's colours 10 % darker: far past the rounding bound of any number of layers.
    darker = dataclasses.replace(theirs, color=(theirs.color * 0.9).astype(theirs.color.dtype))
    assert judge(scene, "opengl", measure(scene, "opengl", reference, darker)).status == "fail"


def test_checks_for_mitsuba_judges_no_colour_where_panes_blend():
    # Its adapter paints the first hit's base colour: nothing blends, so no colour check.
    assert [c.name for c in checks_for(scenes.scene("gl_transparency"), "mitsuba")] == \
        ["coverage", "ids", "depth"]
    assert checks_for(scenes.scene("cube"), "mitsuba")[-1].metric == "color.ssim"
