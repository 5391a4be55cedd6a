"""Cases for the damaged-state corpus (tests/hostile/state_corpus.py): quick, deterministic
cases of every kind a resume keeps, under an algorithm ID of their own among the skimage cases
(``--oracle skimage --algorithm MATH-05`` selects them alone; MATH-07, the crash with control
characters in its message). Imported only through ``conformance run --case-module`` in the
corpus's subprocesses.
"""
from __future__ import annotations

from conformance.judging.criteria import AtLeast, AtMost
from conformance.judging.measurement import Measurement
from conformance.registry import case
from oracles.base import NotSupported

SCENE = "damaged-state corpus"
# What the "tight" case's criterion allows: the bound of the tampered record.
TIGHT_BOUND = 1e-12


@case("MATH-05", scene=SCENE, oracle="skimage", metric="error", criterion=AtMost(TIGHT_BOUND))
def tight(oracle):
    """An exact value well within its bound: a tampered record must not pass in its name."""
    return Measurement({"error": 0.0})


@case("MATH-05", scene=SCENE, oracle="skimage", metric="color.psnr", criterion=AtLeast(40))
def identical(oracle):
    """An infinite PSNR, written as null and a note: a resume must read it back as +inf."""
    return Measurement({"color.psnr": float("inf")})


@case("MATH-05", scene=SCENE, oracle="skimage", metric="error", criterion=AtMost(1))
def refused(oracle):
    """A refusal: a record with no value to judge again."""
    raise NotSupported("refused, as an oracle refuses an input")


@case("MATH-07", scene=SCENE, oracle="skimage", metric="error", criterion=AtMost(1))
def hostile_message(oracle):
    """A crash whose message holds ESC and NUL: the console must show them escaped."""
    raise RuntimeError("bad \x1b[2J\x00 bytes")
