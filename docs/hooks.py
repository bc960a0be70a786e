"""MkDocs hooks of this site (``mkdocs.yml``'s ``hooks``)."""

from __future__ import annotations

import re

ROLE = re.compile(r":(?:meth|func|data|class|mod|attr|exc|obj):(?=<code>)")
"""A Sphinx role before a name, as the docstrings write it (``:meth:`track```), which
mkdocstrings renders as the role's text and the name in code: the role is dropped."""


def on_page_content(html: str, **_: object) -> str:
    """The page's HTML without the docstrings' Sphinx roles."""
    return ROLE.sub("", html)
