"""What a case's measurement returns: numbers, rule counts, details and pictures, never a status.

The harness judges a :class:`Measurement` against the case's declared criterion
(``conformance.judging.verdict``), so that the CLI, the report, ``results.json`` and pytest all read
the same verdict, and no case can pass because its own code said so.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np


@dataclass
class Measurement:
    """The result of measuring one case.

    metrics : dict
        Every number measured, under flat names such as ``"silhouette.iou"``; the case's
        ``metric`` is one of these keys.
    rules : dict
        Divergence-rule name -> how many differences the rule explained (pixels, segments).
        Rules are judged too when the case declares an expectation on ``"rules.<name>"``.
    details : dict
        Anything else worth showing (seeds, small tables); JSON-serialisable.
    images : dict
        Named arrays for the case page: float images in [0, 1] (HxW or HxWx3), boolean masks,
        or depth maps (float with inf).
    notes : str
        What was measured, in words, true whatever the verdict (no "passed" or "failed").
    later_images : callable, optional
        Images too costly to make for a measurement nobody may look at, made only when written
        (:meth:`all_images`): ``conformance run`` writes every case's, the tests a failure's.
    renders : dict
        The renders the measurement compared, scene -> renderer (``"reference"`` or the
        oracle's name) -> render: ``conformance run`` saves what of them the agreement across
        oracles needs (``conformance.recording.agreement``), the only place where the renders of one
        scene by every oracle meet. Empty for a case that compares no scene's renders.
    """

    metrics: dict[str, float]
    rules: dict[str, float] = field(default_factory=dict)    # counts, often read from metrics
    details: dict[str, Any] = field(default_factory=dict)
    images: dict[str, np.ndarray] = field(default_factory=dict)
    notes: str = ""
    later_images: Callable[[], dict[str, np.ndarray]] | None = None
    renders: dict[str, dict[str, Any]] = field(default_factory=dict)

    def all_images(self) -> dict[str, np.ndarray]:
        """``images`` and the ``later_images``, made now.

        >>> Measurement({}, images={"a": np.zeros(1)}, later_images=lambda: {"b": np.ones(1)}
        ...             ).all_images()
        {'a': array([0.]), 'b': array([1.])}
        """
        return {**self.images, **(self.later_images() if self.later_images else {})}

    def value(self, key: str):
        """The number called ``key``: a metric, or ``rules.<name>`` for a rule's count.

        >>> Measurement({"a.b": 2.0}, rules={"edge": 3}).value("rules.edge")
        3
        """
        if key in self.metrics:
            return self.metrics[key]
        if key.startswith("rules.") and key[len("rules."):] in self.rules:
            return self.rules[key[len("rules."):]]
        raise KeyError(f"the measurement has no metric {key!r}; it has "
                       f"{', '.join(sorted(self.metrics)) or 'none'}"
                       + (f" and rules {', '.join(sorted(self.rules))}" if self.rules else ""))
