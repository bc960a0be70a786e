"""Writes ``docs/cli.md``: every ``gaitrs`` subcommand's help, as the command prints it, from the
parser itself (``tests/test_docs.py`` fails where the page is not the parser's).

    python tools/cli_page.py
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

PAGE = Path(__file__).resolve().parents[1] / "docs" / "cli.md"

WIDTH = 100
"""The help's width in columns (argparse takes the terminal's otherwise)."""


def page() -> str:
    """The page's text."""
    os.environ["COLUMNS"] = str(WIDTH)
    from gaitrs.cli import _parser

    parser = _parser()
    commands = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    parts = ["# The command line", "",
             "Every subcommand of `gaitrs` and its options, as `gaitrs COMMAND --help` prints them (this page is",
             "made from the parser by `tools/cli_page.py`; a test fails where the two differ). Exit status 0",
             "when all went well, 3 when the files were written with a warning, 2 with one line on stderr for",
             "input that cannot be used or outputs that cannot be written, 130 after Ctrl-C.", "",
             "```text", parser.format_help().rstrip(), "```", ""]
    for name, sub in commands.choices.items():
        parts += [f"## gaitrs {name}", "", "```text", sub.format_help().rstrip(), "```", ""]
    return "\n".join(parts)


if __name__ == "__main__":
    PAGE.write_text(page())
