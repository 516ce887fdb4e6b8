"""What the analyses share: the default settings common to several of them (each declared once,
here, and used by the option classes of the analyses and the CLI; a setting of one analysis only,
such as the shorter down ramp of ``compare``, is declared under its own name in that analysis's
module), the initial state, the default ramp coordinate and the input checks. A model with its
parameters and contact source is a :class:`railhopf.problem.Problem`."""

from __future__ import annotations

from collections.abc import Mapping
import math

import numpy as np

from railhopf.errors import InputError
from railhopf.models.base import ModelPlugin

__all__ = ["check_varied", "VMIN_M_S", "VMAX_M_S", "SCAN_STEP_M_S", "SPEED_TOL_M_S", "RTOL", "ATOL", "T_SETTLE_S", "T_RECORD_S",
           "PERTURBATION", "MAX_AMPLITUDE", "WORKERS",
           "INTEGRATORS", "INTEGRATOR", "check_integrator", "kernel_method",
           "initial_state", "default_coordinate", "check_speed_range", "check_tolerances"]

#: Speed range searched for the linear critical speed (the Hopf point) [m/s].
VMIN_M_S = 1.0
VMAX_M_S = 150.0
#: Scan step of the critical-speed search and the bracket its refinement stops at [m/s].
SCAN_STEP_M_S = 1.0
SPEED_TOL_M_S = 1e-4
#: Relative and absolute tolerances of the adaptive integrator (absolute in m and rad).
RTOL = 1e-8
ATOL = 1e-10
#: The kernel's adaptive integrators (docs/integrators.md): "adaptive" Dormand-Prince 5(4) (the
#: kernel's dopri5), "ros34pw2" the Rosenbrock-W method for stiff systems, and "auto": Dormand-Prince
#: switching to ROS34PW2 and back as the step is held by stability or by accuracy (the rule of
#: ``railhopf::StiffnessSwitch``).
INTEGRATORS = ("adaptive", "ros34pw2", "auto")
INTEGRATOR = "adaptive"
#: Stepped and continuous ramps: transient discarded and time recorded at each speed [s], the
#: coordinate's offset after a stationary speed [its unit], the displacement limit [m or rad].
T_SETTLE_S = 20.0
T_RECORD_S = 10.0
PERTURBATION = 1e-4
MAX_AMPLITUDE = 0.05
#: Worker threads or processes of the analyses that run in parallel (ramp branches, Monte Carlo).
WORKERS = 2


def check_tolerances(rtol: float, atol: float) -> None:
    """The integrator's relative and absolute tolerances must be positive and finite."""
    for name, v in (("rtol", rtol), ("atol", atol)):
        if not (v > 0 and math.isfinite(v)):
            raise InputError(f"{name} = {v:g} must be positive")


def check_integrator(method: str) -> None:
    """``method`` must name one of :data:`INTEGRATORS`."""
    if method not in INTEGRATORS:
        raise InputError(f"unknown integrator method '{method}' ({', '.join(INTEGRATORS)})")


def kernel_method(method: str) -> str:
    """The kernel Solver's name of an integrator of :data:`INTEGRATORS`."""
    return "dopri5" if method == "adaptive" else method


def initial_state(plugin: ModelPlugin, init: Mapping[str, float]) -> np.ndarray:
    """State vector: zeros except the named entries of ``init`` (SI units)."""
    x0 = np.zeros(len(plugin.states))
    for key, value in init.items():
        if key not in plugin.states:
            raise InputError(f"unknown state '{key}' for model '{plugin.name}'; states: {', '.join(plugin.states)}")
        x0[plugin.states.index(key)] = value
    return x0


def default_coordinate(plugin: ModelPlugin) -> str:
    """The state every ramp (``ramp``, ``ramp-continuous``, ``compare``) records unless told: the
    model's declared ``ramp_coordinate``, else ``yt`` (the bogie frame's lateral displacement) if it
    has one, else its first mode coordinate (docs/ramp.md)."""
    return plugin.ramp_coordinate or ("yt" if "yt" in plugin.states else plugin.mode_coordinates[0])


def check_speed_range(vmin: float, vmax: float) -> None:
    """Reject an empty or non-physical speed range [m/s], naming the values."""
    if not (np.isfinite(vmin) and np.isfinite(vmax)):
        raise InputError(f"speed range must be finite (vmin = {vmin:g}, vmax = {vmax:g})")
    if vmin <= 0:
        raise InputError(f"vmin = {vmin:g} m/s must be positive (creep forces scale with 1/V)")
    if vmin >= vmax:
        raise InputError(f"vmin = {vmin:g} m/s must be below vmax = {vmax:g} m/s")


def check_varied(plugin: ModelPlugin, values: Mapping[str, float], vary) -> tuple[str, ...]:
    """The parameter names of a study's ``--vary``: at least one, none twice, each a parameter of the model."""
    names = tuple(vary)
    if not names:
        raise InputError("--vary needs at least one parameter")
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise InputError(f"--vary names {', '.join(twice)} more than once")
    for n in names:
        if n not in values:
            raise InputError(f"unknown parameter '{n}' for model '{plugin.name}'")
    return names
