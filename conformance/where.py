"""Where an algorithm ID lives: its functions, its cases, its tests and its mutants.

``conformance where LIGHT-07`` prints them. Each part is read from the one place that decides
it, so the index cannot drift from the project:

- **functions**: the functions of ``reference_impl/`` whose operator mutants count for the ID
  (:func:`conformance.mutation.operator_mutants.generate`: the catalogue mutants' functions, and the
  ``[functions]`` and ``[modules]`` tables of ``operator_mutants.toml``), so a function is
  listed exactly where the mutation score judges it for that ID;
- **cases**: the registry's cases of that ID, each with the module whose ``case()`` call
  declared it;
- **tests**: the test functions under ``tests/`` that name the ID in a string or call one of
  its functions by name;
- **mutants**: the catalogue's planted bugs of the ID and the number of operator mutants.
"""
from __future__ import annotations

import ast
import contextlib
import functools
import hashlib
import json
from dataclasses import dataclass
from pathlib import Path

from conformance.catalogue import ALGORITHMS, BEYOND_COURSE, NO_ORACLE, title

ROOT = Path(__file__).resolve().parent.parent
# Folders under tests/ that pytest does not collect (pyproject.toml's norecursedirs): its
# temporary folders (--basetemp=tests/_tmp) hold copies of the project, tests included.
NOT_TESTS = frozenset({"_tmp", "_failures", "__pycache__"})


@dataclass(frozen=True)
class Place:
    """Everything of one algorithm ID, each part sorted."""
    algorithm: str
    title: str
    functions: tuple[str, ...]              # "reference_impl/...py:function"
    cases: tuple[tuple[str, str, str], ...]  # (case key, oracle, declaring module's file)
    tests: tuple[str, ...]                  # "tests/...py::test_name"
    catalogue_mutants: tuple[str, ...]      # the catalogue's mutant ids
    operator_mutants: int                   # operator mutants counted for the ID

    def to_json(self) -> dict:
        return {"algorithm": self.algorithm, "title": self.title,
                "functions": list(self.functions),
                "cases": [{"key": k, "oracle": o, "declared_in": d} for k, o, d in self.cases],
                "tests": list(self.tests), "catalogue_mutants": list(self.catalogue_mutants),
                "operator_mutants": self.operator_mutants}


def known_ids() -> list[str]:
    """Every ID of the catalogue, the course's first."""
    return [*ALGORITHMS, *BEYOND_COURSE]


def places(algorithms=None, root: Path = ROOT) -> dict[str, Place]:
    """The :class:`Place` of each ID of ``algorithms`` (default: every catalogue ID).

    >>> place = places(["LINE-02"])["LINE-02"]
    >>> "reference_impl/raster/lines.py:bresenham_integer" in place.functions
    True
    """
    from conformance.mutation.mutants import catalogue
    from conformance.registry import all_cases
    wanted = list(algorithms or known_ids())
    unknown = [a for a in wanted if a not in ALGORITHMS and a not in BEYOND_COURSE]
    if unknown:
        raise ValueError(f"{unknown[0]!r} is not an ID of the catalogue (ALGORITHMS.md, "
                         f"conformance/catalogue.py), such as LINE-02 or LIGHT-07")
    every_function, every_count = _operator_mutant_functions(root)
    functions = {a: set(every_function.get(a, ())) for a in wanted}
    operator_counts = {a: every_count.get(a, 0) for a in wanted}
    cases: dict[str, list[tuple[str, str, str]]] = {a: [] for a in wanted}
    for case in all_cases():
        if case.algorithm in cases:
            cases[case.algorithm].append((case.key, case.oracle, _module_file(case.module)))
    planted: dict[str, list[str]] = {a: [] for a in wanted}
    for mutant in catalogue():
        if mutant.algorithm in planted:
            planted[mutant.algorithm].append(mutant.id)
    tests = _tests_by_id(wanted, functions, root)
    return {a: Place(a, title(a), tuple(sorted(functions[a])), tuple(sorted(cases[a])),
                     tuple(sorted(tests[a])), tuple(sorted(planted[a])), operator_counts[a])
            for a in wanted}


def _kept(name: str, sources, root: Path, compute):
    """``compute()`` (JSON data) for the content of ``sources`` (paths under ``root``), kept in
    ``root/.cache/where/NAME.json`` under the digest of their paths and bytes and of this
    module's own source: the report asks on every run, and the answer changes only with them.
    A missing, unreadable or stale file is computed again."""
    digest = hashlib.sha256(Path(__file__).read_bytes())
    for path in sorted(sources):
        digest.update(path.relative_to(root).as_posix().encode() + b"\0" + path.read_bytes())
    key, kept = digest.hexdigest(), root / ".cache" / "where" / f"{name}.json"
    with contextlib.suppress(OSError, ValueError):
        stored = json.loads(kept.read_text(encoding="utf-8"))
        if stored["key"] == key:
            return stored["data"]
    data = compute()
    from conformance.recording.healing import write_atomically
    with contextlib.suppress(OSError):      # a folder that cannot be written: computed each time
        kept.parent.mkdir(parents=True, exist_ok=True)
        write_atomically(json.dumps({"key": key, "data": data}), kept)
    return data


