"""The oracle protocol: what every adapter around a production renderer offers.

An adapter imports its renderer lazily (inside methods), so that importing ``oracles`` never
needs any renderer installed. It owns every convention of its renderer and documents each
conversion it makes; a feature the renderer lacks raises :class:`NotSupported`, never a fake
result.
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Protocol

if TYPE_CHECKING:                       # annotations only: importing oracles stays light
    from reference_impl.framebuffer import RenderResult
    from reference_impl.scene.model import Scene


class NotSupported(Exception):
    """The oracle cannot do what was asked; the message says what is missing."""


class Oracle(Protocol):
    name: str
    capabilities: frozenset[str]

    def available(self) -> tuple[bool, str]:
        """(True, version string) when usable here, else (False, why not)."""


class SceneOracle(Oracle, Protocol):
    """A 3D oracle: it renders a scene (the 2D ones answer geometric questions instead)."""

    def render(self, scene: Scene) -> RenderResult:
        """The renderer's image of ``scene``, with the reference's buffers where it has them."""
        ...
