"""`railhopf ramp`: stepped speed ramp up and down, bifurcation diagram and landmarks."""

from __future__ import annotations

import contextlib
import math
import sys
import time
from pathlib import Path

import click
import numpy as np
from rich.console import Console

from railhopf.analysis._common import ATOL, MAX_AMPLITUDE, PERTURBATION, RTOL, T_RECORD_S, T_SETTLE_S, WORKERS
from railhopf.analysis.ramp import Ramp, RampOptions, ramp, ramp_speeds
from railhopf.budget import check_engine, check_steps
from railhopf.cli._common import (FAILED_SPEEDS_EXIT, MAX_SIMULATED_S, check_count, checks_outputs, emit_json,
                                  interrupted_exit, model_options, plain_json, progress_bar, quantity_table,
                                  reports_errors, scheduler_option, speed_text, yes_option, integrator_option)
from railhopf.executors import make_executor
from railhopf.io import save_figure, write_csv, write_json
from railhopf.models.parameters import parse_assignments


#: Memory of one speed of a ramp branch (its results, Poincare points, messages) [bytes].
RAMP_SPEED_BYTES = 4096


def nan_none(v: float) -> float | None:
    return None if np.isnan(v) else v


def write_ramp(r: Ramp, outdir: Path) -> None:
    """ramp.csv (one row per speed), poincare.csv (one row per Poincare point) and ramp.json."""
    about = (f"railhopf ramp: model {r.model}, set {r.parameter_set}, coordinate {r.coordinate} "
             f"(section {r.velocity} = 0)")
    units = (f"units: speed m/s, amplitude and value in the unit of {r.coordinate}, growth rate 1/s, "
             "t s from the record start")
    write_csv(outdir / "ramp.csv",
              ["direction", "speed_m_s", "amplitude_m", "state", "regime", "period", "symmetric", "growth_rate_1_s",
               "lyapunov_1_s", "poincare_points", "nfev", "message"],
              ([b.direction, v, nan_none(a), s, q, p, None if y < 0 else y, nan_none(g), nan_none(lam),
                int((b.poincare_index == i).sum()), n, m]
               for b in r.branches
               for i, (v, a, s, q, p, y, g, lam, n, m) in enumerate(zip(
                   b.speeds, b.amplitude_m, b.state, b.regime, b.period, b.symmetric, b.growth_rate_1_s,
                   b.lyapunov_1_s, b.nfev, b.messages))),
              comments=[about, units])
    write_csv(outdir / "poincare.csv", ["direction", "speed_m_s", "t_s", "value", "extremum"],
              ([b.direction, b.speeds[i], t, x, "max" if e > 0 else "min"]
               for b in r.branches
               for i, t, x, e in zip(b.poincare_index, b.poincare_t_s, b.poincare_value, b.poincare_extremum)),
              comments=[about, units])
    write_json(outdir / "ramp.json", plain_json(r.to_dict()))


@click.command("ramp")
@model_options
@click.option("--vmin", required=True, type=float, help="Lowest speed [m/s].")
@click.option("--vmax", required=True, type=float, help="Highest speed [m/s].")
@click.option("--step", required=True, type=float, help="Speed step [m/s].")
@click.option("--direction", type=click.Choice(["up", "down", "both"]), default="both", show_default=True)
@click.option("--t-settle", default=T_SETTLE_S, show_default=True, help="Transient discarded at each speed [s].")
@click.option("--t-record", default=T_RECORD_S, show_default=True, help="Time recorded at each speed [s].")
@click.option("--coordinate", default=None,
              help="Recorded state; Poincare points where its velocity is zero (default: the model's "
                   "ramp_coordinate, else yt, else its first mode coordinate; docs/ramp.md).")
@click.option("--init", "init", multiple=True, metavar="STATE=VALUE", help="Initial state (repeatable; SI units).")
@click.option("--perturbation", default=PERTURBATION, show_default=True,
              help="Offset of the coordinate after a stationary speed [its unit].")
@click.option("--max-amplitude", default=MAX_AMPLITUDE, show_default=True,
              help="A displacement coordinate beyond this fails the speed [m or rad].")
@click.option("--on-failure", type=click.Choice(["stop", "continue"]), default="stop", show_default=True,
              help="After a failed speed: stop the branch, or go on from the equilibrium.")
@click.option("--rtol", default=RTOL, show_default=True, help="Relative tolerance.")
@click.option("--atol", default=ATOL, show_default=True, help="Absolute tolerance.")
@integrator_option
@click.option("--workers", default=WORKERS, show_default=True,
              help="2: up and down ramps in parallel; 1: one after the other.")
