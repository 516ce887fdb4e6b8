"""Links with one degree of freedom (axle-box rotary arms; docs/vehicles.md, "Links"): the loader's
errors (unknown parent, pivot, axis), and the equations against independent references: the arm on a
held parent with a spring (closed form), the arm on a frame free in bounce (the two-coordinate
Lagrange equations written out here), the kinetic energy of the kernel's mass matrix against the
bodies' velocities, and an arm made rigid against the frame with the arm's mass lumped into it
(parallel axis theorem)."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg

from railhopf import Problem, _core
from railhopf.analysis.vehicle_check import vehicle_check
from railhopf.errors import InputError
from railhopf.models.vehicle import load_description

M_FRAME, M_ARM = 2000.0, 150.0  # [kg]
I_ARM = 12.0                    # arm pitch inertia about its centre of gravity [kg m^2]
PIVOT = (1.0, 1.0, 0.5)         # the pivot on the frame [m]
L_CG, L_TIP = 0.4, 0.55         # the arm's centre of gravity and its spring behind the pivot [m]
K_FRAME, K_TIP = 2.0e6, 1.0e6   # the frame's vertical spring, the arm's tip spring [N/m]

WHEEL_RAIL = """\
name = "arm"
contact = "cone:0.2"
[wheel_rail]
G = { value = 8.0e10, unit = "Pa" }
mu = { value = 0.3, unit = "1" }
creep = { value = "she", unit = "1" }
spin = { value = 0, unit = "1" }
"""

WHEELSET = """
[[wheelset]]
name = "w1"
mass = { value = 1500.0, unit = "kg" }
inertia = { value = [800.0, 100.0, 800.0], unit = "kg m^2" }
cg = { value = [0.0, 0.0, 0.46], unit = "m" }
radius = { value = 0.46, unit = "m" }
half_gauge = { value = 0.75, unit = "m" }
free = []
"""


def _link(parent: str = "frame", pivot: str = "pivot", axis: str = "y") -> str:
    """The arm: a link pivoting on ``parent`` at PIVOT, its centre of gravity L_CG and its tip L_TIP ahead."""
    x, y, z = PIVOT
    return f"""
[[link]]
name = "arm1"
parent = "{parent}"
pivot = "{pivot}"
axis = "{axis}"
mass = {{ value = {M_ARM}, unit = "kg" }}
inertia = {{ value = [5.0, {I_ARM}, 10.0], unit = "kg m^2" }}
cg = {{ value = [{x + L_CG}, {y}, {z}], unit = "m" }}
[link.points]
tip = {{ value = [{x + L_TIP}, {y}, {z}], unit = "m" }}
"""


def _arm(frame_free: str = "[]", axis: str = "y", parent: str = "frame", pivot: str = "pivot") -> str:
    """A frame (held, or free in ``frame_free``) on a vertical spring to the track, an arm pivoting on it
    about ``axis``, its centre of gravity L_CG and a vertical spring to the track L_TIP ahead of the pivot."""
    x, y, z = PIVOT
    return WHEEL_RAIL + f"""
[[body]]
name = "frame"
mass = {{ value = {M_FRAME}, unit = "kg" }}
inertia = {{ value = [1000.0, 800.0, 1500.0], unit = "kg m^2" }}
cg = {{ value = [0.0, 0.0, 0.6], unit = "m" }}
free = {frame_free}
[body.points]
pivot = {{ value = [{x}, {y}, {z}], unit = "m" }}

""" + _link(parent, pivot, axis) + WHEELSET + f"""
[[element]]
name = "frame_spring"
kind = "spring-damper"
a = "frame"
b = "track"
kz = {{ value = {K_FRAME}, unit = "N/m" }}

[[element]]
name = "tip_spring"
kind = "spring-damper"
a = "arm1.tip"
b = "track"
kz = {{ value = {K_TIP}, unit = "N/m" }}
"""


def _write(tmp_path: Path, text: str, name: str = "arm.toml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def _frequencies_hz(problem: Problem, V: float = 5.0) -> np.ndarray:
    """The undamped natural frequencies [Hz] from the eigenvalues of the kernel's Jacobian."""
    core = problem.core()
    lam = np.linalg.eigvals(_core.jacobian(core, V, np.zeros(core.n_states)))
    return np.sort(np.abs(lam.imag[lam.imag > 1e-6])) / (2 * np.pi)


