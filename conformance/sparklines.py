"""The report over time: inline SVG sparklines of each case's value, charts of each benchmark.

Everything here is SVG text written by hand (no charting library, no script, no network): the
pages open from disk. The data come from the history store (``conformance.store``): a case's
judged value in every complete run, and each benchmark group's per-commit medians of time and
of the reference/oracle ratio, with the steps :func:`conformance.trends.detect_steps` finds
marked (red: the ratio went up, a regression; green: down).

>>> svg = sparkline_svg([1.0, 2.0, 1.5], ["pass", "fail", "pass"])
>>> svg.startswith("<svg") and svg.count("<circle") == 3
True
"""
from __future__ import annotations

import html
import math
import os
import pathlib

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


def case_trends(out_dir: pathlib.Path) -> dict[str, str]:
    """Per case key, the sparkline of its value over the complete runs in the store (only
    for cases with two runs or more); {} when there is no store."""
    path = pathlib.Path(out_dir) / "history.sqlite"
    if not os.path.lexists(path):
        return {}
    from conformance.store import open_folder_store
    connection = open_folder_store(out_dir)
    try:
        rows = connection.execute(
            "SELECT c.key, r.commit_id, r.date, c.status, c.value FROM case_results c "
            "JOIN runs r ON r.id = c.run_id WHERE r.complete = 1 ORDER BY r.date, r.id"
        ).fetchall()
    finally:
        connection.close()
    by_key: dict[str, list] = {}
    for key, commit, date, status, value in rows:
        by_key.setdefault(key, []).append((commit, date, status, value))
    return {key: sparkline_svg([v for *_, v in runs], [s for _, _, s, _ in runs],
                               [f"{c[:7]} {d[:19]}" for c, d, _, _ in runs])
            for key, runs in by_key.items() if len(runs) > 1}


def benchmark_charts(out_dir: pathlib.Path, benchmarks_dir: pathlib.Path | None = None) -> str:
    """The HTML of the benchmark section: per group and oracle, a chart of the reference's and
    the oracle's median time and one of the ratio, across commits, steps marked."""
    path = pathlib.Path(out_dir) / "history.sqlite"
    if not os.path.lexists(path):
        return ""
    from conformance.store import open_folder_store
    from conformance.trends import benchmark_series, detect_steps
    connection = open_folder_store(out_dir)
    try:
        all_series = benchmark_series(connection)
    finally:
        connection.close()
    blocks = []
    for (group, oracle), series in all_series.items():
        ratio = series["ratio"]
        commits = [p.commit for p in ratio]
        found = detect_steps(ratio)
        steps = {s.index: s.regression for s in found}
        labels = {p.label for p in series["oracle"] if p.label}
        notes = "".join(f"<li>{'regression' if s.regression else 'improvement'} "
                        f"&times;{s.factor:.2f} from <code>{html.escape(s.commit[:10])}</code> "
                        f"(U test p = {s.p:.2g})</li>" for s in found)
        blocks.append(
            f'<section class="benchmark" id="bench-{html.escape(group)}-{html.escape(oracle)}">'
            f"<h3>{html.escape(group)} vs {html.escape(oracle)}</h3>"
            + chart_svg("median time per commit (ms)", commits,
                        {"reference": [p.median * 1e3 for p in series["reference"]],
                         oracle: [p.median * 1e3 for p in series["oracle"]]}, steps)
            + chart_svg("ratio reference / oracle (median)", commits,
                        {"ratio": [p.median for p in ratio]}, steps)
            + (f"<p>Oracle versions: {html.escape(', '.join(sorted(labels)))}</p>"
               if labels else "")
            + (f"<ul>{notes}</ul>" if notes else "<p>No step detected.</p>") + "</section>")
    return "\n".join(blocks)
