"""HSR-07's speed against size: the reference Z-buffer's and each renderer's time, as curves.

``tests/benchmarks/test_bench_zbuffer_scaling.py`` measures the reference (depth + ids + flat
shading) beside pyrender and VTK in one run, at growing triangle counts (512 x 512) and growing
images (20,480 triangles); each point records its ``faces``, ``pixels`` and the ``series`` it
belongs to. :func:`scaling_section` draws, from the newest saved run holding these points, one
log-log chart a series with a curve a side, and the table of ratios reference / renderer.
"""
from __future__ import annotations

import json
import pathlib

from markupsafe import Markup

from conformance.reporting.charts import log_log_chart
from conformance.reporting.templating import generated, macro

GROUP_PREFIX = "zbuffer-scaling-"
SERIES = {"triangles": ("faces", "triangles (512 x 512 pixels)"),
          "pixels": ("pixels", "pixels (20,480 triangles)")}


def scaling_points(run: dict) -> dict[str, dict[str, list[tuple[float, float]]]]:
    """Per series and side, the (size, median seconds) points of one pytest-benchmark run.

    >>> run = {"benchmarks": [{"group": "zbuffer-scaling-1280-512", "stats": {"median": 0.02},
    ...     "extra_info": {"side": "reference", "faces": 1280, "pixels": 262144,
    ...                    "series": ["triangles"]}}]}
    >>> scaling_points(run)
    {'triangles': {'reference': [(1280.0, 0.02)]}}
    """
    points: dict[str, dict[str, list[tuple[float, float]]]] = {}
    for bench in run.get("benchmarks", []):
        info = bench.get("extra_info", {})
        if not str(bench.get("group", "")).startswith(GROUP_PREFIX) or "side" not in info:
            continue
        side = info["side"].split(":", 1)[-1]
        for series in info.get("series", []):
            size = float(info[SERIES[series][0]])
            points.setdefault(series, {}).setdefault(side, []).append(
                (size, float(bench["stats"]["median"])))
    for sides in points.values():
        for curve in sides.values():
            curve.sort()
    return points


def newest_scaling_run(benchmarks_dir: pathlib.Path) -> tuple[pathlib.Path, dict] | None:
    """The newest saved run (by file time) under ``benchmarks_dir`` with scaling points."""
    found = []
    for path in pathlib.Path(benchmarks_dir).rglob("*.json"):
        try:
            run = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            continue
        if isinstance(run, dict) and scaling_points(run):
            found.append((path.stat().st_mtime, path, run))
    if not found:
        return None
    _, path, run = max(found, key=lambda item: item[0])
    return path, run


def scaling_section(benchmarks_dir: pathlib.Path) -> Markup:
    """The HTML of the Z-buffer scaling section (the macro ``scaling`` of
    ``templates/benchmark_macros.html``), empty when no run holds its points.

    >>> scaling_section(pathlib.Path("/nonexistent"))
    Markup('')
    """
    newest = newest_scaling_run(benchmarks_dir)
    if newest is None:
        return Markup()
    path, run = newest
    points = scaling_points(run)
    charts = [log_log_chart({side: [(x, y * 1e3) for x, y in curve]
                             for side, curve in sorted(sides.items())},
                            f"Z-buffer time against {SERIES[series][1]}", SERIES[series][0],
                            "median time (ms)", "ms")
              for series, sides in sorted(points.items())]
    ratios = [(row["group"][len(GROUP_PREFIX):], row["oracle"], row["ratio"], row["ratio_min"])
              for row in run.get("ratios", []) if row["group"].startswith(GROUP_PREFIX)]
    return macro("benchmark_macros.html", "scaling")(path.name, generated("".join(charts)),
                                                     ratios)
