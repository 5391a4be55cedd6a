"""The appearance of a scene file: its ``[materials]`` (with their textures) and its ``[[lights]]``.

A material holds the Phong coefficients of the course (``pa``, ``pd``, ``ps``, ``n``), its
transparency and specular model, and perhaps a texture (SHADE-04: an image file inside the
scene's folder, or a generated checkerboard). A light is ambient, directional, point or spot,
with its colour, intensity, attenuation (LIGHT-07) and own ambient colour (LIGHT-03).
"""
from __future__ import annotations

from pathlib import Path

from reference_impl import limits
from reference_impl.scene.model import (
    LIGHT_TYPES,
    SPECULAR_MODELS,
    TEXTURE_FILTERS,
    TEXTURE_WRAPS,
    Light,
    Material,
    Texture,
)
from reference_impl.scene.reading import (
    COORDINATE,
    Reader,
    SceneError,
    confined_path,
    read_regular_file,
)

MAX_TEXTURE_SIDE = 4096

# Lights: each one is evaluated at every lit point (every pixel for Phong shading). 100 is far
# more than the 8 of fixed-function OpenGL and keeps a 1-megapixel Phong render under a minute.
MAX_LIGHTS = 100


def material_from_table(read: Reader, key: str, data, base_dir: Path = Path(".")) -> Material:
    """One table of ``[materials]``: the Phong coefficients, each in its range, and a texture.

    Parameters
    ----------
    read : Reader
        The reader of the scene document.
    key : str
        The material's name (``materials.<key>``).
    data : dict
        Its table; an absent coefficient takes the default of ``Material``.
    base_dir : Path
        The scene file's folder, where a texture's image file lies.

    Returns
    -------
    Material

    Examples
    --------
    >>> clay = material_from_table(Reader("s.toml"), "clay", {"specular": 0.5})
    >>> clay.name, clay.diffuse, clay.specular
    ('clay', 0.9, 0.5)
    """
    field = f"materials.{key}"
    read.table(data, field)
    read.known_keys(data, field, {"color", "ambient", "diffuse", "specular", "shininess",
                                  "emission", "transparency", "specular_model", "texture"})
    unit = dict(low=0, high=1)
    return Material(
        key, read.vector3(data.get("color", [0.8, 0.8, 0.8]), f"{field}.color", **unit),
        read.number(data.get("ambient", 0.1), f"{field}.ambient", **unit),
        read.number(data.get("diffuse", 0.9), f"{field}.diffuse", **unit),
        read.number(data.get("specular", 0.0), f"{field}.specular", **unit),
        read.number(data.get("shininess", 32.0), f"{field}.shininess", low=0, high=1e4),
        read.vector3(data.get("emission", [0, 0, 0]), f"{field}.emission", **unit),
        read.number(data.get("transparency", 0.0), f"{field}.transparency", **unit),
        read.choice(data.get("specular_model", "phong"), f"{field}.specular_model",
                    SPECULAR_MODELS),
        None if "texture" not in data else _texture(read, data["texture"], f"{field}.texture",
                                                    base_dir))


