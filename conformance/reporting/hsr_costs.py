"""HSR-09: the course's cost comparison of the hidden-surface algorithms, measured.

The course ("Coûts comparés") draws the cost of the painter, Warnock, the scan line and the
Z-buffer at 100, 2,500 and 60,000 polygons, without numbers; its text gives the reasons: the
painter must sort (O(n log n)) and is "efficace surtout sur des petites scènes", object-space
methods test object against object (O(n^2)), image-space methods test at each pixel
(O(n x p)), and the Z-buffer processes every polygon, hidden or not, with no sort. This module
measures the same comparison on one scene family and fits each algorithm's growth exponent
(the slope of log time against log polygons), so the chart's shape can be read as numbers.

It is a benchmark, not a conformance case: no renderer judges it and no threshold decides it
(timings on a shared machine are too noisy). ``tests/benchmarks/test_bench_hsr_costs.py``
measures every point with pytest-benchmark in one run and writes ``hsr_costs.json``;
``conformance hsr-costs`` runs it; the report draws the chart (``conformance.reporting.charts``).

The scene family, :func:`random_triangles`: ``n`` triangles scattered over a fixed image, their
size shrinking as 1/sqrt(n) so that the mean depth complexity (triangles over a pixel) stays
DEPTH_COMPLEXITY whatever n, as when the same scene is tessellated finer. Each lies in a
plane slightly tilted from the screen (depth differing by at most TILT across it), at a random
depth: overlapping in projection, rarely interpenetrating.
"""
from __future__ import annotations

import json
import math
import platform
import socket
from datetime import datetime, timezone
from pathlib import Path

import numpy as np
from markupsafe import Markup

SIZES = (100, 2_500, 60_000)                 # the course's polygon counts
IMAGE = 128                                  # pixels square, the same for every size
DEPTH_COMPLEXITY = 2.0                       # mean number of triangles over a pixel
TILT = 0.001                                 # relative depth change across one triangle
SEED = 9
# Rounds timed at each size: the big sizes take seconds to minutes a call on this 2-core machine
# (the painter at 60,000 polygons: 15 to 50 s depending on the load), so one round there.
ROUNDS = {100: 3, 2_500: 2, 60_000: 1}
# The most the timed rounds of one point may take: an algorithm that runs past it at a size is
# not measured there nor at larger sizes, and the report lists it. The painter at 60,000 takes
# 15 to 50 s a call (50 s with the load at 8 on the 2 cores); 90 s leaves it room.
POINT_BUDGET_S = 90
# Peak memory comes from a call of its own under tracemalloc, which slows the Python-heavy
# algorithms 2 to 3 times: it is made only where the timed call took at most this long (the
# painter at 60,000 is left without its memory point, and the report says so).
TRACE_LIMIT_S = 20
# Points not attempted, with the measurement that excludes them: the BSP tree at 60,000
# polygons ran past 300 s in a probe (its partition planes, tilted by TILT, cut
# thousands of the small polygons: 1,342 cuts at 2,500 with a tilt of 0.02).
EXCLUDED = {("bsp", 60_000): "not attempted: past 300 s in a probe (2026-12-17), its "
                             "partition planes cutting thousands of the small polygons"}
# The algorithms in the course's chart (scan line: Watkins), and those the project adds.
COURSE = ("painter", "warnock", "watkins", "zbuffer")
ALGORITHMS = COURSE + ("bsp", "scanline_zbuffer", "raycast")
LABELS = {"painter": "Painter (HSR-02)", "bsp": "BSP tree (HSR-03)",
          "warnock": "Warnock (HSR-04)", "watkins": "Scan line, Watkins (HSR-05)",
          "scanline_zbuffer": "Scan-line Z-buffer (HSR-06)", "zbuffer": "Z-buffer (HSR-07)",
          "raycast": "Ray casting (HSR-08)"}
# What the course says of each, for the comparison next to the fitted exponents.
COURSE_CLAIMS = {
    "painter": "sort O(n log n), then every polygon painted; 'efficace surtout sur des petites "
               "scènes': grows fastest in the chart",
    "bsp": "object space, object against object: O(n^2) at worst",
    "warnock": "image space O(n x p): grows with n, slower than the painter at 60,000",
    "watkins": "image space, line by line: grows slowly ('peut être très efficace')",
    "scanline_zbuffer": "the Z-buffer line by line: O(n x p), low memory",
    "zbuffer": "every polygon processed, no sort: nearly flat in the chart (the pixels "
               "dominate)",
    "raycast": "image space O(n x p) without acceleration structure",
}


