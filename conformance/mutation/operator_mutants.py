"""Operator mutants: every small change of an operator or a number in ``reference_impl/``.

The catalogue's mutants (:mod:`conformance.mutation.mutants`) are plausible bugs written beside the
cases; these are generated, blind to the cases, with the operator families of mutmut and
cosmic-ray, read from the source with the standard library's :mod:`ast` and :mod:`tokenize`:

- ``arithmetic``: ``+ -``, ``* /``, ``//`` to ``/``, ``%`` to ``/``, ``**`` to ``*``,
  ``@`` to ``*``, ``<< >>``;
- ``comparison``: ``<`` to ``<=`` and back, ``>`` to ``>=`` and back, ``==`` and ``!=``;
- ``boolean``: ``and or``, ``not x`` to ``x``, ``True False`` and numpy's logical operators
  ``& |``, ``^`` to ``&``, ``~x`` to ``x``;
- ``unary``: ``-x`` to ``x``, ``+x`` to ``-x``;
- ``number``: a number ``n`` to ``n + 1``, ``n - 1`` and ``0``;
- ``augmented``: ``a += b`` to ``a -= b`` and to ``a = b`` (each augmented operator likewise);
- ``loop``: ``break`` and ``continue`` swapped;
- ``slice``: a slice bound dropped (``a[i:j]`` to ``a[:j]``) or moved by one (``a[i + 1:j]``).

A mutant changes one token (or one node's text) in place, so every other line keeps its
number; the changed file is parsed again before it is used (:func:`mutated_source`). Code that
only builds error messages (``raise`` and ``assert`` statements), docstrings and annotations is
not mutated.

Each mutant maps to the algorithm IDs of its function, read off the catalogue: a function
holding a catalogue mutant's text belongs to that mutant's ID, a function holding none to the
IDs of its file's catalogue mutants, and a file the catalogue never touches to the IDs named for
it in ``operator_mutants.toml`` (``[modules]``). A mutant of a file mapped to no ID is outside
the population (counted apart by :func:`unmapped`), and so is one of a function that only the
harness calls (``[unmapped_functions]``, ``file:function``, with the reason).

A mutant's ``id`` is stable while the code around it moves: a hash of its file, its function,
its family, the text before and after, and its rank among the same changes of that function.
``operator_mutants.toml`` lists the known equivalent mutants under that id (``[[equivalent]]``,
with the source line it changes and the reason it changes no result the course defines).
"""
from __future__ import annotations

import ast
import hashlib
import io
import random
import tokenize
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DATA = Path(__file__).resolve().parent / "operator_mutants.toml"
PACKAGE = "reference_impl"

ARITHMETIC = {ast.Add: ("+", "-"), ast.Sub: ("-", "+"), ast.Mult: ("*", "/"),
              ast.Div: ("/", "*"), ast.FloorDiv: ("//", "/"), ast.Mod: ("%", "/"),
              ast.Pow: ("**", "*"), ast.MatMult: ("@", "*"), ast.LShift: ("<<", ">>"),
              ast.RShift: (">>", "<<")}
LOGICAL = {ast.BitAnd: ("&", "|"), ast.BitOr: ("|", "&"), ast.BitXor: ("^", "&")}
COMPARISON = {ast.Lt: ("<", "<="), ast.LtE: ("<=", "<"), ast.Gt: (">", ">="),
              ast.GtE: (">=", ">"), ast.Eq: ("==", "!="), ast.NotEq: ("!=", "==")}
BOOLEAN = {ast.And: ("and", "or"), ast.Or: ("or", "and")}
UNARY = {ast.USub: ("-", "", "unary"), ast.UAdd: ("+", "-", "unary"),
         ast.Not: ("not", "", "boolean"), ast.Invert: ("~", "", "boolean")}
FAMILIES = ("arithmetic", "comparison", "boolean", "unary", "number", "augmented", "loop",
            "slice")


