"""Wheelsets with vertical and roll freedom in the vehicle assembler (docs/vehicles.md, "Wheelsets with
vertical and roll freedom"): each wheel on Hertz's normal contact from its contact table's patch, the
moving track optional. Checked against closed forms (Hertz's approach by railhopf's Python contact code,
the bounce and roll frequencies of the wheelset on its springs, the chain of wheelset, rail and sleeper),
the static weight share, the linear random-vibration integral, and the bad-input cases."""

from __future__ import annotations

import math

import numpy as np
import pytest

from railhopf import Problem, _core
from railhopf.analysis import vehicle_check
from railhopf.contact.hertz import hertz_approach
from railhopf.contact.spec import contact_source
from railhopf.errors import InputError

G = 9.81
TABLE = "S1002_60E1_1in40_g1435_fb1360_r043"
# One car17 VEHICLE 1 wheelset with its carried share (a quarter of the body and half a frame, bouncing
# only) on the CRH380A primary springs, as the hand-written wheelset-vertical's set "jenkins1974".
MC, MW, IWX, KPZ, CPZ, DP = 10530.0, 1751.8, 631.0, 1.176e6, 20.0e3, 1.0
E, NU = 2.1e11, 0.27
TRACK = {"mr": 60.0, "ms": 185.0, "kpad": 1.5e9, "cpad": 40.0e3, "kbal": 1.6666666666666666e8, "cbal": 67901.23456790124}


def description(tmp_path, track_model="rigid", free='["z", "roll"]', extra="", track=None, track_table=None):
    """The one-wheelset description: carried mass (z only) on two primary springs on the wheelset; its
    [track] table (Jenkins et al. 1974's equivalents, as wheelset-vertical's) on the moving track."""
    track = {**TRACK, **(track or {})}
    units = {"mr": "kg", "ms": "kg", "kpad": "N/m", "cpad": "N s/m", "kbal": "N/m", "cbal": "N s/m"}
    rows = "\n".join(f'{k} = {{ value = {v!r}, unit = "{units[k]}" }}' for k, v in track.items())
    track_table = "[track]\n" + rows if (track_model == "moving" if track_table is None else track_table) else ""
    text = f'''name = "carried-wheelset"
description = "one wheelset with its carried mass on Hertz normal contact"
contact = "{TABLE}"
track_model = "{track_model}"

[wheel_rail]
G = {{ value = 82677000000.0, unit = "Pa" }}
mu = {{ value = 0.3, unit = "1" }}
creep = {{ value = "she", unit = "1" }}
spin = {{ value = 0.0, unit = "1" }}
gyroscopic = false
E = {{ value = {E!r}, unit = "Pa" }}
nu = {{ value = {NU!r}, unit = "1" }}
load_limit = {{ value = 10.0, unit = "1" }}
{extra}
{track_table}

[[body]]
name = "carried"
mass = {{ value = {MC!r}, unit = "kg" }}
inertia = {{ value = [1000.0, 1000.0, 1000.0], unit = "kg m^2" }}
cg = {{ value = [0.0, 0.0, 1.0], unit = "m" }}
free = ["z"]
[body.points]
left = {{ value = [0.0, {DP!r}, 0.43], unit = "m" }}
right = {{ value = [0.0, {-DP!r}, 0.43], unit = "m" }}

[[wheelset]]
name = "w1"
mass = {{ value = {MW!r}, unit = "kg" }}
inertia = {{ value = [{IWX!r}, 70.0, 631.0], unit = "kg m^2" }}
cg = {{ value = [0.0, 0.0, 0.43], unit = "m" }}
free = {free}
radius = {{ value = 0.43, unit = "m" }}
half_gauge = {{ value = 0.75, unit = "m" }}
[wheelset.points]
left = {{ value = [0.0, {DP!r}, 0.43], unit = "m" }}
right = {{ value = [0.0, {-DP!r}, 0.43], unit = "m" }}

[groups.primary]
kind = "spring-damper"
kz = {{ value = {KPZ!r}, unit = "N/m" }}
cz = {{ value = {CPZ!r}, unit = "N s/m" }}

[[element]]
name = "primary_l"
group = "primary"
a = "w1.left"
b = "carried.left"

[[element]]
name = "primary_r"
group = "primary"
a = "w1.right"
b = "carried.right"
'''
    path = tmp_path / f"carried-{track_model}.toml"
    path.write_text(text)
    return path


