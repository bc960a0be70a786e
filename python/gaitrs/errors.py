"""The exceptions gaitrs raises.

Every error gaitrs raises on purpose derives from :class:`GaitrsError`; those about a bad
argument are also :class:`ValueError`, so code that already catches ``ValueError`` keeps working.
An argument of the wrong Python type (a string for a number, a list for a Pose) raises
``TypeError``, as usual. A bug inside the Rust code (a panic) raises :class:`InternalError`,
never pyo3's ``PanicException``: gaitrs stays usable, and the message says where to look.
"""

from __future__ import annotations

__all__ = ["GaitrsError", "InternalError", "InvalidInputError", "OutputError"]


class GaitrsError(Exception):
    """Base class of the errors gaitrs raises."""


class InvalidInputError(GaitrsError, ValueError):
    """An argument gaitrs cannot use: NaN, out of range, or of the wrong shape or type."""


class InternalError(GaitrsError, RuntimeError):
    """A bug in gaitrs: a panic in its Rust code, caught where Python called it. The message
    names the place in the Rust source; please report it with the input that caused it. A
    :class:`gaitrs.Tracker` that raised it starts afresh on the next frame."""


class OutputError(GaitrsError, OSError):
    """The outputs could not be written: no permission, no room on the disk, a file-size limit.
    Also an :class:`OSError`, with its ``errno``; nothing was left half-written."""

    def __str__(self) -> str:
        return self.strerror or super().__str__()
