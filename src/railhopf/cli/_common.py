"""Pieces shared by the CLI commands: model/parameter options, JSON output, error handling."""

from __future__ import annotations

import functools
import json
import math
import signal
import sys
import time
from pathlib import Path
from collections.abc import Callable
from typing import Any

import click
import numpy as np
from rich.console import Console
from rich.table import Table

from railhopf.analysis._common import INTEGRATOR, INTEGRATORS
from railhopf.budget import check_count, check_engine
from railhopf.errors import InputError, RailhopfError
from railhopf.io import check_outputs, clear_signalled, plain_json, raise_or_defer
from railhopf.models.parameters import parse_overrides
from railhopf.models.registry import get_model
from railhopf.problem import Problem

__all__ = ["console", "model_options", "emit_json", "plain_json", "reports_errors", "checks_outputs",
           "progress_bar", "PlainProgress", "quantity_table", "speed_text", "interrupted_exit", "quiet_unraisable_hook",
           "FAILED_SPEEDS_EXIT",
           "DIVERGED_EXIT", "check_count", "MAX_SWEEP_POINTS", "MAX_SIMULATED_S", "yes_option", "scheduler_option",
           "workers_option", "integrator_option", "integrator_option_with_rk4", "resume_option", "check_resume", "report_resumed", "parse_band", "track_run_options",
           "track_run"]

console = Console(stderr=True)

#: Exit status of a ramp that finished, every output written, with failed speeds.
FAILED_SPEEDS_EXIT = 3
#: Exit status of a simulation that diverged (state beyond the divergence bound).
DIVERGED_EXIT = 4


class Terminated(KeyboardInterrupt):
    """Raised by the SIGTERM handler; a KeyboardInterrupt, so finished work is kept as on Ctrl-C."""


_received: list[int] = []  # signals received in this process


def _on_signal(signum: int, _frame: Any) -> None:
    _received.append(signum)
    raise_or_defer(Terminated() if signum == signal.SIGTERM else KeyboardInterrupt())


def quiet_unraisable_hook(hook: Callable[[Any], None]) -> Callable[[Any], None]:
    """``sys.unraisablehook`` that drops an interruption a C extension's callback could not raise
    ("Exception ignored in ..."): it is raised again by io.raise_if_signalled."""

    def quiet(unraisable: Any) -> None:
        if not isinstance(unraisable.exc_value, KeyboardInterrupt):
            hook(unraisable)

    return quiet


#: Whether a command has run to its end (its handlers removed again): ``python -m railhopf`` then
#: answers a late signal with "the run had ended" instead of "stopped before a result".
COMMAND_STATE = {"ended": False}


def install_signal_handlers() -> dict[int, Any]:
    """SIGINT and SIGTERM raise (a subclass of) KeyboardInterrupt in the main thread, so that the
    kernel's signal checks stop long calls and the commands keep their finished work. Returns the
    previous handlers (none off the main thread, where handlers cannot be set)."""
    import threading

    _received.clear()
    clear_signalled()
    if threading.current_thread() is not threading.main_thread():
        return {}
    return {sig: signal.signal(sig, _on_signal) for sig in (signal.SIGINT, signal.SIGTERM)}


def interrupt_status() -> int:
    """Exit status after an interruption: 128 + the signal (130 for SIGINT, 143 for SIGTERM)."""
    return 128 + (_received[-1] if _received else signal.SIGINT)


def interrupted_exit(message: str) -> None:
    """Say what was kept and exit with 130 (SIGINT) or 143 (SIGTERM)."""
    click.echo(f"interrupted: {message}", err=True)
    sys.exit(interrupt_status())


#: Limits of runs that need --yes: points of a sweep or map, simulated seconds of a ramp.
MAX_SWEEP_POINTS = 10_000
MAX_SIMULATED_S = 1e5


def yes_option(f: Callable) -> Callable:
    """--yes: allow counts and durations above the limits that guard against runs of hours."""
    return click.option("--yes", "yes", is_flag=True,
                        help="Allow counts and durations above the limits that guard against runs of hours.")(f)


