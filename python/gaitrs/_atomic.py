"""Writing output files whole or not at all."""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path

__all__ = ["FILE_MODE", "atomic_path"]


def _umask_mode() -> int:
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


FILE_MODE = _umask_mode()
"""The mode a file made by ``open`` gets under the process's umask, read once at import (reading
the umask sets it for a moment, which a thread making a file then would see): a temporary file
is made 0600, readable by its owner alone, and is given this mode before it takes its name."""


@contextlib.contextmanager
def atomic_path(final: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a temporary path beside ``final``; on success it is renamed to ``final``.

    If the body raises, the temporary file is removed and ``final`` is left as it was, so a
    reader never sees a half-written file. The file gets the permissions a new file gets
    (:data:`FILE_MODE`), not the temporary file's 0600.
    """
    final = Path(final)
    handle, name = tempfile.mkstemp(prefix=f".{final.name}.", suffix=final.suffix, dir=final.parent)
    os.close(handle)
    temporary = Path(name)
    try:
        yield temporary
        temporary.chmod(FILE_MODE)
        os.replace(temporary, final)
    finally:
        temporary.unlink(missing_ok=True)