@dataclass(frozen=True)
class OperatorMutant:
    """One generated change: the text ``before`` at ``line:column`` of ``file`` becomes ``after``.

    ``line`` is 1-based, ``column`` and ``end_column`` 0-based character columns (the change
    may span lines: ``end_line``); ``source`` is the whole line it changes, stripped.
    """
    id: str
    file: str
    function: str
    line: int
    column: int
    end_line: int
    end_column: int
    operator: str
    before: str
    after: str
    source: str
    algorithms: tuple[str, ...] = ()
    equivalent: str = ""

    @property
    def where(self) -> str:
        """``file:line:column`` (the column 1-based, as editors count)."""
        return f"{self.file}:{self.line}:{self.column + 1}"

    @property
    def families(self) -> tuple[str, ...]:
        """The family prefixes of its IDs, in order."""
        return tuple(dict.fromkeys(a.split("-")[0] for a in self.algorithms))

    def describe(self) -> str:
        """One line: where, what changes, and the line it changes.

        >>> OperatorMutant("x", "f.py", "g", 3, 6, 3, 7, "arithmetic", "+", "-",
        ...                "return a + b").describe()
        "f.py:3:7 g: arithmetic '+' -> '-' in `return a + b`"
        """
        return (f"{self.where} {self.function}: {self.operator} {self.before!r} -> "
                f"{self.after!r} in `{self.source}`")


@dataclass
class _Site:
    line: int
    column: int
    end_line: int
    end_column: int
    operator: str
    before: str
    after: str
    function: str = ""
    rank: int = 0
    extra: dict = field(default_factory=dict)


def sites(source: str) -> list[_Site]:
    """Every mutation site of a module's ``source``, in source order.

    >>> [(s.operator, s.before, s.after) for s in sites("def f(a, b):\\n    return a + b\\n")]
    [('arithmetic', '+', '-')]
    >>> [(s.after, s.column) for s in sites("x = [i for i in y if i < 2]\\n")][:3]
    [('<=', 23), ('3', 25), ('1', 25)]
    """
    return _Visitor(source).run()


