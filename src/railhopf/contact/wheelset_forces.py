"""Wheel-rail forces of a wheelset at given poses, each contact patch on its own (the question of
the Manchester contact benchmark, Shackleton & Iwnicki 2008): the elastic contact problem
(:mod:`railhopf.contact.elastic`) at each lateral shift gives each wheel's patches (position,
angle, rolling radius, normal load, ellipse), and the kernel (``railhopf/wheelset.hpp``, the same
code the models run) computes each patch's creepages and creep forces under a creep law and sums
them on the wheelset.

Each wheel carries half the axle load vertically, its normal and creep forces together (the
benchmark's prescribed vertical force): the elastic solution balances the normal forces alone, and
in flange contact the lateral creep force along the steep contact plane carries a good part of the
load (4.9 of 10 kN at 7 mm on S1002/UIC60). The patches' normal loads are therefore scaled by a
common factor per wheel (their semi-axes by its cube root, as Hertz's do) until the wheel's vertical
force Q is half the axle load (a fixed-point iteration: Q is nearly proportional to the factor).

The contact geometry is that of the un-yawed wheelset (the yaw enters the creepages, not the
contact points: at 24 mrad it moves them by a fraction of a millimetre, ``docs/creep.md``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from railhopf import _core
from railhopf.contact.elastic import PATCH_COLUMNS, ElasticContact, solve_elastic_contact
from railhopf.contact.geometry import WheelRailPair
from railhopf.contact.table import DEFAULT_POISSON_RATIO, DEFAULT_SHEAR_MODULUS
from railhopf.errors import InputError

__all__ = ["WheelsetPoses", "WheelsetForceOptions", "WheelsetForceResult", "wheelset_forces", "PATCH_QUANTITIES"]

#: Quantities of each patch in a result, with units (``WheelsetForceResult.patches``).
PATCH_QUANTITIES = ("u_wheel_m", "position_m", "angle_rad", "radius_m", "N_N", "a_m", "b_m", "xi_x", "xi_y",
                    "xi_sp_1_m", "Fx_N", "Fs_N", "Mz_Nm")
#: Sums per wheel, in the track frame (``WheelsetForceResult.wheels``).
WHEEL_QUANTITIES = ("Fx_N", "Fy_N", "Mz_Nm", "Ny_N", "Nz_N", "Y_N", "Q_N", "wear_N")


@dataclass(frozen=True)
class WheelsetPoses:
    """Poses of the wheelset: lateral shifts ``y_m`` [m] (positive towards the left rail,
    increasing), yaw angles ``yaw_rad`` [rad] (one per shift, or one for all), speed [m/s], yaw rate
    [rad/s] and the rotation speed: ``omega_rad_s`` [rad/s] (one for all shifts or one per shift;
    default: held at speed / r0, r0 the centred rolling radius) or ``free_rotation`` (the quasi-static speed at which the longitudinal
    creep forces exert no moment about the axle)."""

    y_m: tuple[float, ...]
    yaw_rad: tuple[float, ...] = (0.0,)
    speed_m_s: float = 20.0
    yaw_rate_rad_s: float = 0.0
    omega_rad_s: tuple[float, ...] | None = None
    free_rotation: bool = False


@dataclass(frozen=True)
class WheelsetForceOptions:
    """The creep law (``linear``, ``she``, ``fastsim``, ``polach``), the patches (``apart``: each
    wheel's separate contact patches, up to three; ``one``: the equivalent contact, as today's
    contact tables hold it), the axle load [N] (half of it vertically on each wheel), friction
    coefficient [-], shear modulus [Pa] and Poisson ratio [-] of wheel and rail."""

    law: str = "fastsim"
    patches: Literal["apart", "one"] = "apart"
    axle_load_N: float = 20e3
    mu: float = 0.3
    shear_modulus_Pa: float = DEFAULT_SHEAR_MODULUS
    poisson_ratio: float = DEFAULT_POISSON_RATIO


@dataclass(frozen=True)
class WheelsetForceResult:
    """Per pose: ``roll_rad`` [rad], the wheelset's lateral force ``Fy_N`` [N] and yaw moment
    ``Mz_Nm`` [N m]; ``wheels[side][quantity]`` (``WHEEL_QUANTITIES``, track frame, shape (n,));
    ``patches[side][quantity]`` (``PATCH_QUANTITIES``, shape (n, 3), NaN beyond ``count[side]``):
    creep forces in each patch's contact plane (Fx longitudinal, Fs lateral), the force of the rail
    on the wheel (railhopf/creep.hpp signs: forces oppose the creepages)."""

    y_m: np.ndarray
    yaw_rad: np.ndarray
    roll_rad: np.ndarray
    Fy_N: np.ndarray
    Mz_Nm: np.ndarray
    wheels: dict
    patches: dict
    count: dict
    law: str
    patch_mode: str
    mu_N: float
    status: str = "ok"
    sides: tuple[str, str] = field(default=("left", "right"))


def _per_shift(values: tuple[float, ...], n: int, what: str, unit: str) -> np.ndarray:
    v = np.asarray(values, dtype=float).ravel()
    if v.size == 1:
        v = np.full(n, float(v[0]))
    if v.size != n:
        raise InputError(f"{v.size} {what}s for {n} lateral shifts: give one, or one per shift")
    if not np.all(np.isfinite(v)):
        raise InputError(f"{what} {v[~np.isfinite(v)][0]} {unit} is not a number")
    return v


def _check(poses: WheelsetPoses, opts: WheelsetForceOptions) -> tuple[np.ndarray, np.ndarray]:
    y = np.asarray(poses.y_m, dtype=float).ravel()
    if y.size == 0 or not np.all(np.isfinite(y)):
        raise InputError(f"lateral shifts {list(poses.y_m)} must be finite numbers [m]")
    yaw = _per_shift(poses.yaw_rad, y.size, "yaw angle", "rad")
    for name, v, unit in (("speed", poses.speed_m_s, "m/s"), ("axle load", opts.axle_load_N, "N"),
                          ("friction coefficient mu", opts.mu, ""), ("shear modulus", opts.shear_modulus_Pa, "Pa")):
        if not (math.isfinite(v) and v > 0.0):
            raise InputError(f"{name} = {v:g}{' ' + unit if unit else ''} must be positive")
    if opts.patches not in ("apart", "one"):
        raise InputError(f"patches '{opts.patches}' must be apart or one")
    if opts.law not in _core.creep_laws:
        raise InputError(f"unknown creep law '{opts.law}': expected {', '.join(_core.creep_laws)}")
    return y, yaw


def _rows(contact: ElasticContact, side: str, row: int, mode: str) -> np.ndarray:
    """The kernel's (patches, 10) rows of one wheel: its patches apart, or its equivalent contact."""
    if mode == "apart":
        return contact.patch_rows(side, row)
    g, m = getattr(contact.geometry, side), contact.mechanics[side]
    values = {"r": g.radius, "delta": g.angle, "contact": g.position, **m}
    return np.array([[values[q][row] for q in PATCH_COLUMNS]])