@scheduler_option
@click.option("--out", type=click.Path(file_okay=False), default=None,
              help="Directory for ramp.csv, poincare.csv, ramp.json (rewritten as speeds finish).")
@click.option("--plot", type=click.Path(dir_okay=False), default=None,
              help="Bifurcation diagram (.png, .pdf or .svg).")
@yes_option
@click.option("--json", "as_json", is_flag=True, help="Print one JSON document.")
@reports_errors
@checks_outputs(plots=("plot",), dirs={"out": ("ramp.csv", "poincare.csv", "ramp.json")})
def ramp_command(problem, vmin, vmax, step, direction, t_settle, t_record, coordinate, init,
                 perturbation, max_amplitude, on_failure, rtol, atol, method, workers, scheduler, out, plot, yes,
                 as_json) -> None:
    """Raise and lower the speed in steps, carrying the state on: amplitudes, Poincare points, landmarks."""
    plugin, pset = problem.plugin, problem.params
    branches = 2 if direction == "both" else 1
    check_engine(workers, scheduler, yes)
    if math.isfinite(vmax - vmin) and 0 < step <= vmax - vmin:  # ramp_speeds names a bad range or step
        check_steps(f"--step {step:g}", vmax - vmin, step, "ramp speeds", branches * RAMP_SPEED_BYTES)
    n = ramp_speeds(vmin, vmax, step).size
    check_count(n * branches * (t_settle + t_record), MAX_SIMULATED_S, "simulated seconds of the ramp", yes)
    outdir = Path(out) if out else None
    bar = progress_bar(not as_json)
    tasks = {d: bar.add_task(f"ramp {d}", total=n) for d in (("up", "down") if direction == "both" else (direction,))}

    def advance(d: str, k: int) -> None:
        if not started:  # from the first finished speeds on: bad input stops the run before, with one line
            bar.start()
            started.append(True)
        bar.advance(tasks[d], k)

    started: list[bool] = []
    last = [0.0, 0.0]  # end and duration of the last write [s]

    def stream(partial: Ramp) -> None:
        """Rewrite the files as speeds finish, spending at most a fifth of the time on writing."""
        now = time.perf_counter()
        if now - last[0] >= 5.0 * last[1]:
            write_ramp(partial, outdir)
            last[:] = [time.perf_counter(), time.perf_counter() - now]
    try:
        with make_executor(scheduler, workers) if scheduler else contextlib.nullcontext() as ex:
            opts = RampOptions(vmin, vmax, step, direction, t_settle, t_record, coordinate, parse_assignments(init),
                               perturbation, max_amplitude, on_failure, workers, rtol, atol, method=method)
            r = ramp(problem, opts, progress=advance, on_update=stream if outdir else None, executor=ex)
    finally:
        if started:
            bar.stop()
    if outdir:
        write_ramp(r, outdir)
    if plot:
        from railhopf.plotting import ramp_figure

        save_figure(ramp_figure(r), plot)
    for f in r.failures:
        click.echo(f"failed: {f}", err=True)
    if as_json:
        emit_json(r.to_dict())
    else:
        table = quantity_table(f"{r.model} ({r.parameter_set}): ramp of {r.coordinate}, {vmin:g} to {vmax:g} m/s "
                               f"in steps of {step:g} m/s")
        table.add_row("stationary solution lost going up", speed_text(r.hopf_speed_up_m_s))
        table.add_row("nonlinear critical speed (down)", speed_text(r.nonlinear_critical_speed_m_s))
        for j in r.jumps:
            table.add_row(f"jump ({j.direction})", f"{j.from_speed_m_s:.4g} -> {j.to_speed_m_s:.4g} m/s: "
                                                   f"{j.from_amplitude_m:.4g} -> {j.to_amplitude_m:.4g}")
        for lo, hi in r.hysteresis_m_s:
            table.add_row("hysteresis", f"{lo:.4g} to {hi:.4g} m/s")
        for b in r.branches:
            counts = ", ".join(f"{(b.state == s).sum()} {s}" for s in ("stationary", "periodic", "neither", "failed"))
            table.add_row(f"speeds {b.direction}", counts)
        Console().print(table)
    if r.interrupted:
        interrupted_exit("the results cover the finished speeds only")
    if r.failures:
        sys.exit(FAILED_SPEEDS_EXIT)
