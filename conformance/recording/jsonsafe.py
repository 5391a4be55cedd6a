"""Strict JSON: what the harness writes never holds ``NaN`` or ``Infinity``.

Python's ``json`` writes them by default, and strict parsers (JavaScript's ``JSON.parse``, jq,
Go, Rust) reject the file. A non-finite number becomes ``null``, and a note beside it, under the
same key with ``_note`` appended, says which value it was and why it arises::

    "psnr": null, "psnr_note": "+inf: the colours are identical (no error to measure)"
"""
from __future__ import annotations

import json
import math
from typing import Any

import numpy as np

# Why a metric can be non-finite, by the last part of its name.
REASONS = {
    ("psnr", "+inf"): "the colours are identical (no error to measure)",
    ("max_abs", "nan"): "no pixel to compare",
    ("max_rel", "nan"): "no pixel seen by both renderers on the same object",
    ("mean_abs", "nan"): "no pixel seen by both renderers on the same object",
    ("rmse", "nan"): "no pixel seen by both renderers on the same object",
}


def _spelling(number: float) -> str:
    return "nan" if math.isnan(number) else ("+inf" if number > 0 else "-inf")


def finite(value, key: str = ""):
    """``value`` with every non-finite float replaced by None and a note beside it.

    >>> finite({"psnr": float("inf"), "ssim": 1.0})  # doctest: +NORMALIZE_WHITESPACE
    {'psnr': None, 'psnr_note': '+inf: the colours are identical (no error to measure)',
     'ssim': 1.0}
    >>> finite([float("nan"), 2])
    [None, 2]
    """
    if isinstance(value, dict):
        out: dict[Any, Any] = {}
        for k, v in value.items():
            if _non_finite(v):
                spelled = _spelling(float(v))
                reason = REASONS.get((str(k).rsplit(".", 1)[-1], spelled))
                out[k] = None
                out[f"{k}_note"] = spelled + (f": {reason}" if reason else "")
            else:
                out[k] = finite(v, str(k))
        return out
    if isinstance(value, (list, tuple)):
        return [None if _non_finite(v) else finite(v, key) for v in value]
    if isinstance(value, np.generic):
        return finite(value.item(), key)
    if isinstance(value, np.ndarray):
        return finite(value.tolist(), key)
    return value


def _non_finite(value) -> bool:
    return (isinstance(value, (float, np.floating)) and not math.isfinite(float(value)))


def dumps(value, **options) -> str:
    """``json.dumps`` of ``finite(value)``, refusing (ValueError) anything non-finite left.

    >>> dumps({"rmse": float("nan")})
    '{"rmse": null, "rmse_note": "nan: no pixel seen by both renderers on the same object"}'
    """
    return json.dumps(finite(value), allow_nan=False, default=str, **options)