def _balanced(rows: dict, wheel_load: float, kernel: dict) -> dict:
    """The kernel's forces with each wheel's patch loads scaled until its vertical force Q is
    ``wheel_load`` [N] (module docstring); ``rows`` is updated to the scaled patches."""
    for _ in range(50):
        out = _core.wheelset_patch_forces(rows["left"], rows["right"], **kernel)
        factors = {s: wheel_load / out[s]["Q_N"] for s in ("left", "right")}
        if all(abs(f - 1.0) < 1e-9 for f in factors.values()):
            return out
        for s, f in factors.items():
            if not (math.isfinite(f) and f > 0.0):
                raise ValueError(f"the {s} wheel's vertical force {out[s]['Q_N']:g} N cannot carry its load")
            rows[s] = rows[s].copy()
            rows[s][:, 3] *= f                  # normal load
            rows[s][:, 4:6] *= f ** (1.0 / 3.0)  # semi-axes (Hertz)
    raise ValueError("the wheels' vertical force balance did not converge")


def wheelset_forces(pair: WheelRailPair, poses: WheelsetPoses,
                    opts: WheelsetForceOptions = WheelsetForceOptions()) -> WheelsetForceResult:
    """Forces of each patch and their sums for the wheelset of ``pair`` at ``poses`` (module docstring).

    Raises
    ------
    InputError
        A shift, yaw, speed, load or material that is not a number or out of range, an unknown law,
        or a pose the elastic contact cannot carry.
    """
    y, yaw = _check(poses, opts)
    youngs = 2.0 * opts.shear_modulus_Pa * (1.0 + opts.poisson_ratio)
    grid = np.unique(np.concatenate([[0.0], y]))          # the centred pose gives r0
    contact = solve_elastic_contact(pair, grid, axle_load=opts.axle_load_N, youngs_modulus=youngs,
                                    poisson_ratio=opts.poisson_ratio)
    centre = int(np.searchsorted(grid, 0.0))
    r0 = 0.5 * (contact.geometry.left.radius[centre] + contact.geometry.right.radius[centre])
    V = poses.speed_m_s
    n = y.size
    spin = np.zeros(n) if poses.omega_rad_s is None else (
        _per_shift(poses.omega_rad_s, n, "rotation speed", "rad/s") - V / r0)
    wheels = {s: {q: np.zeros(n) for q in WHEEL_QUANTITIES} for s in ("left", "right")}
    patches = {s: {q: np.full((n, 3), np.nan) for q in PATCH_QUANTITIES} for s in ("left", "right")}
    count = {s: np.zeros(n, dtype=int) for s in ("left", "right")}
    roll, fy, mz = np.zeros(n), np.zeros(n), np.zeros(n)
    for i in range(n):
        row = int(np.searchsorted(grid, y[i]))
        rows = {s: _rows(contact, s, row, opts.patches) for s in ("left", "right")}
        roll[i] = contact.geometry.roll[row]
        try:
            out = _balanced(rows, 0.5 * opts.axle_load_N, dict(
                roll=roll[i], r0=r0, speed=V, yaw=yaw[i], yaw_rate=poses.yaw_rate_rad_s, spin=spin[i],
                free_rotation=poses.free_rotation, G=opts.shear_modulus_Pa, mu=opts.mu, law=opts.law))
        except ValueError as exc:
            raise InputError(f"at y = {y[i] * 1e3:g} mm: {exc}") from None
        fy[i], mz[i] = out["Fy_N"], out["Mz_Nm"]
        for s in ("left", "right"):
            for q in WHEEL_QUANTITIES:
                wheels[s][q][i] = out[s][q]
            count[s][i] = len(out[s]["patches"])
            u_wheel = (contact.patch_contact[s]["u_wheel"][row] if opts.patches == "apart"
                       else [getattr(contact.geometry, s).u_wheel[row]])
            for k, p in enumerate(out[s]["patches"]):
                values = {"u_wheel_m": u_wheel[k], "position_m": p["position_m"], "angle_rad": p["angle_rad"],
                          "radius_m": p["radius_m"], "N_N": p["N_N"], "a_m": rows[s][k, 4], "b_m": rows[s][k, 5],
                          "xi_x": p["xi_x"], "xi_y": p["xi_y"], "xi_sp_1_m": p["xi_sp_1_m"], "Fx_N": p["Fx_N"],
                          "Fs_N": p["Fs_N"], "Mz_Nm": p["Mz_Nm"]}
                for q, v in values.items():
                    patches[s][q][i, k] = v
    return WheelsetForceResult(y, yaw, roll, fy, mz, wheels, patches, count, opts.law, opts.patches,
                               opts.mu * 0.5 * opts.axle_load_N)
