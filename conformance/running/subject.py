"""A renderer under test in the reference's place: ``conformance run --subject NAME``.

The subject is a 3D oracle (built-in or another package's entry point, ``oracles.ORACLES``)
whose render stands where the reference's stood in the 3D scene cases: every case whose
measurement compares a scene's render with an oracle's (``SUBJECT_MEASURES``, the tables of
``conformance.cases.geometry_3d``) is run with the subject's render against the same production
oracles, with the same criteria. The cases that measure the reference's own internals (culling
alone, its ray caster, its lighting terms) have no subject counterpart and are left out.

What stays the reference's: the scene's projected geometry (the screen triangles, their edges,
keys and depth planes of :class:`reference_impl.framebuffer.RenderResult`), which the harness
classifies the differing pixels by (``conformance.judging.pixel_classes``). It is a property of the
scene, not of a rasteriser: the subject's buffers (colour, depth, ids, triangle ids) are what is
judged, and a pixel is excused only within 1/256 px of the scene's true edges, where the
subject's own coverage is checked against the exact point-in-triangle test
(``silhouette.band_against_geometry``), so the subject's tie rule is judged too.

A subject may also provide 2D functions, methods of its class named as in :data:`FUNCTIONS`
(the protocol: each function's signature, and the IDs whose cases call it). The cases declared
with ``judges=`` take the function they judge through :func:`judged_function`: the reference's
without a subject, the subject's method with one, and a subject that lacks it is not-supported
there ("not provided" in its grades).

The subject's name reaches the oracles' worker processes through :data:`SUBJECT_ENV` (they are
spawned with the parent's environment), which
:func:`conformance.scene_renders.reference_render` reads.
"""
from __future__ import annotations

import contextlib
import dataclasses
import os
from collections.abc import Collection, Iterable

from conformance.judging.statuses import FAILING, JUDGED, NOT_SUPPORTED
from conformance.registry import Case
from reference_impl.framebuffer import RenderResult
from reference_impl.scene.model import Scene

SUBJECT_ENV = "CONFORMANCE_SUBJECT"
# The geometry of the scene that the harness classifies pixels by (module docstring).
GEOMETRY_FIELDS = ("edges", "triangles", "triangle_keys", "triangle_planes")


def subject_name() -> str | None:
    """The subject of this run (:data:`SUBJECT_ENV`), or None: the reference.

    >>> subject_name() is None            # no subject: the reference is judged
    True
    """
    return os.environ.get(SUBJECT_ENV) or None


@contextlib.contextmanager
def subject_environment(name: str | None):
    """:data:`SUBJECT_ENV` set to ``name`` for the block (None: removed, the reference judged),
    what the workers spawned in it inherit, and restored after it.

    >>> with subject_environment("example"):
    ...     subject_name()
    'example'
    >>> subject_name() is None
    True
    """
    before = os.environ.pop(SUBJECT_ENV, None)
    if name is not None:
        os.environ[SUBJECT_ENV] = name
    try:
        yield
    finally:
        if before is None:
            os.environ.pop(SUBJECT_ENV, None)
        else:
            os.environ[SUBJECT_ENV] = before


_ADAPTERS: dict = {}

# The subject protocol's 2D functions: name -> (the IDs whose cases judge it, its signature).
# The coordinates are skimage.draw's: r the row (down), c the column; the pixels are returned as
# two integer arrays, in any order unless the signature says otherwise.
FUNCTIONS = {
    "line": (("LINE-02",), "line(r0, c0, r1, c1) -> (rr, cc): the pixels of the segment's "
                           "8-connected line from (r0, c0) to (r1, c1), both ends included"),
    "circle_perimeter": (("CIRC-01",), "circle_perimeter(r, c, radius) -> (rr, cc): the "
                                       "pixels of the circle of integer radius about (r, c)"),
}


def _adapter(name: str):
    from oracles import get_oracle
    if name not in _ADAPTERS:
        _ADAPTERS[name] = get_oracle(name)
    return _ADAPTERS[name]


def judged_function(name: str, reference):
    """The function a case judges under the protocol's ``name``: ``reference`` (the
    reference's own) when no subject is judged, else the subject's method of that name; a
    subject without it raises ``NotSupported`` naming the function and its signature.

    >>> from reference_impl.raster.lines import line_simple
    >>> judged_function("line", line_simple) is line_simple        # no subject
    True
    """
    if name not in FUNCTIONS:
        raise KeyError(f"{name!r} is not a function of the subject protocol "
                       f"({', '.join(FUNCTIONS)})")
    subject = subject_name()
    if subject is None or subject == "reference":
        return reference
    from oracles import NotSupported
    provided = getattr(_adapter(subject), name, None)
    if not callable(provided):
        raise NotSupported(f"the subject {subject} provides no {FUNCTIONS[name][1]}")
    return provided


def subject_render(name: str, scene: Scene, reference: RenderResult) -> RenderResult:
    """The subject ``name``'s render of ``scene``, with ``reference``'s geometry of the scene
    (:data:`GEOMETRY_FIELDS`) in place of whatever the subject gave; a scene the subject
    refuses raises ``NotSupported`` naming the subject.

    >>> from reference_impl.pipeline import render
    >>> from reference_impl.scene.examples import one_triangle
    >>> mine = render(one_triangle())
    >>> subject_render("reference", one_triangle(), mine) is mine      # the reference itself
    True
    """
    if name == "reference":
        return reference
    from oracles import NotSupported
    try:
        theirs = _adapter(name).render(scene)
    except NotSupported as exc:
        raise NotSupported(f"the subject {name} does not render {scene.name}: {exc}") from None
    return dataclasses.replace(theirs, **{field: getattr(reference, field)
                                          for field in GEOMETRY_FIELDS})


def subject_cases(cases: Iterable[Case], subject: str, measures: Collection) -> list[Case]:
    """The cases of ``cases`` a subject is judged by: those measured by one of ``measures``
    (the measurements that compare a scene's render with an oracle's:
    ``conformance.cases.geometry_3d.SUBJECT_MEASURES``) and those judging a function of the
    protocol (``judges``), against an oracle other than the subject itself."""
    return [case for case in cases if (case.measure in measures or case.judges)
            and case.oracle != subject]


def grades(records: Iterable[dict]) -> dict[str, dict]:
    """Per algorithm ID of ``records`` (a run's cases): ``grade`` ("fail" when a case fails,
    crashes or times out; "pass" when every judged case passed; "not provided" when no case
    was judged: the subject or the oracles refused them all), the count of each status, and
    the failing records.

    >>> grades([{"algorithm": "HSR-07", "status": "fail"}, {"algorithm": "HSR-07",
    ...          "status": "pass"}, {"algorithm": "VIEW-04", "status": "not-supported"}])["VIEW-04"]
    {'grade': 'not provided', 'counts': {'not-supported': 1}, 'failures': []}
    """
    table: dict[str, dict] = {}
    for record in records:
        entry = table.setdefault(record["algorithm"], {"grade": "", "counts": {},
                                                       "failures": []})
        entry["counts"][record["status"]] = entry["counts"].get(record["status"], 0) + 1
        if record["status"] in FAILING:
            entry["failures"].append(record)
    for entry in table.values():
        judged = any(status in JUDGED for status in entry["counts"])
        entry["grade"] = ("fail" if entry["failures"] else "pass" if judged else
                          "not provided" if set(entry["counts"]) <= {NOT_SUPPORTED} else
                          "skipped")
    return dict(sorted(table.items()))
