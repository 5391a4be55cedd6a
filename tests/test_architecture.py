"""Import rules, read from the source with ``ast`` (nothing is imported):

- an oracle adapter takes the scene as data: from ``reference_impl`` it may import only the
  scene model and the framebuffer contract, never the reference's maths, traversal, camera or
  lighting (otherwise a bug planted there would be copied into the oracle and go unseen);
- the reference is clean-room numpy: nothing from ``oracles`` or ``conformance``, and no
  third-party package but numpy, except the one mesh-file reader (trimesh parses files there);
- no module of the three packages imports another's private name (``_name``): what two modules
  share is public, with its docstring (a private module, such as a package's ``_checks``, may
  be imported by its own package);
- no import cycle among the modules of the three packages: the layers of the harness (judging,
  running, recording, reporting) each import only those below them.

Imports inside functions count as much as those at the top of a module.
"""
from __future__ import annotations

import ast
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
ORACLE_MAY_IMPORT = ("reference_impl.scene.model", "reference_impl.framebuffer")
REFERENCE_THIRD_PARTY = {"numpy"}
# The file readers, the only modules of the reference that may import a third-party package
# (lazily, inside the function that reads): meshes with trimesh, texture images with Pillow.
FILE_READERS = {"reference_impl/scene/mesh_files.py": "trimesh",
                "reference_impl/scene/image_files.py": "PIL"}
MESH_FILE_READER = "reference_impl/scene/mesh_files.py"
PROJECT_PACKAGES = ("reference_impl", "oracles", "conformance")


