"""The scene suite: its files, each loaded once per process, and their features."""
from __future__ import annotations

import functools
from pathlib import Path

from reference_impl.scene.loader import load_scene
from reference_impl.scene.model import Scene

SCENES_DIR = Path(__file__).resolve().parent.parent / "scenes"


def scene_path(name: str) -> Path:
    """``name`` may be a path to a scene file or the stem of one in ``scenes/``."""
    path = Path(name)
    if path.suffix in (".toml", ".json") or path.exists():
        return path
    for suffix in (".toml", ".json"):
        if (SCENES_DIR / f"{name}{suffix}").exists():
            return SCENES_DIR / f"{name}{suffix}"
    return SCENES_DIR / f"{name}.toml"


def suite() -> list[str]:
    """Names of the scenes in ``scenes/``."""
    return sorted(p.stem for p in SCENES_DIR.glob("*.toml")) + \
        sorted(p.stem for p in SCENES_DIR.glob("*.json"))


# Room for every file of the suite (53): the run orders cases by oracle and algorithm, so a scene
# comes back after every other one, and a smaller cache would parse each file again each time.
@functools.lru_cache(maxsize=128)
def scene(name: str) -> Scene:
    """The scene ``name`` (:func:`scene_path`), parsed once per process.

    >>> scene("cube") is scene("cube")
    True
    """
    return load_scene(scene_path(name))


# Features of suite scenes that their files do not state in a field: the degenerate inputs of
# visibility and clipping the course names, and the model's terms a scene was made to show,
# each built into the scene on purpose (its header comment says how).
GEOMETRY_FEATURES: dict[str, tuple[str, ...]] = {
    "gl_clip_rectangle": ("region-rectangle",),
    "gl_clip_convex": ("region-convex",),
    "gl_clip_star": ("region-star",),
    "gl_emission": ("emission",),
    "gl_blinn_phong_local": ("viewer-local",),
    "gl_blinn_phong_infinite": ("viewer-infinite",),
    "gl_attenuation": ("attenuation-terms",),
    "gl_gouraud_perspective": ("perspective-interpolation",),
    "lighting/mitsuba_area": ("light-extended",),
    "lighting/mitsuba_colours": ("coloured-lights",),
    "lighting/mitsuba_halo": ("halo",),
    "lighting/mitsuba_aa": ("scene-3d",),
    "ties/coplanar_decals": ("coplanar-ties",),
    "interpenetrating": ("interpenetrating",),
    "cyclic_overlap": ("cyclic-overlap",),
    "warnock_deep": ("cyclic-overlap", "deep-overlap"),
    "pixel_ties": ("edges-through-centres",),
    "near_plane": ("near-plane-cut", "behind-eye"),
    "ortho_near_far": ("near-plane-cut", "far-plane-cut"),
    "many_small": ("many-small",),
    "icosphere": ("dense-mesh", "single-convex", "grazing-light"),   # light from (1, 1, 1)
    "cube": ("single-convex",),
    "nonconvex_prism": ("non-convex-solid",),
    "open_box": ("open-mesh",),
}


def _uneven(scale) -> bool:
    return isinstance(scale, list) and len(set(scale)) > 1


@functools.lru_cache(maxsize=64)
def features(name: str) -> tuple[str, ...]:
    """The input-domain regions (``docs/input-domains.md``, "Scene features") a suite scene
    reaches, read off its file's fields (camera, lights, each node's shading, textures,
    transparency, non-uniform scales, a mesh or group drawn by several nodes) and
    :data:`GEOMETRY_FEATURES`.

    >>> features("pixel_ties")
    ('camera-orthographic', 'edges-through-centres', 'shading-unlit')
    """
    import tomllib
    path = scene_path(name)
    data = tomllib.loads(path.read_text()) if path.suffix == ".toml" else {}
    found = set(GEOMETRY_FEATURES.get(name, ()))
    found.add(f"camera-{data.get('camera', {}).get('type', 'perspective')}")
    found.update(f"light-{light.get('type')}" for light in data.get("lights", []))
    for material in data.get("materials", {}).values():
        if "transparency" in material:
            found.add("transparency")
        texture = material.get("texture")
        if isinstance(texture, dict):
            found.update({f"texture-wrap-{texture.get('wrap', 'repeat')}",
                          f"texture-filter-{texture.get('filter', 'nearest')}"})
    meshes = [node["mesh"] for node in data.get("nodes", []) if "mesh" in node]
    if len(meshes) > len(set(meshes)):
        found.add("instanced-dag")
    for node in data.get("nodes", []):
        if "shading" in node:
            found.add(f"shading-{node['shading']}")
        if "instance" in node:
            found.add("instanced-dag")
        if any(_uneven(step.get("scale")) for step in node.get("transform", [])
               if isinstance(step, dict)):
            found.add("non-uniform-scale")
    return tuple(sorted(found))
