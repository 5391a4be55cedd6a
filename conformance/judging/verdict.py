"""The harness's judgement of a measurement: the only place a case gets its status.

The case's criterion judges its metric; every ``expect`` condition must hold too (a failing
condition fails the case, whatever the main criterion says). The verdict's reason names what
failed, or for a known divergence why the two sides differ and by how much.

The run judges each case with :func:`judge_case`; ``conformance compare`` and the pytest plugin's
``assert_conforms`` judge a scene's checks (``conformance.judging.scene_checks``: the run's criteria
for the scene's content and the oracle) with :func:`judge_checks`, which judges each check as a case
and combines them: one judge for every way a render is compared.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from conformance.judging.measurement import Measurement
from conformance.judging.statuses import FAIL, KNOWN_DIVERGENCE, PASS, QUALITY_WARNING

# How bad a check's status is, for the status of several checks together: the worst one.
_SEVERITY = {PASS: 0, KNOWN_DIVERGENCE: 1, QUALITY_WARNING: 2, FAIL: 3}


@dataclass(frozen=True)
class Verdict:
    status: str
    value: float | None
    reason: str
    conditions: tuple[dict, ...] = ()


def judge_case(case, measurement: Measurement) -> Verdict:
    """Judge ``measurement`` against ``case``'s criterion and expectations.

    >>> from conformance.judging.criteria import AtMost, Exact
    >>> from conformance.registry import Case
    >>> declared = Case("HSR-07", "s", "o", "a", AtMost(1), lambda o: None, "n",
    ...                 expect=(("rules.edge", Exact(2)),))
    >>> judge_case(declared, Measurement({"a": 0.5}, rules={"edge": 3})).status
    'fail'
    """
    value = measurement.value(case.metric)
    status, reason = _bound(case.criterion, measurement).judge(value)
    conditions = []
    failed = []
    for key, criterion in case.expect:
        observed = measurement.value(key)
        outcome, why = _bound(criterion, measurement).judge(observed)
        conditions.append({"metric": key, "value": observed, "criterion": criterion.to_json(),
                           "status": outcome})
        if outcome == FAIL:
            failed.append(f"{key} {why}")
    if failed:
        reason = "; ".join(failed) + (f"; {reason}" if reason else "")
        status = FAIL
    return Verdict(status, value, reason, tuple(conditions))


def _bound(criterion, measurement: Measurement):
    """``criterion``, or for one whose band the measurement predicts (``PredictedDivergence``)
    the criterion bound to it."""
    bind = getattr(criterion, "bind", None)
    return bind(measurement) if bind is not None else criterion


@dataclass(frozen=True)
class Judgement:
    """The verdicts of several checks of one comparison, and their combined status (the worst:
    fail, then quality-warning, then known-divergence, then pass)."""
    status: str
    verdicts: tuple[tuple[Any, Verdict], ...]      # (check, its verdict)

    def failures(self) -> list[str]:
        """One line per check that did not pass or diverge as known."""
        return [f"{check.name}: {check.metric} = {_number(verdict.value)} (criterion "
                f"{check.criterion.text()}): {verdict.reason}"
                for check, verdict in self.verdicts
                if verdict.status not in (PASS, KNOWN_DIVERGENCE)]

    def to_json(self) -> list[dict]:
        """Each check's name, metric, criterion and verdict, for ``compare --json``."""
        return [{"check": check.name, "metric": check.metric,
                 "criterion": check.criterion.to_json(), "status": verdict.status,
                 "value": verdict.value, "reason": verdict.reason,
                 "conditions": list(verdict.conditions)}
                for check, verdict in self.verdicts]


def _number(value) -> str:
    return f"{value:.6g}" if isinstance(value, (int, float)) else str(value)


def judge_checks(checks, measurement: Measurement) -> Judgement:
    """Judge each of ``checks`` (objects with ``name``, ``metric``, ``criterion`` and ``expect``,
    as a case has) with :func:`judge_case`; the status is the worst of theirs.

    >>> from types import SimpleNamespace as Check
    >>> from conformance.judging.criteria import AtMost, KnownDivergence
    >>> checks = (Check(name="depth", metric="d", criterion=AtMost(1e-4), expect=()),
    ...           Check(name="colour", metric="c", expect=(),
    ...                 criterion=KnownDivergence(110, 125, "Gouraud loses highlights")))
    >>> judged = judge_checks(checks, Measurement({"d": 2e-5, "c": 116.8}))
    >>> judged.status, judged.failures()
    ('known-divergence', [])
    >>> judge_checks(checks, Measurement({"d": 3e-4, "c": 116.8})).failures()
    ['depth: d = 0.0003 (criterion <= 0.0001): value 0.0003 > 0.0001']
    """
    verdicts = tuple((check, judge_case(check, measurement)) for check in checks)
    worst = max((verdict.status for _, verdict in verdicts), key=_SEVERITY.__getitem__,
                default=PASS)
    return Judgement(worst, verdicts)
