"""The Manchester contact benchmark (Shackleton & Iwnicki 2008), case A-2.2, against CONTACT's published
results (Vollebregt; tests/contact/data/mbench_a22_contact.csv, its header cites repository, files and commit):
each patch's contact angle and position on the wheel, the shift at which the flanging wheel's contact moves
to the flange root, and FASTSIM's creep forces per wheel.

Conventions: CONTACT's track y points to the right, so its right wheel is the one running towards its flange
at y > 0 (railhopf's left wheel, y positive to the left); its left wheel's profile coordinate and its right
wheel's contact angle are mirrored against railhopf's; its creepages and forces have the opposite sign of
railhopf's (railhopf/creep.hpp: forces oppose railhopf's creepages), which the creepage check confirms.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

from railhopf.contact.geometry import WheelRailPair
from railhopf.contact.wheelset_forces import WheelsetForceOptions, WheelsetPoses, wheelset_forces

DATA = Path(__file__).parent / "data" / "mbench_a22_contact.csv"
G, NU, MU = 82e9, 0.28, 0.3


def reference() -> dict:
    """CONTACT's patches in railhopf's conventions, per railhopf wheel: arrays over the 21 cases."""
    with DATA.open() as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    out = {}
    for contact_wheel, side, mirror in (("right", "left", 1.0), ("left", "right", -1.0)):
        mine = [r for r in rows if r["wheel"] == contact_wheel]
        assert all(r["patch"] == "1" for r in mine)    # CONTACT finds one patch in every case of
        f = {k: np.array([float(r[k]) for r in mine]) for k in mine[0] if k not in ("wheel",)}
        out[side] = {"y": f["y_mm"] * 1e-3, "yaw": f["yaw_rad"], "omega": -f["vpitch_rad_s"],
                     "u": mirror * f["ycp_w_mm"] * 1e-3, "angle": -mirror * f["deltcp_rad"],
                     "xi_x": -f["cksi"], "xi_y": -f["ceta"], "xi_sp": -f["cphi_1_mm"] * 1e3,
                     "N": f["fn_N"], "Fx": -f["fx_N"], "Fs": -f["fs_N"]}
    return out


REF = reference()


def pair() -> WheelRailPair:
    return WheelRailPair.from_specs("MBench_S1002_v3.prw", "MBench_UIC60_v3.prr", r0=0.46, cant="none")


def solve(rows: np.ndarray, law: str = "fastsim"):
    ref = REF["left"]
    poses = WheelsetPoses(tuple(ref["y"][rows]), tuple(ref["yaw"][rows]), 2.0, 0.0, tuple(ref["omega"][rows]))
    return wheelset_forces(pair(), poses, WheelsetForceOptions(law, "apart", 20e3, MU, G, NU))


def main_patch(r, side: str) -> dict:
    """Per pose, the most loaded of the wheel's patches (CONTACT keeps one)."""
    k = np.nanargmax(r.patches[side]["N_N"], axis=1)
    return {q: v[np.arange(k.size), k] for q, v in r.patches[side].items()}


@pytest.fixture(scope="module")
def every_case():
    return solve(np.arange(REF["left"]["y"].size))


def check_geometry(r, rows: np.ndarray) -> None:
    for side in ("left", "right"):
        ref, ours = REF[side], main_patch(r, side)
        angle_tol = 0.05 * np.abs(ref["angle"][rows]) + 0.001
        # position on the wheel: 5 % of its distance from the tape circle plus CONTACT's lateral element (0.2 mm)
        u_tol = 0.05 * np.abs(ref["u"][rows]) + 0.2e-3
        assert np.all(np.abs(ours["angle_rad"] - ref["angle"][rows]) <= angle_tol), (side, ours["angle_rad"])
        assert np.all(np.abs(ours["u_wheel_m"] - ref["u"][rows]) <= u_tol), (side, ours["u_wheel_m"])


def check_forces(r, rows: np.ndarray) -> None:
    for side in ("left", "right"):
        ref = REF[side]
        mu_n = MU * ref["N"][rows]
        fx = np.nansum(r.patches[side]["Fx_N"], axis=1)
        fs = np.nansum(r.patches[side]["Fs_N"], axis=1)
        assert np.all(np.abs(fx - ref["Fx"][rows]) <= 0.15 * mu_n), (side, fx, ref["Fx"][rows])
        assert np.all(np.abs(fs - ref["Fs"][rows]) <= 0.15 * mu_n), (side, fs, ref["Fs"][rows])


def test_angles_and_positions_every_case_from_1_mm(every_case):
    """Each patch's contact angle within 5 % + 0.001 rad and position within 5 % + 0.2 mm of CONTACT's."""
    rows = np.arange(2, REF["left"]["y"].size)
    check_geometry(_subset(every_case, rows), rows)


def test_fastsim_forces_every_shift(every_case):
    """FASTSIM's total longitudinal and lateral creep force per wheel within 15 % of mu N, 0-10 mm."""
    check_forces(every_case, np.arange(REF["left"]["y"].size))


def test_creepages_match_contacts():
    """The creepages of each patch from the kinematics agree with CONTACT's (sign convention, yaw, pitch)."""
    rows = np.array([2, 10, 14])
    r = solve(rows, "linear")
    for side, s in (("left", 1.0), ("right", -1.0)):
        ours, ref = main_patch(r, side), REF[side]
        assert np.allclose(ours["xi_y"], ref["xi_y"][rows], rtol=0.05, atol=1e-5)   # 1 / cos(delta)
        assert np.allclose(ours["xi_x"], ref["xi_x"][rows], rtol=0.1, atol=1e-5)
        # railhopf's spin takes the contact angle in the track frame (Gao, Li & True), CONTACT's the angle
        # to the rolled axle, delta - s roll: on the non-flanging wheel's tread at 7 mm (delta 6.4 mrad,
        # roll 6.3 mrad) that doubles it
        omega_over_v = REF["left"]["omega"][rows] / 2.0
        axle = -s * omega_over_v * np.sin(ours["angle_rad"] - s * r.roll_rad)
        assert np.allclose(ours["xi_sp_1_m"], -s * omega_over_v * np.sin(ours["angle_rad"]), rtol=1e-9)
        assert np.allclose(axle, ref["xi_sp"][rows], rtol=0.05, atol=2e-3)


def test_flange_root_transition():
    """CONTACT's patch of the flanging wheel lies on the tread at 4.5 mm and on the flange root at 5.0 mm;
    railhopf's most loaded patch moves there within 0.25 mm of that interval."""
    ref = REF["left"]
    assert ref["u"][9] > -20e-3 and ref["u"][10] < -25e-3
    y = np.round(np.arange(4.0, 5.51, 0.05), 6) * 1e-3
    r = wheelset_forces(pair(), WheelsetPoses(tuple(y), (0.0,), 2.0), WheelsetForceOptions("linear", "apart", 20e3,
                                                                                            MU, G, NU))
    u = main_patch(r, "left")["u_wheel_m"]
    moved = y[np.argmax(u < 0.5 * (ref["u"][9] + ref["u"][10]))]
    assert 4.5e-3 - 0.25e-3 <= moved <= 5.0e-3 + 0.25e-3, moved
    assert np.any(r.count["left"] == 2)    # the two patches share the load on the way


def _subset(r, rows):
    """The result r (computed for every case) restricted to ``rows``."""
    from dataclasses import replace

    return replace(r, patches={s: {q: v[rows] for q, v in r.patches[s].items()} for s in r.sides})