def test_an_arm_on_a_held_frame_swings_at_the_closed_form_frequency(tmp_path):
    """One coordinate: w^2 = K_TIP L_TIP^2 / (I_ARM + M_ARM L_CG^2) (the arm about its pivot; the small-angle
    model has no gravity stiffness)."""
    p = Problem.of(str(_write(tmp_path, _arm())))
    assert p.plugin.coordinates == ("theta_arm1",)
    closed = np.sqrt(K_TIP * L_TIP**2 / (I_ARM + M_ARM * L_CG**2)) / (2 * np.pi)
    assert _frequencies_hz(p) == pytest.approx([closed], rel=1e-6)
    check = vehicle_check(p)  # the arm alone on its elements (its parent held)
    assert check.body_modes["arm1"][0].frequency_hz == pytest.approx(closed, rel=1e-6)


def test_an_arm_on_a_bouncing_frame_against_its_lagrange_equations(tmp_path):
    """Frame bounce z and arm pitch b: the arm's centre of gravity moves by z - L_CG b, its tip by z - L_TIP b;
    T = (M_FRAME z'^2 + M_ARM (z' - L_CG b')^2 + I_ARM b'^2) / 2, U = (K_FRAME z^2 + K_TIP (z - L_TIP b)^2) / 2."""
    p = Problem.of(str(_write(tmp_path, _arm('["z"]'))))
    assert p.plugin.coordinates == ("z_frame", "theta_arm1")
    M = np.array([[M_FRAME + M_ARM, -M_ARM * L_CG], [-M_ARM * L_CG, I_ARM + M_ARM * L_CG**2]])
    K = np.array([[K_FRAME + K_TIP, -K_TIP * L_TIP], [-K_TIP * L_TIP, K_TIP * L_TIP**2]])
    closed = np.sqrt(scipy.linalg.eigh(K, M, eigvals_only=True)) / (2 * np.pi)
    np.testing.assert_allclose(_frequencies_hz(p), np.sort(closed), rtol=1e-6)


def test_the_mass_matrix_is_symmetric_and_gives_the_kinetic_energy_of_the_bodies(tmp_path):
    """Frame free in all six coordinates, the arm rotating about x: 1/2 q'^T M q' equals the bodies' kinetic
    energy from their velocities, v_arm = v_pivot + w_arm x (c_arm - pivot), w_arm = w_frame + b' e_x."""
    path = _write(tmp_path, _arm('["x", "y", "z", "roll", "pitch", "yaw"]', axis="x"))
    p = Problem.of(str(path))
    core = p.core()
    M = np.asarray(core.mass_matrix())
    np.testing.assert_allclose(M, M.T, rtol=0, atol=1e-12 * np.abs(M).max())
    d = p.plugin.vehicle
    frame, arm = d.body("frame"), d.body("arm1")
    columns = [0, 1, 2, 3, 4, 5, 6 + 3]  # the frame's six, the arm's rotation about x
    Mq = M[np.ix_(columns, columns)]
    assert np.all(np.linalg.eigvalsh(Mq) > 0)
    I_frame = np.diag([1000.0, 800.0, 1500.0])
    I_arm = np.diag([5.0, I_ARM, 10.0])
    rng = np.random.default_rng(5)
    for _ in range(5):
        q = rng.normal(size=7)
        v, w, b = q[:3], q[3:6], q[6]
        pivot = frame.points[arm.pivot]
        v_pivot = v + np.cross(w, np.subtract(pivot, frame.cg))
        w_arm = w + b * np.array([1.0, 0.0, 0.0])
        v_arm = v_pivot + np.cross(w_arm, np.subtract(arm.cg, pivot))
        T = 0.5 * (M_FRAME * v @ v + w @ I_frame @ w + M_ARM * v_arm @ v_arm + w_arm @ I_arm @ w_arm)
        assert 0.5 * q @ Mq @ q == pytest.approx(T, rel=1e-12)


