"""Every example of the README and the docs, run as written: the Python blocks of one page in
order, in one namespace, and its shell blocks with bash, in a fresh folder (so that what an
example writes stays there).

A Python block that cannot run here says why in an HTML comment right before it,
``<!-- example not run: <reason> -->`` (a cluster address, say); every other block runs. A
shell block too long for CI (the paper-grid reproduction, a calibration) says
``<!-- example parsed only: <reason> -->``: each of its ``slipgait`` commands is then parsed
by the command line itself (every option, choice and value checked, nothing computed), so an
option renamed or removed still fails here. These run the paper grid and so take minutes: they
are kept out of the README's test command and run in CI after it (``python -m pytest -m
docs_examples``).
"""

import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest
import typer
from markdown_it import MarkdownIt

from slipgait.cli import app

ROOT = Path(__file__).resolve().parents[2]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]
NOT_RUN = re.compile(r"<!--\s*example not run:\s*(.+?)\s*-->", re.S)
PARSED_ONLY = re.compile(r"<!--\s*example parsed only:\s*(.+?)\s*-->", re.S)
SHELLS = ("bash", "sh")
SHELL_TIMEOUT_S = 1800


def fences(page: Path, languages: tuple[str, ...]) -> list[tuple[int, str, str]]:
    """The fences of ``page`` in ``languages``: (line, code, the HTML comment right before
    it, or "")."""
    found, previous = [], None
    for token in MarkdownIt().parse(page.read_text(encoding="utf-8")):
        if token.type == "fence" and token.info.strip() in languages:
            comment = previous.content if previous and previous.type == "html_block" else ""
            found.append((token.map[0] + 1, token.content, comment))
        previous = token
    return found


def examples(page: Path) -> list[tuple[int, str, str | None]]:
    """The Python fences of ``page``: (line, code, why it is not run or None)."""
    return [(line, code, match.group(1) if (match := NOT_RUN.search(comment)) else None)
            for line, code, comment in fences(page, ("python",))]


def shell_examples(page: Path) -> list[tuple[int, str, str | None]]:
    """The shell fences of ``page``: (line, code, why it is only parsed or None)."""
    return [(line, code, match.group(1) if (match := PARSED_ONLY.search(comment)) else None)
            for line, code, comment in fences(page, SHELLS)]


def name(page: Path) -> str:
    """The page's path as the docs name it (``guide/maps.md``), the README by its name."""
    return page.name if page.parent == ROOT else page.relative_to(ROOT / "docs").as_posix()


def slipgait_commands(code: str) -> list[list[str]]:
    """The arguments of every ``slipgait`` command of a shell block (comments, ``;`` and
    ``&&`` chains and line continuations understood)."""
    words = [word for line in code.replace("\\\n", " ").splitlines()
             for word in shlex.split(line, comments=True) + [";"]]
    commands, current = [], None
    for word in words:
        if word in (";", "&&", "||", "|") or word.endswith(";"):
            if word.endswith(";") and word != ";" and current is not None:
                current.append(word[:-1])
            if current is not None:
                commands.append(current)
            current = None
        elif current is not None:
            current.append(word)
        elif word == "slipgait":
            current = []
    return commands


def parse(arguments: list[str]) -> None:
    """Parse ``slipgait <arguments>`` as the command line would, down to the subcommand,
    running none of them (option parsers and choices run; ``--help`` is accepted). Typer
    carries its own copy of click, so its exceptions are ``typer.TyperException``s."""
    command = typer.main.get_command(app)
    context = None
    arguments = list(arguments)
    while True:
        try:
            context = command.make_context(command.name or "slipgait", arguments,
                                           parent=context)
        except typer.Exit:  # --help (printed) or --version: parsed
            return
        if not hasattr(command, "get_command"):  # a command, not a group of them
            return
        rest = [*context._protected_args, *context.args]
        if not rest:
            return
        command = command.get_command(context, rest[0])
        assert command is not None, f"no command {rest[0]!r}"
        arguments = rest[1:]


