"""VIEW-02: the viewing transform, world to eye (camera) coordinates.

The camera looks along -Z of its eye frame with +Y up (OpenGL), so ``camera_from_world`` maps
the camera position to the origin and the viewing direction to -Z.
"""
from __future__ import annotations

import numpy as np

from reference_impl.errors import InvalidInputError, finite_array


def look_at(position, target, up=(0.0, 1.0, 0.0)) -> np.ndarray:
    """``camera_from_world`` for a camera at ``position`` looking at ``target``.

    >>> np.round(look_at([0, 0, 5], [0, 0, 0]) @ [0, 0, 0, 1], 12).tolist()
    [0.0, 0.0, -5.0, 1.0]
    """
    return np.linalg.inv(world_from_camera(position, target, up))


def world_from_camera(position, target, up=(0.0, 1.0, 0.0)) -> np.ndarray:
    """The camera's pose: columns are its right, up and backward axes and its position."""
    position = finite_array(position, "position", shape=(3,))
    forward = finite_array(target, "target", shape=(3,)) - position
    up = finite_array(up, "up", shape=(3,))
    if np.linalg.norm(forward) == 0:
        raise InvalidInputError("target: must differ from position")
    backward = -forward / np.linalg.norm(forward)
    right = np.cross(up, backward)
    if not np.linalg.norm(right) > 1e-12 * np.linalg.norm(up):      # also refuses up = 0
        raise InvalidInputError("up: must not be parallel to the viewing direction")
    right /= np.linalg.norm(right)
    pose = np.eye(4)
    pose[:3, 0], pose[:3, 1], pose[:3, 2], pose[:3, 3] = right, np.cross(backward, right), \
        backward, position
    return pose