def imported_names(source: str, package: str) -> list[tuple[int, str]]:
    """(line, dotted name) of everything a module's source imports: ``import x.y`` gives
    ``x.y``; ``from x import a`` gives ``x.a`` (a module or a name in ``x``); relative imports
    are resolved against ``package``.

    >>> imported_names("from .base import A\\nimport numpy as np", "oracles")
    [(1, 'oracles.base.A'), (2, 'numpy')]
    """
    found = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            found += [(node.lineno, alias.name) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parts = package.split(".")
                parts = parts[: len(parts) - node.level + 1] + ([base] if base else [])
                base = ".".join(parts)
            found += [(node.lineno, f"{base}.{alias.name}") for alias in node.names]
    return sorted(found)


def oracle_violations(source: str, package: str = "oracles") -> list[str]:
    """The imports from ``reference_impl`` that are neither the scene model nor the framebuffer
    (nor something inside them)."""
    def allowed(name: str) -> bool:
        return any(name == ok or name.startswith(ok + ".") for ok in ORACLE_MAY_IMPORT)
    return [f"line {line}: {name}" for line, name in imported_names(source, package)
            if name.split(".")[0] == "reference_impl" and not allowed(name)]


def reference_violations(source: str, package: str, reader_package: str | None = None
                         ) -> list[str]:
    """The imports of a reference module that are not numpy, the standard library or itself
    (or, for a file reader, the one package it reads with)."""
    allowed = REFERENCE_THIRD_PARTY | {"reference_impl", "__future__"} | \
        set(sys.stdlib_module_names) | ({reader_package} if reader_package else set())
    return [f"line {line}: {name}" for line, name in imported_names(source, package)
            if name.split(".")[0] not in allowed]


def private_imports(source: str, package: str) -> list[str]:
    """The private names (``_name``, not a module) that a module imports from the project.

    >>> private_imports("from reference_impl.errors import _x, finite_array", "reference_impl")
    ['line 1: reference_impl.errors._x']
    """
    found = []
    for line, name in imported_names(source, package):
        parent, _, last = name.rpartition(".")
        module_path = ROOT / Path(*name.split("."))
        if (name.split(".")[0] in PROJECT_PACKAGES and last.startswith("_")
                and not last.startswith("__") and not module_path.with_suffix(".py").is_file()
                and not module_path.is_dir()):
            found.append(f"line {line}: {name}")
    return found


def _modules(package: str) -> list[Path]:
    return sorted((ROOT / package).rglob("*.py"))


def _package_of(path: Path) -> str:
    return ".".join(path.relative_to(ROOT).parts[:-1])


def _module_name(path: Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def import_graph(sources: dict[str, tuple[str, str]]) -> dict[str, set[str]]:
    """Module -> the modules of ``sources`` it imports (at the top or inside a function);
    ``sources`` maps a module's name to (its source, its package). An import of a name from a
    module counts as an import of the module.

    >>> import_graph({"p.a": ("from p.b import f", "p"), "p.b": ("import os", "p")})
    {'p.a': {'p.b'}, 'p.b': set()}
    """
    graph: dict[str, set[str]] = {name: set() for name in sources}
    for name, (source, package) in sources.items():
        for _, imported in imported_names(source, package):
            target = imported if imported in sources else imported.rpartition(".")[0]
            if target in sources and target != name:
                graph[name].add(target)
    return graph


def import_cycle(graph: dict[str, set[str]]) -> list[str]:
    """One cycle of ``graph`` as the modules along it (the first again at the end), or [].

    >>> import_cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": set()})
    ['a', 'b', 'c', 'a']
    >>> import_cycle({"a": {"b"}, "b": set()})
    []
    """
    done: set[str] = set()         # modules whose every import has been followed
    for start in sorted(graph):
        if start in done:
            continue
        path, unseen = [start], [iter(sorted(graph[start]))]
        while unseen:
            following = next(unseen[-1], None)
            if following is None:
                done.add(path.pop())
                unseen.pop()
            elif following in path:
                return path[path.index(following):] + [following]
            elif following not in done:
                path.append(following)
                unseen.append(iter(sorted(graph[following])))
    return []


def test_no_import_cycle():
    sources = {_module_name(path): (path.read_text(), _package_of(path))
               for package in PROJECT_PACKAGES for path in _modules(package)}
    cycle = import_cycle(import_graph(sources))
    assert not cycle, "import cycle: " + " -> ".join(cycle)


@pytest.mark.parametrize("path", _modules("oracles"), ids=lambda p: p.name)
def test_oracles_import_only_the_scene_model_and_framebuffer(path):
    bad = oracle_violations(path.read_text(encoding="utf-8"), _package_of(path))
    assert not bad, f"{path.relative_to(ROOT)} may import only {', '.join(ORACLE_MAY_IMPORT)} " \
                    f"from reference_impl: {'; '.join(bad)}"


@pytest.mark.parametrize("path", _modules("reference_impl"), ids=lambda p: str(p.relative_to(ROOT)))
def test_reference_imports_numpy_and_itself_only(path):
    reader = FILE_READERS.get(path.relative_to(ROOT).as_posix())
    bad = reference_violations(path.read_text(encoding="utf-8"), _package_of(path), reader)
    assert not bad, f"{path.relative_to(ROOT)} imports only numpy, the standard library and " \
                    f"reference_impl: {'; '.join(bad)}"


@pytest.mark.parametrize("path", [p for package in PROJECT_PACKAGES for p in _modules(package)],
                         ids=lambda p: str(p.relative_to(ROOT)))
def test_no_private_name_imported_across_modules(path):
    bad = private_imports(path.read_text(encoding="utf-8"), _package_of(path))
    assert not bad, f"{path.relative_to(ROOT)} imports private names: {'; '.join(bad)}"


def test_reference_trimesh_only_in_the_mesh_file_reader():
    readers = [p.relative_to(ROOT).as_posix() for p in _modules("reference_impl")
               if any(name.split(".")[0] == "trimesh" for _, name in
                      imported_names(p.read_text(encoding="utf-8"), _package_of(p)))]
    assert readers == [MESH_FILE_READER]


@pytest.mark.parametrize("source", [
    "from reference_impl.scene.graph import instances",
    "def f():\n    from reference_impl.shading.lighting import ambient_light",
    "from reference_impl.scene import model, loader",
    "from reference_impl import camera",
    "import reference_impl.camera.viewing",
    "import reference_impl",
])
def test_oracle_violations_caught(source):
    assert oracle_violations(source, "oracles.sub")


@pytest.mark.parametrize("source", [
    "from reference_impl.scene.model import Node, Scene",
    "from reference_impl.scene import model",
    "import reference_impl.framebuffer",
    "from reference_impl.framebuffer import RenderResult",
    "import numpy as np\nfrom oracles.base import NotSupported\nfrom . import traversal",
])
def test_oracle_violations_allowed(source):
    assert oracle_violations(source) == []


@pytest.mark.parametrize("source, reader, bad", [
    ("import numpy as np\nfrom reference_impl.errors import InvalidInputError", None, False),
    ("import math, json, tomllib\nfrom pathlib import Path\nfrom . import model", None, False),
    ("from oracles.base import NotSupported", None, True),
    ("def f():\n    from conformance import metrics", None, True),
    ("import scipy.spatial", None, True),
    ("def f():\n    import trimesh", None, True),
    ("def f():\n    import trimesh", "trimesh", False),
    ("def f():\n    from PIL import Image", "trimesh", True),
])
def test_reference_violations_cases(source, reader, bad):
    assert bool(reference_violations(source, "reference_impl.scene", reader)) == bad
