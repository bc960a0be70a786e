"""The documentation site's pages that are made from the code: the command line's page holds
every subcommand and option of the parser, and none it lacks (``tools/cli_page.py`` makes it)."""

import argparse
import re
from pathlib import Path

from gaitrs.cli import _parser

PAGE = Path(__file__).resolve().parents[1] / "docs" / "cli.md"


def options(parser: argparse.ArgumentParser) -> set[str]:
    """Every option string of ``parser`` and of its subcommands, prefixed by the subcommand."""
    found = {f"gaitrs {s}" for a in parser._actions for s in a.option_strings if s.startswith("--")}
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                found.add(f"gaitrs {name}")
                found |= {f"gaitrs {name} {s}" for a in sub._actions for s in a.option_strings if s.startswith("--")}
    return found


def test_the_command_line_page_is_the_parsers():
    text = PAGE.read_text()
    sections = re.split(r"^## (gaitrs \w+)$", text, flags=re.M)
    on_page = {"gaitrs"} | {f"gaitrs {s}" for s in re.findall(r"(?<![\w-])(--[a-z][\w-]*)", sections[0])}
    for title, body in zip(sections[1::2], sections[2::2]):
        on_page.add(title)
        on_page |= {f"{title} {s}" for s in re.findall(r"(?<![\w-])(--[a-z][\w-]*)", body)}
    wanted = options(_parser()) | {"gaitrs"}
    assert wanted <= on_page, f"missing from docs/cli.md (python tools/cli_page.py): {sorted(wanted - on_page)}"
    assert on_page <= wanted, f"on docs/cli.md but not in the parser: {sorted(on_page - wanted)}"