RIGID = 1.0e12  # [N/m]: the arm tied to the frame


def _frame_on_corners(arm: bool) -> str:
    """A frame free in six coordinates on springs at four corners; with ``arm``, an arm pivoting on it tied to
    it at its tip by a stiff spring, else the arm's mass and inertia lumped into the frame."""
    x, y, z = PIVOT
    cg_arm = np.array([x + L_CG, y, z])
    cg_frame = np.array([0.0, 0.0, 0.6])
    if arm:
        mass, cg, inertia = M_FRAME, cg_frame, np.diag([1000.0, 800.0, 1500.0])
    else:  # the parallel axis theorem about the common centre of gravity
        mass = M_FRAME + M_ARM
        cg = (M_FRAME * cg_frame + M_ARM * cg_arm) / mass
        inertia = np.diag([1000.0, 800.0, 1500.0]) + np.diag([5.0, I_ARM, 10.0])
        for m, c in ((M_FRAME, cg_frame), (M_ARM, cg_arm)):
            r = c - cg
            inertia = inertia + m * (r @ r * np.eye(3) - np.outer(r, r))
    corners = "\n".join(f'c{i} = {{ value = [{sx}, {sy}, 0.3], unit = "m" }}'
                        for i, (sx, sy) in enumerate(((1.2, 0.9), (1.2, -0.9), (-1.2, 0.9), (-1.2, -0.9))))
    rows = ", ".join("[" + ", ".join(repr(float(v)) for v in row) + "]" for row in inertia)
    text = WHEEL_RAIL + f"""
[[body]]
name = "frame"
mass = {{ value = {float(mass)!r}, unit = "kg" }}
inertia = {{ value = [{rows}], unit = "kg m^2" }}
cg = {{ value = [{float(cg[0])!r}, {float(cg[1])!r}, {float(cg[2])!r}], unit = "m" }}
free = ["x", "y", "z", "roll", "pitch", "yaw"]
[body.points]
{corners}
pivot = {{ value = [{x}, {y}, {z}], unit = "m" }}
tie = {{ value = [{x + L_TIP}, {y}, {z}], unit = "m" }}
"""
    if arm:
        text += f"""
""" + _link() + f"""
[[element]]
name = "tie"
kind = "spring-damper"
a = "arm1.tip"
b = "frame.tie"
kz = {{ value = {RIGID}, unit = "N/m" }}
"""
    text += WHEELSET + """
[groups.corner]
kind = "spring-damper"
kx = { value = 1.0e6, unit = "N/m" }
ky = { value = 0.7e6, unit = "N/m" }
kz = { value = 1.5e6, unit = "N/m" }
"""
    for i in range(4):
        text += f'\n[[element]]\nname = "corner{i}"\ngroup = "corner"\na = "frame.c{i}"\nb = "track"\n'
    return text


def test_an_arm_made_rigid_is_the_frame_with_the_arm_lumped_into_it(tmp_path):
    """The six frame modes with the arm tied by 1e12 N/m equal those of the lumped rigid body within 1e-5
    (the tie's compliance, (f / f_tie)^2: the frame modes below 20 Hz, the arm on the tie near 15 kHz)."""
    with_arm = Problem.of(str(_write(tmp_path, _frame_on_corners(True), "with_arm.toml")))
    lumped = Problem.of(str(_write(tmp_path, _frame_on_corners(False), "lumped.toml")))
    f_arm = _frequencies_hz(with_arm)
    f_lumped = _frequencies_hz(lumped)
    assert len(f_arm) == 7 and len(f_lumped) == 6
    np.testing.assert_allclose(f_arm[:6], f_lumped, rtol=1e-5)
    assert f_arm[6] > 100 * f_lumped[-1]  # the arm against the tie
    check = vehicle_check(with_arm)  # the rest modes of the check (its own stiffness and the kernel's mass matrix)
    np.testing.assert_allclose(sorted(m.frequency_hz for m in check.modes)[:6], f_lumped, rtol=1e-5)
    assert check.wheel_loads_n.shape == (1, 2)


