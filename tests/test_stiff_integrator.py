"""The stiff integrator (ROS34PW2, Rosenbrock-W) and the automatic choice through the bindings and
the analyses: against scipy's matrix exponential on a stiff linear system, against Dormand-Prince
on railhopf's models, the shooting derivative against Dormand-Prince's, and the option checks.
Convergence orders are measured in tests/cpp/test_rosenbrock.cpp."""

from __future__ import annotations

import numpy as np
import pytest
from click.testing import CliRunner
from scipy.linalg import expm

from railhopf import Problem, _core
from railhopf.analysis import RampOptions, SimulateOptions, ramp, simulate
from railhopf.cli import main
from railhopf.errors import InputError

# x' = A x with a fast decaying mode (-5000 1/s) beside a damped oscillation: stiff for dopri5.
A = np.array([[0.0, 1.0, 0.0], [-25.0, -0.4, 30.0], [0.0, 0.0, -5000.0]])
X0 = np.array([1.0, 0.0, 0.3])


def test_ros34pw2_and_auto_on_a_stiff_linear_system():
    model = _core.PythonModel(3, lambda t, x, V: A @ x)
    exact = expm(A * 2.0) @ X0
    steps = {}
    for method in ("dopri5", "ros34pw2", "auto"):
        sol = _core.integrate(model, 0.0, 0.0, X0, 2.0, solver=_core.Solver(method=method, rtol=1e-7, atol=1e-10))
        assert sol.status == "success"
        assert np.max(np.abs(sol.x_last - exact)) < 1e-5
        steps[method] = sol.naccept
    assert sol.nswitch >= 1 and sol.njev >= 1  # auto went over to ros34pw2
    assert steps["auto"] < 0.6 * steps["dopri5"]  # 1,482 against 3,113 (ros34pw2 is order 3 on the oscillation)


def test_auto_equals_dopri5_where_nothing_is_stiff():
    """srt6 at 45 m/s: the explicit step is held by accuracy, so auto never switches: the same run."""
    problem = Problem.of("srt6", "srt")
    core = problem.core()
    x0 = np.zeros(len(problem.plugin.states))
    x0[0] = 0.005
    a = _core.integrate(core, 45.0, 0.0, x0, 2.0, solver=_core.Solver(method="auto"), save_at=_core.SaveAt(every=1))
    d = _core.integrate(core, 45.0, 0.0, x0, 2.0, solver=_core.Solver(), save_at=_core.SaveAt(every=1))
    assert a.nswitch == 0
    np.testing.assert_array_equal(a.x, d.x)


def test_simulate_with_ros34pw2_follows_dopri5_on_car17_with_free_spin():
    problem = Problem.of("car17", "dytsi", overrides={"spin": 2})
    opts = SimulateOptions(80.0, 0.5, init={"yw3": 0.005}, rtol=1e-9, atol=1e-12)
    ref = simulate(problem, opts)
    for method in ("ros34pw2", "auto"):
        r = simulate(problem, SimulateOptions(80.0, 0.5, init={"yw3": 0.005}, method=method, rtol=1e-7, atol=1e-10))
        assert r.status == "success"
        assert np.max(np.abs(r.x - ref.x)) < 1e-6  # [m, rad, m/s, rad/s]: tolerance 1e-7 scale


def test_shooting_derivative_with_ros34pw2_agrees_with_dopri5s():
    core = Problem.of("srt6", "srt").core()
    x0 = np.zeros(12)
    x0[0], x0[1] = 0.002, 0.01
    kw = dict(steps=400, jacobian=True, speed_column=True, fd_step=[1e-6] * 13)
    d = _core.shooting_segment(core, 45.0, x0, 0.3, **kw)
    r = _core.shooting_segment(core, 45.0, x0, 0.3, method="ros34pw2", **kw)
    assert d.status == r.status == "success"
    scale = np.max(np.abs(d.jacobian))
    assert np.max(np.abs(r.jacobian - d.jacobian)) < 1e-4 * scale
    np.testing.assert_allclose(r.x_end, d.x_end, rtol=0, atol=1e-7)


def test_method_options_are_checked():
    with pytest.raises(ValueError, match="unknown method 'ros'"):
        _core.Solver(method="ros")
    with pytest.raises(ValueError, match="auto"):
        _core.Solver(method="auto", step=1e-3)
    with pytest.raises(InputError, match="unknown integrator method 'rk45'"):
        ramp(Problem.of("srt6", "srt"), RampOptions(40, 41, 1, method="rk45"))
    r = CliRunner().invoke(main, ["ramp", "--model", "srt6", "--vmin", "40", "--vmax", "41", "--step", "1",
                                  "--method", "rk45"])
    assert r.exit_code != 0 and "rk45" in r.output
