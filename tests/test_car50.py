"""car50 (docs/models/car50.md): the car17 paper's 50-DOF vehicle as a description. Its degrees of
freedom, and its linear critical speed against car17's with the rotary arms lumped into the frames
(the arms move laterally and in yaw with their frame: car17 with the frames' mass and inertia raised by
the arms', parallel axis theorem, is the independent reference)."""

from __future__ import annotations

import pytest

from railhopf import Problem
from railhopf.analysis.critical import CriticalOptions, critical_speed


def test_car50_has_the_bodies_and_arms_of_the_paper():
    p = Problem.of("car50-vehicle1")
    d = p.plugin.vehicle
    assert len(d.bodies) == 15  # car body, two frames, eight arms, four wheelsets
    arms = [b for b in d.bodies if b.parent]
    assert len(arms) == 8 and all(b.free == ("pitch",) for b in arms)
    # 6 + 2 x 6 + 8 coordinates and the wheelsets in y, z, roll and yaw on their wheels
    assert p.plugin.degrees_of_freedom == 6 + 12 + 8 + 4 * 4
    assert p.values["arm1l.mass"] == 48.2 and p.values["arm1l.Iyy"] == 2.8  # Table 2, VEHICLE 1


def _lumped(pset: str) -> dict[str, float]:
    """car17's frames with their four arms added (each arm's centre of gravity at its axle box)."""
    arm = Problem.of(f"car50-{pset}")
    v, d = arm.values, arm.plugin.vehicle
    out = {}
    for m in (1, 2):
        frame = d.body(f"frame{m}")
        arms = [b for b in d.bodies if b.parent == frame.name]
        mass = v[f"frame{m}.mass"] + sum(v[f"{a.name}.mass"] for a in arms)
        Ixx = v[f"frame{m}.Ixx"] + sum(v[f"{a.name}.Ixx"] + v[f"{a.name}.mass"] * ((a.cg[1] - frame.cg[1]) ** 2 +
                                       (a.cg[2] - frame.cg[2]) ** 2) for a in arms)
        Izz = v[f"frame{m}.Izz"] + sum(v[f"{a.name}.Izz"] + v[f"{a.name}.mass"] * ((a.cg[0] - frame.cg[0]) ** 2 +
                                       (a.cg[1] - frame.cg[1]) ** 2) for a in arms)
        out |= {f"frame{m}.mass": mass, f"frame{m}.Ixx": Ixx, f"frame{m}.Izz": Izz}
    return out


def _held(tmp_path, pset: str) -> Problem:
    """car50 with its wheelsets' z and roll held (car17's wheelsets): the file with their ``free`` edited."""
    from railhopf.models.vehicle import shipped_descriptions

    text = next(p for p in shipped_descriptions() if p.stem == f"car50-{pset}").read_text()
    assert text.count('free = ["y", "z", "roll", "yaw"]') == 4
    path = tmp_path / f"car50-{pset}-held.toml"
    path.write_text(text.replace('free = ["y", "z", "roll", "yaw"]', 'free = ["y", "yaw"]'))
    return Problem.of(str(path))


@pytest.mark.parametrize("pset", ["vehicle1", "vehicle2"])
def test_car50_critical_speed_is_car17s_with_the_arms_lumped_into_the_frames(tmp_path, pset):
    """car50 and car17 with the wheelsets' z and roll held. Measured: vehicle1 345.15 against 345.35 m/s, vehicle2 299.25 against 298.34 m/s (car17: 351.29, 311.20 m/s):
    the arms' mass on the frames lowers it; with nearly massless arms car50 gives 351.13 and 310.45 m/s, the rest
    (0.05 %, 0.24 %) the axle-box nodes' compliance; the vertical, pitch and longitudinal freedom change it by
    less than 1e-8 relative (docs/models/car50.md)."""
    opts = CriticalOptions(100.0, 500.0)
    car50 = critical_speed(_held(tmp_path, pset), opts).critical_speed_m_s
    lumped = critical_speed(Problem.of(f"car17-{pset}").with_values(_lumped(pset)), opts).critical_speed_m_s
    car17 = critical_speed(Problem.of(f"car17-{pset}"), opts).critical_speed_m_s
    assert car50 == pytest.approx(lumped, rel=5e-3)
    assert car50 < car17 * 0.99


@pytest.mark.parametrize("pset", ["vehicle1", "vehicle2"])
def test_car50_rests_on_its_wheels_and_its_arm_swings_at_the_closed_form(pset):
    """Static wheel loads = the weight share (to 1e-9); an arm alone on its node and primary spring, both at
    its axle box L from the pivot: w^2 = (k_node + k_pz) L^2 / (I_zby + M_zb L^2)."""
    import math

    from railhopf.analysis.vehicle_check import vehicle_check

    p = Problem.of(f"car50-{pset}")
    r = vehicle_check(p)
    assert r.status == "ok"
    assert r.weight_share_n == pytest.approx(r.total_mass_kg * 9.81 / 8, rel=1e-9)
    assert abs(r.wheel_loads_n - r.weight_share_n).max() < 1e-9 * r.weight_share_n
    v, d = p.values, p.plugin.vehicle
    arm = d.body("arm1l")
    L = arm.points["box"][0] - d.body("frame1").points[arm.pivot][0]
    closed = math.sqrt((v["axle_box.kz"] + v["primary.kz"]) * L**2 / (v["arm1l.Iyy"] + v["arm1l.mass"] * L**2)) / (2 * math.pi)
    assert r.body_modes["arm1l"][0].frequency_hz == pytest.approx(closed, rel=1e-6)


def test_a_description_declares_its_bogie_mass_as_the_hand_written_car17():
    """EN 14363's m_b: frame and two wheelsets (car17's Mb + 2 Mw), with car50's arms on the frame."""
    assert Problem.of("car17-vehicle1").core().bogie_mass == pytest.approx(Problem.of("car17", "vehicle1").core().bogie_mass,
                                                                            rel=1e-15)
    assert Problem.of("car50-vehicle1").core().bogie_mass == pytest.approx(3120.0 + 4 * 48.2 + 2 * 1751.8, rel=1e-15)


def test_car50_on_a_track_starts_on_its_rails():
    """With a track of constant level 3 mm and cross level 1 mrad, the start state puts each wheelset where its
    rails and the bodies balanced on them: the wheel loads at t = 0 are the static ones (measured within 0.095 %, the
    cross level's change of the contact geometry), not those of a wheel 3 mm into its rail."""
    import numpy as np

    from railhopf import _core

    core = Problem.of("car50-vehicle1").core()
    n = 400
    core.set_track(_core.TrackInput(-100.0, 0.5, np.zeros(n), np.full(n, 3e-3), np.full(n, 1e-3), np.zeros(n)))
    x0 = np.asarray(core.equilibrium(60.0))
    out = dict(zip(core.output_names, np.asarray(core.outputs(np.array([0.0]), x0[None, :], 60.0))[0]))
    r = Problem.of("car50-vehicle1")
    from railhopf.analysis.vehicle_check import vehicle_check

    static = vehicle_check(r).wheel_loads_n
    for k in range(4):
        for side, lr in enumerate("LR"):
            assert out[f"Q{k + 1}{lr}_N"] == pytest.approx(static[k][side], rel=2e-3)