BAD = [  # what is changed, into what, the key, the message the error names
    ('parent = "frame"', 'parent = "frmae"', "parent", "'frmae' names no body a link can pivot on"),
    ('parent = "frame"', 'parent = "w1"', "parent", "'w1' names no body a link can pivot on"),
    ('pivot = "pivot"', 'pivot = "pivto"', "pivot", "'pivto' is no point of body 'frame'"),
    ('axis = "y"', 'axis = "pitch"', "axis", "'pitch' must be x, y or z"),
]


@pytest.mark.parametrize("old,new,key,why", BAD, ids=[b[0].split()[0] + "-" + b[1].split('"')[1] for b in BAD])
def test_a_bad_link_is_one_line_naming_file_line_and_key(tmp_path, old, new, key, why):
    text = _arm().replace(old, new, 1)
    path = _write(tmp_path, text)
    with pytest.raises(InputError) as err:
        load_description(path)
    message = str(err.value)
    match = re.match(rf"^{re.escape(str(path))}:(\d+): {key}: {re.escape(why)}", message)
    assert match and "\n" not in message, message
    assert text.splitlines()[int(match.group(1)) - 1].strip() == new


def test_a_point_coordinate_set_as_a_parameter_equals_editing_the_file(tmp_path):
    """--set arm1.tip.x=... (and a frame point) gives the model of the file with the points moved: the same
    right-hand side and frequencies; the points' coordinates are parameters [m]."""
    text = _arm('["z"]')
    moved = text.replace(f"tip = {{ value = [{PIVOT[0] + L_TIP}, ", f"tip = {{ value = [{PIVOT[0] + 0.8}, ")
    moved = moved.replace(f"pivot = {{ value = [{PIVOT[0]}, ", "pivot = { value = [1.1, ")
    assert moved.count("1.8, ") == 1 and moved.count("[1.1, ") == 1
    edited = Problem.of(str(_write(tmp_path, moved, "edited.toml")))
    base = Problem.of(str(_write(tmp_path, text)))
    par = {p.name: p for p in base.plugin.parameters}
    assert par["arm1.tip.x"].unit == "m" and base.values["arm1.tip.x"] == PIVOT[0] + L_TIP
    set_ = base.with_values({"arm1.tip.x": PIVOT[0] + 0.8, "frame.pivot.x": 1.1})
    rng = np.random.default_rng(3)
    for _ in range(5):
        x = rng.normal(scale=1e-3, size=set_.core().n_states)
        np.testing.assert_allclose(set_.core().rhs(0.0, x, 7.0), edited.core().rhs(0.0, x, 7.0), rtol=1e-14,
                                   atol=1e-14)
    assert not np.allclose(base.core().rhs(0.0, x, 7.0), edited.core().rhs(0.0, x, 7.0))
    np.testing.assert_allclose(_frequencies_hz(set_), _frequencies_hz(edited), rtol=1e-12)


def test_yaw_dampers_moved_by_set_equal_the_description_with_them_moved():
    """car17-vehicle1 with its eight yaw-damper points set 0.3 m outwards (``--set car.d1l.y=1.65`` ...) is
    car17-vehicle1-arb (the file with them moved) without its anti-roll bars."""
    moved = {f"{p}.y": s * 1.65 for p, s in (("car.d1l", 1), ("car.d2l", 1), ("car.d1r", -1), ("car.d2r", -1),
                                             ("frame1.dl", 1), ("frame2.dl", 1), ("frame1.dr", -1), ("frame2.dr", -1))}
    set_ = Problem.of("car17-vehicle1").with_values(moved)
    edited = Problem.of("car17-vehicle1-arb").with_values({"anti_roll_bar.k": 0.0})
    rng = np.random.default_rng(11)
    for _ in range(5):
        x = rng.normal(scale=1e-3, size=set_.core().n_states)
        np.testing.assert_allclose(set_.core().rhs(0.0, x, 80.0), edited.core().rhs(0.0, x, 80.0), rtol=1e-12,
                                   atol=1e-9)