def hertz_springs():
    """Per wheel at y = 0: the static load N0 = Q0 / cos(delta) [N], Hertz's approach d0 [m] of the table's
    patch carried to N0 (semi-axes as N^(1/3)), the linearised stiffness 3 N0 / (2 d0) [N/m], the contact
    angle, position and radius."""
    c = contact_source(TABLE).at(0.0)
    angle = c["delta_left_rad"]
    Q0 = (MC + MW) * G / 2
    N0 = Q0 / math.cos(angle)
    s = (N0 / c["normal_left_N"]) ** (1 / 3)
    d0 = float(hertz_approach(c["a_left_m"] * s, c["b_left_m"] * s, N0, E, NU))
    return N0, d0, 1.5 * N0 / d0, angle, c["contact_left_m"], c["r_left_m"]


@pytest.mark.parametrize("track_model", ["rigid", "moving"])
def test_static_wheel_loads_and_penetrations(tmp_path, track_model):
    problem = Problem.of(str(description(tmp_path, track_model)))
    check = vehicle_check(problem)
    share = (MC + MW) * G / 2
    assert check.wheel_loads_n[0] == pytest.approx([share, share], rel=1e-9)
    N0, d0, *_ = hertz_springs()
    assert check.penetrations_m[0] == pytest.approx([d0, d0], rel=1e-9)
    assert 40e-6 < d0 < 150e-6
    # At rest (the states are measured from the static equilibrium) each wheel carries its share: the
    # kernel's wheel loads at a slow roll, whose creep forces are negligible (spin creep aside: 1e-3).
    core = problem.core()
    x = np.zeros(core.n_states)
    out = dict(zip(core.output_names, np.asarray(core.outputs(np.zeros(1), x[None, :], 1.0))[0]))
    assert out["Q1L_N"] == pytest.approx(share, rel=2e-3) and out["d1L_m"] == pytest.approx(d0, rel=1e-12)


def test_bounce_and_roll_frequencies_on_the_rigid_track_equal_the_closed_forms(tmp_path):
    """Bounce: the chain carried mass / 2 - Kpz - Mw / 2 - Hertz cos^2(delta); roll: the wheelset on the
    primary springs' 2 Kpz dp^2 and the Hertz springs at the arm p cos(delta) + r sin(delta) of their normals."""
    from test_wheelset_vertical import chain_frequencies

    core = Problem.of(str(description(tmp_path))).core()
    _, _, k, delta, p, r = hertz_springs()
    bounce = chain_frequencies([MC / 2, MW / 2], [KPZ, k * math.cos(delta) ** 2])
    roll = math.sqrt((2 * KPZ * DP**2 + 2 * k * (p * math.cos(delta) - r * math.sin(delta)) ** 2) / IWX) / (2 * math.pi)
    hz = np.abs(np.asarray(_core.eigen(core, 50.0).values)) / (2 * np.pi)  # |lambda|: the undamped frequency
    for f in (*bounce, roll):
        assert np.min(np.abs(hz - f)) < 0.01 * f, (f, np.sort(hz))


def test_bounce_on_the_moving_track_equals_the_chain(tmp_path):
    from test_wheelset_vertical import chain_frequencies

    core = Problem.of(str(description(tmp_path, "moving"))).core()
    _, _, k, delta, *_ = hertz_springs()
    t = TRACK
    f = chain_frequencies([MC / 2, MW / 2, t["mr"], t["ms"]], [KPZ, k * math.cos(delta) ** 2, t["kpad"], t["kbal"]])
    hz = np.abs(np.asarray(_core.eigen(core, 30.0).values.imag)) / (2 * np.pi)
    assert 40 < f[1] < 120  # the P2 mode: wheelset, rail and sleeper on the ballast
    for fk in f:
        assert np.min(np.abs(hz - fk)) < 0.02 * fk, (fk, np.sort(hz))


def test_penetration_beyond_the_laws_range_is_one_line(tmp_path):
    core = Problem.of(str(description(tmp_path))).core()
    names = list(Problem.of(str(description(tmp_path))).plugin.states)
    x = np.zeros(core.n_states)
    x[names.index("z_w1")] = -2e-3  # pressed 2 mm into the rails: far beyond 10 static loads
    with pytest.raises(_core.ModelDomainError, match=r"^wheelset w1: left wheel: penetration 2\.\d+ mm .* beyond the "
                       r"normal-contact law's range \(up to 10 times the static wheel load"):
        core.rhs(0.0, x, 50.0)


