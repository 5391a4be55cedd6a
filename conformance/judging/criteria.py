"""Criteria: how the harness judges a measured value.

A case declares its criterion next to its metric; the measurement never decides. Every criterion
has the same interface (dEQP's comparators do the same): ``judge(value) -> (status, reason)``,
``text()`` for people and ``to_json()`` for ``results.json``. A value that is NaN or missing was
not measured, which is always a failure: a case that measured nothing cannot pass.

- :class:`AtMost`, :class:`AtLeast`: a bound, with an optional looser one that turns a miss into a
  quality warning;
- :class:`Within`: a band ``[low, high]``;
- :class:`Exact`: one value (counts, classes);
- :class:`KnownDivergence`: two algorithms that differ by design. It carries its reason and the
  band it was measured in: a divergence that grows past the band fails, and so does one that
  shrinks below it, since the course says the two must differ by that much (a reference that
  stops differing has changed too);
- :class:`PredictedDivergence`: a known divergence on a scene where it was never measured, its
  band predicted from another measured value (the reference's own side of the difference).

>>> AtMost(0).judge(0)
('pass', '')
>>> AtMost(1e-4).judge(3e-4)[0]
'fail'
>>> KnownDivergence(70, 90, "VTK lights each fragment").judge(80.7)[0]
'known-divergence'
>>> KnownDivergence(70, 90, "VTK lights each fragment").judge(0.4)[0]
'fail'
"""
from __future__ import annotations

import math
import operator
from dataclasses import dataclass, fields
from typing import ClassVar

from conformance.judging.statuses import FAIL, KNOWN_DIVERGENCE, PASS, QUALITY_WARNING


def _fmt(value) -> str:
    return f"{value:.6g}" if isinstance(value, float) else str(value)


def _unmeasured(value) -> bool:
    return value is None or (isinstance(value, float) and math.isnan(value))


# The two directions of a bound: its JSON kind, the symbol of a miss, and the verb that says a
# value is past the strict bound, with the comparison that holds on the bound's side.
_DIRECTIONS = {"<=": ("at_most", ">", "exceeds", operator.le),
               ">=": ("at_least", "<", "misses", operator.ge)}


@dataclass(frozen=True)
class _Bound:
    """A one-sided bound ``value <symbol> bound``, with an optional ``loose`` one that turns a
    miss into a quality warning; :class:`AtMost` and :class:`AtLeast` are its two directions."""
    bound: float
    loose: float | None = None
    SYMBOL: ClassVar[str]

    def judge(self, value) -> tuple[str, str]:
        _, miss, verb, meets = _DIRECTIONS[self.SYMBOL]
        if _unmeasured(value):
            return FAIL, "nothing was measured (value is NaN)"
        if meets(value, self.bound):
            return PASS, ""
        if self.loose is not None and meets(value, self.loose):
            return QUALITY_WARNING, (f"value {_fmt(value)} {verb} the strict bound "
                                     f"{_fmt(self.bound)} but meets the loose bound "
                                     f"{_fmt(self.loose)}")
        return FAIL, f"value {_fmt(value)} {miss} {_fmt(self.bound)}"

    def text(self) -> str:
        loose = f" (loose {_fmt(self.loose)})" if self.loose is not None else ""
        return f"{self.SYMBOL} {_fmt(self.bound)}{loose}"

    @property
    def threshold(self):
        return self.bound

    def to_json(self) -> dict:
        return {"kind": _DIRECTIONS[self.SYMBOL][0], "bound": self.bound, "loose": self.loose,
                "text": self.text()}


@dataclass(frozen=True)
class AtMost(_Bound):
    """Pass when ``value <= bound``; a quality warning when only ``value <= loose`` holds.

    >>> AtMost(1, loose=2).judge(1.5)
    ('quality-warning', 'value 1.5 exceeds the strict bound 1 but meets the loose bound 2')
    >>> AtMost(0).text()
    '<= 0'
    """
    SYMBOL: ClassVar[str] = "<="


@dataclass(frozen=True)
class AtLeast(_Bound):
    """Pass when ``value >= bound``; a quality warning when only ``value >= loose`` holds.

    >>> AtLeast(0.99).judge(0.995)
    ('pass', '')
    >>> AtLeast(0.99).judge(0.9)
    ('fail', 'value 0.9 < 0.99')
    """
    SYMBOL: ClassVar[str] = ">="


@dataclass(frozen=True)
class _Band:
    """A band ``[low, high]`` of values, which may not be empty: :class:`Within` and
    :class:`KnownDivergence` judge against one."""
    low: float
    high: float
    KIND: ClassVar[str]
    WORDS: ClassVar[str]            # what the text says before the band

    def __post_init__(self):
        if not self.low <= self.high:
            raise ValueError(f"empty band [{self.low}, {self.high}]")

    def band(self) -> str:
        return f"[{_fmt(self.low)}, {_fmt(self.high)}]"

    def text(self) -> str:
        return f"{self.WORDS} {self.band()}"

    @property
    def threshold(self):
        return [self.low, self.high]

    def to_json(self) -> dict:
        return {"kind": self.KIND, **{f.name: getattr(self, f.name) for f in fields(self)},
                "text": self.text()}


