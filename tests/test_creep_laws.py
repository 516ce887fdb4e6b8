"""Creep laws (FASTSIM, its table, Polach; the kernel's railhopf/creep/) through the Python API and
`railhopf creep`: Kalker's linear theory at small creepage, an independent implementation of
Polach's formulas, the table against the grid, the `creep` model parameter, and bad input."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from click.testing import CliRunner

from railhopf import _core
from railhopf.cli import main
from railhopf.contact.creep import CreepCurveOptions, PatchInput, creep_curves, creep_patch
from railhopf.errors import InputError

#: The centred tread patch of S1002 on 60E1 (README: a = 4.431 mm, b = 9.423 mm), 55 kN, mu 0.3.
TREAD = PatchInput(55e3, 4.431e-3, 9.423e-3, mu=0.3)


def run(*args: str):
    return CliRunner().invoke(main, list(args))


@pytest.mark.parametrize("direction", ["longitudinal", "lateral"])
def test_every_law_approaches_kalkers_linear_theory(direction):
    """At creepage 1e-6 every law gives Kalker's linear force (G ab C11 xi_x, G ab C22 xi_y) within 2 %
    (measured: SHE, Polach 1e-5; FASTSIM table and grid 0.13 %)."""
    r = creep_curves(TREAD, CreepCurveOptions(direction, creepage_max=1e-6, points=2))
    a, b, (c11, c22, _, _) = r.a_m, r.b_m, r.kalker
    G = TREAD.shear_modulus_Pa
    linear = -G * a * b * (c11 if direction == "longitudinal" else c22) * 1e-6
    forces = r.fx_N if direction == "longitudinal" else r.fy_N
    assert forces["linear"][1] == pytest.approx(linear, rel=1e-12)
    for law in ("she", "fastsim", "fastsim-grid", "polach"):
        assert forces[law][1] == pytest.approx(linear, rel=0.02), law


def _polach_1999(patch, xi_x, xi_y, xi_sp):
    """Polach (1999), VSD 33 suppl., eqs. as printed there (written here from the paper, not from the kernel):
    tangential force F = 2 Q mu / pi (eps / (1 + eps^2) + arctan eps) along (xi_x, xi_yc), spin force
    F_yS = 9/16 a Q mu K_M (1 + 6.3 (1 - exp(-a/b))) psi / s_c."""
    a, b, Q, mu, G = patch.a, patch.b, patch.normal_force, patch.mu, patch.G
    syc = xi_y + xi_sp * a if abs(xi_y + xi_sp * a) > abs(xi_y) else xi_y
    sc = math.hypot(xi_x, syc)
    s = math.hypot(xi_x, xi_y)
    cjj = math.sqrt((patch.c11 * xi_x / s) ** 2 + (patch.c22 * xi_y / s) ** 2) if s > 0 else patch.c22
    eps = G * math.pi * a * b * cjj * sc / (4 * Q * mu)
    F = 2 * Q * mu / math.pi * (eps / (1 + eps**2) + math.atan(eps))
    ks = 1 + 6.3 * (1 - math.exp(-a / b))
    em = 8 / 3 * G * b * math.sqrt(a * b) * patch.c23 * abs(syc) / (ks * Q * mu)
    d = (em**2 - 1) / (em**2 + 1)
    km = em * (d**3 / 3 - d**2 / 2 + 1 / 6) - math.sqrt((1 - d**2) ** 3) / 3
    fys = -9 / 16 * a * Q * mu * km * ks * xi_sp / sc
    return -F * xi_x / sc, -(F * xi_y / sc + fys)


@pytest.mark.parametrize("xi_x, xi_y, xi_sp", [(1e-3, 0.0, 0.0), (0.0, 2e-3, 0.0), (1e-3, -1e-3, 0.2),
                                               (0.0, 0.0, 0.5), (5e-3, 3e-3, -0.8), (0.0, 1e-4, 2.0)])
def test_polach_against_an_independent_implementation(xi_x, xi_y, xi_sp):
    """The kernel's Polach law against the formulas of Polach (1999) written out again in Python: within 5 %
    (they agree to rounding); and at large spin the spin force stays below the saturation mu N."""
    patch = creep_patch(TREAD)
    fx, fy, _ = _core.creep_forces("polach", patch, [xi_x], [xi_y], [xi_sp])[0]
    ex, ey = _polach_1999(patch, xi_x, xi_y, xi_sp)
    assert fx == pytest.approx(ex, rel=0.05, abs=1e-9)
    assert fy == pytest.approx(ey, rel=0.05, abs=1e-9)
    assert math.hypot(fx, fy) <= 1.05 * patch.mu * patch.normal_force


def test_polach_falling_friction_falls_to_A_mu0():
    """Polach (2005): mu = mu0 ((1 - A) exp(-B w) + A), w the slip speed; far into the slip region the force is
    mu(w) N: mu0 N when slow, A mu0 N at w = 0.5 x 200 m/s (dry rail: A = 0.4, B = 0.6 s/m)."""
    r_slow = creep_curves(TREAD, CreepCurveOptions(creepage_max=0.5, points=2, polach=(1.0, 0.4, 0.4, 0.6)))
    r_fast = creep_curves(TREAD, CreepCurveOptions(creepage_max=0.5, points=2, polach=(1.0, 0.4, 0.4, 0.6),
                                                   speed_m_s=200.0))
    assert -r_slow.fx_N["polach"][1] / r_slow.mu_N == pytest.approx(1.0, abs=0.01)
    assert -r_fast.fx_N["polach"][1] / r_fast.mu_N == pytest.approx(0.4, abs=0.01)


@pytest.mark.parametrize("spin", [0.0, 0.1, -0.5, 0.5, -1.0, 2.0, -4.0, 4.0])
@pytest.mark.parametrize("direction", ["longitudinal", "lateral"])
def test_fastsim_table_against_its_grid(direction, spin):
    """The FASTSIM table against the grid FASTSIM (20 x 20, the grid it was built on) along the creep curves of
    the tread patch up to 2 % creepage (several times saturation), both components, from tread spin (the
    centred S1002 tread has 0.076 1/m) to the flange root's 4 1/m: within 1 % of mu N (measured 0.13 % at
    tread spin, 0.9 % at worst, at -1 1/m; the coarser table of 17 magnitudes and 9 directions was 2.05 % at
    4 1/m, from the magnitude axis, docs/creep.md)."""
    within = 0.01
    r = creep_curves(TREAD, CreepCurveOptions(direction, creepage_max=0.02, points=81, spin_1_m=spin,
                                              cross_creepage=5e-4))
    for forces in (r.fx_N, r.fy_N):
        assert np.max(np.abs(forces["fastsim"] - forces["fastsim-grid"])) / r.mu_N < within


def test_fastsim_saturates_at_mu_N():
    """Full slip: |F| -> mu N, along -(C11 xi_x, C22 xi_y) (one flexibility per creepage, fastsim.hpp)."""
    patch = creep_patch(TREAD)
    for grid in (None, (40, 40)):
        fx, fy, _ = _core.creep_forces("fastsim", patch, [0.3], [0.4], [0.0], grid=grid)[0]
        assert math.hypot(fx, fy) == pytest.approx(patch.mu * patch.normal_force, rel=0.01)
        assert fx / fy == pytest.approx(0.75 * patch.c11 / patch.c22, rel=0.01) and fx < 0


def test_hertz_curvatures_give_the_semi_axes():
    """--curvatures: the semi-axes of Hertz's ellipse (contact.hertz, checked against elliptic integrals there)."""
    from railhopf.contact.hertz import hertz_semi_axes

    r = creep_curves(PatchInput(55e3, curvatures_1_m=(1.1, 5.0)), CreepCurveOptions(points=2))
    G, nu = TREAD.shear_modulus_Pa, TREAD.poisson_ratio
    a, b = hertz_semi_axes(np.array(1.1), np.array(5.0), np.array(55e3), 2 * G * (1 + nu), nu)
    assert (r.a_m, r.b_m) == pytest.approx((float(a), float(b)), rel=1e-12)


