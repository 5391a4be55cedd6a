"""What changed since the previous run, read from the folder's store (``history.sqlite``).

The store (:mod:`conformance.recording.store`) is the one history of a folder: every run with
each case's status, value and time. A run's changes are the cases whose status differs from
the latest complete run before it; the run prints them and the report lists them.
"""
from __future__ import annotations

import sqlite3

from conformance.recording.results import Results, Run, as_run, cases_of


def previous_statuses(connection: sqlite3.Connection, run: Run | dict
                      ) -> dict[str, str] | None:
    """Each case's status in the latest complete run of the store that is not ``run`` (its
    commit and date: a resumed run is the same run), or None when there is none.

    >>> from conformance.recording.store import open_store, record_results
    >>> store = open_store(":memory:")
    >>> for date, status in [("1", "pass"), ("2", "fail")]:
    ...     _ = record_results(store, {"run": {"commit": "c", "date": date}, "cases": [
    ...         {"key": "k", "status": status, "value": 0.5}]})
    >>> previous_statuses(store, {"commit": "c", "date": "2"})
    {'k': 'pass'}
    >>> previous_statuses(store, {"commit": "c", "date": "1"})
    {'k': 'fail'}
    >>> previous_statuses(open_store(":memory:"), {"commit": "c", "date": "1"}) is None
    True
    """
    latest = latest_runs(connection, 1, other_than=as_run(run))
    if not latest:
        return None
    return dict(connection.execute("SELECT key, status FROM case_results WHERE run_id = ?",
                                   latest).fetchall())


def latest_runs(connection: sqlite3.Connection, count: int = 2,
                other_than: Run | None = None) -> list[int]:
    """Ids of the latest complete runs with case results, newest first; none of them of the
    commit and date of ``other_than``.

    >>> from conformance.recording.store import open_store, record_results
    >>> store = open_store(":memory:")
    >>> for date in ("1", "2"):
    ...     _ = record_results(store, {"run": {"commit": "c", "date": date}, "cases": [
    ...         {"key": "k", "status": "pass"}]})
    >>> latest_runs(store), latest_runs(store, other_than=as_run({"commit": "c", "date": "2"}))
    ([2, 1], [1])
    """
    # NULLs match nothing excluded: every run has a commit and a date in the store.
    commit, date = ((other_than.commit or "unknown", other_than.date or "")
                    if other_than is not None else (None, None))
    return [r for (r,) in connection.execute(
        "SELECT id FROM runs WHERE complete = 1 AND kind IN ('conformance', 'history.jsonl') "
        "AND NOT (commit_id IS ? AND date IS ?) "
        "AND EXISTS (SELECT 1 FROM case_results c WHERE c.run_id = runs.id) "
        "ORDER BY date DESC, id DESC LIMIT ?", (commit, date, count))]


def changes_since(previous: dict[str, str] | None, results: Results | dict) -> list[dict]:
    """Cases whose status changed since the previous run's (``previous``: each case's status,
    :func:`previous_statuses`); new cases are not listed.

    Each change is ``{"key", "before", "after", "regression"}``; a regression is a case that
    was not failing and now fails, crashes or times out.

    >>> changes_since({"a": "pass", "b": "pass"}, {"cases": [
    ...     {"key": "a", "status": "fail"}, {"key": "b", "status": "pass"},
    ...     {"key": "c", "status": "fail"}]})
    [{'key': 'a', 'before': 'pass', 'after': 'fail', 'regression': True}]
    """
    from conformance.judging.statuses import FAILING
    if not previous:
        return []
    changes = []
    for case in cases_of(results):
        before = previous.get(case.key)
        if before and before != case.status:
            changes.append({"key": case.key, "before": before, "after": case.status,
                            "regression": case.status in FAILING and before not in FAILING})
    return changes
