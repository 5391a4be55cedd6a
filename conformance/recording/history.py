"""A run-to-run history: one JSON line per run, with each case's status, value and time.

A line that cannot be read (a run killed while appending it, a hand edit) must not block the
next run: :func:`read_history` moves the damaged file aside
(:func:`conformance.recording.healing.move_aside`, one line on stderr) and writes a fresh one
holding the lines it could read, in their order.
"""
from __future__ import annotations

import json
import os
from pathlib import Path


def append_history(results: dict, path: Path):
    """Append this run's summary to ``path`` (JSON lines), creating it if needed."""
    run = results["run"]
    entry = {"commit": run["commit"], "date": run["date"], "duration_s": run["duration_s"],
             "cases": {c["key"]: [c["status"], c["value"], c["seconds"]]
                       for c in results["cases"]}}
    from conformance.recording import jsonsafe
    with path.open("a", encoding="utf-8") as stream:      # strict JSON: no NaN, no Infinity
        stream.write(jsonsafe.dumps(entry) + "\n")


def read_history(path: Path, report=None) -> list[dict]:
    """The runs of ``path`` (JSON lines), oldest first; a damaged file is healed first.

    A line is a run when it is a JSON object whose ``cases`` map each key to ``[status, value,
    seconds]``. When a line is not, or the file is not UTF-8 text or not a regular file, the
    file is moved aside with the reason (``report``: :func:`conformance.recording.healing.warn` by
    default) and a fresh one holds the lines that were runs.

    >>> read_history(Path("no-such-folder/history.jsonl"))
    []
    """
    from conformance.recording.healing import move_aside, warn, write_atomically
    path = Path(path)
    if not os.path.lexists(path):
        return []
    entries, damage = _parse(path)
    if damage:
        move_aside(path, damage, report or warn)
        from conformance.recording.jsonsafe import dumps
        write_atomically("".join(dumps(entry) + "\n" for entry in entries), path)
    return entries


def _parse(path: Path) -> tuple[list[dict], str]:
    """The runs of the file and, when some of it is not a run, why (else "")."""
    if not path.is_file():
        return [], "not a regular file"
    try:
        text = path.read_bytes().decode("utf-8")
    except UnicodeDecodeError as exc:
        return [], f"not UTF-8 text (byte {exc.start})"
    except OSError as exc:
        return [], f"cannot be read ({exc.strerror or type(exc).__name__})"
    entries, bad = [], []
    for number, line in enumerate(text.splitlines(), 1):
        if not line.strip():
            continue
        try:
            entry = json.loads(line)
        except json.JSONDecodeError as exc:
            bad.append(f"line {number} is not JSON ({exc.msg})")
        except (ValueError, RecursionError) as exc:      # a huge integer, a deep nesting
            bad.append(f"line {number} is not JSON ({type(exc).__name__})")
            continue
        if _is_run(entry):
            entries.append(entry)
        else:
            bad.append(f"line {number} is not a run's summary")
    return entries, "; ".join(bad[:3]) + (f" (and {len(bad) - 3} more)" if len(bad) > 3 else "")


def _is_run(entry) -> bool:
    return (isinstance(entry, dict) and isinstance(entry.get("cases"), dict)
            and all(isinstance(v, list) and len(v) == 3 and isinstance(v[0], str)
                    for v in entry["cases"].values()))


def changes_since(previous: dict | None, results: dict) -> list[dict]:
    """Cases whose status changed since the previous run (new cases are not listed).

    Each change is ``{"key", "before", "after", "regression"}``; a regression is a case that
    was not failing and now fails, crashes or times out.
    """
    from conformance.judging.statuses import FAILING
    if not previous:
        return []
    changes = []
    for case in results["cases"]:
        before = previous["cases"].get(case["key"])
        if before and before[0] != case["status"]:
            changes.append({"key": case["key"], "before": before[0], "after": case["status"],
                            "regression": case["status"] in FAILING and before[0] not in FAILING})
    return changes
