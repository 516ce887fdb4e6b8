"""Analyses: each takes a model and parameters and returns a plain result (dataclasses of numpy arrays)."""

from __future__ import annotations

from railhopf.analysis.compare import Comparison, ComparisonRow, compare
from railhopf.analysis.critical import CriticalSpeed, Mode, Modes, RootLocus, Sweep, critical_speed, modes, root_locus, sweep
from railhopf.analysis.montecarlo import MonteCarlo, monte_carlo, standardized_regression
from railhopf.analysis.normal_form import NormalForm, NormalFormMap, normal_form, normal_form_map
from railhopf.analysis.periodic import Continuation, PeriodicOrbit, continue_orbits, periodic_orbit
from railhopf.analysis.ramp import Jump, Ramp, RampBranch, ramp
from railhopf.analysis.response import ResponseResult, linear_response_rms, response, responses
from railhopf.analysis.sensitivity import Sensitivity, sensitivity
from railhopf.analysis.simulate import Simulation, simulate

__all__ = [
    "Comparison",
    "Continuation",
    "ComparisonRow",
    "CriticalSpeed",
    "Jump",
    "Mode",
    "Modes",
    "MonteCarlo",
    "NormalForm",
    "NormalFormMap",
    "PeriodicOrbit",
    "Ramp",
    "RampBranch",
    "ResponseResult",
    "RootLocus",
    "Sensitivity",
    "Simulation",
    "Sweep",
    "compare",
    "continue_orbits",
    "critical_speed",
    "modes",
    "monte_carlo",
    "normal_form",
    "normal_form_map",
    "periodic_orbit",
    "linear_response_rms",
    "ramp",
    "response",
    "responses",
    "root_locus",
    "sensitivity",
    "simulate",
    "standardized_regression",
    "sweep",
]
