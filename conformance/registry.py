"""The one place where conformance cases are declared.

A case is a declaration and a pure measurement. The declaration says what is judged:

- ``algorithm``: an ID of the course catalogue (``conformance.catalogue``), checked here;
- ``scene``: the input, a suite scene's name or a seeded generator described in words;
- ``oracle``: the independent renderer or library that judges it;
- ``metric``: the key of the measured metrics that the criterion judges;
- ``criterion``: a :mod:`conformance.judging.criteria` object (at most, at least, within, exact, or
a
  known divergence with its reason and measured band);
- ``expect``: further conditions on other metrics or on rule counts (``"rules.<name>"``), each a
  criterion: a divergence rule's count is part of the expectation, so a reference that stops
  differing where its convention says it must is seen too;
- ``covers``: the regions of the algorithm's input domain the case's inputs reach, by the short
  names of ``docs/input-domains.md`` (a test checks that every region listed there is covered
  by a case of its ID, and that every name a case gives is listed). A case whose scene is a
  file of the suite covers that scene's features as well (``conformance.scenes.features``).

The measurement is a function ``measure(oracle, **params) -> Measurement`` that returns numbers,
rule counts, details and images, and never a status: the harness alone judges
(``conformance.judging.verdict``). It must be deterministic: random inputs are seeded and the seed
is in ``details["seed"]``.

There is one way to register, for a single case and for a table of scenes x checks alike::

    @case("LINE-02", scene="10,000 random segments (seed 7)", oracle="skimage",
          metric="unclassified", criterion=Exact(0))
    def bresenham_against_skimage_line(oracle) -> Measurement:
        ...

    for name in SCENES:
        case("HSR-07", scene=name, oracle="vtk", metric="depth.max_rel",
             criterion=AtMost(1e-4), name=f"depth_{name}", params={"scene": name})(measure_scene)

``case(...)`` returns the function unchanged, so one measurement serves many declarations; the
case's ``name`` (by default the function's name) makes its key unique.
"""
from __future__ import annotations

import contextlib
import importlib
import pkgutil
import re
import sys
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any, Callable

from conformance.catalogue import ALGORITHMS, BEYOND_COURSE
from conformance.judging.criteria import Criterion
from conformance.judging.measurement import Measurement


@dataclass(frozen=True)
class Case:
    algorithm: str
    scene: str
    oracle: str
    metric: str
    criterion: Criterion
    measure: Callable[..., Measurement]
    name: str
    params: tuple[tuple[str, Any], ...] = ()
    expect: tuple[tuple[str, Criterion], ...] = ()
    description: str = ""
    covers: tuple[str, ...] = ()
    declared_in: str = ""           # the module whose call to case() declared it
    judges: tuple[str, ...] = ()    # the subject protocol's functions its measurement calls

    @property
    def key(self) -> str:
        """A stable identifier, usable as a file name and a pytest id."""
        slug = re.sub(r"[^A-Za-z0-9]+", "-", f"{self.algorithm} {self.oracle} {self.name}")
        return slug.strip("-").lower()

    @property
    def family(self) -> str:
        return self.algorithm.split("-")[0]

    @property
    def module(self) -> str:
        """The module that declared the case (a table of cases may be measured by another
        module's function); importing it registers the case."""
        return self.declared_in or self.measure.__module__

    def run(self, oracle) -> Measurement:
        """Measure the case with ``oracle`` (an available adapter); no verdict."""
        return self.measure(oracle, **dict(self.params))


_CASES: dict[str, Case] = {}


