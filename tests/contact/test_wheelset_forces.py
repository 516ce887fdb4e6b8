"""`railhopf wheelset-forces` and railhopf.contact.wheelset_forces: each patch's forces and their sums."""

from __future__ import annotations

import json

import numpy as np
import pytest
from click.testing import CliRunner

from railhopf.cli import main
from railhopf.contact.geometry import WheelRailPair
from railhopf.contact.hertz import kalker_coefficients
from railhopf.contact.wheelset_forces import WheelsetForceOptions, WheelsetPoses, wheelset_forces

G, NU = 8.2677e10, 0.28


def run(*args):
    return CliRunner().invoke(main, list(args))


def pair() -> WheelRailPair:
    return WheelRailPair.from_specs("MBench_S1002_v3.prw", "MBench_UIC60_v3.prr", r0=0.46, cant="none")


def test_linear_sums_are_kalkers_forces_of_each_patch():
    """At 4.9 mm the flanging wheel touches on tread and flange root: under Kalker's linear law its
    longitudinal and lateral forces are the sums of -G a b C11 xi_x and -(G a b C22 xi_y + G (ab)^1.5 C23 xi_sp)
    of its two patches, each with its own ellipse and creepages (numpy, Kalker's table)."""
    r = wheelset_forces(pair(), WheelsetPoses((4.9e-3,), (3e-3,), 20.0),
                        WheelsetForceOptions("linear", "apart", 20e3, 0.3, G, NU))
    p = {q: v[0, :r.count["left"][0]] for q, v in r.patches["left"].items()}
    assert p["N_N"].size == 2 and np.all(p["N_N"] > 1e3)
    c11, c22, c23, _ = kalker_coefficients(p["a_m"], p["b_m"], NU)
    ab = p["a_m"] * p["b_m"]
    fx = -G * ab * c11 * p["xi_x"]
    fs = -(G * ab * c22 * p["xi_y"] + G * ab ** 1.5 * c23 * p["xi_sp_1_m"])
    np.testing.assert_allclose(p["Fx_N"], fx, rtol=1e-9)
    np.testing.assert_allclose(p["Fs_N"], fs, rtol=1e-9)
    # each patch's spin from its own angle: the flange root's is twice the tread's
    assert p["xi_sp_1_m"][1] < 1.8 * p["xi_sp_1_m"][0] < 0
    # the wheel's vertical force, normal and creep forces of both patches together, is half the axle load
    assert r.wheels["left"]["Q_N"][0] == pytest.approx(10e3, rel=1e-8)


def test_one_patch_apart_equals_the_equivalent_contact():
    """Where each wheel touches on one patch, keeping patches apart changes nothing."""
    poses = WheelsetPoses((0.0, 2e-3), (0.0, 2e-3), 30.0)
    apart, one = (wheelset_forces(pair(), poses, WheelsetForceOptions("she", mode, 20e3, 0.3, G, NU))
                  for mode in ("apart", "one"))
    assert np.all(apart.count["left"] == 1)
    np.testing.assert_allclose(apart.Fy_N, one.Fy_N, rtol=1e-12)
    np.testing.assert_allclose(apart.Mz_Nm, one.Mz_Nm, rtol=1e-12)
    # centred and not yawed, the wheels are mirror images: no lateral force, no yaw moment on the wheelset
    assert abs(apart.Fy_N[0]) < 1e-6 * 10e3 and abs(apart.Mz_Nm[0]) < 1e-6 * 10e3


def test_command_writes_csv_and_json(tmp_path):
    out = tmp_path / "f.csv"
    result = run("wheelset-forces", "--wheel", "MBench_S1002_v3.prw", "--rail", "MBench_UIC60_v3.prr", "--r0", "0.46",
                 "--cant", "none", "--axle-load", "20000", "--y", "0.001,0.0049", "--yaw", "0.003", "--law", "she", "--out", str(out),
                 "--json")
    assert result.exit_code == 0, result.output
    doc = json.loads(result.output)
    assert doc["patch_mode"] == "apart" and len(doc["patches"]["left"][1]) == 2
    rows = [line for line in out.read_text().splitlines() if not line.startswith("#")]
    assert rows[0].startswith("y_m,yaw_rad,roll_rad,wheel,patch") and len(rows) == 1 + 5
    assert doc["wheels"]["left"]["Q_N"] == pytest.approx([10e3, 10e3])


@pytest.mark.parametrize("args, message", [
    (["--y", "nan"], "lateral shifts [nan] must be finite"),
    (["--y", "0.001,0.002", "--yaw", "0,0,0"], "3 yaw angles for 2 lateral shifts"),
    (["--y", "0.001", "--speed", "-1"], "speed = -1 m/s must be positive"),
    (["--y", "0.001", "--axle-load", "nan"], "axle load = nan N must be positive"),
    (["--y", "0.001", "--omega", "40", "--free-rotation"], "give --omega or --free-rotation, not both"),
    (["--y", "0.001", "--mu", "0"], "friction coefficient mu = 0 must be positive"),
])
def test_bad_input_is_one_line_and_no_file(tmp_path, args, message):
    out = tmp_path / "f.csv"
    result = run("wheelset-forces", *args, "--out", str(out))
    assert result.exit_code != 0
    assert message in result.output and len(result.output.strip().splitlines()) == 1, result.output
    assert not out.exists()
