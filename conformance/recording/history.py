"""The JSON-lines history (``history.jsonl``, one line a run: each case's status, value and
time) that runs wrote before the store: read once into the store
(:func:`conformance.recording.store.import_history_jsonl`), which is the one history now.

A line that cannot be read (a run killed while appending it, a hand edit) must not block the
next run: :func:`read_history` moves the damaged file aside
(:func:`conformance.recording.healing.move_aside`, one line on stderr) and writes a fresh one
holding the lines it could read, in their order.
"""
from __future__ import annotations

import json
import os
from pathlib import Path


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
