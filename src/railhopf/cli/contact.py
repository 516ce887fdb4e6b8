"""`railhopf contact` (contact tables from profiles) and `railhopf conicity` (equivalent conicity)."""

from __future__ import annotations

import time
from collections.abc import Callable

import click
import numpy as np

from railhopf.budget import check_steps
from railhopf.cli._common import checks_outputs, emit_json, reports_errors
from railhopf.contact.conicity import equivalent_conicity, harmonic_conicity
from railhopf.contact.geometry import WheelRailPair, displacements
from railhopf.contact.profile_files import FORMATS
from railhopf.contact.sources import table_from_spec
from railhopf.contact.table import DEFAULT_POISSON_RATIO, DEFAULT_SHEAR_MODULUS, ContactTable, build_table
from railhopf.contact.table import write_rsgeo
from railhopf.contact.table import write_table as write_contact_table
from railhopf.errors import AnalysisError, InputError
from railhopf.io import save_figure

__all__ = ["contact", "conicity"]

#: Peak memory of one row of a contact table being built (elastic contact: its patches) [bytes],
#: measured: 417 MB for 1,201 rows, 1,374 MB for 4,801.
CONTACT_ROW_BYTES = 320 * 1024

#: (option, parameter, default) of the options that define the wheel-rail pair, in command order.
_PAIR_OPTIONS = [("--wheel", "wheel", "S1002"), ("--wheel-right", "wheel_right", None), ("--rail", "rail", "UIC60"),
                 ("--rail-right", "rail_right", None), ("--r0", "r0", 0.4575), ("--r0-right", "r0_right", None),
                 ("--gauge", "gauge", 1.435), ("--gauge-depth", "gauge_depth", 0.014),
                 ("--flange-back", "flange_back", 1.360), ("--cant", "cant", "1:40"),
                 ("--axle-load", "axle_load", 111720.0), ("--shear-modulus", "shear_modulus", DEFAULT_SHEAR_MODULUS),
                 ("--poisson", "poisson", DEFAULT_POISSON_RATIO), ("--ymax", "ymax", 0.012), ("--dy", "dy", 2e-5),
                 ("--profile-units", "profile_units", "mm"), ("--profile-format", "profile_format", None),
                 ("--profile-smoothing", "profile_smoothing", None), ("--contact-model", "contact_model", "elastic"),
                 ("--patches", "patches", "one")]
_FLAGS = ["wheel_flip_lateral", "wheel_flip_vertical", "rail_flip_lateral", "rail_flip_vertical"]


#: The options of a table's displacement range and contact model (not of a single pose).
TABLE_OPTIONS = ("ymax", "dy", "contact_model", "patches")


def pair_options(f: Callable, skip: tuple[str, ...] = ()) -> Callable:
    """The options that define a wheelset on a track, its load and the displacement range (less ``skip``)."""
    helps = {
        "wheel": "Wheel profile: S1002 or a file (mm; 0 at the tape circle, negative towards the flange, "
                 "height above the tape circle).",
        "wheel_right": "Right wheel profile (default: as --wheel).",
        "rail": "Rail profile: UIC60, 60E1, 54E1 or a file (mm; from the head centre, negative towards the gauge "
                "side, 0 at the top, head negative). Files are canted by --cant too.",
        "rail_right": "Right rail profile (default: as --rail).",
        "r0": "Nominal rolling radius [m].", "r0_right": "Right nominal rolling radius [m] (default: --r0).",
        "gauge": "Track gauge [m].", "gauge_depth": "Depth below the rail top where the gauge is measured [m].",
        "flange_back": "Flange-back distance [m].", "cant": "Rail cant: 1:40, 1:20 or none.",
        "axle_load": "Static axle load [N].", "shear_modulus": "Shear modulus of wheel and rail [Pa].",
        "poisson": "Poisson ratio.", "ymax": "Largest lateral displacement [m] (table from -ymax to ymax).",
        "dy": "Step of the lateral displacement [m].", "profile_units": "Unit of CSV profile files.",
        "profile_format": "Read profile files in this format (default: detected from the content).",
        "profile_smoothing": "Cut-off wavelength [m] of the smoothing spline of profile files, 0 for none (default: "
                             "0.002 for measured MiniProf profiles, none for SIMPACK and CSV design profiles).",
        "contact_model": "elastic: the wheelset sinks into the rails under its load and every penetrated strip "
                         "carries load (continuous tables, two-point contact shared); rigid: one point per wheel.",
        "patches": "one: each wheel's equivalent contact (table v1); apart: also each wheel's separate contact "
                   "patches, up to three (table v2; the models then sum the forces of each patch; elastic only).",
    }
    for flag in reversed(_FLAGS):
        f = click.option(f"--{flag.replace('_', '-')}", flag, is_flag=True,
                         help=f"Profile files: negate the {flag.split('_')[-1]} axis of the {flag.split('_')[0]}.")(f)
    for opt, name, default in reversed(_PAIR_OPTIONS):
        if name in skip:
            continue
        choices = {"profile_units": ["mm", "m"], "contact_model": ["elastic", "rigid"], "patches": ["one", "apart"],
                   "profile_format": FORMATS}
        kind = click.Choice(choices[name]) if name in choices else (
            float if isinstance(default, float) or name in ("r0_right", "profile_smoothing") else str)
        f = click.option(opt, name, default=default, type=kind, show_default=default is not None, help=helps[name])(f)
    return f


