"""Adapters around production renderers, one module each, each importing its renderer lazily.

The built-in adapters are listed in :data:`BUILTIN_ORACLES`. Any installed package may add
its own: an entry point in the group ``cg_conformance.oracles`` (:data:`ENTRY_POINT_GROUP`),
named after the oracle, whose value is ``"module:Class"``, a class following
:mod:`oracles.base` (``name``, equal to the entry point's name; ``capabilities``;
``available()``; for a 3D oracle ``render(scene)``). :data:`ORACLES` lists both, and
:func:`get_oracle` builds either: the rest of the project asks nothing else.
"""
from __future__ import annotations

import functools
import importlib
import sys
from collections.abc import Iterator, Mapping
from importlib import metadata
from typing import cast

from oracles.base import NotSupported, Oracle

# name -> "module:class"; importing this package imports no renderer.
BUILTIN_ORACLES = {
    "opengl": "oracles.opengl_fixed:OpenGLFixedOracle",
    "pyrender": "oracles.pyrender_oracle:PyrenderOracle",
    "skimage": "oracles.skimage2d:SkimageOracle",
    "shapely": "oracles.shapely2d:ShapelyOracle",
    "trimesh": "oracles.trimesh_transforms:TrimeshTransformsOracle",
    "vtk": "oracles.vtk_oracle:VtkOracle",
    "mitsuba": "oracles.mitsuba_oracle:MitsubaOracle",
    "exact": "oracles.exact_arithmetic:ExactArithmeticOracle",
}
ENTRY_POINT_GROUP = "cg_conformance.oracles"


class OracleEntryPointError(Exception):
    """An oracle's declaration cannot be used (a name clash, a missing module, a class that
    does not follow :mod:`oracles.base`); the message is one line naming what is wrong."""


@functools.lru_cache(maxsize=4)
def _declared(path: tuple[str, ...]) -> tuple[tuple[str, str, str], ...]:
    """(name, "module:Class", distribution) of each entry point of the group, as found on
    ``path`` (``sys.path``: the cache key, so a folder added later is searched)."""
    found = []
    for point in metadata.entry_points(group=ENTRY_POINT_GROUP):
        dist = point.dist
        origin = f"{dist.name} {dist.version}" if dist is not None else "an unnamed distribution"
        found.append((point.name, point.value, origin))
    # A distribution seen twice on the path (the same folder listed twice) declares nothing new.
    return tuple(dict.fromkeys(found))


def entry_point_oracles() -> dict[str, tuple[str, str]]:
    """The oracles other packages declare: name -> ("module:Class", "distribution version").

    A name declared twice, or the name of a built-in oracle, raises
    :class:`OracleEntryPointError` naming both declarations.

    >>> "vtk" in entry_point_oracles()          # a built-in is never an entry point's
    False
    """
    table: dict[str, tuple[str, str]] = {}
    for name, target, origin in _declared(tuple(sys.path)):
        first = (f"the built-in oracle {name} ({BUILTIN_ORACLES[name]})" if name in BUILTIN_ORACLES
                 else f"the entry point {name} = {table[name][0]} of {table[name][1]}"
                 if name in table else None)
        if first is not None:
            raise OracleEntryPointError(
                f"oracle name clash: the entry point {name} = {target} of {origin} "
                f"({ENTRY_POINT_GROUP}) and {first}; rename the entry point")
        table[name] = (target, origin)
    return table


def oracle_table() -> dict[str, str]:
    """Every oracle, built-in then declared by entry points: name -> "module:Class".

    >>> oracle_table()["vtk"]
    'oracles.vtk_oracle:VtkOracle'
    """
    return {**BUILTIN_ORACLES,
            **{name: target for name, (target, _) in entry_point_oracles().items()}}


def oracle_origin(name: str) -> str:
    """Where the oracle ``name`` comes from: "built-in", or its entry point's distribution.

    >>> oracle_origin("skimage")
    'built-in'
    """
    if name in BUILTIN_ORACLES:
        return "built-in"
    return f"entry point of {entry_point_oracles()[name][1]}"


