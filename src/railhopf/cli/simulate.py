"""`railhopf simulate`: time response at constant speed."""

from __future__ import annotations

import sys

import click
import numpy as np
from rich.console import Console
from rich.table import Table

from railhopf.analysis._common import ATOL, RTOL
from railhopf.analysis.simulate import (LIFTOFF_LIMIT_S, MAX_HISTORY_POINTS, OUTPUT_DT_S, RK4_DT_S, LiftOffWatch,
                                       SimulateOptions, Simulation, SimulationSummary,
                                       derailment_quotients, output_points, simulate_chunks)
from railhopf.cli._common import (DIVERGED_EXIT, integrator_option_with_rk4, check_count, checks_outputs, emit_json, interrupted_exit,
                                  model_options, progress_bar, reports_errors, yes_option)
from railhopf.errors import InputError
from railhopf.io import CsvStream, check_outputs, save_figure
from railhopf.models.parameters import parse_assignments

#: More output points than this need --yes (hours of computing, gigabytes of CSV).
MAX_OUTPUT_POINTS = 1e8


@click.command()
@model_options
@click.option("--speed", required=True, type=float, help="Forward speed [m/s].")
@click.option("--t-end", default=10.0, show_default=True, help="Simulated time [s].")
@click.option("--init", "init", multiple=True, metavar="STATE=VALUE", help="Initial state (repeatable; SI units).")
@integrator_option_with_rk4
@click.option("--dt", default=RK4_DT_S, show_default=True, help="RK4 step [s].")
@click.option("--output-dt", default=OUTPUT_DT_S, show_default=True, help="Output interval [s].")
@click.option("--rtol", default=RTOL, show_default=True, help="Adaptive: relative tolerance (positive).")
@click.option("--atol", default=ATOL, show_default=True, help="Adaptive: absolute tolerance (positive).")
@click.option("--out", type=click.Path(dir_okay=False), default=None,
              help="CSV of the time history, written as it is computed.")
@click.option("--plot", type=click.Path(dir_okay=False), default=None,
              help="Plot of the lateral displacements (.png, .pdf or .svg).")
@click.option("--phase", default=None, metavar="STATE,STATE:FILE",
              help="Phase portrait of two states over the second half, e.g. yw1,yt:phase.png.")
@click.option("--allow-divergence", is_flag=True,
              help="Keep a diverged run (a coordinate beyond 1 m or 1 rad), marked, and exit 0.")
@click.option("--liftoff-limit", default=LIFTOFF_LIMIT_S, show_default=True,
              help="Wheels that carry their load: longest loss of contact before a derailment risk is reported [s].")