def case(algorithm: str, *, scene: str, oracle: str, metric: str, criterion: Criterion,
         expect: Mapping[str, Criterion] | None = None, name: str | None = None,
         params: dict[str, Any] | None = None, description: str | None = None,
         covers: Iterable[str] = (), judges: Iterable[str] = ()):
    """Declare a case measured by the decorated function; the function is returned unchanged.

    ``name`` defaults to the function's name, ``description`` to its docstring; ``params`` are
    passed to the function as keyword arguments after the oracle; ``covers`` names the input
    domain's regions the case reaches (``docs/input-domains.md``); ``judges`` the functions of
    the subject protocol (``conformance.running.subject.FUNCTIONS``) that its measurement takes
    through ``judged_function``, so that a subject providing them is judged by the case.
    """
    if isinstance(covers, str):
        raise TypeError(f"covers of {algorithm} {name}: expected names of regions, got the "
                        f"string {covers!r}")
    if algorithm not in ALGORITHMS and algorithm not in BEYOND_COURSE:
        raise ValueError(f"{algorithm!r} is not an algorithm ID of the catalogue")
    if not (hasattr(criterion, "judge") or hasattr(criterion, "bind")):
        raise TypeError(f"criterion of {algorithm} {name}: expected a conformance.judging.criteria "
                        f"object, got {criterion!r}")

    regions = set(covers) | set(_scene_features(scene))
    declared_in = sys._getframe(1).f_globals.get("__name__", "")

    def register(function: Callable[..., Measurement]):
        declared = Case(algorithm, scene, oracle, metric, criterion, function,
                        name or function.__name__, tuple(sorted((params or {}).items())),
                        tuple((expect or {}).items()),
                        (description or function.__doc__ or "").strip(),
                        tuple(sorted(regions)), declared_in, tuple(judges))
        if declared.key in _CASES:
            first = _CASES[declared.key]
            same = "" if first.name == declared.name else (
                f" (the names {first.name!r} and {declared.name!r} give the same key)")
            raise ValueError(f"case {declared.key} registered twice{same}; give one of them "
                             f"another name")
        _CASES[declared.key] = declared
        return function
    return register


def _scene_features(scene: str) -> tuple[str, ...]:
    """The features of ``scene`` when it names a file of the suite, else none."""
    from conformance import scenes
    try:
        exists = scenes.scene_path(scene).is_file()
    except (OSError, ValueError):
        exists = False
    return scenes.features(scene) if exists else ()


class CaseModuleError(RuntimeError):
    """A ``--case-module`` could not be imported; the message names it, what it did and what
    to do."""


def import_case_modules(names) -> None:
    """Import each module of ``names`` (``--case-module``), which registers its cases.

    Whatever a module does while being imported (raises, calls ``sys.exit``, is missing)
    becomes one :class:`CaseModuleError` naming the module and where it failed.

    >>> import_case_modules(["conformance.no_such_module"])
    Traceback (most recent call last):
    ...
    conformance.registry.CaseModuleError: --case-module conformance.no_such_module: no module \
named 'conformance.no_such_module'; check the name and PYTHONPATH
    """
    for name in names:
        try:
            importlib.import_module(name)
        except ModuleNotFoundError as exc:
            missing = exc.name or name
            raise CaseModuleError(f"--case-module {name}: no module named {missing!r}; check "
                                  f"the name and PYTHONPATH") from None
        except SystemExit as exc:
            raise CaseModuleError(f"--case-module {name}: the module called sys.exit"
                                  f"({exc.code!r}) while being imported; a case module must "
                                  f"only declare cases") from None
        except Exception as exc:
            raise CaseModuleError(f"--case-module {name}: importing it raised "
                                  f"{type(exc).__name__}: {exc}{_where(exc)}; fix the module "
                                  f"or leave it out") from None


def _where(exc: BaseException) -> str:
    """`` at file.py:line``, the innermost frame of ``exc``'s traceback."""
    import traceback
    frames = traceback.extract_tb(exc.__traceback__)
    return f" at {frames[-1].filename.rsplit('/', 1)[-1]}:{frames[-1].lineno}" if frames else ""


def all_cases() -> list[Case]:
    """Every registered case, importing every module of ``conformance.cases`` first."""
    import conformance.cases as package
    for module in pkgutil.iter_modules(package.__path__):
        importlib.import_module(f"{package.__name__}.{module.name}")
    return sorted(_CASES.values(), key=lambda c: (c.algorithm, c.oracle, c.key))


def find_case(key: str, module: str | None = None) -> Case:
    """The case ``key``: registered already, or once ``module`` (the one that declares it) is
    imported, or once every case module is.

    >>> find_case("math-01-trimesh-products-against-trimesh").module
    'conformance.cases.matrices_trimesh'
    """
    if key not in _CASES and module:
        with contextlib.suppress(ImportError):
            importlib.import_module(module)
    if key in _CASES:
        return _CASES[key]
    cases = {c.key: c for c in all_cases()}
    try:
        return cases[key]
    except KeyError:
        raise KeyError(f"no case {key!r}; known: {', '.join(sorted(cases))}") from None
