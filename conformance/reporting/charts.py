"""Every chart of the report, drawn as inline SVG (no script, no image file, no plotting
library): the pages open from disk.

- :func:`log_log_chart`: series of (x, y) points on logarithmic axes, one polyline and marker
  set a series, with decade grid lines and a legend: on such axes a cost growing as n^k is a
  straight line of slope k, which is how the course's cost comparison (HSR-09) is read;
- :func:`sparkline_svg`: a case's value over the runs, one dot a run coloured by its status;
- :func:`chart_svg`: series over commits with axes, the speed steps marked;
- :func:`histogram_svg`: a per-pixel error histogram (``conformance.judging.error_histograms``).

>>> svg = sparkline_svg([1.0, 2.0, 1.5], ["pass", "fail", "pass"])
>>> svg.startswith("<svg") and svg.count("<circle") == 3
True
"""
from __future__ import annotations

import html
import math

import numpy as np

# Colour-blind-safe palette (Okabe and Ito), one colour a series in order.
PALETTE = ("#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000",
           "#F0E442")
MARGIN = {"left": 64, "right": 210, "top": 28, "bottom": 44}


def _decades(low: float, high: float) -> list[float]:
    """The powers of ten spanning [low, high] (one below and one above if needed).

    >>> _decades(120, 5e4)
    [100.0, 1000.0, 10000.0, 100000.0]
    """
    first, last = math.floor(math.log10(low)), math.ceil(math.log10(high))
    if first == last:
        last += 1
    return [10.0 ** k for k in range(first, last + 1)]


def _tick_label(value: float, unit: str = "") -> str:
    """A short label for a power of ten: ``1e-3 s`` style below 0.01, plain otherwise.

    >>> _tick_label(0.001, "s"), _tick_label(100.0), _tick_label(1e6)
    ('1e-3 s', '100', '1e6')
    """
    exponent = round(math.log10(value))
    text = f"{value:g}" if -2 <= exponent <= 4 else f"1e{exponent}"
    return f"{text} {unit}".strip()


def log_log_chart(series: dict[str, list[tuple[float, float]]], title: str, x_label: str,
                  y_label: str, y_unit: str = "", width: int = 620, height: int = 360) -> str:
    """An SVG line chart of ``series`` (name -> [(x, y), ...]) on log-log axes.

    Points with a non-positive or non-finite coordinate are left out (they have no place on a
    logarithmic axis); a series with no point left is listed in the legend only.

    Examples
    --------
    >>> svg = log_log_chart({"painter": [(100, 0.01), (2500, 0.4)], "z-buffer": [(100, 0.1)]},
    ...                     "Time", "polygons", "seconds", "s")
    >>> svg.startswith("<svg") and svg.endswith("</svg>")
    True
    >>> svg.count("<polyline"), svg.count("<circle")
    (2, 3)
    >>> "painter" in svg and "z-buffer" in svg
    True
    """
    def usable(points):
        return [(x, y) for x, y in points if x > 0 and y > 0 and math.isfinite(x)
                and math.isfinite(y)]
    kept = {name: usable(points) for name, points in series.items()}
    every = [point for points in kept.values() for point in points] or [(1.0, 1.0)]
    x_ticks = _decades(min(p[0] for p in every), max(p[0] for p in every))
    y_ticks = _decades(min(p[1] for p in every), max(p[1] for p in every))
    left, top = MARGIN["left"], MARGIN["top"]
    plot_w = width - MARGIN["left"] - MARGIN["right"]
    plot_h = height - MARGIN["top"] - MARGIN["bottom"]

    def sx(x):
        span = math.log10(x_ticks[-1]) - math.log10(x_ticks[0])
        return left + plot_w * (math.log10(x) - math.log10(x_ticks[0])) / span

    def sy(y):
        span = math.log10(y_ticks[-1]) - math.log10(y_ticks[0])
        return top + plot_h * (1 - (math.log10(y) - math.log10(y_ticks[0])) / span)

    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
             f'viewBox="0 0 {width} {height}" font-family="system-ui, sans-serif" '
             f'font-size="11" role="img" aria-label="{html.escape(title)}">',
             f'<text x="{left}" y="16" font-size="13" font-weight="600">'
             f"{html.escape(title)}</text>",
             f'<rect x="{left}" y="{top}" width="{plot_w}" height="{plot_h}" fill="none" '
             f'stroke="#999"/>']
    for tick in x_ticks:
        x = sx(tick)
        parts.append(f'<line x1="{x:.1f}" y1="{top}" x2="{x:.1f}" y2="{top + plot_h}" '
                     f'stroke="#e3e3e3"/><text x="{x:.1f}" y="{top + plot_h + 14}" '
                     f'text-anchor="middle">{_tick_label(tick)}</text>')
    for tick in y_ticks:
        y = sy(tick)
        parts.append(f'<line x1="{left}" y1="{y:.1f}" x2="{left + plot_w}" y2="{y:.1f}" '
                     f'stroke="#e3e3e3"/><text x="{left - 4}" y="{y + 4:.1f}" '
                     f'text-anchor="end">{_tick_label(tick, y_unit)}</text>')
    parts.append(f'<text x="{left + plot_w / 2:.1f}" y="{height - 8}" text-anchor="middle">'
                 f"{html.escape(x_label)}</text>")
    parts.append(f'<text transform="translate(12 {top + plot_h / 2:.1f}) rotate(-90)" '
                 f'text-anchor="middle">{html.escape(y_label)}</text>')
    for index, (name, points) in enumerate(kept.items()):
        colour = PALETTE[index % len(PALETTE)]
        coordinates = " ".join(f"{sx(x):.1f},{sy(y):.1f}" for x, y in points)
        if points:
            parts.append(f'<polyline points="{coordinates}" fill="none" stroke="{colour}" '
                         f'stroke-width="2"/>')
            parts += [f'<circle cx="{sx(x):.1f}" cy="{sy(y):.1f}" r="3.5" fill="{colour}">'
                      f"<title>{html.escape(name)}: {x:g}, {y:.4g}</title></circle>"
                      for x, y in points]
        legend_y = top + 6 + 16 * index
        legend_x = left + plot_w + 12
        parts.append(f'<line x1="{legend_x}" y1="{legend_y}" x2="{legend_x + 18}" '
                     f'y2="{legend_y}" stroke="{colour}" stroke-width="2"/>'
                     f'<text x="{legend_x + 24}" y="{legend_y + 4}">{html.escape(name)}</text>')
    parts.append("</svg>")
    return "".join(parts)


