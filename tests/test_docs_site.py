"""The documentation site (mkdocs.yml): every public function and class of `railhopf.analysis` and
`railhopf.indices` is on its API reference page and states its units; `mkdocs build --strict`
itself runs in .ci/run (broken links and missing references fail it)."""

from __future__ import annotations

import inspect
import re
from pathlib import Path

import pytest

import railhopf.analysis as analysis
import railhopf.indices as indices

ROOT = Path(__file__).resolve().parents[1]
#: A unit as the docstrings write it: in brackets ([m/s], [1], [Hz]) or after "in" (f in Hz).
UNIT = re.compile(r"\[[^\]]+\]")


def _public(module):
    return [(n, getattr(module, n)) for n in module.__all__]


def test_every_public_name_of_the_analyses_is_on_the_reference_page():
    page = (ROOT / "docs" / "reference" / "analysis.md").read_text()
    listed = set(re.findall(r"^        - (\w+)$", page, re.M))
    modules = set(re.findall(r"^::: (railhopf\.analysis\.\w+)$", page, re.M))
    for name, obj in _public(analysis):
        assert name in listed and obj.__module__ in modules, name


def test_the_indices_page_documents_the_whole_module():
    page = (ROOT / "docs" / "reference" / "indices.md").read_text()
    assert re.search(r"^::: railhopf\.indices$", page, re.M)


@pytest.mark.parametrize("module", [analysis, indices], ids=["analysis", "indices"])
def test_every_public_function_states_its_units(module):
    missing = [n for n, obj in _public(module) if inspect.isfunction(obj) and not UNIT.search(inspect.getdoc(obj) or "")]
    assert not missing, f"docstrings without a unit in brackets: {missing}"


def test_the_site_is_built_by_ci_strictly():
    ci = (ROOT / ".ci" / "run").read_text()
    assert "mkdocs build --strict" in ci
    assert "strict: true" in (ROOT / "mkdocs.yml").read_text()


def _command_pages():
    from railhopf.cli import main

    return main, {name: ROOT / "docs" / "commands" / f"{name}.md" for name in main.commands}


def test_every_command_has_its_own_page_in_the_site():
    main, pages = _command_pages()
    nav = (ROOT / "mkdocs.yml").read_text()
    index = (ROOT / "docs" / "cli.md").read_text()
    for name, page in pages.items():
        assert page.exists(), f"no docs/commands/{name}.md"
        assert f"<!-- railhopf-options {name} -->" in page.read_text(), name
        assert f"commands/{name}.md" in nav and f"(commands/{name}.md)" in index, name
    extra = {p.stem for p in (ROOT / "docs" / "commands").glob("*.md")} - set(pages)
    assert not extra, f"pages of no command: {sorted(extra)}"


def test_the_options_table_is_the_commands_own_help():
    """The hook's table lists every option of every command and subcommand, with its help text."""
    import importlib.util

    import click

    spec = importlib.util.spec_from_file_location("commands_hook", ROOT / "docs" / "hooks" / "commands.py")
    hook = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(hook)
    main, pages = _command_pages()

    class Page:
        class file:
            src_path = "commands/x.md"

    def flags(command, parent):
        ctx = click.Context(command, parent=parent)
        found = [(o, p.help) for p in command.params if isinstance(p, click.Option) for o in p.opts]
        for sub in getattr(command, "commands", {}).values():
            found += flags(sub, ctx)
        return found

    root = click.Context(main, info_name="railhopf")
    for name, command in main.commands.items():
        text = hook.on_page_markdown(f"<!-- railhopf-options {name} -->", Page, None, None)
        for flag, help_text in flags(command, root):
            assert flag in text, (name, flag)
            if help_text:
                assert hook._cell(help_text)[:40] in text, (name, flag)
    with pytest.raises(click.ClickException, match="no command 'nosuch'"):
        hook.on_page_markdown("<!-- railhopf-options nosuch -->", Page, None, None)