def resume_option(what: str) -> Callable:
    """--resume of a study whose --out holds a result store of ``what`` (samples, runs, values, speeds),
    and --force (read by :func:`check_resume`)."""
    resume = click.option("--resume", is_flag=True,
                          help=f"Keep the finished {what} of the result store in --out (the same study) and "
                               "compute only the missing ones.")
    force = click.option("--force", is_flag=True, expose_value=False, callback=_store_force,
                         help="Empty a result store in --out that holds finished results and start again "
                              "(without --resume or --force such a store is refused).")
    return lambda f: resume(force(f))


def _store_force(ctx: click.Context, _param: click.Parameter, value: bool) -> None:
    ctx.meta["railhopf.force"] = value


def check_resume(resume: bool, out: str | None) -> None:
    """--resume and --force need the store's directory and exclude each other; with --out, the
    store's lock is held until the command ends (its last output file written), and a store with
    finished results is refused without --resume or --force (:func:`railhopf.store.study_lock`)."""
    from railhopf.store import study_lock

    ctx = click.get_current_context()
    force = bool(ctx.meta.get("railhopf.force"))
    for flag, given in (("--resume", resume), ("--force", force)):
        if given and not out:
            raise InputError(f"{flag} needs --out (the directory of the result store)")
    if resume and force:
        raise InputError("--resume keeps the store's results and --force discards them: give one of them")
    if out:
        ctx.with_resource(study_lock(out, resume, force))


def report_resumed(what: str, from_store: int, total: int, out: str) -> None:
    """On stderr: how many of the study's ``what`` came from the store in ``out``, how many were computed."""
    if from_store:
        from railhopf.store import STORE_NAME

        click.echo(f"resumed: {from_store} of {total} {what} from {Path(out) / STORE_NAME}, {total - from_store} "
                   "computed", err=True)


def integrator_option(f: Callable) -> Callable:
    """``--method``: the integrator of the commands that integrate (docs/integrators.md); ``extra``:
    further choices of one command (simulate's fixed-step rk4)."""
    return _integrator_option(f, ())


def _integrator_option(f: Callable, extra: tuple[str, ...]) -> Callable:
    return click.option("--method", "method", type=click.Choice(INTEGRATORS + extra), default=INTEGRATOR,
                        show_default=True,
                        help="Integrator: adaptive (Dormand-Prince 5(4)), ros34pw2 (Rosenbrock-W, stiff systems), "
                             "auto (Dormand-Prince, switching to ros34pw2 while the step is held by stability)"
                             + "".join(f", {e}" for e in extra) + ".")(f)


def integrator_option_with_rk4(f: Callable) -> Callable:
    """:func:`integrator_option` with simulate's fixed-step rk4 (step --dt)."""
    return _integrator_option(f, ("rk4",))


def workers_option(f: Callable) -> Callable:
    """--workers of a study whose tasks run in this process unless asked (sweeps, maps)."""
    return click.option("--workers", default=1, show_default=True,
                        help="Local worker processes for the study's tasks (1: in this process).")(f)


def parse_band(text: str) -> tuple[float, float]:
    """A wavelength band ``MIN:MAX`` [m] (--wavelengths of track, response and index:NAME quantities)."""
    try:
        lo, hi = (float(v) for v in text.split(":"))
    except ValueError:
        raise InputError(f"wavelength band '{text}': expected MIN:MAX in metres, e.g. 1:100") from None
    return lo, hi


def track_run_options(f: Callable) -> Callable:
    """The track run of an index quantity (--quantity index:NAME): speed, spectrum, seed, band, distance."""
    for opt in reversed((
            click.option("--speed", "run_speed", type=float, default=None, metavar="V",
                         help="index:NAME: the speed of the track run [m/s]."),
            click.option("--track", "run_track", default="german-high", show_default=True, metavar="SPECTRUM",
                         help="index:NAME: the irregularity spectrum of the track run (german-low, german-high)."),
            click.option("--track-seed", "run_seed", default=1, show_default=True,
                         help="index:NAME: random seed of the synthesised track (one track for every sample)."),
            click.option("--wavelengths", "run_band", default="1:100", show_default=True, metavar="MIN:MAX",
                         help="index:NAME: wavelength band of the synthesised track [m]."),
            click.option("--distance", "run_distance", default=1000.0, show_default=True,
                         help="index:NAME: distance evaluated per sample [m]."))):
        f = opt(f)
    return f


