"""The oracle protocol: what every adapter around a production renderer offers.

An adapter imports its renderer lazily (inside methods), so that importing ``oracles`` never
needs any renderer installed. It owns every convention of its renderer and documents each
conversion it makes; a feature the renderer lacks raises :class:`NotSupported`, never a fake
result.
"""
from __future__ import annotations

from typing import Protocol


class NotSupported(Exception):
    """The oracle cannot do what was asked; the message says what is missing."""


class Oracle(Protocol):
    name: str
    capabilities: frozenset[str]

    def available(self) -> tuple[bool, str]:
        """(True, version string) when usable here, else (False, why not)."""