class _Visitor(ast.NodeVisitor):
    """Collects the sites of one module (function names qualified, ranks counted)."""

    def __init__(self, source: str):
        self.source = source
        self.lines = source.splitlines(keepends=True)
        self.tokens = [t for t in tokenize.generate_tokens(io.StringIO(source).readline)
                       if t.type in (tokenize.OP, tokenize.NAME)]
        self.found: list[_Site] = []
        self.scope: list[str] = []

    def run(self) -> list[_Site]:
        self.visit(ast.parse(self.source))
        ranks: dict[tuple, int] = {}
        for site in self.found:
            key = (site.function, site.operator, site.before, site.after)
            site.rank = ranks.get(key, 0)
            ranks[key] = site.rank + 1
        return self.found

    # -- positions
    def _char(self, line: int, byte_column: int) -> int:
        text = self.lines[line - 1] if line - 1 < len(self.lines) else ""
        return len(text.encode()[:byte_column].decode(errors="replace"))

    def _start(self, node) -> tuple[int, int]:
        return node.lineno, self._char(node.lineno, node.col_offset)

    def _end(self, node) -> tuple[int, int]:
        return node.end_lineno, self._char(node.end_lineno, node.end_col_offset)

    def _token(self, text: str, after: tuple[int, int], before: tuple[int, int]):
        """The first token ``text`` between two positions (an operator between its operands)."""
        for token in self.tokens:
            if token.start >= after and token.end <= before and token.string == text:
                return token
            if token.start >= before:
                break
        return None

    def _add(self, start, end, operator, before, after):
        self.found.append(_Site(start[0], start[1], end[0], end[1], operator, before, after,
                                ".".join(self.scope) or "<module>"))

    def _add_token(self, text, after_node, before_node, operator, replacement):
        token = self._token(text, self._end(after_node), self._start(before_node))
        if token is not None:
            self._add(token.start, token.end, operator, text, replacement)

    # -- what is not mutated
    def visit_Raise(self, node):   # an error message changes no result
        return

    def visit_Assert(self, node):
        return

    def visit_Expr(self, node):    # a docstring, or a call for its effect
        if not (isinstance(node.value, ast.Constant) and isinstance(node.value.value, str)):
            self.generic_visit(node)

    def visit_AnnAssign(self, node):
        if node.value is not None:
            self.visit(node.value)

    def visit_arguments(self, node):  # defaults are mutated, annotations are not
        for default in [*node.defaults, *(d for d in node.kw_defaults if d is not None)]:
            self.visit(default)

    def _scoped(self, node):
        self.scope.append(node.name)
        for decorator in node.decorator_list:
            self.visit(decorator)
        if not isinstance(node, ast.ClassDef):
            self.visit(node.args)
        for statement in node.body:
            self.visit(statement)
        self.scope.pop()

    visit_FunctionDef = visit_AsyncFunctionDef = visit_ClassDef = _scoped

    # -- the families
    def visit_BinOp(self, node):
        table = ARITHMETIC if type(node.op) in ARITHMETIC else LOGICAL
        if type(node.op) in table:
            text, replacement = table[type(node.op)]
            family = "arithmetic" if table is ARITHMETIC else "boolean"
            self._add_token(text, node.left, node.right, family, replacement)
        self.generic_visit(node)

    def visit_AugAssign(self, node):
        pair = ARITHMETIC.get(type(node.op)) or LOGICAL.get(type(node.op))
        if pair:
            token = self._token(pair[0] + "=", self._end(node.target), self._start(node.value))
            if token is not None:
                for replacement in (pair[1] + "=", "="):
                    self._add(token.start, token.end, "augmented", token.string, replacement)
        self.generic_visit(node)

    def visit_Compare(self, node):
        left = node.left
        for op, right in zip(node.ops, node.comparators):
            if type(op) in COMPARISON:
                text, replacement = COMPARISON[type(op)]
                self._add_token(text, left, right, "comparison", replacement)
            left = right
        self.generic_visit(node)

    def visit_BoolOp(self, node):
        text, replacement = BOOLEAN[type(node.op)]
        for left, right in zip(node.values, node.values[1:]):
            self._add_token(text, left, right, "boolean", replacement)
        self.generic_visit(node)

    def visit_UnaryOp(self, node):
        text, replacement, family = UNARY[type(node.op)]
        token = self._token(text, self._start(node), self._start(node.operand))
        if token is not None:
            self._add(token.start, token.end, family, text, replacement)
        self.generic_visit(node)

    def visit_Constant(self, node):
        value = node.value
        start, end = self._start(node), self._end(node)
        before = self.lines[start[0] - 1][start[1]:end[1]] if start[0] == end[0] else repr(value)
        if isinstance(value, bool):
            self._add(start, end, "boolean", before, str(not value))
        elif isinstance(value, (int, float)):
            for changed in _numbers(value):
                self._add(start, end, "number", before, changed)

    def visit_Break(self, node):
        self._add(self._start(node), self._end(node), "loop", "break", "continue")

    def visit_Continue(self, node):
        self._add(self._start(node), self._end(node), "loop", "continue", "break")

    def visit_Slice(self, node):
        for bound in (node.lower, node.upper):
            if bound is None:
                continue
            start, end = self._start(bound), self._end(bound)
            if start[0] != end[0]:
                continue
            text = self.lines[start[0] - 1][start[1]:end[1]]
            self._add(start, end, "slice", text, "")
            if not isinstance(bound, ast.Constant):
                self._add(start, end, "slice", text, f"({text}) + 1")
        self.generic_visit(node)


def _numbers(value: int | float) -> list[str]:
    """A number's mutants: ``n + 1``, ``n - 1`` and ``0``, each once and each a change.

    >>> _numbers(1), _numbers(0), _numbers(0.5)
    (['2', '0'], ['1', '(-1)'], ['1.5', '(-0.5)', '0.0'])
    """
    zero = 0.0 if isinstance(value, float) else 0
    texts: list[str] = []
    for changed in (value + 1, value - 1, zero):
        if changed != value and all(changed != float(t.strip("()")) for t in texts):
            text = repr(changed)
            texts.append(f"({text})" if changed < 0 else text)
    return texts


def _stable_id(file: str, site: _Site) -> str:
    key = f"{file}|{site.function}|{site.operator}|{site.before}|{site.after}|{site.rank}"
    return hashlib.sha1(key.encode()).hexdigest()[:12]


