"""The view of a scene file: its ``[image]`` (size, background, clip region) and its ``[camera]``.

Each function reads one section of the parsed document with a :class:`~reference_impl.scene.
reading.Reader` and returns the model's value (``reference_impl.scene.model``), or raises the
reader's one-line ``SceneError``.
"""
from __future__ import annotations

import numpy as np

from reference_impl.limits import MAX_COORDINATE
from reference_impl.scene.model import CAMERA_TYPES, VIEWERS, Camera, ClipRegion
from reference_impl.scene.reading import COORDINATE, Reader

MAX_IMAGE_SIDE = 8192


def image_from_table(read: Reader, data) -> tuple[int, int, tuple[float, float, float]]:
    """The ``[image]`` table: width and height in pixels and the background colour.

    Parameters
    ----------
    read : Reader
        The reader of the scene document.
    data : dict
        The ``image`` table (its ``clip`` is read by :func:`clip_region_from_table`).

    Returns
    -------
    (width, height, background)
        Sides of 1 to ``MAX_IMAGE_SIDE`` pixels, and an RGB colour in [0, 1] (black if absent).

    Examples
    --------
    >>> image_from_table(Reader("s.toml"), {"width": 4, "height": 3})
    (4, 3, (0.0, 0.0, 0.0))
    """
    read.table(data, "image")
    read.known_keys(data, "image", {"width", "height", "background", "clip"})
    width = read.integer(data.get("width"), "image.width", low=1, high=MAX_IMAGE_SIDE)
    height = read.integer(data.get("height"), "image.height", low=1, high=MAX_IMAGE_SIDE)
    background = read.vector3(data.get("background", [0, 0, 0]), "image.background",
                              low=0, high=1)
    return width, height, background


def clip_region_from_table(read: Reader, data, width: int, height: int) -> ClipRegion | None:
    """CLIP-06: ``clip = { rectangle = [c0, r0, c1, r1] }`` or ``{ polygon = [[x, y], ...] }``.

    Parameters
    ----------
    read : Reader
        The reader of the scene document.
    data : dict or None
        The ``image.clip`` table, or None where the image has none.
    width, height : int
        The image's size in pixels, which a rectangle must lie within.

    Returns
    -------
    ClipRegion or None
        The region that drawing is confined to ("clôture"); None: the whole image.

    Examples
    --------
    >>> clip_region_from_table(Reader("s.toml"), {"rectangle": [0, 0, 2, 1]}, 4, 3).rectangle
    (0, 0, 2, 1)
    """
    if data is None:
        return None
    field = "image.clip"
    read.table(data, field)
    read.known_keys(data, field, {"rectangle", "polygon"})
    if len(data) != 1:
        read.fail(field, "exactly one of rectangle, polygon", data)
    if "rectangle" in data:
        c0, r0, c1, r1 = read.integers(data["rectangle"], f"{field}.rectangle", 4)
        if not (0 <= c0 < c1 <= width and 0 <= r0 < r1 <= height):
            read.fail(f"{field}.rectangle", f"0 <= c0 < c1 <= {width}, 0 <= r0 < r1 <= {height}",
                      data["rectangle"])
        return ClipRegion("rectangle", rectangle=(c0, r0, c1, r1))
    polygon = read.array(data["polygon"], f"{field}.polygon", 2)
    if len(polygon) < 3:
        read.fail(f"{field}.polygon", "at least 3 vertices", len(polygon))
    return ClipRegion("polygon", polygon=tuple(map(tuple, polygon.tolist())))


def camera_from_table(read: Reader, data) -> Camera:
    """The ``[camera]`` table: a perspective, orthographic or oblique camera placed by look-at.

    Parameters
    ----------
    read : Reader
        The reader of the scene document.
    data : dict
        The ``camera`` table.

    Returns
    -------
    Camera
        With ``target`` away from ``position``, ``up`` not along the viewing direction and
        ``0 < near < far``.

    Examples
    --------
    >>> camera = camera_from_table(Reader("s.toml"), {"type": "perspective",
    ...                            "position": [0, 0, 3], "target": [0, 0, 0]})
    >>> camera.up, camera.near, camera.far
    ((0.0, 1.0, 0.0), 0.1, 100.0)
    """
    read.table(data, "camera")
    read.known_keys(data, "camera", {"type", "position", "target", "up", "near", "far", "yfov_deg",
                                     "ymag", "oblique_angle_deg", "oblique_direction_deg",
                                     "viewer"})
    kind = read.choice(data.get("type"), "camera.type", CAMERA_TYPES)
    position = read.vector3(data.get("position"), "camera.position", **COORDINATE)
    target = read.vector3(data.get("target"), "camera.target", **COORDINATE)
    up = read.direction(data.get("up", [0, 1, 0]), "camera.up")
    forward = np.subtract(target, position)
    if not np.any(forward):
        read.fail("camera.target", "a point different from camera.position", list(target))
    # Both directions made unit length after scaling by their largest component, so that
    # neither a camera far away (1e100) nor a tiny up vector overflows or underflows the test.
    forward = forward / np.max(np.abs(forward))
    forward, up_unit = forward / np.linalg.norm(forward), np.divide(up, np.linalg.norm(up))
    if not np.linalg.norm(np.cross(forward, up_unit)) > 1e-12:
        read.fail("camera.up", "a direction not parallel to the viewing direction", list(up))
    near = read.number(data.get("near", 0.1), "camera.near", low=1e-9, high=MAX_COORDINATE)
    far = read.number(data.get("far", 100.0), "camera.far", low=1e-9, high=MAX_COORDINATE)
    if far <= near:
        read.fail("camera.far", f"a number greater than camera.near ({near})", far)
    return Camera(kind, position, target, up, near, far,
                  yfov_deg=read.number(data.get("yfov_deg", 45.0), "camera.yfov_deg",
                                       low=1e-3, high=179.0),
                  ymag=read.number(data.get("ymag", 1.0), "camera.ymag", low=1e-9,
                                   high=MAX_COORDINATE),
                  oblique_angle_deg=read.number(data.get("oblique_angle_deg", 45.0),
                                                "camera.oblique_angle_deg", low=1, high=90),
                  oblique_direction_deg=read.number(data.get("oblique_direction_deg", 45.0),
                                                    "camera.oblique_direction_deg", low=-360,
                                                    high=360),
                  viewer=read.choice(data.get("viewer", "local"), "camera.viewer", VIEWERS))