def test_a_lifted_wheel_has_no_load_and_no_creep_force(tmp_path):
    problem = Problem.of(str(description(tmp_path)))
    core, names = problem.core(), list(problem.plugin.states)
    x = np.zeros(core.n_states)
    x[names.index("z_w1")], x[names.index("phi_w1")] = 50e-6, 1e-4  # 50 um up, the left wheel 75 um more: off
    out = dict(zip(core.output_names, np.asarray(core.outputs(np.zeros(1), x[None, :], 50.0))[0]))
    _, d0, *_ = hertz_springs()
    assert out["d1L_m"] < 0 and out["Q1L_N"] == 0.0 and out["Y1L_N"] == 0.0
    # The right wheel pressed in by d0 + 25 um: Hertz's N0 ((d0 + 25 um) / d0)^(3/2) (creep forces aside).
    share = (MC + MW) * G / 2
    assert out["Q1R_N"] == pytest.approx(share * ((out["d1R_m"]) / d0) ** 1.5, rel=5e-3)
    assert out["d1R_m"] == pytest.approx(d0 + 25e-6, rel=2e-2)


def test_a_track_parameter_out_of_range_is_one_line(tmp_path):
    path = description(tmp_path, "moving", track={"kbal": -1e8})
    with pytest.raises(InputError, match=r"carried-moving\.toml:\d+: kbal: -1e\+08 N/m must be positive"):
        Problem.of(str(path)).core()


def test_z_without_roll_is_one_line(tmp_path):
    with pytest.raises(InputError, match=r":\d+: free: a wheelset's 'z' and 'roll' are free together"):
        Problem.of(str(description(tmp_path, free='["z"]'))).core()


def test_an_unknown_track_model_is_one_line(tmp_path):
    path = description(tmp_path)
    path.write_text(path.read_text().replace('track_model = "rigid"', 'track_model = "elastic"'))
    with pytest.raises(InputError, match=r":\d+: track_model: 'elastic' must be 'rigid' or 'moving'"):
        Problem.of(str(path)).core()


@pytest.mark.slow  # 4.5 s: 12.5 s of track at 80 m/s
def test_wheel_load_rms_on_the_german_high_track_equals_the_linear_integral(tmp_path):
    """On the moving track: the simulated wheel-load standard deviation over the German high track's
    level at 80 m/s against the integral of |H|^2 S over the band, H from the kernel's Jacobian and input
    matrices and the wheel load's row d Q / dx (linear_response_rms), within 5 %."""
    from railhopf.analysis import linear_response_rms
    from railhopf.track import COMPONENTS, synthesize

    problem, speed, length = Problem.of(str(description(tmp_path, "moving"))), 80.0, 500.0
    cf = linear_response_rms(problem, speed=speed, spectrum="german-high", wavelengths=(1.0, 100.0), output="Q1L_N",
                             component="level")["rms"]
    m = problem.core()
    tr = synthesize("german-high", length, seed=3)
    level = tr.level[:-1]
    # Periodic: the second pass is the steady response; shifted to start at the vehicle's rest level (a
    # constant level moves nothing but the rest position).
    twice = np.concatenate([level, level, level[:1]]) - level[0]
    m.set_track(_core.TrackInput(0.0, tr.uniform_step(), *[twice if c == "level" else 0 * twice for c in COMPONENTS]))
    T = 2 * length / speed
    times = np.linspace(T - length / speed, T, 40001)
    sol = _core.integrate(m, speed, 0.0, np.zeros(m.n_states), T,
                          solver=_core.Solver(rtol=1e-8, atol=1e-12), save_at=_core.SaveAt(t=times))
    assert sol.status == "success", sol.message
    q = np.asarray(m.outputs(sol.t, sol.x, speed))[:, list(m.output_names).index("Q1L_N")]
    share = (MC + MW) * G / 2
    assert 0.3 * share < cf < 0.6 * share
    assert float(np.std(q[:-1])) == pytest.approx(cf, rel=0.05)


