"""Import rules, read from the source with ``ast`` (nothing is imported):

- an oracle adapter takes the scene as data: from ``reference_impl`` it may import only the
  scene model and the framebuffer contract, never the reference's maths, traversal, camera or
  lighting (otherwise a bug planted there would be copied into the oracle and go unseen);
- the reference is clean-room numpy: nothing from ``oracles`` or ``conformance``, and no
  third-party package but numpy, except the one mesh-file reader (trimesh parses files there);
- no module of the three packages imports another's private name (``_name``): what two modules
  share is public, with its docstring (a private module, such as a package's ``_checks``, may
  be imported by its own package).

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