STATUS_DOT = {"pass": "#2e7d32", "known-divergence": "#1565c0", "quality-warning": "#f9a825",
              "fail": "#e53935", "crash": "#7f0000", "timeout": "#6a1b9a"}


def _scale(values: list[float], low: float, high: float):
    finite = [v for v in values if v is not None and math.isfinite(v)]
    lo, hi = (min(finite), max(finite)) if finite else (0.0, 1.0)
    if hi - lo < 1e-300:
        lo, hi = lo - 0.5, hi + 0.5          # a flat series sits in the middle

    def at(value):
        return high - (value - lo) / (hi - lo) * (high - low)
    return at, lo, hi


def sparkline_svg(values: list, statuses: list | None = None, labels: list | None = None,
                  width: int = 160, height: int = 28) -> str:
    """A small line of ``values`` (oldest left), one dot a run coloured by its status.

    A run without a numeric value (a crash, a skip) has a grey dot on the base line. Each dot's
    tooltip (``labels``) names the run.

    >>> "polyline" in sparkline_svg([0.1, 0.2])
    True
    >>> sparkline_svg([])
    ''
    """
    if not values:
        return ""
    statuses = statuses or [""] * len(values)
    labels = labels or [""] * len(values)
    y, lo, hi = _scale(values, 3, height - 3)
    step = (width - 6) / max(len(values) - 1, 1)
    xs = [3 + i * step for i in range(len(values))]
    line = " ".join(f"{x:.1f},{y(v):.1f}" for x, v in zip(xs, values)
                    if v is not None and math.isfinite(v))
    dots = "".join(
        f'<circle cx="{x:.1f}" '
        f'cy="{(y(v) if v is not None and math.isfinite(v) else height - 3):.1f}"'
        f' r="2.5" fill="{STATUS_DOT.get(s, "#999")}"><title>{html.escape(str(t))}: '
        f'{html.escape(str(s))} {"" if v is None else f"{v:.6g}"}</title></circle>'
        for x, v, s, t in zip(xs, values, statuses, labels))
    return (f'<svg class="sparkline" width="{width}" '
            f'height="{height}" viewBox="0 0 {width} {height}" role="img" '
            f'aria-label="value over {len(values)} runs, {lo:.4g} to {hi:.4g}">'
            f'<polyline points="{line}" fill="none" stroke="#555" stroke-width="1.2"/>'
            f"{dots}</svg>")


