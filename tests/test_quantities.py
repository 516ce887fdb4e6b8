"""The quantities per sample of Monte Carlo and sensitivity studies (--quantity, issue 17)."""

from __future__ import annotations

import json
import os

import numpy as np
import pytest
from click.testing import CliRunner

from railhopf import _core
from railhopf.analysis.quantities import SampleStudy, fold_start, sample
from railhopf.cli import main
from railhopf import Problem
from railhopf.analysis import CriticalOptions, SweepOptions, RampOptions, ResponseOptions, MonteCarloOptions, SensitivityOptions

#: rigid-bogie with a subcritical yaw damper (docs/continuation.md): Hopf at 61.561 m/s, the fold of
#: the branch at 53.513 m/s; the 0.1 m/s down ramp keeps the cycle at 53.6 m/s and loses it at 53.5.
SUBCRITICAL = {"cd1": 1e5, "cd3": -1e10, "cd5": 2e14, "vd_break": 1e3}
SETTINGS = {"vmin": 40.0, "vmax": 70.0, "scan_step": 2.0, "tol": 1e-3}


def _one(quantity: str, changes: dict, settings: dict = SETTINGS, vary=("cd3",), factor: float = 1.0):
    problem = Problem.of("rigid-bogie").with_values(changes)
    row = np.array([problem.values[n] * factor for n in vary])
    return sample(SampleStudy(quantity, problem, tuple(vary), settings), row)


@pytest.mark.slow  # 2 s: a continuation through the fold
def test_nonlinear_critical_speed_of_a_subcritical_bogie_is_the_fold_the_down_ramp_brackets():
    r = _one("nonlinear", SUBCRITICAL)
    v, msg, info = r.value, r.message, r.info
    assert not msg and info["method"] == "continuation"
    assert 53.5 <= v <= 53.6  # the 0.1 m/s down ramp's bracket, a second method
    assert info["linear_m_s"] == pytest.approx(61.561, abs=2e-3)
    h = _one("hopf-type", SUBCRITICAL)
    assert h.value == 1.0 and h.info["type"] == "subcritical" and h.ok


def test_a_supercritical_bogie_hunts_from_its_linear_critical_speed():
    got = _one("nonlinear", {}, {**SETTINGS, "vmax": 75.0})
    v, msg = got.value, got.message
    problem = Problem.of("rigid-bogie", None)
    r = _core.critical_speed(problem.core(), 40.0, 75.0, scan_step=2.0, tol=1e-6)
    assert not msg and v == pytest.approx(float(r.speed), abs=2e-3)  # the eigenvalue scan, another method
    h = _one("hopf-type", {})
    assert h.value == -1.0 and h.info["type"] == "supercritical"


@pytest.mark.slow  # 4 s: three continuations
def test_the_fold_method_gives_the_full_continuations_fold():
    problem = Problem.of("rigid-bogie", None)
    plugin, pset = problem.plugin, problem.params
    start = fold_start(Problem.of(plugin, pset.with_values(plugin, SUBCRITICAL)), 40.0, 70.0)
    assert start is not None and start["fold_m_s"] == pytest.approx(53.513, abs=1e-3)
    continued = {k: v for k, v in start.items() if k != "fold"}  # without the direct solver's start
    fold = _one("nonlinear", SUBCRITICAL, {**SETTINGS, "start": continued}, factor=1.03)
    full = _one("nonlinear", SUBCRITICAL, factor=1.03)
    assert fold.info["method"] == "fold" and full.info["method"] == "continuation"
    assert fold.value == pytest.approx(full.value, abs=1e-4) and abs(fold.value - 53.513) > 0.01  # it moved, identically