def _texture(read: Reader, data, field: str, base_dir: Path) -> Texture:
    """SHADE-04: an image file (``path``) or a generated ``checkerboard``, filter and wrap mode."""
    from reference_impl.errors import InvalidInputError
    from reference_impl.scene.image_files import decode_image
    from reference_impl.shading import texture as tx
    read.table(data, field)
    read.known_keys(data, field, {"path", "checkerboard", "filter", "wrap"})
    if ("path" in data) == ("checkerboard" in data):
        read.fail(field, "exactly one of path, checkerboard")
    if "path" in data:
        relative = read.string(data["path"], f"{field}.path")
        path = confined_path(read, base_dir, relative, f"{field}.path")
        try:
            contents = read_regular_file(path, limits.MAX_TEXTURE_FILE_BYTES,
                                         "MAX_TEXTURE_FILE_BYTES")
        except SceneError as exc:
            read.fail(f"{field}.path", f"a readable image file ({exc})")
        try:
            image = decode_image(contents, relative, MAX_TEXTURE_SIDE)
        except InvalidInputError as exc:
            read.fail(f"{field}.path", f"a readable image ({exc})")
        if max(image.shape[:2]) > MAX_TEXTURE_SIDE:
            read.fail(f"{field}.path", f"an image at most {MAX_TEXTURE_SIDE} pixels a side",
                      list(image.shape[:2]))
    else:
        where = f"{field}.checkerboard"
        board = read.table(data["checkerboard"], where)
        read.known_keys(board, where, {"size", "squares", "colors"})
        size = read.integers(board.get("size", [64, 64]), f"{where}.size", 2, low=1,
                             high=MAX_TEXTURE_SIDE)
        squares = read.integers(board.get("squares", [8, 8]), f"{where}.squares", 2, low=1,
                                high=MAX_TEXTURE_SIDE)
        colors = board.get("colors", [[1, 1, 1], [0, 0, 0]])
        if not isinstance(colors, list) or len(colors) != 2:
            read.fail(f"{where}.colors", "two colours", colors)
        colors = [read.vector(c, f"{where}.colors[{i}]", 3, low=0, high=1)
                  for i, c in enumerate(colors)]
        image = tx.checkerboard(size[0], size[1], squares, colors)
    return Texture(image, read.choice(data.get("filter", "nearest"), f"{field}.filter",
                                      TEXTURE_FILTERS),
                   read.choice(data.get("wrap", "repeat"), f"{field}.wrap", TEXTURE_WRAPS))


def light_from_table(read: Reader, index: int, data) -> Light:
    """One table of ``[[lights]]``, with the keys its type needs and no key of another type.

    Parameters
    ----------
    read : Reader
        The reader of the scene document.
    index : int
        The light's place in the list (``lights[<index>]``).
    data : dict
        Its table: ``type`` and the keys of that type (a directional light's ``direction``, a
        point light's ``position``, a spot light's both).

    Returns
    -------
    Light
        Its direction rescaled so that its largest component is +-1.

    Examples
    --------
    >>> sun = light_from_table(Reader("s.toml"), 0, {"type": "directional",
    ...                                              "direction": [0, -2, 0]})
    >>> sun.direction, sun.intensity
    ((0.0, -1.0, 0.0), 1.0)
    """
    field = f"lights[{index}]"
    read.table(data, field)
    kind = read.choice(data.get("type"), f"{field}.type", LIGHT_TYPES)
    needs = {"ambient": set(), "directional": {"direction"}, "point": {"position"},
             "spot": {"position", "direction"}}[kind]
    # attenuation (LIGHT-07) belongs to lights at a finite distance, a light's own ambient colour
    # (LIGHT-03) to every direct light
    extras = ({"attenuation"} if kind in ("point", "spot") else set()) | (
        {"ambient"} if kind != "ambient" else set())
    read.known_keys(data, field, needs | extras | {"type", "color", "intensity", "cutoff_deg",
                                                   "exponent"})
    for required in sorted(needs):
        if required not in data:
            read.fail(f"{field}.{required}", f"a list of 3 numbers for a {kind} light")
    direction = data.get("direction")
    if direction is not None:
        direction = read.direction(direction, f"{field}.direction")
    position = data.get("position")
    return Light(kind,
                 read.vector3(data.get("color", [1, 1, 1]), f"{field}.color", low=0, high=1),
                 read.number(data.get("intensity", 1.0), f"{field}.intensity", low=0, high=1e6),
                 None if position is None else read.vector3(position, f"{field}.position",
                                                            **COORDINATE),
                 direction,
                 read.number(data.get("cutoff_deg", 45.0), f"{field}.cutoff_deg", low=0, high=90),
                 read.number(data.get("exponent", 1.0), f"{field}.exponent", low=0, high=1e4),
                 _attenuation(read, data.get("attenuation", [1, 0, 0]), f"{field}.attenuation"),
                 read.vector3(data.get("ambient", [0, 0, 0]), f"{field}.ambient", low=0, high=1))


def _attenuation(read: Reader, data, field: str) -> tuple[float, float, float]:
    """(k0, k1, k2) of Fd = 1 / (k0 + k1 d + k2 d^2): non-negative, not all zero."""
    terms = read.vector3(data, field, low=0, high=1e6)
    if not sum(terms) > 0:
        read.fail(field, "at least one positive term (all zero divides by zero)", list(terms))
    return terms
