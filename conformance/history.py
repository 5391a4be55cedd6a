"""A run-to-run history: one JSON line per run, with each case's status, value and time."""
from __future__ import annotations

import json
from pathlib import Path


def append_history(results: dict, path: Path):
    """Append this run's summary to ``path`` (JSON lines), creating it if needed."""
    run = results["run"]
    entry = {"commit": run["commit"], "date": run["date"], "duration_s": run["duration_s"],
             "cases": {c["key"]: [c["status"], c["value"], c["seconds"]]
                       for c in results["cases"]}}
    with path.open("a", encoding="utf-8") as stream:
        stream.write(json.dumps(entry, allow_nan=False) + "\n")


def read_history(path: Path) -> list[dict]:
    if not path.exists():
        return []
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]
