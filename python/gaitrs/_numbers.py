"""Numbers from callers, as floats that every comparison and numpy call can take."""

from __future__ import annotations

import math
import numbers

__all__ = ["real"]


def real(value: object) -> float:
    """``value`` as a float: an int too large for one is the infinity it rounds to (``float()``
    would raise ``OverflowError``), so that range checks refuse it as they refuse
    ``float("inf")``. Raises ``TypeError`` for anything but a real number (a string included)."""
    if not isinstance(value, numbers.Real):
        raise TypeError(f"a number is needed; got {type(value).__name__}")
    try:
        return float(value)
    except OverflowError:
        return math.inf if value > 0 else -math.inf