def chart_svg(title: str, commits: list[str], series: dict[str, list[float]],
              steps: dict[int, bool] | None = None, unit: str = "",
              width: int = 560, height: int = 180) -> str:
    """A line chart of several series over commits, with axes and the steps marked.

    ``steps`` maps a commit's index to True (a regression starts there: red) or False (an
    improvement: green); a dashed vertical line marks it.

    >>> svg = chart_svg("t", ["a", "b"], {"ratio": [1.0, 2.0]}, {1: True})
    >>> "stroke-dasharray" in svg and "regression" in svg
    True
    """
    left, right, top, bottom = 56, 10, 22, 34
    values = [v for vs in series.values() for v in vs if v is not None and math.isfinite(v)]
    y, lo, hi = _scale(values + ([0.0] if values and min(values) > 0 else []), top,
                       height - bottom)
    step = (width - left - right) / max(len(commits) - 1, 1)

    def x(i):
        return left + i * step
    colours = ["#1565c0", "#e65100", "#2e7d32", "#6a1b9a"]
    parts = [f'<text x="{left}" y="14" font-size="12" font-weight="600">{html.escape(title)}'
             f"</text>",
             f'<line x1="{left}" y1="{top}" x2="{left}" y2="{height - bottom}" stroke="#999"/>',
             f'<line x1="{left}" y1="{height - bottom}" x2="{width - right}" '
             f'y2="{height - bottom}" stroke="#999"/>']
    for tick in (lo, (lo + hi) / 2, hi):
        parts.append(f'<text x="{left - 4}" y="{y(tick) + 4:.1f}" font-size="10" '
                     f'text-anchor="end">{tick:.3g}{html.escape(unit)}</text>')
    every = max(1, len(commits) // 8)
    for i, commit in enumerate(commits):
        if i % every == 0 or i == len(commits) - 1:
            parts.append(f'<text x="{x(i):.1f}" y="{height - bottom + 14}" font-size="10" '
                         f'text-anchor="middle">{html.escape(commit[:7])}</text>')
    for index, regression in (steps or {}).items():
        colour = "#e53935" if regression else "#2e7d32"
        word = "regression" if regression else "improvement"
        parts.append(f'<line x1="{x(index) - step / 2:.1f}" y1="{top}" '
                     f'x2="{x(index) - step / 2:.1f}" y2="{height - bottom}" stroke="{colour}" '
                     f'stroke-dasharray="4 3" stroke-width="1.5"><title>{word} from '
                     f"{html.escape(commits[index][:10])}</title></line>")
    for k, (name, vs) in enumerate(series.items()):
        colour = colours[k % len(colours)]
        points = " ".join(f"{x(i):.1f},{y(v):.1f}" for i, v in enumerate(vs)
                          if v is not None and math.isfinite(v))
        parts.append(f'<polyline points="{points}" fill="none" stroke="{colour}" '
                     f'stroke-width="1.8"/>')
        parts += [f'<circle cx="{x(i):.1f}" cy="{y(v):.1f}" r="2.5" fill="{colour}">'
                  f"<title>{html.escape(commits[i][:10])} {html.escape(name)} {v:.4g}</title>"
                  f"</circle>" for i, v in enumerate(vs) if v is not None and math.isfinite(v)]
        parts.append(f'<text x="{width - right - 4}" y="{14 + 12 * k}" font-size="11" '
                     f'text-anchor="end" fill="{colour}">{html.escape(name)}</text>')
    return (f'<svg class="chart" width="{width}" '
            f'height="{height}" viewBox="0 0 {width} {height}" role="img">{"".join(parts)}</svg>')


def histogram_svg(entry: dict, label: str, width: int = 300, height: int = 90) -> str:
    """A histogram as a small SVG bar chart: heights on a log scale (log10 of 1 + count, for
    counts span orders of magnitude), each bar's lower edge under it and its count in its
    tooltip.

    >>> histogram_svg({"edges": [0.0, 0.5], "counts": [3, 0]}, "x")[:22]
    '<svg class="histogram"'
    """
    counts, edges = entry["counts"], entry["edges"]
    top = max((np.log10(1 + c) for c in counts), default=0) or 1.0
    bar = width / max(len(counts), 1)
    plot = height - 28
    parts = [f'<svg class="histogram" width="{width}" height="{height}" role="img" '
             f'aria-label="{html.escape(label)}"><title>{html.escape(label)}</title>']
    for i, (count, edge) in enumerate(zip(counts, edges)):
        tall = plot * np.log10(1 + count) / top
        upper = f"{edges[i + 1]:g}" if i + 1 < len(edges) else "inf"
        parts.append(f'<rect x="{i * bar + 1:.1f}" y="{14 + plot - tall:.1f}" '
                     f'width="{bar - 2:.1f}" height="{tall:.1f}" fill="#4a78b5">'
                     f"<title>[{edge:g}, {upper}): {count:,} pixels</title></rect>")
        parts.append(f'<text x="{i * bar + bar / 2:.1f}" y="{height - 2}" font-size="8" '
                     f'text-anchor="middle">{edge:g}</text>')
    parts.append(f'<text x="2" y="10" font-size="9">{html.escape(label)}</text></svg>')
    return "".join(parts)
