"""Resuming a run: which records of the folder's previous results.json may be kept.

A record is kept when it was measured at this commit for this subject, its case is declared
now with the same metric, criterion and expectations, it was not skipped (an oracle may have
been installed since), and it holds: its checksum matches, its key appears once, and judged
again from its own values by the case's current criterion it gets the status and value it
says. Every other record is run again, and each doubt is said in one line.
"""
from __future__ import annotations

import json
import math
import os
from datetime import datetime, timezone
from pathlib import Path

from conformance.judging.measurement import Measurement
from conformance.judging.statuses import SKIPPED
from conformance.judging.verdict import judge_case
from conformance.recording import jsonsafe
from conformance.recording.results import CaseResult
from conformance.registry import Case
from conformance.running.execution import json_number


def kept_records(path: Path, run: dict, cases: list[Case], progress) -> dict[str, CaseResult]:
    """The records of ``path`` worth keeping, by key (the module's rule; the doubts are
    :func:`_doubt`'s); ``run`` (the JSON of the run going on) takes over the previous run's
    date, time and oracles."""
    from conformance.recording.records import ResultsError
    from conformance.recording.results import Results
    if not os.path.lexists(path):
        progress(f"resume: no {path} yet; running every case")
        return {}
    try:
        previous = Results.load(path, unique_keys=False)
    except ResultsError as exc:
        progress(f"resume: {exc}; running every case")
        return {}
    before, records = previous.run, previous.cases
    if run["commit"] == "unknown" or before.commit != run["commit"]:
        progress(f"resume: {path} is from commit {before.commit}, not {run['commit']}; "
                 f"running every case")
        return {}
    if before.subject != run.get("subject"):
        progress(f"resume: {path} judged {before.subject or 'the reference'}, not "
                 f"{run.get('subject') or 'the reference'}; running every case")
        return {}
    declared = {c.key: c for c in cases}
    counts: dict[str, int] = {}
    for record in records:
        counts[record.key] = counts.get(record.key, 0) + 1
    kept = {}
    for record in records:
        key = record.key
        if key not in declared or record.status == SKIPPED \
                or not _same_declaration(declared[key], record):
            continue
        doubt = "its key appears twice" if counts[key] > 1 else _doubt(declared[key], record)
        if doubt:
            progress(f"resume: {key}: {doubt}; running it again")
        else:
            kept[key] = record
    run["date"] = before.date if "date" in before.fields else run["date"]
    run["earlier_s"] = float(before.duration_s or 0)
    # The circuits are opened again by the kept records themselves, replayed in order.
    run["oracles"] = {name: {k: v for k, v in info.items() if k != "circuit"}
                      for name, info in (before.oracles or {}).items()}
    run["resumed"] = [*(before.resumed or []), {"date": _now(), "kept": len(kept)}]
    progress(f"resume: keeping {len(kept)} of {len(cases)} cases measured at {run['commit']} "
             f"since {run['date']}")
    return kept


def _doubt(case: Case, record: CaseResult) -> str | None:
    """Why ``record`` cannot be kept on a resume, or None: its seal is broken, or the case's
    criterion, judging the values it holds, gives another status or value."""
    from conformance.judging.statuses import JUDGED
    problem = record.seal_problem()
    if problem:
        return problem
    if record.status not in JUDGED:     # a crash, a refusal: no value to judge again
        return None
    measurement = Measurement(_restored(record.metrics or {}),
                              rules=_restored(record.rules or {}))
    try:
        verdict = judge_case(case, measurement)
    except (KeyError, TypeError, ValueError) as exc:
        return f"its values cannot be judged again ({type(exc).__name__}: {exc})"
    if verdict.status != record.status:
        return (f"judged again from its values it is {verdict.status}, not "
                f"{record.status}")
    written = _restored({"v": record.value, "v_note": record.note("value")})["v"]
    if not _same_number(verdict.value, written):
        return (f"its value {record.value!r} is not that of its metric "
                f"{case.metric} ({verdict.value!r})")
    return None


def _same_number(a, b) -> bool:
    """Equal as JSON writes them, NaN equal to NaN (an unmeasured value is the same twice).

    >>> _same_number(float("nan"), float("nan")), _same_number(12.0, 12), _same_number(1, 2)
    (True, True, False)
    """
    a, b = json_number(a), json_number(b)
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return a == b


def _restored(values: dict) -> dict:
    """``values`` as measured: a ``null`` whose ``<name>_note`` spells a non-finite number
    (``"+inf: ..."``) is that number again, and the notes are dropped.

    >>> _restored({"psnr": None, "psnr_note": "+inf: identical", "ssim": 1})
    {'psnr': inf, 'ssim': 1}
    """
    spelled = {"nan": math.nan, "+inf": math.inf, "-inf": -math.inf}
    out = {}
    for name, value in values.items():
        if name.endswith("_note") and name[:-len("_note")] in values:
            continue
        note = values.get(f"{name}_note")
        if value is None and isinstance(note, str):
            value = spelled.get(note.split(":", 1)[0], None)
        out[name] = value
    return out


def _same_declaration(case: Case, record: CaseResult) -> bool:
    def strict(value):
        return json.loads(jsonsafe.dumps(value))
    expect = record.expect or []
    return (record.metric == case.metric
            and record.criterion == strict(case.criterion.to_json())
            and [(c.get("metric"), c.get("criterion")) for c in expect]
            == [(key, strict(criterion.to_json())) for key, criterion in case.expect])


def _now() -> str:
    return datetime.now(timezone.utc).isoformat(timespec="seconds")
