"""Pieces shared by the CLI commands: model/parameter options, JSON output, error handling."""

from __future__ import annotations

import functools
import json
import math
from dataclasses import replace
from collections.abc import Callable
from typing import Any

import click
import numpy as np
from rich.console import Console
from rich.table import Table

from railhopf.analysis._common import resolve
from railhopf.errors import InputError, RailhopfError
from railhopf.models.base import ModelPlugin
from railhopf.models.parameters import ParameterSet, parse_assignments

__all__ = ["console", "model_options", "emit_json", "resolve_model", "reports_errors", "progress_bar",
           "quantity_table", "speed_text", "FAILED_SPEEDS_EXIT"]

console = Console(stderr=True)

#: Exit status of a ramp that finished, every output written, with failed speeds.
FAILED_SPEEDS_EXIT = 3


def quantity_table(title: str) -> Table:
    """A Rich table of (quantity, value) rows, the summary every command prints."""
    table = Table(title=title)
    table.add_column("quantity")
    table.add_column("value", justify="right")
    return table


def speed_text(v: float) -> str:
    """A speed [m/s] for a summary table, "-" when not found (NaN)."""
    return "-" if math.isnan(v) else f"{v:.4g} m/s"


def model_options(f: Callable) -> Callable:
    """--model, --params, --set and --contact."""
    f = click.option("--contact", default=None, metavar="SOURCE", expose_value=False, callback=_store_contact,
                     help="Contact source of models that use one: a table name or file, fit:S1002CN, fit:LMA, "
                          "cone:CONICITY.")(f)
    f = click.option("--set", "overrides", multiple=True, metavar="KEY=VALUE",
                     help="Override one parameter (repeatable).")(f)
    f = click.option("--params", "params", default=None, metavar="NAME|PATH",
                     help="Parameter set name or TOML file (default: the model's default set).")(f)
    f = click.option("--model", "model", required=True, help="Model name (see `railhopf models`).")(f)
    return f


def _store_contact(ctx: click.Context, _param: click.Parameter, value: str | None) -> None:
    ctx.meta["railhopf.contact"] = value


def resolve_model(model: str, params: str | None, overrides: tuple[str, ...]) -> tuple[ModelPlugin, ParameterSet]:
    """The model, its parameter set with --set overrides and the --contact source applied."""
    plugin, pset = resolve(model, params)
    changes = parse_assignments(overrides)
    if changes:
        pset = pset.with_values(plugin, changes)
    contact = click.get_current_context().meta.get("railhopf.contact")
    if contact:
        if not plugin.uses_contact:
            raise InputError(f"model '{plugin.name}' takes no contact source (--contact {contact})")
        pset = replace(pset, contact=contact)
    return plugin, pset


def _plain(obj: Any) -> Any:
    if isinstance(obj, dict):
        return {str(k): _plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_plain(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _plain(obj.tolist())
    if isinstance(obj, (np.floating, float)):
        v = float(obj)
        return v if math.isfinite(v) else None
    if isinstance(obj, np.integer):
        return int(obj)
    return obj


def emit_json(doc: Any) -> None:
    """Print one JSON document on stdout (NaN as null)."""
    click.echo(json.dumps(_plain(doc), indent=2))


def reports_errors(f: Callable) -> Callable:
    """Turn railhopf errors into a one-line `Error: ...` message and exit status 1."""

    @functools.wraps(f)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            return f(*args, **kwargs)
        except RailhopfError as exc:
            raise click.ClickException(str(exc)) from None

    return wrapper


def progress_bar(enabled: bool = True):
    """A Rich progress bar on stderr (disabled for --json so stdout stays one document)."""
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

    return Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeRemainingColumn(),
                    console=console, disable=not enabled, transient=True)