def track_run(quantity: str, problem: Problem, speed: float | None, spectrum: str, seed: int, band: str,
              distance: float) -> dict | None:
    """The checked track-run settings of an index quantity (None for the other quantities)."""
    from railhopf.analysis.quantities import INDEX_PREFIX, index_run

    if not quantity.startswith(INDEX_PREFIX):
        if speed is not None:
            raise InputError(f"--speed {speed:g} applies only to --quantity index:NAME (not {quantity})")
        return None
    return index_run(problem, speed, spectrum, seed, parse_band(band), distance, quantity[len(INDEX_PREFIX):])


def scheduler_option(f: Callable) -> Callable:
    """--scheduler: run the study's tasks on a Dask cluster instead of the local process pool."""
    return click.option("--scheduler", default=None, envvar="RAILHOPF_SCHEDULER", metavar="tcp://HOST:PORT|local:N",
                        help="Run the tasks on a Dask distributed cluster: a running scheduler (tcp://HOST:PORT) "
                             "or a LocalCluster of N processes started here (local:N); default: the local "
                             "process pool of --workers (env RAILHOPF_SCHEDULER).")(f)


def checks_outputs(files: tuple[str, ...] = (), plots: tuple[str, ...] = (),
                   dirs: dict[str, tuple[str, ...] | Callable[[], tuple[str, ...]]] | None = None) -> Callable:
    """Decorator of a command: before it computes, refuse output options (given by parameter name)
    that are an input of the same run (any other option naming an existing file), cannot be
    written, or are plots without a .png/.pdf/.svg extension. ``dirs``: directory option -> the
    names written in it (or a function giving them when the command runs: a registry's)."""
    dirs = dirs or {}
    outs = set(files) | set(plots) | set(dirs)

    def deco(f: Callable) -> Callable:
        @functools.wraps(f)
        def wrapper(*args: Any, **kwargs: Any) -> Any:
            values = [v for k, v in kwargs.items() if k not in outs]
            values += [t for key in ("problem", "problems") if key in kwargs
                       for p in ([kwargs[key]] if key == "problem" else kwargs[key]) for t in p.inputs]
            inputs = [p for v in values if isinstance(v, str) for p in (v, *v.split(","))]
            check_outputs(files=[kwargs.get(k) for k in files], plots=[kwargs.get(k) for k in plots],
                          dirs={kwargs[k]: names() if callable(names) else names for k, names in dirs.items()
                                if kwargs.get(k)}, inputs=inputs)
            return f(*args, **kwargs)

        return wrapper

    return deco


def quantity_table(title: str) -> Table:
    """A Rich table of (quantity, value) rows, the summary every command prints."""
    table = Table(title=title)
    table.add_column("quantity")
    table.add_column("value", justify="right")
    return table


def speed_text(v: float) -> str:
    """A speed [m/s] for a summary table, "-" when not found (NaN)."""
    return "-" if math.isnan(v) else f"{v:.4g} m/s"


def _split(text: str | None) -> list[str]:
    return [s.strip() for s in text.split(",") if s.strip()] if text else []


def build_problems(model: str, params: str | None, overrides: tuple[str, ...], contact: str | None,
                   many: bool = False) -> list[Problem]:
    """The problems of --model, --params, --set and --contact: one, or (``many``) one per
    comma-separated parameter set and contact source, sets outermost."""
    changes = parse_overrides(get_model(model), overrides)
    if many and params is not None and not _split(params):
        raise InputError("--params needs at least one parameter set")
    names = (_split(params) or [None]) if many else [params]
    contacts = (_split(contact) or [None]) if many else [contact or None]
    return [Problem.of(model, name, overrides=changes, contact=c) for name in names for c in contacts]