# ----------------------------------------------------------------------------- IDs

def load_data(path: Path = DATA) -> dict:
    """``operator_mutants.toml``: ``modules`` (file -> IDs), ``functions`` (``file:function``
    -> IDs its cases run beside the catalogue's), ``unmapped`` (file -> why no case judges
    it), ``unmapped_functions`` (``file:function`` -> why) and ``equivalent`` (mutant id -> its
    entry).

    >>> data = load_data()
    >>> data["modules"]["reference_impl/raster/antialias/samples.py"]
    ('AA-02',)
    >>> all(entry["reason"] for entry in data["equivalent"].values())
    True
    """
    data = tomllib.loads(path.read_text()) if path.is_file() else {}
    equivalents = {}
    for entry in data.get("equivalent", []):
        if not {"id", "file", "line", "reason"} <= set(entry):
            raise ValueError(f"{path.name}: an [[equivalent]] needs id, file, line and reason: "
                             f"{entry}")
        equivalents[entry["id"]] = entry
    return {"modules": {k: tuple(v) for k, v in data.get("modules", {}).items()},
            "functions": {k: tuple(v) for k, v in data.get("functions", {}).items()},
            "unmapped": dict(data.get("unmapped", {})),
            "unmapped_functions": dict(data.get("unmapped_functions", {})),
            "equivalent": equivalents}


def function_ids(root: Path = ROOT) -> tuple[dict[tuple[str, str], set[str]],
                                              dict[str, set[str]]]:
    """The catalogue's IDs by (file, function) and by file: where each catalogue mutant's text
    lies (its innermost function, or ``<module>``).

    >>> by_function, by_file = function_ids()
    >>> by_function["reference_impl/geometry/frames.py", "frame_matrix"]
    {'MATH-06'}
    """
    from conformance.mutation.mutants import CATALOGUE, catalogue
    by_function: dict[tuple[str, str], set[str]] = {}
    by_file: dict[str, set[str]] = {}
    for mutant in catalogue(root / CATALOGUE.relative_to(ROOT)):
        path = root / mutant.file
        if not path.is_file():
            continue
        text = path.read_text()
        at = text.find(mutant.find)
        if at < 0:
            continue
        line = text.count("\n", 0, at) + 1
        by_file.setdefault(mutant.file, set()).add(mutant.algorithm)
        by_function.setdefault((mutant.file, _function_at(text, line)), set()).add(
            mutant.algorithm)
    return by_function, by_file


def _function_at(text: str, line: int) -> str:
    """The qualified name of the innermost function or class holding ``line``."""
    best = "<module>"

    def walk(node, scope):
        nonlocal best
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                inner = [*scope, child.name]
                if child.lineno <= line <= (child.end_lineno or child.lineno):
                    best = ".".join(inner)
                walk(child, inner)
    walk(ast.parse(text), [])
    return best


def _ids_of(file: str, function: str, by_function, by_file, modules) -> tuple[str, ...]:
    parts = function.split(".")
    for cut in range(len(parts), 0, -1):
        found = by_function.get((file, ".".join(parts[:cut])))
        if found:
            return tuple(sorted(found))
    return tuple(sorted(by_file.get(file) or modules.get(file, ())))


# ----------------------------------------------------------------------------- population

