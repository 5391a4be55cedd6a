"""Oracle: ``trimesh.transformations`` (Gohlke's transformations.py) for 4x4 transforms.

An independent implementation of homogeneous transforms, with its own parameterisation, which
this adapter converts to the course's:
- rotations take radians and an axis direction, optionally a point the axis passes through;
- ``shear_matrix(angle, direction, point, normal)`` shears along ``direction`` by
  ``tan(angle)`` times the distance from the plane through ``point`` with ``normal``: the
  course's ``x' = x + k (y - y_ref)`` is direction x, normal y, point (0, y_ref, 0),
  angle atan(k);
- ``reflection_matrix(point, normal)`` mirrors through a plane; ``scale_matrix(factor, origin,
  direction)`` scales about a point, along one direction when given.
Matrices act on column vectors, as the reference's do.
"""
from __future__ import annotations

import numpy as np


class TrimeshTransformsOracle:
    name = "trimesh"
    capabilities = frozenset({"rotation", "translation", "scaling", "reflection", "shear",
                              "inverse", "compose", "rotation_about_point", "decompose"})

    def available(self) -> tuple[bool, str]:
        try:
            import trimesh
        except ImportError as exc:
            return False, f"trimesh is not installed ({exc}); pip install '.[meshes]'"
        return True, f"trimesh {trimesh.__version__} (transformations.py)"

    @staticmethod
    def _t():
        import trimesh.transformations as transformations
        return transformations

    def rotation(self, axis, degrees: float, point=None) -> np.ndarray:
        return self._t().rotation_matrix(np.radians(degrees), axis, point)

    def translation(self, offset) -> np.ndarray:
        return self._t().translation_matrix(offset)

    def scaling(self, factor: float, origin=None, direction=None) -> np.ndarray:
        return self._t().scale_matrix(factor, origin, direction)

    def reflection(self, normal, point=(0.0, 0.0, 0.0)) -> np.ndarray:
        return self._t().reflection_matrix(point, normal)

    def shear_x(self, k: float, y_ref: float) -> np.ndarray:
        return self._t().shear_matrix(np.arctan(k), [1, 0, 0], [0, y_ref, 0], [0, 1, 0])

    def inverse(self, matrix) -> np.ndarray:
        return self._t().inverse_matrix(matrix)

    def compose(self, *matrices) -> np.ndarray:
        return self._t().concatenate_matrices(*matrices)

    def decompose(self, matrix):
        """(scale, shear, angles, translation, perspective) of trimesh's decompose_matrix."""
        return self._t().decompose_matrix(matrix)
