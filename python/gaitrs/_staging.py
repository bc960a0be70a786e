"""Writing an output folder's files so that none is ever seen half-written.

:func:`staged_folder` yields a fresh hidden folder beside the output folder; everything is
written there, and only when the whole job has succeeded are the files moved (each by one
``os.replace``, atomic on one file system, with the permissions the umask gives new files)
into the output folder, the files named "last" (``summary.json``) after the rest. On an error
or Ctrl-C the staging folder is deleted and the output folder is left as it was.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from collections.abc import Iterator, Sequence
from pathlib import Path

from gaitrs.errors import InvalidInputError

__all__ = ["staged_folder"]


def _file_mode() -> int:
    """The mode a new file gets under the process's umask (temporary files are made 0600)."""
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


@contextlib.contextmanager
def staged_folder(final: Path, last: Sequence[str] = ()) -> Iterator[Path]:
    """Yield a staging folder for ``final``; on success move its files into ``final``
    (created if need be), those named in ``last`` after the others."""
    if final.exists() and not final.is_dir():
        raise InvalidInputError(f"{final} exists and is not a folder")
    final.parent.mkdir(parents=True, exist_ok=True)
    stage = Path(tempfile.mkdtemp(prefix=f".{final.name}.partial-", dir=final.parent))
    try:
        yield stage
        final.mkdir(exist_ok=True)
        mode = _file_mode()
        for path in sorted(stage.iterdir(), key=lambda path: (path.name in last, path.name)):
            path.chmod(mode)
            os.replace(path, final / path.name)
    finally:
        shutil.rmtree(stage, ignore_errors=True)
