"""Benchmark of the stiff integrator (issue 30, item 2): the kernel's Rosenbrock-W method ROS34PW2
and the automatic choice ("auto": Dormand-Prince switching to ROS34PW2 while its step is held by
stability) against today's explicit path (Dormand-Prince 5(4), "adaptive"), each pair in one run.

(a) Where the steps go: car17 `dytsi` with free wheel spin (spin = 2), 2 s on its hunting cycle
    at 115 m/s and at rest near the equilibrium at 52 m/s, each method at rtol 1e-8 and 1e-5:
    accepted steps, Jacobians, wall time, and h rho (the mean step times the spectral radius of the
    Jacobian; Dormand-Prince is stable up to about 3.3).
(b) wheelset-vertical (jenkins1974) over 500 m of the German high track's level at 80 m/s, on the
    moving track and with Hertz stiffened (E x 40), rtol 1e-6 (as benchmarks/bench_wheel_load.py).
(c) cooperrider (gao), down ramp 120 to 60 m/s in 2 m/s steps from yw1 = 5 mm, 10 s + 5 s per speed.
(d) The acceptance run: car17 `dytsi`, spin = 2, the 71-speed down ramp of docs/models/car17.md
    (115 to 45 m/s in 1 m/s steps from yw3 = 5 mm, recording yw3, 20 s + 10 s per speed, one
    worker), "adaptive" (today) against "auto", both at rtol 1e-8, atol 1e-10; with `loose` also both
    at rtol 1e-6, atol 1e-8.

Run: python benchmarks/bench_stiff.py [a] [b] [c] [d] [loose]   (no argument: a, b, c and d)
"""

from __future__ import annotations

import os
import sys
import time

import numpy as np

from railhopf import Problem, _core
from railhopf.analysis import RampOptions, ramp
from railhopf.track import COMPONENTS, synthesize


def load() -> str:
    return "load %.1f" % os.getloadavg()[0]


def rho(core, V, x) -> float:
    """Spectral radius of the Jacobian at (x, V) [1/s]."""
    n = len(x)
    J = np.empty((n, n))
    for j in range(n):
        e = 1e-7 * max(1.0, abs(x[j]))
        xp, xm = x.copy(), x.copy()
        xp[j] += e
        xm[j] -= e
        J[:, j] = (np.asarray(core.rhs(0.0, xp, V)) - np.asarray(core.rhs(0.0, xm, V))) / (2 * e)
    return float(np.max(np.abs(np.linalg.eigvals(J))))


def part_a() -> None:
    p = Problem.of("car17", "dytsi", overrides={"spin": 2})
    core, states = p.core(), p.plugin.states
    x0 = np.zeros(len(states))
    x0[states.index("yw3")] = 0.005
    print(f"(a) car17 dytsi spin = 2, 2 s from the state reached after 20 s ({load()}):")
    for V in (115.0, 52.0):
        x = np.asarray(_core.integrate(core, V, 0.0, x0, 20.0, solver=_core.Solver()).x_last)
        r = rho(core, V, x)
        print(f"  V = {V:g} m/s, yw3 = {x[states.index('yw3')] * 1e3:.3g} mm, spectral radius {r:.0f} 1/s")
        for rtol in (1e-8, 1e-5):
            for method in ("dopri5", "ros34pw2", "auto"):
                t0 = time.perf_counter()
                s = _core.integrate(core, V, 0.0, x, 2.0, solver=_core.Solver(method=method, rtol=rtol, atol=rtol * 1e-2))
                wall = time.perf_counter() - t0
                print(f"    rtol {rtol:g} {method:9s} {s.naccept:7d} steps {s.njev:5d} Jacobians {s.nswitch:3d} "
                      f"switches {wall * 1e3:8.1f} ms  h rho {2.0 / s.naccept * r:6.2f}")


