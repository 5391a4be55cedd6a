"""Measuring one case, in whichever process runs it: the oracle served, the case judged.

:func:`execute` runs a case's measurement against its oracle, judges it by the case's own
criterion (:func:`conformance.judging.verdict.judge_case`) and returns the case's record
(:func:`case_record`, a :class:`conformance.recording.results.CaseResult`, which crosses the
worker's pipe and the Dask task as it is); :class:`ServedOracle` is an oracle made ready to
serve cases (the case modules imported, the adapter loaded, checked, cached and timed). The executor
(:mod:`conformance.running.executor`) decides where this runs: in a worker process of the oracle's
(:mod:`conformance.running.workers`), or in the calling process for a run that is contained already.
"""
from __future__ import annotations

import contextlib
import hashlib
import json
import math
import time
import traceback
from collections import OrderedDict
from collections.abc import Collection
from pathlib import Path

import numpy as np

from conformance.judging.measurement import Measurement
from conformance.judging.statuses import CRASH, NOT_SUPPORTED
from conformance.judging.verdict import Verdict, judge_case
from conformance.recording import jsonsafe
from conformance.recording.results import CaseResult
from conformance.registry import Case, find_case, import_case_modules
from conformance.reporting.images import encode_png, magnify, to_rgb8
from conformance.running.oracle_clock import OracleClock


def execute(case: Case, oracle, images_dir: Path | None,
            images_of: Collection[str] | None = None, renders_dir: Path | None = None
            ) -> CaseResult:
    """Measure one case in this process, judge it, and return its record.

    The measurement returns numbers; the verdict comes from the case's declared criterion
    (``conformance.judging.verdict``). An oracle that refuses the input makes it ``not-supported``;
    any other exception, or a measurement that is not a :class:`Measurement`, is a ``crash``.
    The measurement's images are written under ``images_dir`` (if given) for every status, or
    only for the statuses in ``images_of`` (the tests keep a failure's images alone). The
    renders it compared (``Measurement.renders``) are saved under ``renders_dir`` (if given)
    for the agreement across oracles (:mod:`conformance.recording.agreement`).
    """
    from oracles.base import NotSupported
    started = time.perf_counter()
    measurement = None
    try:
        measurement = case.run(oracle)
        if not isinstance(measurement, Measurement):
            raise TypeError(f"the measurement returned {type(measurement).__name__}, "
                            f"not a Measurement")
        verdict = judge_case(case, measurement)
    except NotSupported as exc:
        verdict = Verdict(NOT_SUPPORTED, None, str(exc))
    except Exception as exc:  # a case that raises is a crash of that case, reported with its cause
        frames = traceback.extract_tb(exc.__traceback__)
        where = f" at {Path(frames[-1].filename).name}:{frames[-1].lineno}" if frames else ""
        verdict = Verdict(CRASH, None, f"{type(exc).__name__}: {exc}{where}")
        if not isinstance(measurement, Measurement):
            measurement = None
    record = case_record(case, verdict, measurement, time.perf_counter() - started)
    if images_dir is not None and measurement is not None and (
            measurement.images or measurement.later_images) and (
            images_of is None or verdict.status in images_of):
        record = record.updated(images=write_images(measurement.all_images(),
                                                     images_dir / case.key,
                                                     images_dir.name + "/" + case.key))
    if renders_dir is not None and measurement is not None and measurement.renders:
        from conformance.recording.agreement import save_renders
        save_renders(renders_dir, measurement.renders)
    return record


def case_record(case: Case, verdict: Verdict, measurement: Measurement | None = None,
                seconds: float = 0.0) -> CaseResult:
    """The record of one judged case (``results.json``'s ``cases`` entries).

    The record's JSON is strict already (:func:`conformance.recording.jsonsafe.finite`): a
    non-finite value is ``None`` with a ``<name>_note`` beside it (in ``extra``), so what the
    runner holds in memory and what it wrote are the same.
    """
    measured = measurement or Measurement({})
    record = {"key": case.key, "algorithm": case.algorithm, "scene": case.scene,
              "oracle": case.oracle, "metric": case.metric,
              "value": json_number(verdict.value), "threshold": case.criterion.threshold,
              "criterion": case.criterion.to_json(),
              "expect": [dict(c, value=json_number(c["value"])) for c in verdict.conditions]
              or [{"metric": key, "criterion": criterion.to_json()}
                  for key, criterion in case.expect],
              "status": verdict.status, "reason": verdict.reason, "notes": measured.notes,
              "description": case.description, "module": case.module,
              "metrics": {k: json_number(v) for k, v in measured.metrics.items()},
              "rules": {k: json_number(v) for k, v in measured.rules.items()},
              "details": _jsonable(measured.details), "images": {},
              "seconds": round(seconds, 4)}
    strict = jsonsafe.finite(record)
    if strict.get("value_note"):        # say why in the judged metric's own words
        strict["value_note"] = jsonsafe.finite({case.metric: verdict.value})[f"{case.metric}_note"]
    return CaseResult.from_json(strict)


