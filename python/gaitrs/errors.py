"""The exceptions gaitrs raises.

Every error gaitrs raises on purpose derives from :class:`GaitrsError`; those about a bad
argument are also :class:`ValueError`, so code that already catches ``ValueError`` keeps working.
"""

from __future__ import annotations

__all__ = ["GaitrsError", "InvalidInputError"]


class GaitrsError(Exception):
    """Base class of the errors gaitrs raises."""


class InvalidInputError(GaitrsError, ValueError):
    """An argument gaitrs cannot use: NaN, out of range, or of the wrong shape or type."""
