"""The real-scene cases: every shipped mesh from every viewpoint against every 3D oracle, judged
by the checks of `conformance compare`; the lists of cases that wait, and a planted error."""
from __future__ import annotations

import dataclasses
import hashlib
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from conformance.cases import real_meshes
from conformance.judging.compare import judge, measure, unlit
from conformance.judging.measurement import Measurement
from conformance.judging.scene_checks import checks_for
from conformance.judging.verdict import judge_case
from conformance.mesh_scene import SHADINGS, shipped_meshes
from conformance.registry import all_cases
from reference_impl.pipeline import render

pytestmark = pytest.mark.skipif(not shipped_meshes(), reason="pyvista's meshes are not installed")
REAL = [c for c in all_cases() if c.measure is real_meshes.measure_real]


def test_real_meshes_every_mesh_viewpoint_and_oracle_has_its_checks():
    waiting = set(real_meshes.AWAITING_GRAZING_DEPTH)
    declared = {(c.name, c.oracle) for c in REAL}
    assert len(shipped_meshes()) >= 4 and real_meshes.VIEWPOINTS >= 8
    assert set(real_meshes.real_meshes()) == {*shipped_meshes(), "airplane_fine", "nut_fine"}
    seen = set()
    for mesh in real_meshes.real_meshes():
        assert len(real_meshes.views(mesh)) == (real_meshes.FINE_VIEWPOINTS if mesh.endswith(
            "_fine") else real_meshes.VIEWPOINTS)
        for view in real_meshes.views(mesh):
            scene = real_meshes.real_scene(mesh, view)
            for oracle in real_meshes.ORACLES:
                cases = real_meshes.case_checks(scene, oracle)
                # Declared from a scene made without reading the mesh: the same checks.
                assert real_meshes.case_checks(real_meshes.declared_scene(mesh, view),
                                               oracle) == cases, (mesh, view, oracle)
                # Every check of conformance compare is judged by one of the scene's cases.
                judged = {key for c in cases for key in (c.metric, *dict(c.expect))}
                assert {c.metric for c in checks_for(scene, oracle)} <= judged
                for check in cases:
                    key = (f"real_{real_meshes.scene_label(mesh, view)}_{check.name}", oracle)
                    assert (key in declared) != (key in waiting), key
                    seen.add(key)
    assert waiting and waiting <= seen and not waiting & declared
    assert declared <= seen


def test_case_checks_fail_where_any_check_of_the_scene_fails():
    # The joined geometry case judges coverage, ids and depth (edge band included) at once: a
    # measurement passing all passes it, and each one failing fails it, named in the reason.
    scene = real_meshes.real_scene("airplane", 0)
    geometry, colour = real_meshes.case_checks(scene, "vtk")
    passing = {"silhouette.mismatch_outside_edge": 0, "silhouette.band_against_geometry": 0,
               "ids.mismatch_unexplained": 0, "depth.max_rel": 1e-6,
               "depth.edge_band_max_rel": 1e-6}
    assert judge_case(geometry, Measurement(passing)).status == "pass"
    for key, wrong in (("silhouette.band_against_geometry", 1), ("ids.mismatch_unexplained", 2),
                       ("depth.max_rel", 2e-4), ("depth.edge_band_max_rel", 2e-4)):
        verdict = judge_case(geometry, Measurement({**passing, key: wrong}))
        assert verdict.status == "fail" and key in verdict.reason, key
    assert colour.metric == "flat.max_abs_255" and dict(colour.expect) == {}


def test_real_meshes_viewpoints_are_seeded_and_cycle_the_shading_models():
    assert real_meshes.viewpoints() == real_meshes.viewpoints()
    assert real_meshes.viewpoints()[0] == (0.6, 0.9, 1.4)
    shadings = [real_meshes.real_scene("sphere", view).root.children[0].shading
                for view in range(real_meshes.VIEWPOINTS)]
    assert shadings == [SHADINGS[view % 4] for view in range(real_meshes.VIEWPOINTS)]


def test_real_meshes_gouraud_against_vtk_is_a_predicted_divergence():
    declared, = [c for c in REAL if c.oracle == "vtk" and c.name == "real_nut_view1_gouraud_colour"]
    assert declared.algorithm == "SHADE-02"
    assert type(declared.criterion).__name__ == "PredictedDivergence"
    assert dict(declared.expect)["per_pixel.max_abs_255"].bound == 1.0


