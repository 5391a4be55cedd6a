"""The statuses a case can end in. Only the harness (``conformance.judging.verdict``) assigns
them."""
from __future__ import annotations

PASS = "pass"
FAIL = "fail"
QUALITY_WARNING = "quality-warning"      # fails the strict bound, passes a looser one
KNOWN_DIVERGENCE = "known-divergence"    # a documented convention difference, within its bound
NOT_SUPPORTED = "not-supported"          # the oracle refused this input at run time
SKIPPED = "skipped"                      # the oracle is not installed here
CRASH = "crash"
TIMEOUT = "timeout"

STATUSES = (PASS, FAIL, QUALITY_WARNING, KNOWN_DIVERGENCE, NOT_SUPPORTED, SKIPPED, CRASH, TIMEOUT)
FAILING = frozenset({FAIL, CRASH, TIMEOUT})
NEEDS_REASON = frozenset({QUALITY_WARNING, KNOWN_DIVERGENCE, NOT_SUPPORTED, SKIPPED, CRASH,
                          TIMEOUT, FAIL})
# The statuses a criterion gives (conformance.judging.verdict); the others say why nothing was
# judged.
JUDGED = frozenset({PASS, FAIL, QUALITY_WARNING, KNOWN_DIVERGENCE})

# Worst first: a matrix cell takes the colour of the worst status of its cases and lists its
# counts in this order. Not-supported and skipped judged nothing, so they rank below pass and
# colour a cell only when it holds nothing else: ranked above pass, they painted HSR-07 x
# pyrender "not-supported" over its 102 passing cases, and a reader took the Z-buffer for
# unjudged (issue 23). The counts beside the colour keep the unjudged cases in sight.
SEVERITY = (CRASH, TIMEOUT, FAIL, QUALITY_WARNING, KNOWN_DIVERGENCE, PASS, NOT_SUPPORTED, SKIPPED)


def _rank(status: str) -> int:
    # An unknown status ranks as the worst: a report must never make it look harmless.
    return SEVERITY.index(status) if status in SEVERITY else -1


def worst_status(statuses) -> str:
    """The worst of ``statuses`` by :data:`SEVERITY` (an unknown one is worse than any).

    >>> worst_status(["pass", "not-supported", "fail"]), worst_status(["pass", "odd"])
    ('fail', 'odd')
    """
    return min(statuses, key=_rank)


def status_counts(statuses) -> dict[str, int]:
    """How many of ``statuses`` are of each status, worst first (:data:`SEVERITY`; an unknown
    status before all, as :func:`_rank` ranks it): the first key is the one a cell shows.

    >>> status_counts(["pass", "not-supported", "pass", "fail"])
    {'fail': 1, 'pass': 2, 'not-supported': 1}
    >>> next(iter(status_counts(["not-supported", "pass"])))
    'pass'
    """
    counts: dict[str, int] = {}
    for status in statuses:
        counts[str(status)] = counts.get(str(status), 0) + 1
    return dict(sorted(counts.items(), key=lambda item: (_rank(item[0]), item[0])))