def model_options(f: Callable | None = None, *, many: bool | str = False, params_required: bool = False,
                  params_help: str | None = None, contact_help: str | None = None,
                  set_help: str = "Override one parameter (repeatable).") -> Callable:
    """--model, --params, --set and --contact, given to the command as ``problem`` (a
    :class:`~railhopf.problem.Problem`), or with ``many`` as ``problems`` (one per comma-separated
    parameter set and contact source; ``many`` the name of a flag: only when that flag is given, else
    the one problem in a list). Errors in them are reported as by :func:`reports_errors`."""

    def deco(f: Callable) -> Callable:
        @functools.wraps(f)
        def wrapper(*args: Any, model: str, params: str | None, overrides: tuple[str, ...], contact: str | None,
                    **kwargs: Any) -> Any:
            try:
                problems = build_problems(model, params, overrides, contact,
                                          bool(kwargs[many]) if isinstance(many, str) else many)
            except RailhopfError as exc:
                raise click.ClickException(str(exc)) from None
            if many:
                return f(*args, problems=problems, **kwargs)
            return f(*args, problem=problems[0], **kwargs)

        g = click.option("--contact", "contact", default=None, metavar="SOURCE" if not many else "SPEC1,SPEC2,..",
                         help=contact_help or "Contact source of models that use one: a table name or file, "
                                              "fit:S1002CN, fit:LMA, cone:CONICITY.")(wrapper)
        g = click.option("--set", "overrides", multiple=True, metavar="KEY=VALUE",
                         help=set_help)(g)
        g = click.option("--params", "params", default=None, required=params_required, metavar="NAME|PATH" if not many else "SET1,SET2,..",
                         help=params_help or "Parameter set name or TOML file (default: the model's default set).")(g)
        return click.option("--model", "model", required=True, help="Model name (see `railhopf models`).")(g)

    return deco(f) if f is not None else deco


def emit_json(doc: Any) -> None:
    """Print one JSON document on stdout (NaN as null)."""
    click.echo(json.dumps(plain_json(doc), indent=2))


def reports_errors(f: Callable) -> Callable:
    """Turn railhopf errors into a one-line `Error: ...` message and exit status 1; an interruption
    (Ctrl-C, SIGTERM) into one line and exit status 130 or 143."""

    @functools.wraps(f)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        previous, hook = install_signal_handlers(), sys.unraisablehook
        sys.unraisablehook = quiet_unraisable_hook(hook)
        try:
            result = f(*args, **kwargs)
            if _received:  # a signal whose interruption some library swallowed: the run went on to its end
                interrupted_exit("the run ended, its outputs written")
            return result
        except RailhopfError as exc:
            raise click.ClickException(str(exc)) from None
        except KeyboardInterrupt:  # before the study stored anything, or while its outputs were written
            interrupted_exit("stopped; the results finished before the signal are kept")
        except Exception:
            if not _received:
                raise
            # the interruption turned into another error on its way (an extension module's
            # initialisation makes it an ImportError): the interruption it is
            interrupted_exit("stopped; the results finished before the signal are kept")
        finally:
            sys.unraisablehook = hook
            for sig, handler in previous.items():
                signal.signal(sig, handler)
            COMMAND_STATE["ended"] = True

    return wrapper


class PlainProgress:
    """Progress as one plain line on stderr every ``every`` seconds (stderr not a terminal: logs,
    batch jobs); the subset of Rich's Progress the commands use."""

    def __init__(self, enabled: bool = True, every: float = 5.0):
        self.enabled, self.every = enabled, every
        self.tasks: list[list] = []  # [description, total, completed]
        self.start_time = self.last = time.monotonic()

    def add_task(self, description: str, total: float) -> int:
        self.tasks.append([description, total, 0])
        return len(self.tasks) - 1

    def advance(self, task: int, n: float = 1) -> None:
        self.tasks[task][2] += n
        now = time.monotonic()
        if self.enabled and now - self.last >= self.every:
            self.last = now
            done = ", ".join(f"{d} {c:g}/{t:g} ({100 * c / t:.0f} %)" for d, t, c in self.tasks if t)
            click.echo(f"progress: {done}, {now - self.start_time:.0f} s elapsed", err=True)

    def start(self) -> None:
        pass

    def stop(self) -> None:
        pass

    def __enter__(self) -> PlainProgress:
        return self

    def __exit__(self, *exc: object) -> None:
        return None


def progress_bar(enabled: bool = True):
    """A Rich progress bar on stderr, or a plain line every few seconds when stderr is not a
    terminal (disabled for --json so stdout stays one document)."""
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

    if not console.is_terminal:
        return PlainProgress(enabled)
    return Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeRemainingColumn(),
                    console=console, disable=not enabled, transient=True)
