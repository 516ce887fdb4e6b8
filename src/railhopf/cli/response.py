"""`railhopf response`: the running-behaviour indices against speed on an irregular track."""

from __future__ import annotations

import math
from dataclasses import replace
import sys
from pathlib import Path

import click
from rich.table import Table

from railhopf.analysis.registry import get_index, index_names
from railhopf.analysis.response import ResponseOptions, responses
from railhopf.budget import check_engine, check_memory
from railhopf.cli._common import (FAILED_SPEEDS_EXIT, check_resume, checks_outputs, console, emit_json,
                                  interrupted_exit, model_options, parse_band,
                                  progress_bar, report_resumed, reports_errors, resume_option,
                                  scheduler_option, yes_option)
from railhopf.errors import InputError
from railhopf.executors import make_executor
from railhopf.io import save_figure, write_csv, write_json
from railhopf.store import STORE_NAME
from railhopf.track import SPECTRA, read_track

__all__ = ["response_command", "parse_speeds"]

#: Memory of one speed's result (its indices and their details) [bytes].
SPEED_BYTES = 64 * 1024


def parse_speeds(text: str) -> list[float]:
    """Speeds [m/s] from 'V1,V2,...' or 'START:STOP:STEP' (STOP included when on the grid)."""
    try:
        if ":" not in text:
            return [float(v) for v in text.split(",") if v.strip()]
        a, b, c = (float(v) for v in text.split(":"))
    except ValueError:
        raise InputError(f"--speeds '{text}': expected START:STOP:STEP or V1,V2,... in m/s") from None
    if not (c > 0 and b >= a):
        raise InputError(f"--speeds {text}: need START <= STOP and STEP > 0")
    if not all(math.isfinite(v) for v in (a, b, c)):
        raise InputError(f"--speeds {text}: START, STOP and STEP must be finite")
    check_memory(f"--speeds {text}", f"{(b - a) / c + 1:.3g} speeds", ((b - a) / c + 1) * SPEED_BYTES)
    n = int(math.floor((b - a) / c + 1e-9))
    return [a + i * c for i in range(n + 1)]


@click.command("response")
@model_options(many="compare")
@click.option("--track", "track_spec", default="german-high", show_default=True, metavar="SPECTRUM|CSV",
              help=f"Irregularities: a spectrum ({', '.join(SPECTRA)}) to synthesise, or a track CSV.")
@click.option("--seed", default=1, show_default=True, type=int, help="Random seed of the synthesised track.")
@click.option("--wavelengths", default="1:100", show_default=True, metavar="MIN:MAX",
              help="Wavelength band of the synthesised track [m].")
@click.option("--speeds", default="50:120:15", show_default=True, metavar="START:STOP:STEP|V1,V2",
              help="Speeds [m/s].")
@click.option("--distance", default=2000.0, show_default=True, type=float, help="Distance evaluated per speed [m].")
@click.option("--workers", default=1, show_default=True, type=int, help="Speeds run in parallel (processes).")
@scheduler_option
@click.option("--compare", is_flag=True,
              help="--contact and --params take comma-separated lists; one curve per combination.")
@click.option("--vn", "vn", default=None, type=float,
              help="Nonlinear critical speed V_n [m/s] to mark (from `railhopf ramp`, `continue` or `compare`).")
@click.option("--history-speed", default=None, type=float,
              help="Write the time histories of this speed (one of --speeds) to --out/history.csv.")
@click.option("--out", type=click.Path(file_okay=False), default=None,
              help="Directory for response.csv, response.json (and history.csv) and the result store results.sqlite "
                   "(every finished speed, written at once).")
@resume_option("speeds")
@click.option("--plot", "plot_dir", type=click.Path(file_okay=False), default=None,
              help="Directory for one figure per index against speed (<index>.png).")
@click.option("--allow-failures", is_flag=True,
              help="Exit with status 0 when some speeds fail (the run leaves the contact source or the track); "
                   "by default such a run writes every output and exits with 3.")
@yes_option
@click.option("--json", "as_json", is_flag=True, help="Print one JSON document.")
@reports_errors
@checks_outputs(dirs={"out": ("response.csv", "response.json", "history.csv", STORE_NAME),
                      "plot_dir": lambda: tuple(f"{n}.png" for n in index_names())})
