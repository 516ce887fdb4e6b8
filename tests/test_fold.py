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