@dataclass(frozen=True)
class Within(_Band):
    """Pass when ``low <= value <= high``.

    >>> Within(1.0, 2.0).judge(2.5)
    ('fail', 'value 2.5 outside [1, 2]')
    """
    KIND: ClassVar[str] = "within"
    WORDS: ClassVar[str] = "in"

    def judge(self, value) -> tuple[str, str]:
        if _unmeasured(value):
            return FAIL, "nothing was measured (value is NaN)"
        if self.low <= value <= self.high:
            return PASS, ""
        return FAIL, f"value {_fmt(value)} outside {self.band()}"


@dataclass(frozen=True)
class Exact:
    """Pass when ``value == expected`` (counts, classes, identical pixel sets).

    >>> Exact(0).judge(3)
    ('fail', 'value 3 != 0')
    """
    expected: float

    def judge(self, value) -> tuple[str, str]:
        if _unmeasured(value):
            return FAIL, "nothing was measured (value is NaN)"
        if value == self.expected:
            return PASS, ""
        return FAIL, f"value {_fmt(value)} != {_fmt(self.expected)}"

    def text(self) -> str:
        return f"== {_fmt(self.expected)}"

    @property
    def threshold(self):
        return self.expected

    def to_json(self) -> dict:
        return {"kind": "exact", "expected": self.expected, "text": self.text()}


@dataclass(frozen=True)
class KnownDivergence(_Band):
    """Two algorithms that differ by design, by an amount measured to lie in ``[low, high]``.

    ``reason`` says why they differ. Inside the band the status is ``known-divergence``; outside
    it the case fails: grown past ``high`` (something else changed too) or shrunk below ``low``
    (the difference the convention predicts is gone, so one side no longer does what its
    convention says). The band is set from the value measured when the divergence was
    documented, wide enough for the renderer's rounding only; the measured value is given next
    to each declaration.

    >>> KnownDivergence(0.0, 0.0, "thicker circles by design").judge(0)
    ('known-divergence', 'thicker circles by design (measured 0, bound [0, 0])')
    >>> KnownDivergence(110, 125, "Gouraud loses highlights").judge(180.4)[1]
    'divergence 180.4 grew past its measured bound [110, 125]: Gouraud loses highlights'
    """
    reason: str
    KIND: ClassVar[str] = "known_divergence"
    WORDS: ClassVar[str] = "known divergence in"

    def __post_init__(self):
        super().__post_init__()
        if not self.reason:
            raise ValueError("a known divergence needs its reason")

    def judge(self, value) -> tuple[str, str]:
        if _unmeasured(value):
            return FAIL, f"nothing was measured (value is NaN): {self.reason}"
        band = self.band()
        if value > self.high:
            return FAIL, (f"divergence {_fmt(value)} grew past its measured bound {band}: "
                          f"{self.reason}")
        if value < self.low:
            return FAIL, (f"divergence {_fmt(value)} fell below its measured bound {band}, where "
                          f"the convention predicts it: {self.reason}")
        return KNOWN_DIVERGENCE, f"{self.reason} (measured {_fmt(value)}, bound {band})"


@dataclass(frozen=True)
class PredictedDivergence:
    """A known divergence whose band is predicted from the measurement, not measured once.

    Where a renderer's convention differs from the course's on a scene nobody measured (a user's
    scene), the size of the difference can still be predicted from the reference alone: the
    course's render against the course's model evaluated as the renderer evaluates it. When the
    renderer agrees with that model within ``slack`` at every pixel (a condition the check must
    expect too), the triangle inequality puts the divergence within ``slack`` of the prediction.
    :meth:`bind` reads the prediction (metric ``prediction``) and returns the
    :class:`KnownDivergence` that judges; ``conformance.judging.verdict`` binds it before judging.

    >>> from conformance.judging.measurement import Measurement
    >>> rule = PredictedDivergence("predicted", 1.0, "VTK lights each fragment")
    >>> rule.bind(Measurement({"predicted": 40.0})).judge(40.6)
    ('known-divergence', 'VTK lights each fragment (measured 40.6, bound [39, 41], predicted)')
    """
    prediction: str
    slack: float
    reason: str

    def bind(self, measurement) -> KnownDivergence:
        """The known divergence of band ``prediction +- slack`` (not below 0), read off
        ``measurement``; an unmeasured prediction gives a band that nothing meets."""
        predicted = measurement.value(self.prediction)
        if _unmeasured(predicted):
            return KnownDivergence(math.inf, math.inf, f"{self.reason} (no prediction measured)")
        return _Predicted(max(0.0, predicted - self.slack), predicted + self.slack, self.reason)

    def text(self) -> str:
        return f"known divergence predicted by {self.prediction} +- {_fmt(self.slack)}"

    @property
    def threshold(self):
        return self.slack

    def to_json(self) -> dict:
        return {"kind": "predicted_divergence", "prediction": self.prediction,
                "slack": self.slack, "reason": self.reason, "text": self.text()}


@dataclass(frozen=True)
class _Predicted(KnownDivergence):
    """A :class:`KnownDivergence` whose band was predicted: its reason says so."""

    def judge(self, value) -> tuple[str, str]:
        status, reason = super().judge(value)
        if status == KNOWN_DIVERGENCE:
            reason = reason[:-1] + ", predicted)"
        return status, reason


# A criterion that judges a value alone, and any criterion (one may read the measurement).
ValueCriterion = AtMost | AtLeast | Within | Exact | KnownDivergence
Criterion = ValueCriterion | PredictedDivergence
