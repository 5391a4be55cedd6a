"""The time a case spends inside its oracle, apart from the time of its measurement.

A case's time has two parts: the oracle's calls (a renderer's render, a library's functions)
and the measurement around them (the reference's render, the comparison, the metrics). A
timeout is the oracle's when its calls ran out of time, and the harness's when the measurement
did: charging a slow comparison (all-NaN colours took over 20 s) to the oracle would count a
fault of this project against the renderer and open its circuit.

In a worker process the case sees its oracle through :class:`TimedOracle`, which adds the
time of every call into the oracle to an :class:`OracleClock` held in shared memory; the
parent reads the clock while it waits for the case (:meth:`OracleClock.oracle_seconds`), and
gives each part its own limit. The clock is a seqlock: the worker bumps a counter before and
after each update, and the parent reads again until it sees the same even count on both
sides, so it never reads half an update.

>>> clock = OracleClock.local()
>>> timed = TimedOracle(sorted, clock)
>>> timed.__call__([3, 1, 2])
[1, 2, 3]
>>> 0 <= clock.oracle_seconds() < 1
True
"""
from __future__ import annotations

import functools
import time

_TOTAL, _SINCE, _SEQUENCE = 0, 1, 2


class OracleClock:
    """Seconds spent inside the oracle since the last :meth:`reset`, shared by a worker (which
    writes it) and its parent (which reads it). Monotonic clocks agree across processes on
    Linux (``CLOCK_MONOTONIC``).
    """

    def __init__(self, cells):
        self.cells = cells            # [total, entered at (0: outside), sequence]

    @classmethod
    def shared(cls, context) -> OracleClock:
        """A clock in shared memory of ``context`` (a multiprocessing context), to hand to a
        worker process when it is started."""
        return cls(context.RawArray("d", 3))

    @classmethod
    def local(cls) -> OracleClock:
        """A clock in this process only (tests, doctests)."""
        return cls([0.0, 0.0, 0.0])

    def reset(self) -> None:
        """Zero the clock: called by the parent between cases, when no call is in progress."""
        self.cells[_TOTAL] = self.cells[_SINCE] = 0.0

    def _write(self, total: float, since: float) -> None:
        self.cells[_SEQUENCE] += 1
        self.cells[_TOTAL], self.cells[_SINCE] = total, since
        self.cells[_SEQUENCE] += 1

    def enter(self) -> bool:
        """A call into the oracle begins; False when one is in progress already (an oracle
        method handed back to the oracle), which is not counted twice."""
        if self.cells[_SINCE]:
            return False
        self._write(self.cells[_TOTAL], time.monotonic())
        return True

    def leave(self) -> None:
        """The call :meth:`enter` began has returned (or raised)."""
        self._write(self.cells[_TOTAL] + time.monotonic() - self.cells[_SINCE], 0.0)

    def oracle_seconds(self) -> float:
        """Seconds inside the oracle so far, the call in progress included."""
        for _ in range(10_000):        # a worker killed mid-update leaves an odd count
            before = self.cells[_SEQUENCE]
            total, since = self.cells[_TOTAL], self.cells[_SINCE]
            if before % 2 == 0 and self.cells[_SEQUENCE] == before:
                break
        return total + (time.monotonic() - since if since else 0.0)


class TimedOracle:
    """An oracle adapter whose every method call is timed into ``clock``; attributes that are
    not callable (``name``, ``capabilities``) are the adapter's own.

    >>> class Adapter:
    ...     name = "demo"
    ...     def double(self, x):
    ...         return 2 * x
    >>> clock = OracleClock.local()
    >>> oracle = TimedOracle(Adapter(), clock)
    >>> oracle.name, oracle.double(21)
    ('demo', 42)
    """

    def __init__(self, oracle, clock: OracleClock):
        self._oracle, self._clock = oracle, clock
        self._methods: dict[str, object] = {}     # a wrapper a method name, made once

    def __call__(self, *args, **kwargs):
        return self._timed(self._oracle)(*args, **kwargs)

    def __getattr__(self, name: str):
        if name in self._methods:
            return self._methods[name]
        value = getattr(self._oracle, name)
        if not callable(value) or isinstance(value, type):
            return value
        self._methods[name] = wrapped = self._timed(value)
        return wrapped

    def _timed(self, function):
        clock = self._clock

        @functools.wraps(function)
        def timed(*args, **kwargs):
            if not clock.enter():
                return function(*args, **kwargs)
            try:
                return function(*args, **kwargs)
            finally:
                clock.leave()
        return timed