def write_images(images: dict, folder: Path, relative: str) -> dict[str, str]:
    """Write each of ``images`` as ``folder/NAME.png``; return their paths under ``relative``.

    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     write_images({"mask": np.eye(2, dtype=bool)}, Path(folder), "images/k")
    {'mask': 'images/k/mask.png'}
    """
    folder.mkdir(parents=True, exist_ok=True)
    paths = {}
    for name, image in images.items():
        (folder / f"{name}.png").write_bytes(picture_png(image))
        paths[name] = f"{relative}/{name}.png"
    return paths


# The cases of one scene and oracle show the same pictures again (the two renders, their masks):
# a run's pyrender cases write 2,398 images of which 569 differ. Each picture is encoded once
# while it is among the last PICTURES_KEPT seen, found by its content.
PICTURES_KEPT = 64
_pictures: OrderedDict[tuple, bytes] = OrderedDict()


def picture_png(image) -> bytes:
    """The PNG of ``image`` as the report shows it (``to_rgb8``, then ``magnify``), encoded once
    for equal arrays among the last :data:`PICTURES_KEPT`.

    >>> picture_png(np.zeros((3, 3))) is picture_png(np.zeros((3, 3)))
    True
    >>> picture_png(np.zeros((3, 3))) == picture_png(np.zeros((3, 3), np.float32))
    True
    """
    array = np.ascontiguousarray(image)
    key = (array.dtype.str, array.shape, hashlib.sha1(array.data, usedforsecurity=False).digest())
    if key in _pictures:
        _pictures.move_to_end(key)
    else:
        _pictures[key] = encode_png(magnify(to_rgb8(array)))
        if len(_pictures) > PICTURES_KEPT:
            _pictures.popitem(last=False)
    return _pictures[key]


def json_number(value):
    """A finite number as JSON writes it best (12.0 as 12); non-finite ones are left for
    :func:`conformance.recording.jsonsafe.finite` to replace by ``null`` and a note."""
    if value is None:
        return None
    value = float(value)
    if not math.isfinite(value):
        return value
    return int(value) if value.is_integer() and abs(value) < 2 ** 53 else value


def _jsonable(value):
    return json.loads(json.dumps(value, default=lambda o: o.tolist() if hasattr(o, "tolist")
                                 else str(o)))

def cache_outcome(counts: dict[str, int]) -> dict[str, str]:
    """The record's ``oracle_cache`` field for a case's cache counts: ``hit`` (every oracle
    answer read from the cache), ``miss`` (every one computed), ``partial``; none without calls.

    >>> cache_outcome({"hits": 2, "misses": 0}), cache_outcome({"hits": 0, "misses": 0})
    ({'oracle_cache': 'hit'}, {})
    """
    hits, misses = counts["hits"], counts["misses"]
    if not hits + misses:
        return {}
    return {"oracle_cache": "miss" if not hits else "hit" if not misses else "partial"}



class ServedOracle:
    """An oracle made ready to serve cases, in whichever process runs them: the case modules
    imported, the adapter loaded and checked (``ok``, ``why``), seen through the cache (with a
    ``cache_folder``: :class:`conformance.running.oracle_cache.CachedOracle`, each record then
    saying whether its oracle answers came from the cache) and through ``clock``
    (:class:`conformance.running.oracle_clock.TimedOracle`, the time inside the oracle's calls)."""

    def __init__(self, oracle_name: str, case_modules, clock: OracleClock,
                 cache_folder: str | Path | None):
        from oracles import get_oracle
        self.clock, self.cache = clock, None
        try:
            # The case modules named are imported now; each of the package's is imported with
            # its first case (find_case): a worker for two cases need not declare 1,000.
            import_case_modules(case_modules)
            oracle = get_oracle(oracle_name)
            ok, why = oracle.available()
        except Exception as exc:    # an oracle that fails to load is unavailable, with why
            ok, why, oracle = False, f"failed to load: {type(exc).__name__}: {exc}", None
        self.ok, self.why = bool(ok), str(why)
        if ok and cache_folder is not None:
            from conformance.running.oracle_cache import CachedOracle, OracleCache, Uncacheable
            with contextlib.suppress(Uncacheable):      # an adapter without a source file
                oracle = self.cache = CachedOracle(oracle, OracleCache(Path(cache_folder)),
                                                   version=why)
        from conformance.running.oracle_clock import TimedOracle
        self.oracle = TimedOracle(oracle, clock)

    def run(self, key: str, module: str, images_dir: str | Path | None,
            renders_dir: str | Path | None) -> CaseResult:
        """The record of the case ``key``, declared in ``module`` (:func:`execute`)."""
        declared = find_case(key, module)
        if self.cache is not None:
            self.cache.begin(key)
        record = execute(declared, self.oracle, Path(images_dir) if images_dir else None,
                         renders_dir=Path(renders_dir) if renders_dir else None)
        if self.cache is not None:
            self.cache.end()
            record = record.updated(**cache_outcome(self.cache.counts()))
        return record

