"""FLIP beside SSIM: color.flip_mean and its error map, judged by no criterion, and the
metrics that judge nothing left out where no report is made (metrics.judged_only)."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from conformance.judging import metrics
from conformance.judging.compare import compare_renders, comparison_images
from conformance.judging.metrics import REPORTED_ONLY, judged_only
from conformance.judging.scene_checks import checks_for
from conformance.registry import all_cases
from conformance.reporting.images import BAR_ROWS
from conformance.reporting.report import write_report
from conformance.running.execution import write_images
from conformance.scenes import scene_path
from reference_impl.pipeline import render
from reference_impl.scene.loader import load_scene

pytest.importorskip("flip_evaluator", reason="flip-evaluator (the report extra) is not installed")


def test_flip_identical_images_is_zero_everywhere():
    image = np.random.default_rng(3).random((12, 20, 3))
    mean, error = metrics.flip(image, image)
    assert mean == 0.0 and error.shape == (12, 20) and not error.any()


def test_flip_grows_with_a_uniform_difference():
    grey = np.full((24, 24, 3), 0.4)
    means = [metrics.flip(grey, grey + step)[0] for step in (0.01, 0.05, 0.2, 0.6)]
    assert means == sorted(means) and 0 < means[0] and means[-1] <= 1


def test_flip_black_against_white_is_near_its_maximum():
    assert metrics.flip(np.zeros((16, 16, 3)), np.ones((16, 16, 3)))[0] > 0.9


@pytest.fixture(scope="module")
def triangle():
    reference = render(load_scene(scene_path("triangle")))
    darker = dataclasses.replace(reference, color=reference.color * 0.8)
    return reference, darker


def test_compare_renders_flip_mean_zero_for_the_same_render(triangle):
    reference, _ = triangle
    assert compare_renders(reference, reference)["color.flip_mean"] == 0.0


def test_compare_renders_flip_mean_seen_and_no_criterion_uses_it(triangle):
    reference, darker = triangle
    measured = compare_renders(reference, darker)
    assert measured["color.flip_mean"] > 0.01
    scene = load_scene(scene_path("triangle"))
    for oracle in (None, "pyrender", "vtk", "opengl", "mitsuba"):
        judged = {check.metric for check in checks_for(scene, oracle)}
        judged |= {key for check in checks_for(scene, oracle) for key, _ in check.expect}
        assert "color.flip_mean" not in judged


def test_comparison_images_flip_map_has_its_bar(triangle, tmp_path):
    reference, darker = triangle
    flip = comparison_images(reference, darker)["flip"]
    height, width = reference.depth.shape
    assert flip.shape == (height + 1 + BAR_ROWS, width, 3)
    assert flip[:height].max() > 0 and flip.min() >= 0 and flip.max() <= 1
    # the case page shows it with its parameters stated
    paths = write_images({"flip": flip}, tmp_path / "images" / "k", "images/k")
    record = {"key": "k", "algorithm": "HSR-07", "scene": "triangle", "oracle": "vtk",
              "metric": "color.ssim", "value": 1.0, "threshold": 0.99,
              "criterion": {"kind": "at_least", "bound": 0.99, "text": ">= 0.99"},
              "status": "pass", "reason": "", "description": "", "metrics": {},
              "details": {}, "images": paths, "seconds": 0.1}
    results = {"schema": 1, "run": {"commit": "abc", "date": "2026-12-16", "duration_s": 1,
                                    "machine": {}, "oracles": {}}, "cases": [record]}
    write_report(results, tmp_path)
    page = next((tmp_path / "cases").glob("*.html")).read_text()
    assert "67 pixels per degree" in page and "images/k/flip.png" in page


def test_judged_only_leaves_out_exactly_the_reported_metrics(triangle):
    reference, darker = triangle
    measured = compare_renders(reference, darker)
    with judged_only():
        judged = compare_renders(reference, darker)
    assert set(measured) - set(judged) == set(REPORTED_ONLY)
    assert all(judged[key] == measured[key] for key in judged)


def test_reported_only_metrics_judged_by_no_case():
    for declared in all_cases():
        named = {declared.metric} | {key for key, _ in declared.expect}
        assert not named & set(REPORTED_ONLY), declared.key