def test_creep_command_writes_table_csv_plot_and_json(tmp_path):
    out, plot = tmp_path / "c.csv", tmp_path / "c.png"
    res = run("creep", "--a", "4.431e-3", "--b", "9.423e-3", "--load", "55e3", "--out", str(out), "--plot", str(plot))
    assert res.exit_code == 0, res.output
    assert out.read_text().count("\n") == 2 + 1 + 101 and plot.stat().st_size > 0
    doc = json.loads(run("creep", "--a", "4.431e-3", "--b", "9.423e-3", "--load", "55e3", "--direction", "lateral",
                         "--points", "5", "--json").output)
    assert set(doc["curves"]) == {"linear", "she", "fastsim", "fastsim-grid", "polach"}
    assert doc["mu_N"] == pytest.approx(0.3 * 55e3)


@pytest.mark.parametrize("change, message", [
    ({"--load": "-1"}, "normal load N = -1 N"),
    ({"--load": "nan"}, "normal load N = nan N"),
    ({"--b": "0"}, "semi-axis b = 0 m"),
    ({"--cross": "nan"}, "is not a number"),
    ({"--polach": "1,2,1,0"}, "Polach kS = 2"),
    ({"--points": "1000000000"}, "--points 1000000000: a curve takes 2 to 100000 points"),  # 7.5 GB: refused first
    ({"--grid": "100000,100000"}, "--grid 100000,100000"),  # 1e10 elements per creepage: hours
    ({"--grid": "0,20"}, "--grid 0,20"),
])
def test_creep_command_refuses_bad_input_in_one_line(tmp_path, change, message):
    """A NaN or negative load, a NaN creepage, a zero semi-axis, inadmissible Polach parameters: one line naming
    the value, a non-zero exit, no output file."""
    options = {"--a": "4.4e-3", "--b": "9.4e-3", "--load": "55e3", **change}
    out = tmp_path / "c.csv"
    res = run("creep", *[x for kv in options.items() for x in kv], "--out", str(out))
    assert res.exit_code != 0
    lines = [line for line in res.output.splitlines() if line.strip()]
    assert len(lines) == 1 and message in lines[0], res.output
    assert not out.exists()