def random_triangles(count: int, size: int = IMAGE, seed: int = SEED):
    """The scene family: ``count`` triangles as a visibility stage receives them.

    Returns ``(screen, inv_w, depth_over_w, width, height)``, a perspective projection (w = eye
    depth, between 2 and 6), every triangle counter-clockwise on the screen (none culled).

    Examples
    --------
    >>> screen, inv_w, depth_over_w, width, height = random_triangles(100, 64)
    >>> screen.shape, inv_w.shape, width
    ((100, 3, 2), (100, 3), 64)
    >>> u, v = screen[:, 1] - screen[:, 0], screen[:, 2] - screen[:, 0]
    >>> area = 0.5 * np.abs(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0])
    >>> bool(abs(area.sum() / 64 ** 2 - DEPTH_COMPLEXITY) < 0.3)
    True
    """
    rng = np.random.default_rng(seed)
    # An equilateral triangle inscribed in a circle of radius r has area 3 sqrt(3) r^2 / 4.
    radius = math.sqrt(DEPTH_COMPLEXITY * size * size / count * 4 / (3 * math.sqrt(3)))
    centres = rng.uniform(0, size, (count, 1, 2))
    angles = (rng.uniform(0, 2 * np.pi, (count, 1)) + np.array([0, 2, 4]) * np.pi / 3
              + rng.uniform(-0.3, 0.3, (count, 3)))
    screen = centres + radius * np.stack([np.cos(angles), np.sin(angles)], axis=-1)
    # Counter-clockwise as the Z-buffer's edge functions count it (positive area, y down).
    u, v = screen[:, 1] - screen[:, 0], screen[:, 2] - screen[:, 0]
    ccw = u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0] > 0
    screen[~ccw] = screen[~ccw][:, ::-1]
    depth = rng.uniform(2.0, 6.0, (count, 1)) * (1 + rng.uniform(-TILT / 2, TILT / 2, (count, 3)))
    return screen, 1.0 / depth, np.ones_like(depth), size, size


def stage(name: str):
    """The visibility stage called ``name`` (``algorithms.VISIBILITY``, and ray casting)."""
    if name == "raycast":
        from reference_impl.visibility.raycast import raycast
        return raycast
    from reference_impl.visibility.algorithms import VISIBILITY
    return VISIBILITY[name]


def fit_exponent(counts, values) -> float:
    """The growth exponent k of ``value ~ c count^k``: the least-squares slope in log-log.

    Examples
    --------
    >>> fit_exponent([100, 2500, 60000], [1.0, 25.0, 600.0])
    1.0
    >>> fit_exponent([100, 2500, 60000], [2.0, 2.0, 2.0])
    0.0
    """
    x, y = np.log(np.asarray(counts, float)), np.log(np.asarray(values, float))
    if len(x) < 2 or np.ptp(x) == 0:
        return float("nan")
    return round(float(np.polyfit(x, y, 1)[0]), 12) + 0.0     # + 0.0: no -0.0


def summarise(points: list[dict]) -> dict:
    """Per algorithm: its points in polygon order and the fitted exponents of time and memory
    (None with fewer than two sizes).

    ``points`` are ``{"algorithm", "polygons", "seconds", "peak_bytes", ...}``; a
    ``peak_bytes`` of None (not measured) is left out of the memory fit.

    Examples
    --------
    >>> summary = summarise([{"algorithm": "zbuffer", "polygons": n, "seconds": 0.01 * n,
    ...                       "peak_bytes": 1000} for n in (100, 2500)])
    >>> summary["zbuffer"]["time_exponent"], summary["zbuffer"]["memory_exponent"]
    (1.0, 0.0)
    """
    summary = {}
    for name in dict.fromkeys(p["algorithm"] for p in points):
        mine = sorted((p for p in points if p["algorithm"] == name), key=lambda p: p["polygons"])
        counts = [p["polygons"] for p in mine]
        summary[name] = {
            "label": LABELS.get(name, name), "course": COURSE_CLAIMS.get(name, ""),
            "polygons": counts, "seconds": [p["seconds"] for p in mine],
            "peak_bytes": [p["peak_bytes"] for p in mine],
            "time_exponent": _or_none(fit_exponent(counts, [p["seconds"] for p in mine])),
            "memory_exponent": _or_none(fit_exponent(
                [p["polygons"] for p in mine if p["peak_bytes"] is not None],
                [p["peak_bytes"] for p in mine if p["peak_bytes"] is not None])),
        }
    return summary


