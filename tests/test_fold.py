"""The direct fold solver (railhopf.analysis.fold, issue 30): the fold of periodic orbits solved for
from the nominal fold's orbit and Jacobian, against the continuation's located fold (a second
method: the tangent's speed component through zero, Illinois on the arclength)."""

from __future__ import annotations

import numpy as np
import pytest

from railhopf import Problem
from railhopf.analysis import ContinuationOptions, FromOrbit, continue_orbits
from railhopf.analysis.fold import fold_point
from railhopf.analysis.quantities import SampleStudy, fold_start, sample

#: rigid-bogie with a subcritical yaw damper (tests/test_quantities.py): the fold of the branch at 53.513 m/s.
SUBCRITICAL = {"cd1": 1e5, "cd3": -1e10, "cd5": 2e14, "vd_break": 1e3}
SETTINGS = {"vmin": 40.0, "vmax": 70.0, "scan_step": 2.0, "tol": 1e-3}


@pytest.fixture(scope="module")
def start():
    s = fold_start(Problem.of("rigid-bogie").with_values(SUBCRITICAL), 40.0, 70.0)
    assert s is not None and s["fold_m_s"] == pytest.approx(53.513, abs=1e-3)
    return s


def _continued_fold(problem: Problem, start: dict) -> float:
    c = continue_orbits(problem, FromOrbit(start["speed"], np.array(start["x0"]), start["period"]),
                        ContinuationOptions(40.0, 70.0, direction=-1, max_points=40, ds=start["ds"], stop_at_fold=True),
                        keep_partial=False)
    return min(p.speed_m_s for p in c.points if p.type == "LP")


@pytest.mark.parametrize("factor", [1.03, 0.97])
def test_the_direct_fold_is_the_continuations_fold(start, factor):
    nominal = Problem.of("rigid-bogie").with_values(SUBCRITICAL)
    problem = nominal.with_values({"cd3": nominal.values["cd3"] * factor})
    f = fold_point(problem, start["fold"])
    assert f.status == "converged", f.message
    assert f.speed_m_s == pytest.approx(_continued_fold(problem, start), abs=1e-6)
    assert abs(f.speed_m_s - start["fold_m_s"]) > 0.3  # the sample's own fold, not the nominal one
    assert f.jacobians <= 2 and f.period_s > 0 and abs(f.x0[f.x0.size // 2:]).max() > 0


def test_a_sample_records_the_direct_method_and_falls_back_where_it_fails(start):
    nominal = Problem.of("rigid-bogie").with_values(SUBCRITICAL)
    row = np.array([nominal.values["cd3"] * 1.03])
    direct = sample(SampleStudy("nonlinear", nominal, ("cd3",), {**SETTINGS, "start": start}), row)
    assert direct.info["method"] == "fold-direct" and direct.value == direct.info["fold_m_s"]
    # the supercritical bogie has no fold near the subcritical one's: the continuation gives its Hopf point
    plain = Problem.of("rigid-bogie")
    fell = sample(SampleStudy("nonlinear", plain, ("cd3",), {**SETTINGS, "vmax": 75.0, "start": start}),
                  np.array([plain.values["cd3"]]))
    assert fell.info["method"] == "continuation" and fell.info["fold_direct"]
    assert fell.value == pytest.approx(fell.info["linear_m_s"], abs=2e-3)


@pytest.mark.slow  # about 10 minutes: the nominal branch, then 100 samples by both methods
def test_cooperrider_direct_folds_equal_the_continuations_on_100_samples():
    """Issue 30: the direct fold against the previous fold method (the continuation of the nominal
    orbit down to the sample's first fold) on 100 samples at sigma 5 %. Where the direct fold lies
    more than 1e-4 m/s below the continuation's, an orbit exists between the two (periodic_orbit at
    a fixed speed 1e-5 m/s above the direct fold or half-way, from the direct fold's orbit): the
    continuation's location is then the coarser one."""
    from railhopf.analysis import OrbitOptions, FromOrbit, periodic_orbit
    from railhopf.analysis.quantities import study_settings
    from railhopf.analysis.fold import fold_point

    vary = ("Kpx", "Kpy", "Csy")
    nominal = Problem.of("cooperrider")
    settings = study_settings("nonlinear", nominal, 40.0, 100.0, 2.0, 1e-6)
    previous = {**settings, "start": {k: v for k, v in settings["start"].items() if k != "fold"}}
    rows = np.array([[nominal.values[n] for n in vary]]) * (1 + 0.05 * np.random.default_rng(1).standard_normal((100, 3)))
    methods, below = [], 0
    for row in rows:
        new = sample(SampleStudy("nonlinear", nominal, vary, settings), row)
        old = sample(SampleStudy("nonlinear", nominal, vary, previous), row)
        methods.append(new.info["method"])
        fn, fo = new.info.get("fold_m_s"), old.info.get("fold_m_s")
        if fn is not None and fo is not None and fn < fo - 1e-4:
            below += 1
            problem = SampleStudy("nonlinear", nominal, vary, settings).at(row)
            f = fold_point(problem, settings["start"]["fold"])
            coordinate = nominal.plugin.states[int(settings["start"]["fold"]["k"])]
            orbits = [periodic_orbit(problem, FromOrbit(v, f.x0, f.period_s), OrbitOptions(coordinate=coordinate))
                      for v in (fn + 1e-5, 0.5 * (fn + fo))]  # Newton at a fixed speed next to a fold may fail
            assert any(o.status == "converged" and o.amplitude > 1e-4 for o in orbits)
            continue
        assert new.value == pytest.approx(old.value, abs=1e-4)
        if fn is not None and fo is not None:
            assert fn == pytest.approx(fo, abs=1e-4)
    assert methods.count("fold-direct") >= 95 and below <= 10
