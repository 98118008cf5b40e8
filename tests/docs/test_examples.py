"""Every Python example of the README and the docs, run as written: the blocks of one page in
order, in one namespace, in a fresh folder (so that what an example writes stays there).

A block that cannot run here says why in an HTML comment right before it,
``<!-- example not run: <reason> -->`` (a cluster address, say); every other block runs. These
run the paper grid and so take minutes: they are kept out of the README's test command and run
in CI after it (``python -m pytest -m docs_examples``).
"""

import re
from pathlib import Path

import pytest
from markdown_it import MarkdownIt

ROOT = Path(__file__).resolve().parents[2]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]
NOT_RUN = re.compile(r"<!--\s*example not run:\s*(.+?)\s*-->", re.S)


def examples(page: Path) -> list[tuple[int, str, str | None]]:
    """The Python fences of ``page``: (line, code, why it is not run or None)."""
    found, previous = [], None
    for token in MarkdownIt().parse(page.read_text(encoding="utf-8")):
        if token.type == "fence" and token.info.strip() == "python":
            comment = previous.content if previous and previous.type == "html_block" else ""
            match = NOT_RUN.search(comment)
            found.append((token.map[0] + 1, token.content, match.group(1) if match else None))
        previous = token
    return found


def test_every_page_with_examples_is_found():
    found = {name(page) for page in PAGES if examples(page)}
    assert found >= {"README.md", "getting-started.md", "guide/maps.md", "guide/regions.md",
                     "guide/gaits.md", "guide/transitions.md", "guide/montecarlo.md",
                     "guide/sweeps.md", "guide/recordings.md", "guide/dask.md"}


def name(page: Path) -> str:
    """The page's path as the docs name it (``guide/maps.md``), the README by its name."""
    return page.name if page.parent == ROOT else page.relative_to(ROOT / "docs").as_posix()


@pytest.mark.docs_examples
@pytest.mark.parametrize("page", [p for p in PAGES if examples(p)], ids=name)
def test_the_examples_of_a_page_run_as_written(page, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    namespace = {"__name__": "__main__"}  # the guide's Dask example guards on it
    skipped = []
    for line, code, reason in examples(page):
        if reason:
            skipped.append(f"line {line}: {reason}")
            continue
        try:
            exec(compile(code, f"{name(page)}:{line}", "exec"), namespace)
        except Exception as err:
            raise AssertionError(f"{name(page)}, the example at line {line} fails: "
                                 f"{type(err).__name__}: {err}") from err
    assert len(skipped) <= 2, skipped  # a page is its examples: almost all of them run