class _OracleTable(Mapping[str, str]):
    """:func:`oracle_table` read anew at each use, so that a package installed after this one
    was imported is listed, and a clash is raised where the table is used, not on import."""

    def __getitem__(self, name: str) -> str:
        return oracle_table()[name]

    def __iter__(self) -> Iterator[str]:
        return iter(oracle_table())

    def __len__(self) -> int:
        return len(oracle_table())

    def __repr__(self) -> str:
        return f"ORACLES({oracle_table()!r})"


ORACLES: Mapping[str, str] = _OracleTable()


def oracle_class(name: str) -> type[Oracle]:
    """The adapter class of the oracle ``name``, imported and checked against the protocol.

    Raises ``KeyError`` for a name nobody declares, and :class:`OracleEntryPointError` (one
    line) for a module that cannot be imported, a missing class, or a class without ``name``
    (equal to the declared name) or ``available``.

    >>> oracle_class("trimesh").__name__
    'TrimeshTransformsOracle'
    """
    table = oracle_table()
    if name not in table:
        raise KeyError(f"unknown oracle {name!r}; known: {', '.join(table)}")
    target = table[name]
    where = (f"oracle {name}" if name in BUILTIN_ORACLES else
             f"oracle entry point {name} = {target} of {entry_point_oracles()[name][1]}")
    module_name, _, class_name = target.partition(":")
    try:
        module = importlib.import_module(module_name)
    except ModuleNotFoundError as exc:
        raise OracleEntryPointError(f"{where}: no module named {exc.name or module_name!r}; "
                                    f"install what it needs or remove the entry point") from None
    except Exception as exc:      # whatever the module raises while imported: one line
        raise OracleEntryPointError(f"{where}: importing {module_name} raised "
                                    f"{type(exc).__name__}: {exc}") from None
    found = getattr(module, class_name, None) if class_name else None
    if not isinstance(found, type):
        raise OracleEntryPointError(f"{where}: module {module_name} has no class "
                                    f"{class_name!r}; the value must be 'module:Class'")
    missing = [attribute for attribute in ("name", "capabilities", "available")
               if not hasattr(found, attribute)]
    if missing:
        raise OracleEntryPointError(f"{where}: class {class_name} has no "
                                    f"{' and no '.join(missing)} (oracles.base.Oracle)")
    cls = cast("type[Oracle]", found)      # what the protocol asks of a class is checked above
    if cls.name != name:
        raise OracleEntryPointError(f"{where}: class {class_name} is named {cls.name!r}, not "
                                    f"{name!r}; the entry point's name must be the oracle's")
    return cls


def get_oracle(name: str) -> Oracle:
    """A new adapter for the oracle called ``name`` (built-in or declared by an entry point).

    >>> get_oracle("trimesh").name
    'trimesh'
    """
    return oracle_class(name)()


def scene_oracles_from_entry_points() -> dict[str, type[Oracle]]:
    """The 3D oracles other packages declare (their class has ``render``): name -> class,
    those that load; a broken declaration is left to :func:`oracle_class` to name where the
    oracle is asked for (``conformance doctor``, ``run --oracle``).

    >>> scene_oracles_from_entry_points().keys() <= set(entry_point_oracles())
    True
    """
    found = {}
    for name in entry_point_oracles():
        try:
            cls = oracle_class(name)
        except OracleEntryPointError:
            continue
        if callable(getattr(cls, "render", None)):
            found[name] = cls
    return found


__all__ = ["BUILTIN_ORACLES", "ENTRY_POINT_GROUP", "ORACLES", "NotSupported", "Oracle",
           "OracleEntryPointError", "entry_point_oracles", "get_oracle", "oracle_class",
           "oracle_origin", "oracle_table", "scene_oracles_from_entry_points"]