def generate(root: Path = ROOT, module: str | None = None, data: dict | None = None,
             mapped_only: bool = True) -> list[OperatorMutant]:
    """Every operator mutant of ``root/reference_impl`` (or of one ``module``), in id order.

    ``module`` is a file path relative to ``root`` (``reference_impl/raster/lines.py``), a
    folder, or a dotted module name (``reference_impl.raster.lines``). With ``mapped_only``
    (the default) a mutant whose file maps to no algorithm ID is left out.

    >>> mutants = generate(module="reference_impl.camera.viewport")
    >>> mutants == generate(module="reference_impl/camera/viewport.py")
    True
    >>> {m.operator for m in mutants} <= set(FAMILIES) and mutants[0].algorithms
    ('VIEW-06',)
    """
    data = load_data() if data is None else data
    by_function, by_file = function_ids(root)
    mutants = []
    for path in _files(root, module):
        file = path.relative_to(root).as_posix()
        text = path.read_text()
        lines = text.splitlines()
        for site in sites(text):
            if f"{file}:{site.function.split('.')[0]}" in data["unmapped_functions"]:
                continue
            algorithms = tuple(sorted({
                *_ids_of(file, site.function, by_function, by_file, data["modules"]),
                *data["functions"].get(f"{file}:{site.function.split('.')[0]}", ())}))
            if mapped_only and not algorithms:
                continue
            mutant_id = _stable_id(file, site)
            equivalent = data["equivalent"].get(mutant_id, {}).get("reason", "")
            mutants.append(OperatorMutant(
                mutant_id, file, site.function, site.line, site.column, site.end_line,
                site.end_column, site.operator, site.before, site.after,
                lines[site.line - 1].strip(), algorithms, equivalent))
    return sorted(mutants, key=lambda m: m.id)


def unmapped(root: Path = ROOT) -> dict[str, int]:
    """File -> how many mutants it would have, for the files of the reference mapped to no ID.

    >>> "reference_impl/errors.py" in unmapped()
    True
    """
    counts: dict[str, int] = {}
    for mutant in generate(root, mapped_only=False):
        if not mutant.algorithms:
            counts[mutant.file] = counts.get(mutant.file, 0) + 1
    return dict(sorted(counts.items()))


def _files(root: Path, module: str | None) -> list[Path]:
    base = root / PACKAGE
    if module:
        relative = module if "/" in module or module.endswith(".py") else \
            module.replace(".", "/")
        target = root / relative
        if target.is_dir():
            base = target
        elif target.with_suffix(".py").is_file() or target.is_file():
            return [target if target.suffix == ".py" else target.with_suffix(".py")]
        else:
            raise ValueError(f"--module {module!r}: no such file or folder under "
                             f"{PACKAGE}/")
    return sorted(p for p in base.rglob("*.py") if "__pycache__" not in p.parts)


def draw(mutants: list[OperatorMutant], sample: int, seed: int) -> list[OperatorMutant]:
    """``sample`` mutants drawn at random without replacement (all when there are fewer),
    the same for the same population and ``seed``; returned in id order.

    >>> population = generate(module="reference_impl.camera.viewport")
    >>> draw(population, 3, seed=1) == draw(population, 3, seed=1)
    True
    >>> len(draw(population, 10**6, seed=1)) == len(population)
    True
    """
    ordered = sorted(mutants, key=lambda m: m.id)
    if sample >= len(ordered):
        return ordered
    return sorted(random.Random(seed).sample(ordered, sample), key=lambda m: m.id)


def mutated_source(mutant: OperatorMutant, text: str) -> str:
    """``text`` (the file's source) with the mutant's change made, parsed again to be sure it
    is Python and differs from the original.

    >>> m = generate(module="reference_impl.camera.viewport")[0]
    >>> text = (ROOT / m.file).read_text()
    >>> changed = mutated_source(m, text)
    >>> changed != text and len(changed.splitlines()) == len(text.splitlines())
    True
    """
    lines = text.splitlines(keepends=True)
    start = sum(len(line) for line in lines[:mutant.line - 1]) + mutant.column
    end = sum(len(line) for line in lines[:mutant.end_line - 1]) + mutant.end_column
    if text[start:end] != mutant.before and mutant.line == mutant.end_line:
        raise ValueError(f"operator mutant {mutant.id}: {mutant.where} holds "
                         f"{text[start:end]!r}, not {mutant.before!r} (the code moved on)")
    changed = text[:start] + mutant.after + text[end:]
    try:
        same = ast.dump(ast.parse(changed)) == ast.dump(ast.parse(text))
    except SyntaxError as exc:
        raise ValueError(f"operator mutant {mutant.id}: {mutant.describe()} is not Python: "
                         f"{exc.msg}") from None
    if same:
        raise ValueError(f"operator mutant {mutant.id}: {mutant.describe()} changes nothing")
    return changed
