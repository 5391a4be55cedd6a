"""The report's agreement across renderers: the index's list of scenes and one page a scene
(``agreement/<scene>.html``, template ``agreement.html``)."""
from __future__ import annotations

from collections.abc import Iterable

from conformance.recording.results import CaseResult, as_case
from conformance.reporting.templating import render

AGREEMENT_MEANING = (
    "Where the reference and an oracle see a different primitive at a pixel (another "
    "instance, another triangle, or coverage on one side only), which renderers side with "
    "which: a split shared by every renderer built on one rasteriser (pyrender, VTK and "
    "OpenGL all run on Mesa's llvmpipe) reads as that rasteriser's convention, one renderer "
    "alone against all the others as that renderer's bug.")

# The classification's counts (conformance.judging.pixel_classes) shown above a scene's rules.
PIXEL_CLASSES = ("pixels.differing", "pixels.edge_band", "pixels.depth_tie",
                 "pixels.unexplained")


def _count(value) -> float:
    return value if isinstance(value, (int, float)) and not isinstance(value, bool) else 0


def agreement_rows(agreement: dict) -> list[dict]:
    """The index's scenes with an agreement page, most disagreeing pixels first, each with its
    largest split.

    >>> [row["scene"] for row in agreement_rows({"a": {"pixels": 3}, "b": {"pixels": 9}})]
    ['b', 'a']
    """
    rows = []
    for scene, entry in sorted(agreement.items(),
                               key=lambda item: (-_count(item[1].get("pixels")), item[0])):
        splits = entry.get("splits") or []
        shown = splits[0].get("line", "") if splits else "all agree"
        if len(splits) > 1:
            shown += f" (and {len(splits) - 1} other split{'s' * (len(splits) > 2)})"
        rows.append({"scene": scene, "names": ", ".join(map(str, entry.get("names") or [])),
                     "level": entry.get("level", ""), "pixels": entry.get("pixels"),
                     "split": shown})
    return rows


def agreement_page(scene: str, entry: dict, cases: Iterable[CaseResult | dict]) -> str:
    """A scene's agreement (``entry``, of ``results.json``'s ``agreement``): the renderer x
    renderer matrix, the splits, and each oracle's rule counts and cases (of ``cases``, the
    run's records).

    >>> page = agreement_page("cube", {"names": ["reference", "vtk"], "counts": [[0, 2], [2, 0]],
    ...                                "level": "instance", "pixels": 2}, [])
    >>> '<td class="num zero"><span title="0">0</span></td>' in page
    True
    """
    names = [str(name) for name in entry.get("names") or []]
    oracles = names[1:]
    own = [c for c in map(as_case, cases) if c.scene == scene and c.oracle in oracles]
    left_out = entry.get("left_out")
    return render(
        "agreement.html", heading=f"Agreement: {scene}", scene=scene, entry=entry,
        names=names, oracles=oracles, own_cases=[c.to_json() for c in own],
        agreement_meaning=AGREEMENT_MEANING,
        counts=[(name, [(count, bool(_count(count))) for count in row])
                for name, row in zip(names, entry.get("counts") or [])],
        rule_counts=_rule_counts(own), left_out_renders=left_out
        if isinstance(left_out, dict) else {})


def _rule_counts(cases: list[CaseResult]) -> dict[str, dict[str, float]]:
    """Per rule or pixel class, the largest count each oracle's cases give on the scene (they
    measure one comparison)."""
    table: dict[str, dict[str, float]] = {}
    for entry in cases:
        metrics, rules = entry.metrics or {}, entry.rules or {}
        counts = {**{name: metrics[name] for name in PIXEL_CLASSES if name in metrics},
                  **rules}
        for name, count in counts.items():
            if isinstance(count, (int, float)) and not isinstance(count, bool):
                cell = table.setdefault(str(name), {})
                oracle = str(entry.oracle)
                cell[oracle] = max(cell.get(oracle, count), count)
    return table
