"""A clean-room reference implementation of the algorithms of a classical computer-graphics course.

numpy only. Nothing here imports from ``oracles`` or ``conformance``: the reference must stand
on its own so that agreeing with an oracle means something.
"""
from reference_impl.errors import InvalidInputError

__all__ = ["InvalidInputError"]