def _or_none(value: float):
    return None if math.isnan(value) else value


def save(points: list[dict], path: Path, skipped=()) -> dict:
    """Write the measured points, those left out (``skipped``: algorithm, polygons, reason),
    the run's facts and the fitted exponents to ``path``."""
    data = {"schema": 1, "algorithm": "HSR-09",
            "date": datetime.now(timezone.utc).isoformat(timespec="seconds"),
            "machine": {"hostname": socket.gethostname(), "platform": platform.platform(),
                        "python": platform.python_version()},
            "scene": {"family": "random_triangles", "image": IMAGE,
                      "depth_complexity": DEPTH_COMPLEXITY, "tilt": TILT, "seed": SEED},
            "budget_s": POINT_BUDGET_S,
            "points": sorted(points, key=lambda p: (p["algorithm"], p["polygons"])),
            "skipped": list(skipped), "summary": summarise(points)}
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(data, indent=1, allow_nan=False))
    return data


def load(path: Path) -> dict | None:
    """The saved data of :func:`save`, or None when the file is absent or unreadable."""
    try:
        return json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None


DEFAULT_PATH = Path(__file__).resolve().parents[2] / "reports" / "hsr_costs.json"
FILE_NAME = "hsr_costs.json"


def find_saved(out_dir: Path) -> Path | None:
    """The HSR-09 data in a report folder (``hsr_costs.json``, where ``conformance hsr-costs
    --out`` and the benchmark write it, ``reports/`` by default), or None."""
    path = Path(out_dir) / FILE_NAME
    return path if path.is_file() else None


def report_section(data: dict) -> Markup:
    """The report's HSR-09 section: time and memory charts, and a table of the measured
    points, the fitted exponents and the course's claims (``templates/hsr_costs.html``).

    Examples
    --------
    >>> points = [{"algorithm": "zbuffer", "polygons": n, "seconds": 0.01, "peak_bytes": 2 ** 20}
    ...           for n in (100, 2500)]
    >>> html_text = report_section({"points": points, "summary": summarise(points),
    ...                             "date": "2026-12-17", "machine": {}, "scene": {}})
    >>> html_text.count("<svg"), "HSR-09" in html_text, "benchmark" in html_text
    (2, True, True)
    """
    from conformance.reporting.charts import log_log_chart
    from conformance.reporting.templating import generated, macro
    summary = data.get("summary") or summarise(data.get("points", []))
    time_series = {row["label"]: list(zip(row["polygons"], row["seconds"]))
                   for row in summary.values()}
    memory_series = {row["label"]: [(n, b / 2 ** 20) for n, b in zip(row["polygons"],
                                                                      row["peak_bytes"])
                                    if b is not None]
                     for row in summary.values()}
    sizes = sorted({n for row in summary.values() for n in row["polygons"]} | set(SIZES))
    rows = []
    for row in summary.values():
        seconds = dict(zip(row["polygons"], row["seconds"]))
        memory = {n: b / 2 ** 20 for n, b in zip(row["polygons"], row["peak_bytes"])
                  if b is not None}
        rows.append({"label": row["label"], "course": row["course"],
                     "seconds": [seconds.get(n) for n in sizes],
                     "mebibytes": [memory.get(n) for n in sizes],
                     "time_exponent": row["time_exponent"],
                     "memory_exponent": row["memory_exponent"]})
    machine = ", ".join(f"{k} {v}" for k, v in data.get("machine", {}).items())
    return macro("hsr_costs.html", "section")(
        str(data.get("date", "?")), machine, data.get("scene", {}),
        generated(log_log_chart(time_series, "Visibility time", "polygons", "seconds", "s")),
        generated(log_log_chart(memory_series, "Peak memory", "polygons", "MiB (tracemalloc)")),
        sizes, rows, data.get("skipped", []))
