"""Adapters around production renderers, one module each, each importing its renderer lazily."""
from __future__ import annotations

import importlib

from oracles.base import NotSupported, Oracle

# name -> "module:class"; importing this package imports no renderer.
ORACLES = {
    "opengl": "oracles.opengl_fixed:OpenGLFixedOracle",
    "pyrender": "oracles.pyrender_oracle:PyrenderOracle",
    "skimage": "oracles.skimage2d:SkimageOracle",
    "shapely": "oracles.shapely2d:ShapelyOracle",
    "trimesh": "oracles.trimesh_transforms:TrimeshTransformsOracle",
    "vtk": "oracles.vtk_oracle:VtkOracle",
    "mitsuba": "oracles.mitsuba_oracle:MitsubaOracle",
    "exact": "oracles.exact_arithmetic:ExactArithmeticOracle",
}


def get_oracle(name: str) -> Oracle:
    """A new adapter for the oracle called ``name``."""
    try:
        module, cls = ORACLES[name].split(":")
    except KeyError:
        raise KeyError(f"unknown oracle {name!r}; known: {', '.join(ORACLES)}") from None
    return getattr(importlib.import_module(module), cls)()


__all__ = ["ORACLES", "NotSupported", "Oracle", "get_oracle"]
