"""The report's page of one case: its status and reason, the judged metric, how to reproduce
it, every metric and rule count, the per-pixel error and the pictures (``case.html``)."""
from __future__ import annotations

import json
import os
import pathlib
from urllib.parse import quote

from conformance.catalogue import title
from conformance.recording.records import case_slug
from conformance.recording.results import CaseResult, as_case
from conformance.reporting.templating import CACHE_WORDS, generated, image_order, render

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENE_ORACLES = ("pyrender", "vtk", "mitsuba", "opengl")   # the oracles `compare` can render

# Captions that state what a picture's colours mean (the scale of conformance/reporting/images.py);
# HTML written here, with its entities, so marked safe.
CAPTIONS = {name: generated(text) for name, text in {
    "difference": "difference: oracle &minus; reference (mean of R, G, B); bar below: blue "
                  "&minus;8/255, white 0, red +8/255, saturated beyond",
    "coverage": "coverage: grey both, red reference only, cyan oracle only, yellow other "
                "instance",
    "flip": "FLIP error (color.flip_mean is its mean; LDR sRGB, 67 pixels per degree: 0.7 m "
            "from a 0.7 m wide 3840-pixel screen); bar below: magma, black 0 to pale 1. "
            "SSIM beside it: Gaussian window &sigma; 1.5, data range 1",
}.items()}


def case_page(entry: CaseResult | dict, out_dir: pathlib.Path, sparkline: str = "") -> str:
    """The page of one case record.

    Parameters
    ----------
    entry : conformance.recording.results.CaseResult or dict
        The case's record (or its JSON in ``results.json``); the template gets its JSON.
    out_dir : pathlib.Path
        The report folder (its images are looked for there).
    sparkline : str
        The case's value over the recorded runs (``trends.case_trends``), an SVG; or empty.

    Returns
    -------
    str
        The page.

    Examples
    --------
    >>> page = case_page({"key": "k", "algorithm": "MATH-01", "oracle": "numpy",
    ...                   "status": "pass", "reason": "<b>"}, pathlib.Path("/nonexistent"))
    >>> "<strong>Reason:</strong> &lt;b&gt;" in page
    True
    """
    entry = as_case(entry)
    algorithm = entry.algorithm or ""
    heading = " — ".join([f"{algorithm} {title(algorithm)}".strip(),
                          str(entry.oracle or ""), str(entry.scene or "")])
    back = f"../index.html#case-{case_slug(entry.key)}"
    details = entry.details or {}
    rules = details.get("divergence_rules")
    other = {key: value for key, value in details.items()
             if key not in ("divergence_rules", "error_histograms")}
    if rules is not None and not isinstance(rules, dict):
        other["divergence_rules"] = rules
    declared, commands = _reproduce(entry, out_dir)
    return render(
        "case.html", heading=heading, entry=entry.to_json(), back=quote(back, safe="/.#"),
        seal_problem=entry.seal_problem(),
        cache_words=CACHE_WORDS.get(str(entry.oracle_cache)),
        sparkline=generated(sparkline), declared=declared, commands=commands,
        histograms=_histograms(details.get("error_histograms")),
        detail_rules=rules if isinstance(rules, dict) else None,
        other_details=json.dumps(other, indent=2, sort_keys=True, default=str) if other else "",
        figures=_figures(entry.images or {}, out_dir))


def _scene_oracles() -> tuple[str, ...]:
    """:data:`SCENE_ORACLES` and the 3D oracles installed packages declare (entry points); a
    broken declaration only loses its ``compare`` command here (the run said why)."""
    from oracles import OracleEntryPointError, scene_oracles_from_entry_points
    try:
        return (*SCENE_ORACLES, *scene_oracles_from_entry_points())
    except OracleEntryPointError:
        return SCENE_ORACLES


def _reproduce(entry: CaseResult, out_dir: pathlib.Path) -> tuple[list[dict], list[str]]:
    """The files that declare the case (its module, its scene file), each with its link from
    the case's page, and the commands that reproduce it."""
    cases_dir = pathlib.Path(out_dir).resolve() / "cases"

    def link(path: pathlib.Path, module: str = "") -> dict:
        href = quote(pathlib.Path(os.path.relpath(path, cases_dir)).as_posix(), safe="/.")
        return {"path": path.relative_to(ROOT).as_posix(), "href": href, "module": module}
    declared = []
    module = str(entry.module or "")
    source = ROOT / (module.replace(".", "/") + ".py")
    if module and source.is_file():
        declared.append(link(source, module))
    scene = str(entry.scene or "")
    scene_file = next((ROOT / "scenes" / f"{scene}{suffix}" for suffix in (".toml", ".json")
                       if scene and (ROOT / "scenes" / f"{scene}{suffix}").is_file()), None)
    if scene_file is not None:
        declared.append(link(scene_file))
    oracle, algorithm = str(entry.oracle or ""), str(entry.algorithm or "")
    commands = [f"conformance run --algorithm {algorithm} --oracle {oracle} --out /tmp/case"]
    if scene_file is not None and oracle in _scene_oracles():
        commands.append(f"conformance compare {scene} --oracle {oracle} --json")
    return declared, commands


def _histograms(histograms) -> str:
    """The per-pixel error's histograms (``conformance.judging.error_histograms``) as SVG
    charts, one after the other; empty without any."""
    from conformance.judging.error_histograms import KINDS
    from conformance.reporting.charts import histogram_svg as svg
    if not isinstance(histograms, dict):
        return ""
    return generated("".join(svg(histograms[kind], label) for kind, label in KINDS.items()
                             if isinstance(histograms.get(kind), dict)))


def _figures(images: dict, out_dir: pathlib.Path) -> list[dict]:
    """The case's pictures in :func:`image_order`: each one's link, caption and whether its
    file is there."""
    figures = []
    for name in image_order(images):
        path = str(images[name]).replace("\\", "/")
        figures.append({"name": name, "source": quote("../" + path, safe="/."),
                        "caption": CAPTIONS.get(name, name),
                        "missing": not (out_dir / path).is_file()})
    return figures
