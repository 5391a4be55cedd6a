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


@functools.lru_cache(maxsize=16)
def reference_render(name: str) -> RenderResult:
    return render(scene(name))


@functools.lru_cache(maxsize=16)
def unlit_reference_render(name: str) -> RenderResult:
    """The reference render with every node unlit: what pyrender's FLAT colour shows."""
    from conformance.compare import unlit
    return render(unlit(scene(name)))


_oracle_renders: dict[tuple[str, str], RenderResult] = {}


def oracle_render(oracle, name: str) -> RenderResult:
    """The oracle's render of a scene, cached per process (cases share them)."""
    key = (oracle.name, name)
    if key not in _oracle_renders:
        _oracle_renders[key] = oracle.render(scene(name))
    return _oracle_renders[key]


_comparisons: dict[tuple[str, str, bool], tuple[dict, dict]] = {}


def comparison(oracle, name: str, unlit_colour: bool) -> tuple[dict, dict]:
    """Every metric of the oracle's render of a scene against the reference, and the pictures,
    computed once per process: the cases of one scene judge different keys of the same numbers.

    ``unlit_colour`` compares colour with the unlit reference (an oracle that draws base
    colours, such as pyrender's FLAT), else with the lit one.
    """
    from conformance.compare import compare_renders, comparison_images
    key = (oracle.name, name, unlit_colour)
    if key not in _comparisons:
        reference, theirs = reference_render(name), oracle_render(oracle, name)
        colour = unlit_reference_render(name) if unlit_colour else None
        _comparisons[key] = (compare_renders(reference, theirs, colour),
                             comparison_images(reference, theirs, colour))
    return _comparisons[key]


def visibility_level(oracle, name: str) -> str:
    """The level at which :func:`comparison` judged the oracle's render of a scene: "triangle",
    or "instance (why)" where a render has no triangle ids."""
    from conformance.compare import visibility_level as level
    return level(reference_render(name), oracle_render(oracle, name))
