"""Writing an output folder's files so that none is ever seen half-written.

:func:`staged_folder` yields a fresh hidden folder beside the output folder; everything is
written there, and only when the whole job has succeeded are the files moved (each by one
``os.replace``, atomic on one file system, with the permissions the umask gives new files)
into the output folder, the files named "last" (``summary.json``) after the rest. On an error
or Ctrl-C the staging folder is deleted and the output folder is left as it was.

Whether the output folder can be written is found out before the job starts (a folder that
exists is probed with a file made and removed at once), not after it has run. A folder that
cannot be made or written, and a write that finds no room (a full disk, a quota, a file-size
limit), raise :class:`gaitrs.errors.OutputError` naming the output folder.
"""

from __future__ import annotations

import contextlib
import errno
import os
import shutil
import tempfile
from collections.abc import Iterator, Sequence
from pathlib import Path

from gaitrs._atomic import FILE_MODE
from gaitrs.errors import InvalidInputError, OutputError

__all__ = ["NO_ROOM", "staged_folder"]

NO_ROOM = frozenset({errno.ENOSPC, errno.EFBIG, errno.EDQUOT})
"""The errors of a write that found no room: disk full, file too large, quota exceeded."""


def _unwritable(final: Path, error: OSError) -> OutputError:
    return OutputError(error.errno, f"cannot write the output folder {final} ({error.strerror or error})")


def _stage_beside(final: Path) -> Path:
    """A fresh staging folder beside ``final``, once ``final`` is known to be writable."""
    if final.exists() and not final.is_dir():
        raise InvalidInputError(f"{final} exists and is not a folder")
    for parent in final.parents:
        if parent.exists():
            if not parent.is_dir():
                raise InvalidInputError(f"cannot make the output folder {final}: {parent} is not a folder")
            break
    try:
        final.parent.mkdir(parents=True, exist_ok=True)
        if final.is_dir():
            tempfile.TemporaryFile(dir=final).close()
        return Path(tempfile.mkdtemp(prefix=f".{final.name}.partial-", dir=final.parent))
    except OSError as error:
        raise _unwritable(final, error) from None


@contextlib.contextmanager
def staged_folder(final: Path, last: Sequence[str] = ()) -> Iterator[Path]:
    """Yield a staging folder for ``final``; on success move its files into ``final``
    (created if need be), those named in ``last`` after the others."""
    stage = _stage_beside(final)
    try:
        try:
            yield stage
        except OSError as error:
            if error.errno in NO_ROOM and not isinstance(error, OutputError):
                raise OutputError(error.errno, f"no room to write the outputs for {final} ({error.strerror}: "
                                               "the disk is full or a file-size limit was reached)") from None
            raise
        try:
            final.mkdir(exist_ok=True)
            for path in sorted(stage.iterdir(), key=lambda path: (path.name in last, path.name)):
                path.chmod(FILE_MODE)
                os.replace(path, final / path.name)
        except OSError as error:
            raise _unwritable(final, error) from None
    finally:
        shutil.rmtree(stage, ignore_errors=True)
