"""The one place where conformance cases are registered.

A case is (algorithm ID, scene, oracle, metric, threshold) plus the function that measures it.
The CLI and pytest both read this registry, so a case that passes in one passes in the other.

Case modules live in ``conformance/cases/`` and register with the :func:`case` decorator::

    @case("LINE-02", scene="10,000 random segments (seed 7)", oracle="skimage",
          metric="unclassified differing pixels", threshold=0)
    def bresenham_against_skimage_line(oracle) -> Outcome:
        ...

The function receives the oracle adapter (already checked available) and returns an
:class:`~conformance.outcome.Outcome`. It must be deterministic: random inputs are seeded, and
the seed is recorded in ``Outcome.details["seed"]`` so that any failure can be replayed.
"""
from __future__ import annotations

import importlib
import pkgutil
import re
from dataclasses import dataclass
from typing import Callable

from conformance.outcome import Outcome

_ID = re.compile(r"^(MATH|SCENE|VIEW|LINE|CIRC|AA|CLIP|FILL|HSR|LIGHT|SHADE)-\d{2}$")


@dataclass(frozen=True)
class Case:
    algorithm: str
    scene: str
    oracle: str
    metric: str
    threshold: float
    run: Callable[..., Outcome]
    higher_is_better: bool = False
    description: str = ""

    @property
    def key(self) -> str:
        """A stable identifier, usable as a file name and a pytest id."""
        slug = re.sub(r"[^A-Za-z0-9]+", "-", f"{self.algorithm} {self.oracle} {self.run.__name__}")
        return slug.strip("-").lower()


_CASES: dict[str, Case] = {}


def case(algorithm: str, *, scene: str, oracle: str, metric: str, threshold: float,
         higher_is_better: bool = False):
    """Register the decorated function as a conformance case."""
    if not _ID.match(algorithm):
        raise ValueError(f"{algorithm!r} is not an algorithm ID of ALGORITHMS.md")

    def register(function: Callable[..., Outcome]):
        registered = Case(algorithm, scene, oracle, metric, float(threshold), function,
                          higher_is_better, (function.__doc__ or "").strip())
        if registered.key in _CASES:
            raise ValueError(f"case {registered.key} registered twice")
        _CASES[registered.key] = registered
        return function
    return register


def all_cases() -> list[Case]:
    """Every registered case, importing every module of ``conformance.cases`` first."""
    import conformance.cases as package
    for module in pkgutil.iter_modules(package.__path__):
        importlib.import_module(f"{package.__name__}.{module.name}")
    return sorted(_CASES.values(), key=lambda c: (c.algorithm, c.oracle, c.key))


def find_case(key: str) -> Case:
    cases = {c.key: c for c in all_cases()}
    try:
        return cases[key]
    except KeyError:
        raise KeyError(f"no case {key!r}; known: {', '.join(sorted(cases))}") from None
