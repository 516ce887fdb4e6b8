"""Benchmark of the wheel-load elements: how the explicit integrator copes with the contact and track
stiffness, printed as numbers and ratios measured in one run.

(a) wheelset-vertical (jenkins1974) over 500 m of the German high track's level at 80 m/s, on the moving
    and on the rigid track, against car17v (vehicle1) over the same distance in the same run: wall time
    per simulated second, right-hand sides per simulated second, the mean accepted step and the fastest
    eigenvalue of the linearised model |lambda|_max times that step (Dormand-Prince 5(4) is stable for
    h |lambda| up to about 3.3 on the negative real axis: a product near it means the steps are limited
    by stability, i.e. stiffness, not by accuracy).
(b) The same for Hertz stiffened artificially (E x 10 and x 40: the contact stiffness grows as E^(2/3)),
    to show how the step follows the stiffest mode.
(c) car17's description (VEHICLE 1) with its four wheelsets freed in z and roll (docs/vehicles.md),
    on the moving track (Jenkins et al. 1974's equivalents, as wheelset-vertical) and on the rigid
    track, over the same 500 m of every irregularity, against car17v: issue 28's target is at most
    0.2 s of wall time per simulated second on the moving track.

Run: python benchmarks/bench_wheel_load.py
"""

from __future__ import annotations

import math
import time

import numpy as np

import tempfile
from pathlib import Path

from railhopf import Problem, _core
from railhopf._paths import data_dir
from railhopf.analysis.response import track_input
from railhopf.track import COMPONENTS, synthesize

V, DISTANCE = 80.0, 500.0


def run(core, x0, rtol=1e-6, atol=1e-9):
    t_end = DISTANCE / V
    t0 = time.perf_counter()
    sol = _core.integrate(core, V, 0.0, x0, t_end, solver=_core.Solver(rtol=rtol, atol=atol),
                          save_at=_core.SaveAt(t=np.arange(0.0, t_end, 0.002)))
    wall = time.perf_counter() - t0
    assert sol.status == "success", sol.message
    return t_end, wall, sol.nfev, sol.naccept


def level_only(track):
    cols = [np.asarray(track.component(c)) if c == "level" else np.zeros(track.distance.size) for c in COMPONENTS]
    return _core.TrackInput(float(track.distance[0]), track.uniform_step(), *cols)


def row(name, core, ti, atol=1e-9):
    fastest = float(np.max(np.abs(np.asarray(_core.eigen(core, V).values))))
    core.set_track(ti)
    t_end, wall, nfev, naccept = run(core, np.asarray(core.equilibrium(V)), atol=atol)  # where the rails are
    h = t_end / naccept
    print(f"  {name:38s} {wall / t_end:8.4f} s/s  {nfev / t_end:9.0f} rhs/s  step {h * 1e6:7.1f} us  "
          f"|lambda|max {fastest:9.0f} 1/s  h |lambda| {h * fastest:5.2f}")
    return wall / t_end


MOVING_TRACK = """[track]
mr = { value = 60.0, unit = "kg" }
ms = { value = 185.0, unit = "kg" }
kpad = { value = 1.5e9, unit = "N/m" }
cpad = { value = 40.0e3, unit = "N s/m" }
kbal = { value = 1.6666666666666666e8, unit = "N/m" }
cbal = { value = 67901.23456790124, unit = "N s/m" }
"""


def freed_car17(directory: Path, moving: bool) -> str:
    """car17-vehicle1's description with its wheelsets free in z and roll on Hertz's normal contact."""
    text = (data_dir() / "vehicles" / "car17-vehicle1.toml").read_text()
    text = text.replace('free = ["y", "yaw"]', 'free = ["y", "z", "roll", "yaw"]').replace(
        "gyroscopic = false", 'gyroscopic = false\nE = { value = 2.1e11, unit = "Pa" }\nnu = { value = 0.27, unit = "1" }\n'
        'load_limit = { value = 10.0, unit = "1" }')
    name = f"car17-freed-{'moving' if moving else 'rigid'}"
    text = text.replace('name = "car17-vehicle1"', f'name = "{name}"')
    if moving:
        text = text.replace(f'name = "{name}"', f'name = "{name}"\ntrack_model = "moving"')
        text = text.replace("[[body]]", MOVING_TRACK + "\n[[body]]", 1)
    path = directory / f"{name}.toml"
    path.write_text(text)
    return str(path)


def from_rest(track):
    """Every irregularity less its value at the start: the vehicle starts at rest on the rails."""
    cols = [np.asarray(track.component(c)) - float(np.asarray(track.component(c))[0]) for c in COMPONENTS]
    return _core.TrackInput(float(track.distance[0]), track.uniform_step(), *cols)


def main() -> None:
    trk = synthesize("german-high", 600.0, seed=1)
    print(f"(a) {DISTANCE:g} m at {V:g} m/s, rtol 1e-6, outputs every 2 ms; wall time per simulated second:")
    car = Problem.of("car17v", "vehicle1").core()
    reference = row("car17v vehicle1 (rigid wheelsets)", car, track_input(trk))
    results = {}
    for name, changes in (("wheelset-vertical, moving track", {}), ("wheelset-vertical, rigid track", {"moving_track": 0.0}),
                          ("moving track, E x 10", {"E": 2.1e12}), ("moving track, E x 40", {"E": 8.4e12})):
        core = Problem.of("wheelset-vertical", overrides=changes).core()
        results[name] = row(name, core, level_only(trk))
    print("ratios to car17v in this run: " + ", ".join(f"{k}: {v / reference:.2f}" for k, v in results.items()))
    print(f"(c) car17's description with free wheelset z and roll, {DISTANCE:g} m of every irregularity at {V:g} m/s:")
    with tempfile.TemporaryDirectory() as tmp:
        freed = {}
        for moving in (True, False):
            name = f"car17 freed, {'moving' if moving else 'rigid'} track"
            freed[name] = row(name, Problem.of(freed_car17(Path(tmp), moving)).core(), from_rest(trk))
    print("ratios to car17v in this run: " + ", ".join(f"{k}: {v / reference:.2f}" for k, v in freed.items()) +
          " (target: at most 0.2 s/s on the moving track)")
    print("(a 2-core machine shared with other work: compare the ratios, not the seconds)")


if __name__ == "__main__":
    main()