def response_command(problems, track_spec, seed, wavelengths, speeds, distance, workers, scheduler,
                     compare, vn, history_speed, out, resume, plot_dir, allow_failures, yes, as_json):
    """Ride, comfort, safety and wear indices against speed on an irregular track (definitions: docs/indices.md)."""
    speed_list = parse_speeds(speeds)
    band = parse_band(wavelengths)
    check_engine(workers, scheduler, yes)
    if track_spec in SPECTRA:
        trk, spectrum = None, track_spec
    elif Path(track_spec).suffix.lower() == ".csv":
        trk, spectrum = read_track(track_spec), None
    else:
        raise InputError(f"unknown track '{track_spec}': a spectrum ({', '.join(SPECTRA)}) or a .csv track file")
    check_resume(resume, out)
    with make_executor(scheduler, workers) as ex, progress_bar(not as_json) as bar:
        task = bar.add_task("speeds", total=len(speed_list) * len(problems))
        opts = ResponseOptions(spectrum or "german-high", seed, band, speed_list, distance,
                               history_speed=history_speed, nonlinear_critical_speed=vn)
        results = responses([replace(p, track=trk) for p in problems], opts, executor=ex,
                            progress=lambda n: bar.advance(task, n), store=out, resume=resume)
    if out:
        report_resumed("speeds", sum(r.from_store or 0 for r in results), sum(len(r.speeds) for r in results), out)
    shown = index_names()
    header = ["parameter_set", "contact", "speed_m_s", "status"] + [f"{n}{s}" for n in shown
                                                                     for s in ("", "_normalised")]
    rows = [[r.parameter_set, r.contact, s.speed_m_s, s.status]
            + [v for n in shown for v in (s.indices.get(n, {}).get("value"), s.indices.get(n, {}).get("normalised"))]
            for r in results for s in r.speeds]
    interrupted = any(r.interrupted for r in results)
    doc = {"model": results[0].model, "results": [r.to_dict() for r in results], "interrupted": interrupted}
    if out:
        outdir = Path(out)
        outdir.mkdir(parents=True, exist_ok=True)
        write_csv(outdir / "response.csv", header, ([None if isinstance(v, float) and math.isnan(v) else v for v in row]
                                                    for row in rows),
                  comments=[f"railhopf response: model {results[0].model}, track {track_spec}, seed {seed}, "
                            f"distance {distance:g} m", "speeds in m/s; forces in N; accelerations in m/s^2"],
                  footer=["interrupted: the speeds finished before the interruption"] if interrupted else [])
        write_json(outdir / "response.json", doc)
        h = next((r.histories for r in results if r.histories), None)
        if h is not None:
            import numpy as np

            names = ["t_s", *h["states"], *h["output_names"]]
            data = np.column_stack([h["t"], h["x"], h["outputs"]])
            write_csv(outdir / "history.csv", names, data.tolist(),
                      comments=[f"time histories at {h['speed_m_s']:g} m/s (SI units; states as `railhopf models`)"])
    if plot_dir and not interrupted:
        from railhopf.plotting import response_figure

        Path(plot_dir).mkdir(parents=True, exist_ok=True)
        for n in shown:
            save_figure(response_figure(results, get_index(n)), Path(plot_dir) / f"{n}.png")
    if as_json:
        emit_json(doc)
    else:
        for r in results:
            table = Table(title=f"{r.model} ({r.parameter_set}, {r.contact}) on {track_spec}, {distance:g} m, "
                                f"V_A = {r.linear_critical_speed_m_s:.4g} m/s: value (value / limit)")
            table.add_column("index")
            table.add_column("limit", justify="right")
            for s in r.speeds:
                table.add_column(f"{s.speed_m_s:g} m/s", justify="right")
            for n in shown:
                lims = [s.indices.get(n, {}).get("limit") for s in r.speeds if s.status == "ok"]
                lim = next((v for v in lims if v), None)
                cells = []
                for s in r.speeds:
                    ix = s.indices.get(n, {}) if s.status == "ok" else {}
                    v, q = ix.get("value", float("nan")), ix.get("normalised", float("nan"))
                    cells.append(s.status if s.status != "ok" else "-" if v is None or math.isnan(v) else
                                 f"{v:.3g}" + ("" if q is None or math.isnan(q) else f" ({q:.2f})"))
                table.add_row(n.replace("_", " "), "-" if lim is None else f"{lim:.3g}", *cells)
            console.print(table)
            for s in r.speeds:
                for n, ix in s.indices.items():
                    if isinstance(ix.get("undetermined"), str) and s.status == "ok":
                        click.echo(f"{s.speed_m_s:g} m/s: {n} undetermined: {ix['undetermined']}", err=True)
    failed = [(r, s) for r in results for s in r.speeds if s.status == "model_error"]
    for r, s in failed:  # on stderr in both forms: --json keeps stdout one document
        click.echo(f"failed: {r.parameter_set}, {r.contact}, {s.speed_m_s:g} m/s: {s.message}", err=True)
    if interrupted:
        interrupted_exit("the table covers the speeds finished before the interruption" + (" (no figures)" if plot_dir else ""))
    if failed and not allow_failures:
        click.echo(f"{len(failed)} of {len(rows)} speeds failed (every output written; --allow-failures to exit "
                   "with 0)", err=True)
        sys.exit(FAILED_SPEEDS_EXIT)
