"""A case module declaring two names that make the same key (tests/hostile/state_corpus.py)."""
from conformance.judging.criteria import AtMost
from conformance.judging.measurement import Measurement
from conformance.registry import case


def measure(oracle):
    """Zero."""
    return Measurement({"value": 0})


case("MATH-06", scene="slug", oracle="skimage", metric="value", criterion=AtMost(1),
     name="a b")(measure)
case("MATH-06", scene="slug", oracle="skimage", metric="value", criterion=AtMost(1),
     name="a-b")(measure)
