"""The commands' report on standard output, a line at a time, said only as long as someone
reads it: a reader that has gone (``gaitrs track … | head -1``) does not turn a job whose files
are all written into an error. Standard output is then pointed at ``os.devnull`` for the rest of
the process, so that neither a later line nor the interpreter's last flush fails either; the
exit status and the warnings on standard error are those of the job."""

from __future__ import annotations

import os
import sys

__all__ = ["say"]


def say(line: str) -> None:
    """Write ``line`` to standard output at once; nothing if its reader has gone."""
    try:
        print(line, flush=True)
    except BrokenPipeError:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