@yes_option
@click.option("--json", "as_json", is_flag=True, help="Print one JSON document (summary and amplitudes).")
@reports_errors
@checks_outputs(files=("out",), plots=("plot",))
def simulate(problem, speed, t_end, init, method, dt, output_dt, rtol, atol, out, plot, phase,
             allow_divergence, liftoff_limit, yes, as_json):
    """Integrate the model at constant speed from an initial disturbance. A wheel that carries its load
    (a penetration output) and lifts off for longer than --liftoff-limit is a derailment risk: reported
    with its time and position, exit status 4, the history still written."""
    plugin, pset = problem.plugin, problem.params
    phase_states, phase_png = None, None
    if phase:
        states, sep, phase_png = phase.partition(":")
        phase_states = states.split(",")
        if not sep or len(phase_states) != 2 or not phase_png:
            raise InputError(f"--phase must be STATE,STATE:FILE.png, got '{phase}'")
        for s in phase_states:
            if s not in plugin.states:
                raise InputError(f"unknown state '{s}' in --phase; states: {', '.join(plugin.states)}")
        check_outputs(plots=[phase_png, plot], files=[out], inputs=list(problem.inputs))
    initial = parse_assignments(init)
    if not (t_end > 0 and np.isfinite(t_end) and output_dt > 0 and np.isfinite(output_dt)):
        raise InputError(f"t-end {t_end:g} s and output step {output_dt:g} s must be positive")
    points = output_points(t_end, output_dt)
    if (plot or phase_png) and points > MAX_HISTORY_POINTS:
        raise InputError(f"--plot/--phase hold the whole history: {points} output points exceed {MAX_HISTORY_POINTS}; "
                         "raise --output-dt or shorten --t-end")
    check_count(points, MAX_OUTPUT_POINTS, f"output points of t-end {t_end:g} s every {output_dt:g} s", yes)
    half = t_end / 2
    if not (liftoff_limit > 0 and np.isfinite(liftoff_limit)):
        raise InputError(f"--liftoff-limit {liftoff_limit:g} s must be positive")
    summary = SimulationSummary(plugin.states, half, LiftOffWatch(speed, liftoff_limit))
    kept: list = []  # the pieces, for --plot and --phase
    stream, t_done = None, 0.0
    try:
        with progress_bar(not as_json) as bar:
            task = bar.add_task("simulate", total=t_end)
            for chunk in simulate_chunks(problem, SimulateOptions(speed, t_end, initial, method, output_dt, dt, rtol, atol)):
                if not summary.points and not initial:  # the settings were valid: the run has started
                    click.echo("hint: no --init, so the model starts at its equilibrium and stays there; disturb "
                               f"it, e.g. --init {plugin.mode_coordinates[0]}=0.001", err=True)
                if stream is None and out:
                    stream = _open_csv(out, plugin, pset, speed, method, chunk)
                if stream is not None:
                    for batch in _rows(chunk):
                        stream.write(batch)
                summary.add(chunk)
                if plot or phase_png:
                    kept.append(chunk)
                bar.advance(task, summary.t_last - t_done)
                t_done = summary.t_last
    except KeyboardInterrupt:
        if stream is None:
            interrupted_exit(f"stopped at t = {summary.t_last:.6g} s, nothing written")
        t_kept = stream.last[0] if stream.last else 0.0
        stream.close(f"interrupted at t = {t_kept:.6g} s")
        interrupted_exit(f"{stream.rows} rows up to t = {t_kept:.6g} s kept in {out}")
    except BaseException:
        if stream is not None:
            stream.discard()
        raise
    diverged, failed = summary.status == "diverged", summary.status == "failed"
    if stream is not None:
        if diverged and not allow_divergence:
            stream.discard()
        else:
            stream.close(summary.message if diverged or failed else None)
    if failed:  # the history up to the failure is kept (written with --out, summarised below)
        click.echo(f"Error: {summary.message} (at t = {summary.t_last:.6g} s)" +
                   (f"; the history so far is in {out}" if stream is not None else ""), err=True)
    if diverged:
        click.echo(f"{'warning' if allow_divergence else 'Error'}: {plugin.name} at {speed:g} m/s {summary.message}" +
                   ("" if allow_divergence else "; nothing written (--allow-divergence keeps the run)"), err=True)
        if not allow_divergence:
            sys.exit(DIVERGED_EXIT)
    if kept:
        sim = Simulation(plugin.name, pset.name, speed, method, plugin.states, np.concatenate([c.t for c in kept]),
                         np.concatenate([c.x for c in kept]), summary.nfev,
                         {k: np.concatenate([c.outputs[k] for c in kept]) for k in kept[-1].outputs},
                         summary.status, summary.message)
        if plot:
            from railhopf.plotting import simulation_figure

            save_figure(simulation_figure(sim, flange_clearance=_flange_clearance(problem)), plot)
        if phase_png:
            from railhopf.plotting import phase_portrait_figure

            save_figure(phase_portrait_figure(sim, *phase_states, t_from=half), phase_png)
    amps = {s: {"max_abs": float(summary.max_abs[i]), "max_abs_second_half": float(summary.max_abs_late[i])}
            for i, s in enumerate(plugin.states)}
    if as_json:
        doc = {"model": plugin.name, "parameter_set": pset.name, "speed_m_s": speed, "t_end_s": t_end,
               "method": method, "points": summary.points, "nfev": summary.nfev, "amplitude": amps,
               "final_state": dict(zip(plugin.states, summary.final_state.tolist())),
               "outputs_range": summary.ranges, "status": summary.status, "t_last_s": summary.t_last,
               "message": summary.message}
        if any(k.startswith("d") and k.endswith("_m") for k in getattr(plugin, "outputs", None) or ()):  # wheels carrying their load
            doc |= {"liftoffs": summary.liftoff.count, "derailment_risk": summary.liftoff.message()}
        emit_json(doc)
        if failed:
            sys.exit(1)  # as any error, with the history so far printed and kept
        _derailment_exit(summary)
        return
    table = Table(title=f"{plugin.name} ({pset.name}) at {speed:g} m/s, {method}" +
                        (f", DIVERGED at t = {summary.t_last:.4g} s" if diverged else "") +
                        (f", FAILED at t = {summary.t_last:.4g} s" if failed else ""))
    table.add_column("state")
    table.add_column("max |x|", justify="right")
    table.add_column("max |x|, 2nd half", justify="right")
    for s, a in amps.items():
        table.add_row(s, f"{a['max_abs']:.4g}", f"{a['max_abs_second_half']:.4g}")
    Console().print(table)
    if failed:
        sys.exit(1)
    _derailment_exit(summary)


def _derailment_exit(summary: SimulationSummary) -> None:
    """A derailment risk: its line on stderr, exit status 4 (the history written)."""
    if summary.liftoff.risk is not None:
        click.echo(summary.liftoff.message(), err=True)
        sys.exit(DIVERGED_EXIT)


def _open_csv(out, plugin, pset, speed, method, chunk) -> CsvStream:
    extra = list({**chunk.outputs, **derailment_quotients(chunk.outputs)})
    units = ["s"] + [plugin.unit_of(s) for s in plugin.states] + [k.rsplit("_", 1)[1] if "_" in k else "1"
                                                                   for k in extra]
    return CsvStream(out, ["t"] + list(plugin.states) + extra,
                     comments=[f"railhopf simulate: model {plugin.name}, parameter set {pset.name}, speed {speed:g} "
                               f"m/s, method {method}", "units: " + ", ".join(units)])


def _rows(chunk, batch: int = 5000):
    """The CSV rows of a piece in batches (lists of rows; bounded memory)."""
    extra = {**chunk.outputs, **derailment_quotients(chunk.outputs)}
    cols = np.column_stack([chunk.t, chunk.x] + [v[:, None] for v in extra.values()])
    for i in range(0, len(cols), batch):
        yield cols[i: i + batch].tolist()


def _flange_clearance(problem) -> float | None:
    """Flange clearance [m] of the model's parameter set (``delta``), or of its contact table."""
    if "delta" in problem.values:
        return float(problem.values["delta"])
    table = problem.plugin.contact_table(problem.contact_text)  # None: no contact, a fit or a cone
    return None if table is None else table.flange_clearance()
    return None