def part_b() -> None:
    V, distance = 80.0, 500.0
    trk = synthesize("german-high", 600.0, seed=1)
    cols = [np.asarray(trk.component(c)) if c == "level" else np.zeros(trk.distance.size) for c in COMPONENTS]
    ti = _core.TrackInput(float(trk.distance[0]), trk.uniform_step(), *cols)
    print(f"(b) wheelset-vertical, {distance:g} m of level at {V:g} m/s, rtol 1e-6, outputs every 2 ms ({load()}):")
    for name, changes in (("moving track", {}), ("moving track, E x 40", {"E": 8.4e12})):
        core = Problem.of("wheelset-vertical", overrides=changes).core()
        core.set_track(ti)
        x = np.asarray(core.equilibrium(V))
        t_end = distance / V
        walls, finals = {}, {}
        for method in ("dopri5", "ros34pw2", "auto"):
            t0 = time.perf_counter()
            s = _core.integrate(core, V, 0.0, x, t_end, solver=_core.Solver(method=method, rtol=1e-6, atol=1e-9),
                                save_at=_core.SaveAt(t=np.arange(0.0, t_end, 0.002)))
            walls[method] = time.perf_counter() - t0
            finals[method] = np.asarray(s.x)
            print(f"  {name:22s} {method:9s} {walls[method]:7.3f} s  {s.naccept:7d} steps {s.njev:5d} Jacobians "
                  f"{s.nswitch:3d} switches  ({s.status})")
        d = max(np.max(np.abs(finals[m] - finals["dopri5"])) for m in ("ros34pw2", "auto"))
        print(f"  {name:22s} ratio dopri5 / ros34pw2 {walls['dopri5'] / walls['ros34pw2']:.2f}, dopri5 / auto "
              f"{walls['dopri5'] / walls['auto']:.2f}; largest state difference at the outputs {d:.1e}")


def timed_ramp(problem, opts):
    t0 = time.perf_counter()
    r = ramp(problem, opts)
    return time.perf_counter() - t0, r


def compare_ramps(title, problem, base: RampOptions, methods=("adaptive", "auto")) -> None:
    print(f"{title} ({load()}):")
    walls = {}
    for method in methods:
        opts = RampOptions(**{**base.__dict__, "method": method})
        wall, r = timed_ramp(problem, opts)
        walls[method] = wall
        d = r.down
        states = {s: int((d.state == s).sum()) for s in ("stationary", "periodic", "neither", "failed")}
        print(f"  {method:9s} {wall:8.1f} s  nonlinear critical speed {r.nonlinear_critical_speed_m_s:g} m/s  "
              f"{int(d.nfev.sum())} rhs  {states}  ({load()})")
    print(f"  ratio adaptive / auto: {walls['adaptive'] / walls['auto']:.2f}")


def part_c() -> None:
    base = RampOptions(60.0, 120.0, 2.0, direction="down", t_settle_s=10.0, t_record_s=5.0, init={"yw1": 0.005},
                       workers=1)
    compare_ramps("(c) cooperrider gao, down ramp 120 to 60 m/s, 2 m/s steps, 10 s + 5 s per speed",
                  Problem.of("cooperrider", "gao"), base)


def part_d(loose: bool) -> None:
    problem = Problem.of("car17", "dytsi", overrides={"spin": 2})
    base = RampOptions(45.0, 115.0, 1.0, direction="down", coordinate="yw3", init={"yw3": 0.005}, workers=1)
    compare_ramps("(d) car17 dytsi spin = 2, 71-speed down ramp 115 to 45 m/s, rtol 1e-8", problem, base)
    if loose:
        base = RampOptions(**{**base.__dict__, "rtol": 1e-6, "atol": 1e-8})
        compare_ramps("(d) the same at rtol 1e-6, atol 1e-8", problem, base)


def main() -> None:
    parts = set(sys.argv[1:]) or {"a", "b", "c", "d"}
    if "a" in parts:
        part_a()
    if "b" in parts:
        part_b()
    if "c" in parts:
        part_c()
    if "d" in parts:
        part_d("loose" in parts)


if __name__ == "__main__":
    main()