def test_an_unknown_law_and_a_nan_creepage_are_refused():
    patch = creep_patch(TREAD)
    with pytest.raises(ValueError, match="unknown creep law 'kalker'"):
        _core.creep_forces("kalker", patch, [0.0], [0.0], [0.0])
    with pytest.raises(ValueError, match="longitudinal creepage xi_x = nan"):
        _core.creep_forces("fastsim", patch, [float("nan")], [0.0], [0.0])
    with pytest.raises(InputError, match="semi-axis a = 0 m"):
        creep_patch(PatchInput(55e3, 0.0, 9e-3))
    res = run("critical", "--model", "wheelset", "--set", "creep=kalker")
    assert res.exit_code != 0 and "creep = 'kalker' is not one of linear, she, fastsim, polach" in res.output
    res = run("critical", "--model", "wheelset", "--set", "creep=7")
    assert res.exit_code != 0 and "creep = 7 must be one of 0 (linear), 1 (she), 2 (fastsim), 3 (polach)" in res.output


def test_the_creep_parameter_reads_names_and_keeps_she_the_default():
    """`creep = "she"` in the parameter files is code 1 (the former `saturate = 1`); `--set creep=polach`
    names a law; a file's unknown name is refused naming it."""
    from railhopf import Problem
    from railhopf.models import get_model, load_parameters
    from railhopf.models.parameters import parse_overrides

    for model in ("cooperrider", "wheelset", "car17"):
        assert load_parameters(get_model(model)).values["creep"] == 1.0
    changes = parse_overrides(get_model("cooperrider"), ["creep=polach", "mu=0.2"])
    assert changes == {"creep": 3.0, "mu": 0.2}
    assert Problem.of("cooperrider", overrides=changes).values["creep"] == 3.0


@pytest.mark.parametrize("law", ["she", "fastsim", "polach"])
def test_every_law_gives_the_linear_critical_speed_when_friction_is_ample(law):
    """Kalker's linear theory is every law's small-creepage limit: with mu = 100 (no saturation at the
    equilibrium's spin creepage) the wheelset's linear critical speed on the S1002 table is creep = linear's
    (measured: she 1e-4, polach 1e-7; fastsim, whose spin moment is its own, 0.11 %)."""
    from railhopf import Problem
    from railhopf.analysis import CriticalOptions, critical_speed

    opts = CriticalOptions(vmin_m_s=20.0, vmax_m_s=300.0)
    ref = critical_speed(Problem.of("wheelset", overrides={"creep": 0.0, "mu": 100.0}), opts).critical_speed_m_s
    code = {"she": 1.0, "fastsim": 2.0, "polach": 3.0}[law]
    vc = critical_speed(Problem.of("wheelset", overrides={"creep": code, "mu": 100.0}), opts).critical_speed_m_s
    assert vc == pytest.approx(ref, rel=0.01)