def test_every_page_with_examples_is_found():
    found = {name(page) for page in PAGES if examples(page)}
    assert found >= {"README.md", "getting-started.md", "guide/maps.md", "guide/regions.md",
                     "guide/gaits.md", "guide/transitions.md", "guide/montecarlo.md",
                     "guide/sweeps.md", "guide/recordings.md", "guide/dask.md"}
    assert sum(len(shell_examples(page)) for page in PAGES) >= 15


def test_the_command_parser_finds_every_command_and_refuses_a_wrong_option():
    assert slipgait_commands("slipgait cache info; slipgait cache clear --stale  # two") == \
        [["cache", "info"], ["cache", "clear", "--stale"]]
    parse(["cache", "clear", "--stale"])
    parse(["simulate", "-E", "820", "--r", "0.97", "--alpha", "69"])
    with pytest.raises(typer.TyperException, match="no such option|No such option"):
        parse(["simulate", "-E", "820", "--r", "0.97", "--alpha", "69", "--no-such-option"])
    with pytest.raises(typer.BadParameter, match="not one of froude"):
        parse(["transition", "--strategy", "fastest"])


@pytest.mark.parametrize("page", [p for p in PAGES if shell_examples(p)], ids=name)
def test_every_command_of_the_shell_examples_parses(page):
    """Cheap, so in the README's test command: every ``slipgait`` command the docs show is
    one the command line accepts."""
    for line, code, _ in shell_examples(page):
        for arguments in slipgait_commands(code):
            try:
                parse(arguments)
            except typer.TyperException as err:
                raise AssertionError(f"{name(page)}, line {line}: slipgait "
                                     f"{shlex.join(arguments)}: {err.format_message()}") from err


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


@pytest.mark.docs_examples
@pytest.mark.parametrize("page", [p for p in PAGES
                                  if any(why is None for *_, why in shell_examples(p))],
                         ids=name)
def test_the_shell_examples_of_a_page_run_as_written(page, tmp_path):
    """Each shell block not marked parsed-only runs with bash, in order, in one folder, with
    this Python's ``slipgait`` first on the PATH."""
    bin_folder = str(Path(sys.executable).parent)
    env = {**os.environ, "PATH": bin_folder + os.pathsep + os.environ.get("PATH", ""),
           "CI": "true"}
    for line, code, why in shell_examples(page):
        if why is not None:
            continue
        done = subprocess.run(["bash", "-e", "-o", "pipefail", "-c", code], cwd=tmp_path,
                              env=env, capture_output=True, text=True, timeout=SHELL_TIMEOUT_S)
        assert done.returncode == 0, (f"{name(page)}, the shell example at line {line} exits "
                                      f"{done.returncode}:\n{done.stderr[-3000:]}")


def test_every_example_note_is_shown_on_the_site():
    """The notes of examples that are not run were HTML comments, invisible to readers: the
    site's hook (``docs/hooks/example_notes.py``, in mkdocs.yml) shows each in a note box."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("example_notes",
                                                  ROOT / "docs" / "hooks" / "example_notes.py")
    hook = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(hook)
    assert "docs/hooks/example_notes.py" in (ROOT / "mkdocs.yml").read_text()
    shown = 0
    for page in PAGES:
        markdown = page.read_text(encoding="utf-8")
        notes = [m for m in (*NOT_RUN.finditer(markdown), *PARSED_ONLY.finditer(markdown))
                 if m.start() == 0 or markdown[m.start() - 1] == "\n"]
        built = hook.on_page_markdown(markdown, None, None, None)
        assert built.count('\n!!! note "Not run when the docs are built') == len(notes), page
        for note in notes:
            assert " ".join(note[1].split()) in built.split(note[0], 1)[1][:600]
        shown += len(notes)
    assert shown >= 8
