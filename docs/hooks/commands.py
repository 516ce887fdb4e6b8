"""MkDocs hook: a command page's `<!-- railhopf-options NAME -->` becomes its usage and options.

The table is what `railhopf NAME --help` prints (Click's own help records), so the pages cannot
drift from the commands. A group (`railhopf vehicle`) gets one table per subcommand.
"""

from __future__ import annotations

import html
import re

import click

_MARKER = re.compile(r"<!-- railhopf-options ([a-z-]+) -->")


def _cell(text: str) -> str:
    """One table cell: whitespace folded, HTML escaped, pipes as entities (they would split the row)."""
    return html.escape(" ".join(text.split())).replace("|", "&#124;")


def _command_markdown(command: click.Command, path: str, parent: click.Context | None) -> str:
    ctx = click.Context(command, info_name=path.split()[-1], parent=parent)
    lines = [f"`{ctx.command_path} {' '.join(command.collect_usage_pieces(ctx))}`", ""]
    if command.help:
        lines += [command.help.strip(), ""]
    records = [p.get_help_record(ctx) for p in command.get_params(ctx)]
    records = [r for r in records if r is not None]
    if records:
        lines += ["| option | meaning |", "|---|---|"]
        lines += [f"| <code>{_cell(opts)}</code> | {_cell(text)} |" for opts, text in records]
        lines.append("")
    if isinstance(command, click.Group):
        for name, sub in command.commands.items():
            lines += [f"### `{ctx.command_path} {name}`", "", _command_markdown(sub, f"{path} {name}", ctx)]
    return "\n".join(lines)


def on_page_markdown(markdown: str, page, config, files) -> str:
    """Replace each marker by the command's usage and options table."""
    from railhopf.cli import main

    root = click.Context(main, info_name="railhopf")

    def replace(match: re.Match) -> str:
        name = match.group(1)
        if name not in main.commands:
            raise click.ClickException(f"{page.file.src_path}: no command {name!r}")
        return _command_markdown(main.commands[name], f"railhopf {name}", root)

    return _MARKER.sub(replace, markdown)