@pytest.mark.parametrize("args, text", [
    (["--quantity", "bar"], "unknown --quantity 'bar' (linear, nonlinear, hopf-type, index:NAME)"),
    (["--quantity", "index:wear"], "--quantity index:wear: unknown index 'wear' (one of sperling_lateral"),
    (["--quantity", "index:"], "--quantity index:: unknown index ''"),
    (["--quantity", "index:wear_number"], "index quantities need --speed (the speed of the track run) [m/s]"),
    (["--quantity", "index:wear_number", "--speed", "-3"], "--speed -3 m/s must be positive"),
    (["--quantity", "index:wear_number", "--speed", "50", "--track", "german-medium"], "german-medium"),
    (["--quantity", "index:wear_number", "--speed", "50"], "model 'srt6' has no output for wear_number"),
    (["--speed", "50"], "--speed 50 applies only to --quantity index:NAME (not linear)"),
])
def test_montecarlo_refuses_an_unknown_quantity_in_one_line(args, text, tmp_path):
    result = CliRunner().invoke(main, ["montecarlo", "--model", "srt6", "--vary", "Kwx,lam", "--samples", "20",
                                       "--workers", "1", "--out", str(tmp_path / "mc"), *args])
    assert result.exit_code == 1 and isinstance(result.exception, SystemExit), result.output
    lines = [line for line in result.output.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("Error: ") and text in lines[0], result.output
    assert not (tmp_path / "mc").exists()  # no partial output


@pytest.mark.slow  # 4 s: six continuations
def test_morris_on_the_nonlinear_critical_speed_of_a_supercritical_bogie_sees_only_the_linear_damping():
    """Supercritical: the nonlinear critical speed is the Hopf point, which the cubic damper
    coefficient cd3 cannot move (it vanishes in the linearisation): its elementary effects are 0."""
    from railhopf.analysis.sensitivity import sensitivity

    r = sensitivity(
        Problem.of("rigid-bogie"),
        SensitivityOptions(
            tuple(["cd1", "cd3"]),
            method="morris",
            samples=2,
            bounds={"cd1": (1.6e5, 1.9e5), "cd3": (2.5e9, 3.2e9)},
            quantity="nonlinear",
            seed=2,
            vmin_m_s=40.0,
            vmax_m_s=75.0,
        ),
    )
    assert r.quantity == "nonlinear" and r.values.size == 2 * 3
    assert r.indices["cd3"]["mu_star"] < 1e-6 < 0.5 < r.indices["cd1"]["mu_star"]


def test_an_index_quantity_is_the_response_analysis_index_at_that_speed():
    """``--quantity index:NAME`` of a sample at the nominal values equals what ``railhopf response``
    gives at that speed on the same synthesised track (the same seed and band), and the Monte Carlo
    records it in the index's unit."""
    from railhopf.analysis.montecarlo import monte_carlo
    from railhopf.analysis.quantities import index_run
    from railhopf.analysis.response import response

    problem = Problem.of("car17", "vehicle1")
    plugin, pset = problem.plugin, problem.params
    run = index_run(Problem.of(plugin, pset), 60.0, "german-high", 3, (2.0, 80.0), 200.0)
    r = response(
        Problem.of("car17", "vehicle1"),
        ResponseOptions(seed=3, wavelengths=(2.0, 80.0), speeds=[60.0], distance_m=200.0, linear_critical=False),
    )
    for name in ("wear_number", "sperling_lateral"):
        s = sample(SampleStudy(f"index:{name}", problem, ("Kpy",), {"track_run": run}), np.array([pset.values["Kpy"]]))
        v, msg, info = s.value, s.message, s.info
        want = r.speeds[0].indices[name]
        assert not msg and v == want["value"] and np.isfinite(v)
        assert info["normalised"] == want["normalised"] or not np.isfinite(want["normalised"])
    mc = monte_carlo(
        Problem.of("car17", "vehicle1"),
        MonteCarloOptions(
            tuple(["Kpy", "Csy"]), samples=6, sigma=0.05, seed=1, quantity="index:wear_number", track_run=run
        ),
    )
    assert mc.to_dict()["unit"] == "N" and np.all(np.isfinite(mc.values))


@pytest.mark.slow
def test_a_nonlinear_sweep_is_a_family_of_continuations_hunting_from_the_closed_form_speed(tmp_path):
    """rigid-bogie S1002CN is supercritical for any linear yaw damping: the nonlinear critical speed
    of every sweep value is its Hurwitz closed-form Vc. The same numbers on a pool of 2, and from
    the result store on --resume."""
    from railhopf.analysis.critical import sweep
    from railhopf.executors import local_executor
    from railhopf.models.rigid_bogie import hurwitz_critical_speed

    problem = Problem.of("rigid-bogie", None)
    plugin, pset = problem.plugin, problem.params
    values = [1.2e5, 1.8e5, 2.4e5]  # the CLI sweep cd1=1.2e5:2.4e5:3 below
    opts = SweepOptions("cd1", tuple(values), quantity="nonlinear",
                        search=CriticalOptions(vmin_m_s=40.0, vmax_m_s=90.0, scan_step_m_s=2.0))
    sw = sweep(Problem.of(plugin, pset), opts)
    assert sw.quantity == "nonlinear" and sw.methods == ["continuation"] * 3 and not sw.messages
    for v, vn, vc in zip(values, sw.critical_speeds, sw.linear_speeds):
        exact = hurwitz_critical_speed({**pset.values, "cd1": v})
        assert vn == pytest.approx(exact, rel=1e-6) and vc == pytest.approx(exact, rel=1e-5)
    assert sw.critical_speeds[0] < sw.critical_speeds[1] < sw.critical_speeds[2]  # more damping, faster
    with local_executor(2) as ex:
        pooled = sweep(
            Problem.of(plugin, pset),
            opts,
            executor=ex,
        )
    np.testing.assert_array_equal(pooled.critical_speeds, sw.critical_speeds)
    args = ["critical", "--model", "rigid-bogie", "--sweep", "cd1=1.2e5:2.4e5:3", "--quantity", "nonlinear",
            "--vmin", "40", "--vmax", "90", "--scan-step", "2", "--out", str(tmp_path)]
    first = CliRunner().invoke(main, args)
    assert first.exit_code == 0, first.output
    for name in ("sweep.csv", "sweep.json", "sweep.png", "results.sqlite"):
        assert (tmp_path / name).stat().st_size > 0
    again = CliRunner().invoke(main, args + ["--resume", "--json"])
    assert again.exit_code == 0 and "resumed: 3 of 3 values" in again.output, again.output
    doc = json.loads(again.output[again.output.index("{"):])
    assert [row[1] for row in doc["sweep"]] == [float(x) for x in sw.critical_speeds]


@pytest.mark.parametrize("args, text", [
    (["--sweep", "cd1=1e5:2e5:3", "--out", "X"], "a result store (--out, --resume) is for nonlinear sweeps"),
    (["--quantity", "nonlinear"], "--quantity, --out and --resume are options of --sweep"),
    (["--sweep", "cd1=1e5:2e5:3", "--quantity", "nonlinear", "--resume"], "--resume needs --out"),
])
def test_sweep_options_out_of_place_are_one_line(args, text, tmp_path):
    args = [str(tmp_path / a) if a == "X" else a for a in args]
    result = CliRunner().invoke(main, ["critical", "--model", "rigid-bogie", *args])
    assert result.exit_code == 1, result.output
    lines = [line for line in result.output.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("Error: ") and text in lines[0], result.output
    assert not (tmp_path / "X").exists()


@pytest.mark.slow  # 35 s: a continuation and a down ramp of 60 speeds
def test_a_stiffer_cooperrider_hunts_below_its_linear_critical_speed_as_the_down_ramp_shows():
    """cooperrider with Kpx = 1.3e7 N/m: supercritical Hopf point at 86.53 m/s, but the large
    flange-contact cycle folds at 84.53 m/s. The nonlinear sweep's value lies inside the bracket of
    a 0.1 m/s down ramp started on the large cycle (a second method: time integration)."""
    from railhopf.analysis import ramp
    from railhopf.analysis.critical import sweep

    problem = Problem.of("cooperrider", None)
    plugin, pset = problem.plugin, problem.params
    sw = sweep(Problem.of(plugin, pset), SweepOptions("Kpx", tuple([1.3e7]), quantity="nonlinear",
                                                      search=CriticalOptions(vmin_m_s=40.0, vmax_m_s=150.0)))
    vn, vc = float(sw.critical_speeds[0]), float(sw.linear_speeds[0])
    assert vc == pytest.approx(86.53, abs=0.01) and sw.methods == ["continuation"]
    stiff = pset.with_values(plugin, {"Kpx": 1.3e7})
    r = ramp(Problem.of(plugin, stiff), RampOptions(84.0, 90.0, 0.1, direction="down", perturbation=5e-3, workers=1))
    d = r.down
    periodic = d.speeds[d.state == "periodic"]
    kept, lost = float(periodic.min()), float(d.speeds[d.speeds < periodic.min()].max())
    assert d.state[d.speeds == lost][0] == "stationary" and d.amplitude_m[d.speeds == kept][0] > 4e-3
    assert lost <= vn <= kept and kept - lost < 0.11  # 84.5 and 84.6 m/s


@pytest.mark.slow
def test_nonlinear_samples_do_not_depend_on_the_kernel_threads_or_the_engine(monkeypatch):
    """The shooting Jacobian's columns are split over RAILHOPF_THREADS threads (2 here, in this
    process) or run on one (pool workers): the nonlinear critical speeds are identical to the bit."""
    from railhopf.analysis import monte_carlo
    from railhopf.executors import SerialExecutor, local_executor

    problem = Problem.of("rigid-bogie", None)
    plugin, pset = problem.plugin, problem.params
    sub = pset.with_values(plugin, SUBCRITICAL)
    args = (Problem.of(plugin, sub), MonteCarloOptions(("cd3", "cd1"), 4, 0.05, seed=2, vmin_m_s=40.0, vmax_m_s=70.0,
                                                      quantity="nonlinear", bootstrap=10))
    monkeypatch.setenv("RAILHOPF_THREADS", "2")
    here = monte_carlo(*args, executor=SerialExecutor())
    monkeypatch.delenv("RAILHOPF_THREADS")  # the pool's workers get RAILHOPF_THREADS=1 (executors.ONE_THREAD)
    with local_executor(2) as ex:
        assert ex.submit(os.getenv, "RAILHOPF_THREADS").result() == "1"
        pooled = monte_carlo(*args, executor=ex)
    assert np.isfinite(here.values).all() and here.subcritical_fraction == 1.0
    np.testing.assert_array_equal(pooled.values, here.values)