def _command_line(name: str, params: dict) -> str:
    """The command that reproduces a table, for its header."""
    parts = [f"railhopf {name}"]
    for opt, key, _ in _PAIR_OPTIONS:
        if params.get(key) is not None and not (key == "patches" and params[key] == "one"):  # v1 tables as before
            parts.append(f"{opt} {params[key]}")
    parts += [f"--{flag.replace('_', '-')}" for flag in _FLAGS if params.get(flag)]
    return " ".join(parts)


def table_from_options(params: dict, command: str) -> ContactTable:
    """Build the contact table the pair options describe (``params`` as click passes them)."""
    ymax, dy = params["ymax"], params["dy"]
    if np.isfinite(ymax) and ymax > 0:  # displacements() names a bad range
        check_steps(f"--dy {dy:g}", 2 * ymax, dy, "table rows", CONTACT_ROW_BYTES)
    y = displacements(params["ymax"], params["dy"])
    return build_table(pair_from_options(params), y, axle_load=params["axle_load"],
                       shear_modulus=params["shear_modulus"], poisson_ratio=params["poisson"],
                       contact_model=params["contact_model"], meta={"generated_by": _command_line(command, params)},
                       patches=params["patches"])


def pair_from_options(params: dict) -> WheelRailPair:
    """The wheel-rail pair the pair options describe (``params`` as click passes them)."""
    files = {"units": params["profile_units"], "format": params["profile_format"],
             "smoothing": params["profile_smoothing"]}
    return WheelRailPair.from_specs(
        params["wheel"], params["rail"], wheel_right=params["wheel_right"], rail_right=params["rail_right"],
        r0=params["r0"], r0_right=params["r0_right"], flange_back=params["flange_back"], gauge=params["gauge"],
        gauge_depth=params["gauge_depth"], cant=params["cant"],
        wheel_options={"flip_lateral": params["wheel_flip_lateral"], "flip_vertical": params["wheel_flip_vertical"],
                       **files},
        rail_options={"flip_lateral": params["rail_flip_lateral"], "flip_vertical": params["rail_flip_vertical"],
                      **files})


@click.command()
@pair_options
@click.option("--out", type=click.Path(dir_okay=False), required=True, help="Contact table (CSV) to write.")
@click.option("--plot", type=click.Path(dir_okay=False), default=None,
              help="Plot of the table (.png, .pdf or .svg).")
@click.option("--rsgeo", type=click.Path(dir_okay=False), default=None,
              help="Also write the table's left wheel in RSGEO's format (symmetric pairs only).")
