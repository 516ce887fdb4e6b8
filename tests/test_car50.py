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
    # 6 + 2 x 6 + 8 coordinates; the wheelsets in y and yaw while their z and roll are held
    assert p.plugin.degrees_of_freedom == 6 + 12 + 8 + 4 * 2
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


@pytest.mark.parametrize("pset", ["vehicle1", "vehicle2"])
def test_car50_critical_speed_is_car17s_with_the_arms_lumped_into_the_frames(pset):
    """Measured: vehicle1 345.15 against 345.35 m/s, vehicle2 299.25 against 298.34 m/s (car17: 351.29, 311.20 m/s):
    the arms' mass on the frames lowers it; with nearly massless arms car50 gives 351.13 and 310.45 m/s, the rest
    (0.05 %, 0.24 %) the axle-box nodes' compliance; the vertical, pitch and longitudinal freedom change it by
    less than 1e-8 relative (docs/models/car50.md)."""
    opts = CriticalOptions(100.0, 500.0)
    car50 = critical_speed(Problem.of(f"car50-{pset}"), opts).critical_speed_m_s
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
