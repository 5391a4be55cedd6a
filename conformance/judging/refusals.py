"""Counting the inputs outside an algorithm's domain that the reference fails to refuse.

A public function of the reference refuses an input outside its domain with
:class:`reference_impl.errors.InvalidInputError` (one line naming what is wrong). A case that
covers the domain's edges counts the refusals missed: the call returned, or raised anything
else (an IndexError from deep inside numpy is a refusal the user cannot read).
"""
from __future__ import annotations

from collections.abc import Callable, Iterable

from reference_impl.errors import InvalidInputError


def refusals_missed(calls: Iterable[tuple[Callable, tuple]]) -> int:
    """How many of ``calls`` (function, arguments) do not raise InvalidInputError.

    >>> def positive(x):
    ...     if x <= 0:
    ...         raise InvalidInputError(f"x: expected > 0, got {x}")
    ...     return x
    >>> refusals_missed([(positive, (-1,)), (positive, (2,)), (int, ("a",))])
    2
    """
    missed = 0
    for function, arguments in calls:
        try:
            function(*arguments)
        except InvalidInputError:
            continue
        except Exception:           # refused, but not as an input error: missed too
            pass
        missed += 1
    return missed