@click.option("--json", "as_json", is_flag=True, help="Print the table as one JSON document of arrays.")
@reports_errors
@checks_outputs(files=("out", "rsgeo"), plots=("plot",))
def contact(out, plot, rsgeo, as_json, **params):
    """Contact table of a wheelset on a track against the lateral displacement (y positive to the left)."""
    start = time.perf_counter()
    table = table_from_options(params, "contact")
    elapsed = time.perf_counter() - start
    if rsgeo and not table.symmetric:
        raise InputError(f"--rsgeo {rsgeo}: an RSGEO table holds the left wheel only, and this pair's wheels are not "
                         "mirror images (give the same profiles and radii to both sides)")
    write_contact_table(table, out)
    if rsgeo:
        write_rsgeo(table, rsgeo)
    if plot:
        from railhopf.contact.plots import table_figure

        save_figure(table_figure(table), plot)
    if as_json:
        emit_json(table.as_json())
        return
    fc = table.flange_clearance()
    c = table.columns
    i = int(np.argmin(np.abs(table.y)))
    f11, f22, f23, f33 = (float(v[i]) for v in table.creep_coefficients("left"))
    click.echo(f"{table.y.size} displacements in {elapsed:.2f} s -> {out}")
    click.echo("flange clearance: " + ("none in range" if fc is None else f"{fc * 1e3:.3f} mm"))
    click.echo(f"centred, left wheel: r = {c['r_left_m'][i]:.6f} m, delta = {c['delta_left_rad'][i]:.5f} rad, "
               f"a = {c['a_left_m'][i] * 1e3:.3f} mm, b = {c['b_left_m'][i] * 1e3:.3f} mm")
    click.echo(f"centred creep coefficients: f11 = {f11 / 1e6:.3f} MN, f22 = {f22 / 1e6:.3f} MN, "
               f"f23 = {f23 / 1e3:.3f} kN m, f33 = {f33:.2f} N m^2")
    if table.meta.get("two_point_contact", "none") != "none":
        click.echo(f"two-point contact (second patch above 0.1 % of the load): {table.meta['two_point_contact']}")
    for jump in table.jumps:
        click.echo(f"contact jump: {jump['side']} wheel at y = {jump['y_m'] * 1e3:.3f} mm "
                   f"({jump['u_from_m'] * 1e3:.2f} -> {jump['u_to_m'] * 1e3:.2f} mm on the wheel)")


def _harmonic_or_nan(y: np.ndarray, dr: np.ndarray, amplitude: float) -> float:
    """Harmonic conicity, nan where its circle ``y0 +- A`` leaves the table (unequal radii)."""
    try:
        return harmonic_conicity(y, dr, amplitude)
    except AnalysisError:
        return float("nan")


@click.command()
@click.option("--table", "table_path", default=None,
              help="Contact table: a CSV from `railhopf contact`, an RSGEO table, or a shipped table's name; "
                   "otherwise the profile options build one.")
@pair_options
@click.option("--amplitude", default=0.003, show_default=True, type=float, help="Amplitude [m].")
@click.option("--plot", type=click.Path(dir_okay=False), default=None,
              help="Plot of conicity against amplitude (.png, .pdf or .svg).")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON document.")
@reports_errors
@checks_outputs(plots=("plot",))
def conicity(table_path, amplitude, plot, as_json, **params):
    """Equivalent conicity (EN 15302 integration; harmonic linearisation for comparison)."""
    table = table_from_spec(table_path) if table_path else table_from_options(params, "contact")
    y, dr = table.y, table.radius_difference
    reach = min(y[-1], -y[0])
    if not 0.0 < amplitude <= reach:
        raise InputError(f"amplitude {amplitude} m lies outside the table's range (up to {reach:g} m)")
    value = equivalent_conicity(y, dr, amplitude)
    amplitudes = np.arange(1, int(np.floor(reach / 2.5e-4 + 1e-9)) + 1) * 2.5e-4
    curve, stopped = [], None
    for a in amplitudes:  # up to the table's reach, or the first amplitude whose motion leaves it
        try:
            curve.append(equivalent_conicity(y, dr, float(a)))
        except AnalysisError as exc:
            stopped = str(exc)
            break
    amplitudes = amplitudes[: len(curve)]
    curve = np.array(curve)
    harmonic = np.array([_harmonic_or_nan(y, dr, float(a)) for a in amplitudes])
    fc = table.flange_clearance()
    if plot:
        from railhopf.contact.plots import conicity_figure

        save_figure(conicity_figure(table, amplitudes, curve, harmonic), plot)
    if as_json:
        emit_json({"amplitude_m": amplitude, "tan_gamma_e": value,
                   "curve": [[float(a), float(v)] for a, v in zip(amplitudes, curve)],
                   "flange_clearance_m": fc, "curve_stopped": stopped,
                   "tan_gamma_e_harmonic": _harmonic_or_nan(y, dr, amplitude),
                   "curve_harmonic": [[float(a), float(v)] for a, v in zip(amplitudes, harmonic)]})
        return
    click.echo(f"equivalent conicity at {amplitude * 1e3:g} mm: {value:.4f} (EN 15302), "
               f"{_harmonic_or_nan(y, dr, amplitude):.4f} (harmonic linearisation)")
    click.echo("flange clearance: " + ("none in range" if fc is None else f"{fc * 1e3:.3f} mm"))
    if stopped:
        click.echo(f"conicity curve ends at {amplitudes[-1] * 1e3:g} mm: {stopped}")
