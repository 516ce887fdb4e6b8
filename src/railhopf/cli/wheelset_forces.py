"""`railhopf wheelset-forces`: the forces of each contact patch and their sums for a wheelset at
given lateral shifts and yaw angles, on any profile pair (table, CSV, ``--json``)."""

from __future__ import annotations

import click
import numpy as np
from rich.table import Table

from railhopf.cli._common import checks_outputs, console, emit_json, reports_errors
from railhopf.cli.contact import TABLE_OPTIONS, pair_from_options, pair_options
from railhopf.contact.creep import CREEP_LAWS
from railhopf.contact.wheelset_forces import (PATCH_QUANTITIES, WHEEL_QUANTITIES, WheelsetForceOptions,
                                              WheelsetPoses, wheelset_forces)
from railhopf.errors import InputError
from railhopf.io import write_csv

__all__ = ["wheelset_forces_command"]

#: Most poses of one run (each is an elastic contact solution of both wheels).
MAX_POSES = 2001


def _values(text: str, what: str) -> tuple[float, ...]:
    try:
        values = tuple(float(v) for v in text.split(","))
    except ValueError:
        raise InputError(f"{what} '{text}' is not a comma-separated list of numbers") from None
    if len(values) > MAX_POSES:
        raise InputError(f"{what}: {len(values)} values, at most {MAX_POSES} poses per run")
    return values


def _skip_table(f):
    return pair_options(f, skip=TABLE_OPTIONS)


@click.command("wheelset-forces")
@_skip_table
@click.option("--y", "y_text", required=True, metavar="Y[,Y...]",
              help="Lateral shifts of the wheelset [m], positive towards the left rail.")
@click.option("--yaw", "yaw_text", default="0", show_default=True, metavar="PSI[,PSI...]",
              help="Yaw angles [rad]: one for all shifts or one per shift.")
@click.option("--speed", type=float, default=20.0, show_default=True, help="Rolling speed [m/s].")
@click.option("--yaw-rate", type=float, default=0.0, show_default=True, help="Yaw rate [rad/s].")
@click.option("--omega", "omega_text", default=None, metavar="W[,W...]",
              help="Rotation speed of the wheelset [rad/s], one for all shifts or one per shift (default: speed / "
                   "r0, r0 the centred rolling radius).")
@click.option("--free-rotation", is_flag=True,
              help="The rotation speed at which the longitudinal creep forces exert no moment about the axle.")
@click.option("--law", type=click.Choice(CREEP_LAWS), default="fastsim", show_default=True, help="Creep law.")
@click.option("--patches", type=click.Choice(["apart", "one"]), default="apart", show_default=True,
              help="apart: each wheel's separate contact patches; one: its equivalent contact (as contact tables).")
