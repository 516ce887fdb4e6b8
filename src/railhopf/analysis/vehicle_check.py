"""``railhopf vehicle check``: what a vehicle description makes (docs/vehicles.md).

The degrees of freedom and masses; the static equilibrium on the ideal track under gravity with
the wheelsets held (the elements' linear stiffness, from the kernel's element forces by central
differences; every suspended body in all six coordinates), its wheel loads; and the rest modes at V
= 0 with the wheelsets held: of all suspended bodies together, and of each body alone on its
elements (its neighbours held: the closed forms of a rigid body on its springs). A spring in series
with a damper carries no static load and adds no rest stiffness.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.linalg

from railhopf.errors import InputError
from railhopf.models.vehicle import DOFS, VehiclePlugin, static_equilibrium, suspended_coordinates
from railhopf.problem import Problem

__all__ = ["VehicleCheckOptions", "VehicleCheck", "RestMode", "vehicle_check"]

_MOTION = {"x": "longitudinal", "y": "lateral", "z": "bounce", "roll": "roll", "pitch": "pitch", "yaw": "yaw"}


@dataclass(frozen=True)
class VehicleCheckOptions:
    """``step_m``: the displacement [m] (and rotation [rad]) of the central differences of the
    element forces; ``modes``: how many coupled rest modes to report (lowest first)."""

    step_m: float = 1e-6
    modes: int = 12


@dataclass(frozen=True)
class RestMode:
    """A rest mode: frequency [Hz] and its largest components (``body motion`` -> amplitude, scaled to 1)."""

    frequency_hz: float
    shape: dict[str, float]

    def text(self) -> str:
        return ", ".join(f"{k} {v:+.2f}" for k, v in self.shape.items())


@dataclass(frozen=True)
class VehicleCheck:
    """The result: ``wheel_loads_n`` (per wheelset: left, right) [N]; ``weight_share_n`` the total weight
    less what the track frame holds, over the wheels [N]; ``reference_load_n`` the vertical load the
    track frame (the car body's reference) holds [N]; ``body_modes`` per body its six modes alone; ``status``
    "ok", or "unsupported: ..." naming the bounces no element holds (their weight left out)."""

    name: str
    degrees_of_freedom: int
    coordinates: tuple[str, ...]
    masses_kg: dict[str, float]
    total_mass_kg: float
    wheelsets: tuple[str, ...]
    wheel_loads_n: np.ndarray
    weight_share_n: float
    reference_load_n: float
    modes: tuple[RestMode, ...]
    body_modes: dict[str, tuple[RestMode, ...]] = field(default_factory=dict)
    status: str = "ok"
    #: per wheelset (left, right) the wheels' static penetrations [m] when its z and roll are free (0: held)
    penetrations_m: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))




def _modes(K: np.ndarray, M: np.ndarray, labels: list[str], count: int) -> tuple[RestMode, ...]:
    w2, vec = scipy.linalg.eigh(K, M)
    out = []
    for i in np.argsort(w2)[:count]:
        shape = vec[:, i] / np.abs(vec[:, i]).max()
        big = [j for j in np.argsort(-np.abs(shape)) if abs(shape[j]) >= 0.1][:4]
        out.append(RestMode(float(np.sqrt(max(w2[i], 0.0)) / (2 * np.pi)), {labels[j]: float(shape[j]) for j in big}))
    return tuple(out)


def vehicle_check(problem: Problem, opts: VehicleCheckOptions = VehicleCheckOptions()) -> VehicleCheck:
    """Degrees of freedom, masses [kg], static wheel loads [N] and rest modes [Hz] of a vehicle
    description's problem (docs/vehicles.md)."""
    plugin = problem.plugin
    if not isinstance(plugin, VehiclePlugin):
        raise InputError(f"model '{plugin.name}' is not a vehicle description (a *.toml file or one in data/vehicles)")
    d, values, core = plugin.vehicle, problem.values, problem.core()
    suspended = [i for i, b in enumerate(d.bodies) if not b.wheelset]
    # Every suspended body in its six coordinates, a link in its rotation (the kernel's coordinates).
    dofs = {i: suspended_coordinates(d.bodies[i]) for i in suspended}
    labels = [f"{d.bodies[i].name} {_MOTION[DOFS[k]]}" for i in suspended for k in dofs[i]]
    rest = static_equilibrium(core, d, values, opts.step_m)
    K, columns, gravity, held, Q = rest.K, rest.columns, rest.gravity, rest.held, rest.Q
    M = np.asarray(core.mass_matrix())[np.ix_(columns, columns)]
    masses = {b.name: values[f"{b.name}.mass"] for b in d.bodies}
    unsupported = [labels[j] for j in range(len(columns)) if not held[j]]
    total = sum(masses.values())
    weight = -float(gravity[2::6].sum())  # of the bodies whose bounce is held by elements, and the wheelsets
    wheel_loads = rest.wheel_loads_n
    reference = float(Q[2::6].sum())  # the net upward force of the elements: what the track frame holds
    penetrations = np.array([core.static_approaches(k) for k in range(len(d.wheelsets))])
    body_modes = {}
    start = 0
    for i in suspended:
        block = slice(start, start + len(dofs[i]))
        start += len(dofs[i])
        body_modes[d.bodies[i].name] = _modes(K[block, block], M[block, block], labels[block], 6)
    return VehicleCheck(d.name, plugin.degrees_of_freedom, plugin.coordinates, masses, total,
                        tuple(b.name for b in d.wheelsets), wheel_loads,
                        (weight - reference) / wheel_loads.size, reference,
                        _modes(K, M, labels, opts.modes), body_modes,
                        f"unsupported: {', '.join(unsupported)} (no element holds them; their weight is left out of "
                        "the static loads)" if any(lab.endswith("bounce") for lab in unsupported) else "ok",
                        penetrations)