@functools.cache
def _operator_mutant_functions(root: Path) -> tuple[dict[str, frozenset[str]], dict[str, int]]:
    """Per ID, the functions ("file:function") its operator mutants lie in, and their number;
    generating the population parses every file of the reference, so the answer is kept for
    the content of the reference and of the mutation package (:func:`_kept`)."""
    from conformance.mutation.operator_mutants import generate

    def compute():
        functions: dict[str, set[str]] = {}
        counts: dict[str, int] = {}
        for generated in generate(root):
            for algorithm in generated.algorithms:
                functions.setdefault(algorithm, set()).add(
                    f"{generated.file}:{generated.function.split('.')[0]}")
                counts[algorithm] = counts.get(algorithm, 0) + 1
        return {"functions": {a: sorted(f) for a, f in functions.items()}, "counts": counts}
    sources = [p for folder in ("reference_impl", "conformance/mutation")
               for p in (root / folder).rglob("*") if p.is_file() and p.suffix != ".pyc"]
    data = _kept("operator_mutant_functions", sources, root, compute)
    return {a: frozenset(f) for a, f in data["functions"].items()}, data["counts"]


def _module_file(module: str) -> str:
    return module.replace(".", "/") + ".py"


def _tests_by_id(wanted, functions, root: Path) -> dict[str, set[str]]:
    """Test functions naming each ID in a string, or calling one of its functions by name."""
    names = {a: {f.rsplit(":", 1)[1] for f in functions[a]} for a in wanted}
    found: dict[str, set[str]] = {a: set() for a in wanted}
    for test, strings, called in _test_index(root):
        for algorithm in wanted:
            if algorithm in strings or names[algorithm] & called:
                found[algorithm].add(test)
    return found


@functools.cache
def _test_index(root: Path) -> tuple[tuple[str, str, frozenset[str]], ...]:
    """``(path::name, its string constants joined, the names it calls)`` of every test function
    under ``tests/``; parsing the suite's files is the scan's cost, so the index is kept for
    their content (:func:`_kept`). The strings are joined with NUL, which no ID holds, so that
    an ID found in the joined text is an ID found in one of the strings."""
    paths = [path for path in sorted((root / "tests").rglob("test_*.py"))
             if not any(part in NOT_TESTS or part.startswith(".")
                        for part in path.relative_to(root / "tests").parts[:-1])]

    def compute():
        index = []
        for path in paths:
            relative = path.relative_to(root).as_posix()
            for test, strings, called in _test_functions(path.read_text()):
                index.append([f"{relative}::{test}", "\0".join(sorted(strings)),
                              sorted(called)])
        return index
    return tuple((test, strings, frozenset(called))
                 for test, strings, called in _kept("test_index", paths, root, compute))


def function_line(function: str, root: Path = ROOT) -> int | None:
    """The line of the top-level ``def`` (or ``class``) of ``function``, a ``Place`` function
    (``"reference_impl/...py:name"``), or None where the file does not define it.

    >>> function_line("reference_impl/raster/lines.py:bresenham_integer") > 1
    True
    >>> function_line("reference_impl/raster/lines.py:no_such_function") is None
    True
    """
    file, name = function.rsplit(":", 1)
    return _definition_lines(root / file).get(name)


@functools.cache
def _definition_lines(path: Path) -> dict[str, int]:
    """The line of each top-level function and class of ``path``; once a process."""
    try:
        body = ast.parse(path.read_text(encoding="utf-8")).body
    except (OSError, SyntaxError):
        return {}
    return {node.name: node.lineno for node in body
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef))}


def _test_functions(text: str):
    """(name, string constants, names called) of each top-level ``test_*`` function."""
    for node in ast.parse(text).body:
        if isinstance(node, ast.FunctionDef) and node.name.startswith("test_"):
            strings, called = set(), set()
            for inner in ast.walk(node):
                if isinstance(inner, ast.Constant) and isinstance(inner.value, str):
                    strings.add(inner.value)
                elif isinstance(inner, ast.Call):
                    target = inner.func
                    called.add(target.id if isinstance(target, ast.Name) else
                               target.attr if isinstance(target, ast.Attribute) else "")
            for decorator in node.decorator_list:      # parametrize ids and arguments
                strings |= {c.value for c in ast.walk(decorator)
                            if isinstance(c, ast.Constant) and isinstance(c.value, str)}
            yield node.name, strings, called


def format_place(place: Place) -> str:
    """The text ``conformance where`` prints for one ID."""
    lines = [f"{place.algorithm}  {place.title}"]
    if place.algorithm in NO_ORACLE:
        lines.append(f"  no oracle: {NO_ORACLE[place.algorithm]}")
    lines.append(f"functions ({len(place.functions)}):")
    lines += [f"  {f}" for f in place.functions]
    lines.append(f"cases ({len(place.cases)}):")
    lines += [f"  {key}  [{oracle}]  {declared}" for key, oracle, declared in place.cases]
    lines.append(f"tests ({len(place.tests)}):")
    lines += [f"  {t}" for t in place.tests]
    lines.append(f"mutants: {len(place.catalogue_mutants)} in the catalogue, "
                 f"{place.operator_mutants} operator mutants")
    lines += [f"  {m}" for m in place.catalogue_mutants]
    return "\n".join(lines)
