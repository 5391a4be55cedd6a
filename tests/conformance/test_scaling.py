"""The Z-buffer scaling section of the report: curves from the newest saved benchmark run."""
import json
import os

from conformance.reporting.scaling import scaling_points, scaling_section


def _bench(faces, size, side, median, series):
    return {"group": f"zbuffer-scaling-{faces}-{size}", "stats": {"median": median},
            "extra_info": {"side": side, "faces": faces, "pixels": size * size,
                           "series": series}}


RUN = {"benchmarks": [_bench(1280, 512, "reference", 0.02, ["triangles"]),
                      _bench(1280, 512, "oracle:pyrender", 0.1, ["triangles"]),
                      _bench(20480, 512, "reference", 0.05, ["triangles", "pixels"]),
                      _bench(20480, 512, "oracle:pyrender", 0.15, ["triangles", "pixels"]),
                      _bench(20480, 1024, "reference", 0.1, ["pixels"]),
                      {"group": "lines-batch", "stats": {"median": 1.0},
                       "extra_info": {"side": "reference"}}],
       "ratios": [{"group": "zbuffer-scaling-1280-512", "oracle": "pyrender", "ratio": 0.2,
                   "ratio_min": 0.21}]}


def test_scaling_points_series_and_sides():
    points = scaling_points(RUN)
    assert points["triangles"] == {"reference": [(1280.0, 0.02), (20480.0, 0.05)],
                                   "pyrender": [(1280.0, 0.1), (20480.0, 0.15)]}
    assert points["pixels"] == {"reference": [(262144.0, 0.05), (1048576.0, 0.1)],
                                "pyrender": [(262144.0, 0.15)]}


def test_scaling_section_draws_both_curves_from_the_newest_run(tmp_path):
    old = tmp_path / "old.json"
    old.write_text(json.dumps({"benchmarks": [RUN["benchmarks"][0]]}))
    os.utime(old, (1e9, 1e9))                                      # written long ago
    (tmp_path / "broken.json").write_text("{not json")
    newest = tmp_path / "machine" / "0002.json"
    newest.parent.mkdir()
    newest.write_text(json.dumps(RUN))
    html = scaling_section(tmp_path)
    assert html.count("<svg") == 2 and "0002.json" in html
    assert "pyrender" in html and "reference" in html and "<td>0.20</td>" in html


def test_scaling_section_empty_without_points(tmp_path):
    (tmp_path / "other.json").write_text(json.dumps({"benchmarks": [RUN["benchmarks"][-1]]}))
    assert scaling_section(tmp_path) == ""