def test_liftoff_watch_finds_each_loss_of_contact_across_pieces():
    from railhopf.analysis.simulate import LiftOffWatch

    t = np.linspace(0.0, 2.0, 2001)
    d = np.cos(2 * np.pi * t) * 1e-5  # off on (0.25, 0.75) and (1.25, 1.75) s
    watch = LiftOffWatch(speed_m_s=40.0, limit_s=0.4)
    for piece in np.array_split(np.arange(t.size), 7):  # pieces that cut through the intervals
        watch.add(t[piece], {"d1L_m": d[piece], "Q1L_N": d[piece]})
    assert watch.count == 2
    wheel, start, duration, position = watch.risk
    assert wheel == "1L" and start == pytest.approx(0.25, abs=1e-6) and duration == pytest.approx(0.5, abs=1e-6)
    assert position == pytest.approx(40.0 * 0.25, abs=1e-4)
    assert LiftOffWatch(40.0, limit_s=0.6).risk is None


def test_a_long_lift_off_in_simulate_is_a_derailment_risk_with_time_and_position(tmp_path):
    """The wheelset dropped from 0.5 mm above its rest: in the air for sqrt(2 h / a), a = 2 Q0 / Mw (the
    preloads; the primary springs' change aside), 3.8 ms; a limit of 2 ms makes it a risk, exit 4."""
    from click.testing import CliRunner

    from railhopf.cli import main

    path = description(tmp_path)
    r = CliRunner().invoke(main, ["simulate", "--model", str(path), "--speed", "50", "--t-end", "0.05", "--init",
                                  "z_w1=0.0005", "--liftoff-limit", "0.002", "--json"])
    assert r.exit_code == 4, r.output
    line = r.stderr.strip().splitlines()[-1]
    assert line.startswith("derailment risk: wheel 1L lifted off for more than 2 ms (") and "from t = 0 s, 0 m" in line
    air = float(line.split("(")[1].split(" ms")[0]) * 1e-3
    assert air == pytest.approx(math.sqrt(2 * 0.0005 / (2 * (MC + MW) * G / 2 / MW)), rel=0.1)
    r = CliRunner().invoke(main, ["simulate", "--model", str(path), "--speed", "50", "--t-end", "0.05", "--init",
                                  "z_w1=0.0005", "--liftoff-limit", "0.02", "--json"])
    assert r.exit_code == 0, r.output


def test_dytsi_cooperrider_vertical_has_dytsis_normal_force_law():
    """DYTSI's N = N0 (1 + dq / q0)^(3/2) (WheelSetComponent.cpp:1077) with q0 the RSGEO table's static
    penetration at y = 0: the wheelset pressed 10 um down adds dq = 10 um cos(delta) on both wheels."""
    from railhopf.models.vehicle import shipped_descriptions

    path = next(p for p in shipped_descriptions() if p.stem == "dytsi-cooperrider-vertical")
    problem = Problem.of(str(path))
    check = vehicle_check(problem)
    q0 = problem.values["static_approach"]
    assert q0 == pytest.approx(7.01077e-05) and check.penetrations_m == pytest.approx(np.full((4, 2), q0), rel=1e-12)
    core, names = problem.core(), list(problem.plugin.states)
    x = np.zeros(core.n_states)
    x[names.index("z_w1")] = -10e-6
    out = dict(zip(core.output_names, np.asarray(core.outputs(np.zeros(1), x[None, :], 1.0))[0]))
    delta = contact_source(problem.plugin.vehicle.contact).at(0.0)["delta_left_rad"]
    N0 = check.wheel_loads_n[0, 0] / math.cos(delta)
    dq = 10e-6 * math.cos(delta)
    assert out["d1L_m"] == pytest.approx(q0 + dq, rel=1e-9)
    assert out["Q1L_N"] == pytest.approx(N0 * (1 + dq / q0) ** 1.5 * math.cos(delta), rel=2e-3)


def test_a_track_table_on_the_rigid_track_and_an_unknown_wheel_rail_key_are_one_line(tmp_path):
    """Neither is silently ignored: a [track] table under track_model = "rigid" (e.g. track_model written
    inside [wheel_rail]), a misspelt key of [wheel_rail]."""
    with pytest.raises(InputError, match=r":\d+: track: a \[track\] table needs track_model = 'moving'"):
        Problem.of(str(description(tmp_path, "rigid", track_table=True))).core()
    path = description(tmp_path, "moving", extra='track_model = "moving"')
    with pytest.raises(InputError, match=r":\d+: track_model: unknown key \(one of "):
        Problem.of(str(path)).core()
