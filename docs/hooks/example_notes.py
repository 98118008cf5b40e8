"""mkdocs hook: the notes the docs test reads from HTML comments, shown to readers as well.

A shell example that is only parsed or not run says why in ``<!-- example parsed only: … -->``
or ``<!-- example not run: … -->`` (``tests/docs/test_examples.py``); as comments they were
invisible on the site, so each gets a note box with the same words beside its example.
"""

import re

NOTE = re.compile(r"^<!--\s*example (?P<kind>parsed only|not run):\s*(?P<why>.+?)\s*-->",
                  re.S | re.M)
"""An example note as the docs test reads it, on a line of its own (a mention in running text,
as on the development page, is left)."""
TITLES = {"parsed only": "Not run when the docs are built: its commands are checked to parse",
          "not run": "Not run when the docs are built"}


def on_page_markdown(markdown: str, page, config, files) -> str:
    """Follow each example note with an admonition that says it (mkdocs ``on_page_markdown``
    event)."""
    def boxed(match: re.Match) -> str:
        why = " ".join(match["why"].split())
        return f'{match[0]}\n\n!!! note "{TITLES[match["kind"]]}"\n    {why}\n\n'

    return NOTE.sub(boxed, markdown)
