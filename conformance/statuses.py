"""The statuses a case can end in. Only the harness (``conformance.verdict``) assigns them."""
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
# The statuses a criterion gives (conformance.verdict); the others say why nothing was judged.
JUDGED = frozenset({PASS, FAIL, QUALITY_WARNING, KNOWN_DIVERGENCE})