@click.option("--mu", type=float, default=0.3, show_default=True, help="Friction coefficient [-].")
@click.option("--out", type=click.Path(dir_okay=False), default=None, help="CSV of every patch to write.")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON document.")
@reports_errors
@checks_outputs(files=("out",))
def wheelset_forces_command(y_text, yaw_text, speed, yaw_rate, omega_text, free_rotation, law, patches, mu, out, as_json,
                            **params):
    """Forces of each contact patch and their sums for a wheelset at given lateral shifts and yaw angles."""
    if omega_text is not None and free_rotation:
        raise InputError("give --omega or --free-rotation, not both")
    omega = None if omega_text is None else _values(omega_text, "--omega")
    poses = WheelsetPoses(_values(y_text, "--y"), _values(yaw_text, "--yaw"), speed, yaw_rate, omega, free_rotation)
    opts = WheelsetForceOptions(law, patches, params["axle_load"], mu, params["shear_modulus"], params["poisson"])
    r = wheelset_forces(pair_from_options(params), poses, opts)
    rows = [(i, s, k) for i in range(r.y_m.size) for s in r.sides for k in range(r.count[s][i])]
    if out:
        header = ["y_m", "yaw_rad", "roll_rad", "wheel", "patch", *PATCH_QUANTITIES,
                  *(f"wheel_{q}" for q in WHEEL_QUANTITIES), "wheelset_Fy_N", "wheelset_Mz_Nm"]
        write_csv(out, header, [
            [f"{r.y_m[i]:.8g}", f"{r.yaw_rad[i]:.8g}", f"{r.roll_rad[i]:.8g}", s, k + 1,
             *(f"{r.patches[s][q][i, k]:.8g}" for q in PATCH_QUANTITIES),
             *(f"{r.wheels[s][q][i]:.8g}" for q in WHEEL_QUANTITIES), f"{r.Fy_N[i]:.8g}", f"{r.Mz_Nm[i]:.8g}"]
            for i, s, k in rows], comments=[
            f"wheelset forces, creep law {law}, patches {patches}, mu = {mu:g}, speed {speed:g} m/s; patch forces "
            "in each patch's contact plane (Fs lateral), wheel sums in the track frame; forces of the rail on the "
            "wheel"])
    if as_json:
        emit_json({"law": law, "patch_mode": patches, "mu": mu, "speed_m_s": speed, "status": r.status,
                   "y_m": r.y_m.tolist(), "yaw_rad": r.yaw_rad.tolist(), "roll_rad": r.roll_rad.tolist(),
                   "Fy_N": r.Fy_N.tolist(), "Mz_Nm": r.Mz_Nm.tolist(),
                   "wheels": {s: {q: v.tolist() for q, v in r.wheels[s].items()} for s in r.sides},
                   "patches": {s: [[{q: float(r.patches[s][q][i, k]) for q in PATCH_QUANTITIES}
                                    for k in range(r.count[s][i])] for i in range(r.y_m.size)] for s in r.sides}})
        return
    table = Table(title=f"creep forces of each contact patch in its contact plane ({law}, patches {patches}, "
                        f"mu = {mu:g}, {speed:g} m/s; creepages in --out and --json)")
    for name in ("y [mm]", "wheel", "patch", "u wheel [mm]", "angle [rad]", "N [kN]", "Fx [kN]", "Fs [kN]"):
        table.add_column(name, justify="right")
    for i, s, k in rows:
        p = {q: r.patches[s][q][i, k] for q in PATCH_QUANTITIES}
        table.add_row(f"{r.y_m[i] * 1e3:.3f}", s, str(k + 1), f"{p['u_wheel_m'] * 1e3:.2f}", f"{p['angle_rad']:.4f}",
                      f"{p['N_N'] / 1e3:.3f}", f"{p['Fx_N'] / 1e3:.3f}", f"{p['Fs_N'] / 1e3:.3f}")
    console.print(table)
    sums = Table(title="sums per wheel (track frame; Y guiding, Q vertical force) and on the wheelset (Fy, Mz)")
    for name in ("y [mm]", "wheel", "Fx [kN]", "Fy creep [kN]", "Y [kN]", "Q [kN]", "Fy [kN]", "Mz [kN m]"):
        sums.add_column(name, justify="right")
    for i in range(r.y_m.size):
        for s in r.sides:
            w = {q: r.wheels[s][q][i] for q in WHEEL_QUANTITIES}
            sums.add_row(f"{r.y_m[i] * 1e3:.3f}", s, f"{w['Fx_N'] / 1e3:.3f}", f"{w['Fy_N'] / 1e3:.3f}",
                         f"{w['Y_N'] / 1e3:.3f}", f"{w['Q_N'] / 1e3:.3f}", f"{r.Fy_N[i] / 1e3:.3f}",
                         f"{r.Mz_Nm[i] / 1e3:.4f}")
    console.print(sums)
    if np.any(r.count["left"] + r.count["right"] > 2):
        console.print("two-point contact: a wheel touches on more than one patch at some shift")
