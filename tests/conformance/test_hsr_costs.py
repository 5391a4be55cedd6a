"""HSR-09 plumbing: the scene family, the exponent fit, the saved data and the report's chart."""
import json

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from conformance.reporting import charts, hsr_costs
from conformance.reporting.report import write_report
from reference_impl.visibility.algorithms import compare_buffers
from reference_impl.visibility.zbuffer import zbuffer


def test_random_triangles_seeded_and_counter_clockwise():
    first, second = hsr_costs.random_triangles(50, 32), hsr_costs.random_triangles(50, 32)
    np.testing.assert_array_equal(first[0], second[0])
    u, v = first[0][:, 1] - first[0][:, 0], first[0][:, 2] - first[0][:, 0]
    assert np.all(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0] > 0)
    assert np.all((first[1] > 1 / 6.1) & (first[1] < 1 / 1.9))


@pytest.mark.parametrize("count", [100, 2500])
def test_random_triangles_depth_complexity_constant(count):
    screen, *_ = hsr_costs.random_triangles(count, 64)
    u, v = screen[:, 1] - screen[:, 0], screen[:, 2] - screen[:, 0]
    area = 0.5 * np.abs(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]).sum()
    assert area / 64 ** 2 == pytest.approx(hsr_costs.DEPTH_COMPLEXITY, rel=0.1)


@pytest.mark.parametrize("name", ["painter", "warnock", "watkins", "bsp", "raycast"])
def test_stage_like_zbuffer_on_the_family(name):
    args = hsr_costs.random_triangles(100, 32)
    assert compare_buffers(hsr_costs.stage(name)(*args), zbuffer(*args))["mismatch"] == 0


def test_fit_exponent_literal():
    assert hsr_costs.fit_exponent([100, 2500, 60000], [1, 625, 360000]) == pytest.approx(2.0)
    assert np.isnan(hsr_costs.fit_exponent([100], [1.0]))


@given(st.floats(-2, 3), st.floats(1e-6, 1e3))
def test_fit_exponent_recovers_power_laws(k, c):
    counts = [100, 2500, 60000]
    assert hsr_costs.fit_exponent(counts, [c * n ** k for n in counts]) == pytest.approx(
        k, abs=1e-9)


def _points():
    return [{"algorithm": name, "polygons": n, "seconds": s * n ** k, "peak_bytes": 2 ** 20 * n}
            for name, s, k in (("painter", 1e-4, 1.5), ("zbuffer", 1e-2, 0.1))
            for n in (100, 2500)]


def test_save_load_summary(tmp_path):
    data = hsr_costs.save(_points(), tmp_path / "hsr_costs.json",
                          [{"algorithm": "bsp", "polygons": 60000, "reason": "over budget"}])
    assert hsr_costs.load(tmp_path / "hsr_costs.json") == json.loads(json.dumps(data))
    assert data["summary"]["painter"]["time_exponent"] == pytest.approx(1.5)
    assert data["summary"]["zbuffer"]["memory_exponent"] == pytest.approx(1.0)
    assert hsr_costs.load(tmp_path / "absent.json") is None


def test_write_report_draws_hsr_costs_when_saved(tmp_path):
    results = {"schema": 1, "run": {}, "cases": []}
    index = write_report(results, tmp_path)
    assert "<svg" not in index.read_text()
    hsr_costs.save(_points(), tmp_path / hsr_costs.FILE_NAME,
                   [{"algorithm": "bsp", "polygons": 60000, "reason": "over budget"}])
    text = write_report(results, tmp_path).read_text()
    assert text.count("<svg") == 2 and "not a conformance case" in text
    assert "1.50" in text and "bsp at 60,000 polygons: over budget" in text
    assert text.rstrip().endswith("</html>")


def test_log_log_chart_slope_is_exponent():
    # y = n^1.5 from 10 to 1000: x spans 2 decades, y 3 decades (1e1.5 .. 1e4.5 -> 1e1..1e5).
    svg = charts.log_log_chart({"a": [(10, 10 ** 1.5), (1000, 10 ** 4.5)]}, "t", "n", "s",
                               width=620, height=360)
    (x0, y0), (x1, y1) = [tuple(map(float, p.split(","))) for p in
                          svg.split('<polyline points="')[1].split('"')[0].split()]
    plot_w = 620 - charts.MARGIN["left"] - charts.MARGIN["right"]
    plot_h = 360 - charts.MARGIN["top"] - charts.MARGIN["bottom"]
    decades_x = (x1 - x0) / plot_w * 2          # x ticks 10 .. 1000
    decades_y = (y0 - y1) / plot_h * 4          # y ticks 10 .. 1e5
    assert decades_y / decades_x == pytest.approx(1.5, abs=0.01)


def test_log_log_chart_drops_non_positive_points():
    svg = charts.log_log_chart({"a": [(10, 0.0), (100, 1.0)], "b": []}, "t", "n", "s")
    assert svg.count("<circle") == 1 and svg.count("<polyline") == 1 and ">b<" in svg


def test_log_log_chart_escapes_labels():
    svg = charts.log_log_chart({"<x>": [(1, 1)]}, "a & b", "n", "s")
    assert "&lt;x&gt;" in svg and "a &amp; b" in svg and "<x>" not in svg
