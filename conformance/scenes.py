"""The scene suite: finding scene files and rendering them once per process."""
from __future__ import annotations

import functools
from pathlib import Path

from reference_impl.framebuffer import RenderResult
from reference_impl.pipeline import render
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


@functools.lru_cache(maxsize=16)
def scene(name: str) -> Scene:
    return load_scene(scene_path(name))


# Seconds of the renders made in this process: the reference's by scene, each oracle's by
# (oracle, scene) (conformance.render_timing).
_render_seconds: dict[tuple[str | None, str], float | None] = {}


def reference_render(name: str) -> RenderResult:
    """The render the oracles' renders of a scene are compared with: the reference's, or in a
    subject run (``conformance.subject``) the subject's, with the scene's geometry."""
    from conformance.subject import subject_name
    return _judged_render(name, subject_name(), lit=True)


def unlit_reference_render(name: str) -> RenderResult:
    """The reference render with every node unlit: what pyrender's FLAT colour shows (the
    subject's, in a subject run)."""
    from conformance.subject import subject_name
    return _judged_render(name, subject_name(), lit=False)


@functools.lru_cache(maxsize=32)
def _judged_render(name: str, subject: str | None, lit: bool) -> RenderResult:
    from conformance.compare import unlit
    from conformance.render_timing import timed
    shown = scene(name) if lit else unlit(scene(name))
    reference, seconds = timed(lambda: render(shown))
    if subject is None:
        if lit:                     # the render the speed records hold (the reference's)
            _render_seconds[None, name] = seconds
        return reference
    from conformance.subject import subject_render
    return subject_render(subject, shown, reference)


_oracle_renders: dict[tuple[str, str], RenderResult] = {}


def oracle_render(oracle, name: str) -> RenderResult:
    """The oracle's render of a scene, cached per process (cases share them)."""
    from conformance.render_timing import timed
    key = (oracle.name, name)
    if key not in _oracle_renders:
        _oracle_renders[key], _render_seconds[key] = timed(lambda: oracle.render(scene(name)),
                                                           oracle)
    return _oracle_renders[key]


def render_seconds(oracle, name: str) -> dict[str, float]:
    """The seconds of the reference's and the oracle's renders of a scene made in this
    process (those the comparison read), for the run's speed records."""
    found = {"reference": _render_seconds.get((None, name)),
             "oracle": _render_seconds.get((oracle.name, name))}
    return {side: seconds for side, seconds in found.items() if seconds is not None}


_comparisons: dict[tuple[str, str, bool, str | None], tuple[dict, dict]] = {}


def comparison(oracle, name: str, unlit_colour: bool) -> tuple[dict, dict]:
    """Every metric of the oracle's render of a scene against the reference, and the pictures,
    computed once per process: the cases of one scene judge different keys of the same numbers.

    ``unlit_colour`` compares colour with the unlit reference (an oracle that draws base
    colours, such as pyrender's FLAT), else with the lit one.
    """
    from conformance.compare import compare_renders, comparison_images
    from conformance.subject import subject_name
    key = (oracle.name, name, unlit_colour, subject_name())
    if key not in _comparisons:
        reference, theirs = reference_render(name), oracle_render(oracle, name)
        colour = unlit_reference_render(name) if unlit_colour else None
        _comparisons[key] = (compare_renders(reference, theirs, colour),
                             comparison_images(reference, theirs, colour))
    return _comparisons[key]


_histograms: dict[tuple[str, str, bool, str | None], dict] = {}


def error_histograms(oracle, name: str, unlit_colour: bool) -> dict:
    """The per-pixel error's histograms of the oracle's render of a scene
    (``conformance.error_histograms``), computed once per process as :func:`comparison`."""
    from conformance.error_histograms import error_histograms as histograms
    from conformance.subject import subject_name
    key = (oracle.name, name, unlit_colour, subject_name())
    if key not in _histograms:
        colour = unlit_reference_render(name) if unlit_colour else None
        _histograms[key] = histograms(reference_render(name), oracle_render(oracle, name),
                                      colour)
    return _histograms[key]


def visibility_level(oracle, name: str) -> str:
    """The level at which :func:`comparison` judged the oracle's render of a scene: "triangle",
    or "instance (why)" where a render has no triangle ids."""
    from conformance.compare import visibility_level as level
    return level(reference_render(name), oracle_render(oracle, name))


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