@pytest.mark.parametrize("oracle", real_meshes.ORACLES)
def test_real_meshes_judge_fails_one_pixel_planted_one_percent_deeper(oracle):
    # The reference's own render in the oracle's place (its unlit one for an oracle that
    # draws base colours) passes every check; one pixel of the airplane moved 1 % deeper (its
    # id unchanged, so its depth is compared) fails depth, and only depth.
    scene = real_meshes.real_scene("airplane", 0)
    reference, unlit_reference = render(scene), render(unlit(scene))
    colour = unlit_reference if oracle in real_meshes.UNLIT_ORACLES else None
    theirs = colour or reference
    assert judge(scene, oracle, measure(scene, oracle, reference, theirs, colour)).status \
        == "pass"
    rows, cols = np.nonzero(reference.coverage)
    depth = theirs.depth.copy()
    depth[rows[len(rows) // 2], cols[len(cols) // 2]] *= 1.01
    planted = dataclasses.replace(theirs, depth=depth)
    judged = judge(scene, oracle, measure(scene, oracle, reference, planted, colour))
    assert judged.status == "fail"
    assert [line.split(":")[0] for line in judged.failures()] == ["depth"]


@pytest.mark.parametrize("mesh", sorted(shipped_meshes()))
def test_real_scene_frames_the_whole_mesh_from_every_viewpoint(mesh):
    # The field of view frames the bounding sphere: the mesh never reaches the image's border,
    # and it fills a good part of the frame.
    for view in range(real_meshes.VIEWPOINTS):
        covered = render(real_meshes.real_scene(mesh, view)).coverage
        border = np.concatenate([covered[0], covered[-1], covered[:, 0], covered[:, -1]])
        assert covered.any() and not border.any(), (mesh, view)
        rows, cols = np.nonzero(covered)
        assert max(np.ptp(rows), np.ptp(cols)) > covered.shape[0] / 4, (mesh, view)


def test_real_meshes_fine_copies_are_the_same_surface_16_times_finer():
    from reference_impl.scene.mesh_files import read_mesh
    for name in real_meshes.FINE:
        coarse, coarse_faces = read_mesh(shipped_meshes()[name])
        fine, fine_faces = read_mesh(real_meshes.real_meshes()[f"{name}_fine"])
        assert len(fine_faces) == 16 * len(coarse_faces)
        # Midpoints only: the bounds, hence the framing, are the coarse mesh's.
        assert np.array_equal(fine.min(axis=0), coarse.min(axis=0))
        assert np.array_equal(fine.max(axis=0), coarse.max(axis=0))


def test_measure_real_images_made_when_written(tmp_path, pyrender_oracle):
    # The comparison's images are not made with the metrics, only when a record writes them.
    from conformance.running.execution import execute
    declared, = [c for c in REAL if c.oracle == "pyrender"
                 and c.name == "real_sphere_view0_flat_geometry"]
    measured = declared.run(pyrender_oracle)
    assert measured.images == {} and measured.later_images is not None
    record = execute(declared, pyrender_oracle, tmp_path / "images")
    assert record.status == "pass"
    assert {"reference", "oracle", "coverage", "depth_error_vs_threshold"} <= set(
        record.images)
    assert (tmp_path / "images" / declared.key / "coverage.png").is_file()


def test_declaring_the_cases_imports_no_trimesh_and_makes_no_fine_copy():
    # Every process that declares the cases (each pytest-xdist worker, each run's subprocess)
    # would otherwise pay trimesh's import and the fine copies' check.
    code = ("import sys; from conformance.cases import real_meshes; "
            "from conformance.registry import all_cases; all_cases(); "
            "print('trimesh' in sys.modules, real_meshes.real_meshes.cache_info().currsize)")
    shown = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                           check=True, cwd=Path(real_meshes.__file__).parents[2])
    assert shown.stdout.split() == ["False", "0"]


def test_fine_mesh_made_again_only_when_its_key_or_its_file_differs(tmp_path, monkeypatch):
    source = shipped_meshes()["nut"]
    made = real_meshes.fine_mesh(source, tmp_path)
    key = made.with_suffix(".key")
    good = made.read_bytes()
    assert good == real_meshes._subdivided_ply(source)
    assert json.loads(key.read_text())["subdivisions"] == real_meshes.SUBDIVISIONS

    def refused(source):
        raise AssertionError("made again")
    with monkeypatch.context() as patched:           # a matching key: nothing made
        patched.setattr(real_meshes, "_subdivided_ply", refused)
        assert real_meshes.fine_mesh(source, tmp_path) == made
    stale = {**json.loads(key.read_text()), "trimesh": "0.0.1"}
    for damage in (lambda: made.write_bytes(good[:-100]),           # truncated PLY
                   lambda: made.write_bytes(good.replace(b"vertex", b"vertax", 1)),
                   made.unlink,
                   lambda: key.write_bytes(b"\0" * 10),             # damaged key
                   key.unlink,
                   lambda: key.write_text(json.dumps(stale))):      # another trimesh
        damage()
        assert real_meshes.fine_mesh(source, tmp_path) == made
        assert made.read_bytes() == good
        assert json.loads(key.read_text())["ply_sha256"] == hashlib.sha256(
            good).hexdigest()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["nut_fine.key", "nut_fine.ply"]
