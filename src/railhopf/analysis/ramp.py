"""Stepped speed ramp: bifurcation diagrams by slowly raising and lowering the speed.

At each speed the kernel (``railhopf::ramp``, ``cpp/include/railhopf/ramp.hpp``) integrates
with the adaptive Dormand-Prince 5(4) method, discards the transient, records the Poincare
points where the chosen coordinate's velocity is zero (maxima and minima), classifies the
motion as stationary, periodic (with its period) or neither, and carries the final state on to
the next speed. The up and down ramps run in parallel. Landmarks (Hopf speed going up,
nonlinear critical speed going down, jumps, hysteresis) are found from the per-speed results.
Definitions: ``docs/ramp.md``.

References
----------
Gao, Li, Yue, "The dynamic bifurcations of a railway bogie", sec. 3-4 (Poincare
sections of both signs, resultant bifurcation diagram, hysteresis).
H. True, "On the theory of nonlinear dynamics and its applications in vehicle systems
dynamics", Vehicle System Dynamics 31 (1999) 393-421.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Callable, Mapping
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from railhopf import _core
from railhopf.analysis._common import (ATOL, INTEGRATOR, MAX_AMPLITUDE, PERTURBATION, RTOL, T_RECORD_S, T_SETTLE_S,
                                       WORKERS, check_integrator, check_speed_range, kernel_method, check_tolerances,
                                       default_coordinate, initial_state)
from railhopf.errors import InputError
from railhopf.executors import Executor, SerialExecutor, local_executor
from railhopf.problem import Problem

__all__ = ["Ramp", "RampBranch", "RampOptions", "Jump", "ramp", "ramp_speeds"]

MOTIONS = ("stationary", "periodic", "neither", "failed")
JUMP_FACTOR = 3.0  # a jump is this many times larger than the amplitude changes beside it
ATTRACTOR_TOL = 0.05  # relative amplitude difference taken as a different attractor (hysteresis)
CHAOS_GROWTH = 5.0  # chaotic if the largest Lyapunov exponent times t_record exceeds this (e^5 ~ 150)
DECAYED_FRACTION = 1e-2  # down ramp: a decaying speed whose amplitude fell below this fraction of the
# previous speed's has lost the cycle (its last speed before the stationary one is not the fold)


@dataclass
class RampBranch:
    """One direction of a ramp, in ramp order.

    Attributes
    ----------
    direction : "up" or "down"
    speeds : ndarray, shape (m,)  [m/s], the finished speeds
    amplitude_m : ndarray, shape (m,)  [unit of the coordinate], max |coordinate| over the record;
        NaN for a failed speed
    state : ndarray, shape (m,) of str: "stationary", "periodic", "neither" or "failed"
    period : ndarray, shape (m,) of int: cycles per period of a periodic motion (1 to max_period), else 0
    symmetric : ndarray, shape (m,) of int: 1 if the oscillation's minima mirror its maxima about the
        equilibrium (the reflected Poincare points coincide), 0 if not, -1 without oscillation
    growth_rate_1_s : ndarray, shape (m,)  [1/s], exponential rate of the oscillation envelope
        over the record (NaN without oscillation)
    lyapunov_1_s : ndarray, shape (m,)  [1/s], largest Lyapunov exponent of an irregular motion
        (neither growing, decaying nor periodic) over a further t_record; NaN otherwise
    t_record_s : float  [s], recorded time per speed
    nfev : ndarray, shape (m,) of int, right-hand side evaluations
    messages : list of str, one per speed ("" unless it failed)
    poincare_index : ndarray, shape (k,) of int, the speed index of each Poincare point
    poincare_t_s : ndarray, shape (k,)  [s] from the start of the record
    poincare_value : ndarray, shape (k,)  [unit of the coordinate], the coordinate at the point
    poincare_extremum : ndarray, shape (k,) of int, +1 maximum, -1 minimum
    stopped : bool, the ramp stopped at a failed speed
    """

    direction: str
    speeds: np.ndarray
    amplitude_m: np.ndarray
    state: np.ndarray
    period: np.ndarray
    symmetric: np.ndarray
    growth_rate_1_s: np.ndarray
    lyapunov_1_s: np.ndarray
    nfev: np.ndarray
    messages: list[str]
    poincare_index: np.ndarray
    poincare_t_s: np.ndarray
    poincare_value: np.ndarray
    poincare_extremum: np.ndarray
    t_record_s: float
    stopped: bool = False

    def poincare(self, i: int) -> np.ndarray:
        """Signed coordinate values at the Poincare points of speed index ``i``."""
        return self.poincare_value[self.poincare_index == i]

    @property
    def failures(self) -> list[str]:
        return [f"{self.direction} {v:g} m/s: {m}" for v, s, m in zip(self.speeds, self.state, self.messages)
                if s == "failed"]

    @property
    def transient(self) -> np.ndarray:
        """Speeds still growing steadily at the end of the record (no attractor reached), or failed."""
        growing = (self.state == "neither") & (np.nan_to_num(self.growth_rate_1_s) > 0) & np.isnan(self.lyapunov_1_s)
        return (self.state == "failed") | growing

    @property
    def regime(self) -> list[str]:
        """Per speed: "stationary", "period-<p>", "quasi-periodic", "chaotic" (largest Lyapunov
        exponent times t_record above CHAOS_GROWTH), "transient" (neither, not irregular) or "failed"."""
        out = []
        for s, p, lam in zip(self.state, self.period, self.lyapunov_1_s):
            if s == "periodic":
                out.append(f"period-{p}")
            elif s == "neither":
                out.append("transient" if np.isnan(lam) else
                           "chaotic" if lam * self.t_record_s > CHAOS_GROWTH else "quasi-periodic")
            else:
                out.append(str(s))
        return out

    def to_dict(self) -> dict:
        return {
            "speeds": self.speeds,
            "amplitude_m": self.amplitude_m,
            "state": list(self.state),
            "period": self.period,
            "symmetric": [None if v < 0 else bool(v) for v in self.symmetric],
            "regime": self.regime,
            "growth_rate_1_s": self.growth_rate_1_s,
            "lyapunov_1_s": self.lyapunov_1_s,
            "poincare": [self.poincare(i) for i in range(self.speeds.size)],
            "messages": self.messages,
            "stopped": self.stopped,
        }


@dataclass(frozen=True)
class Jump:
    """An amplitude discontinuity between two consecutive speeds of one branch [m/s, unit of the coordinate]."""

    direction: str
    from_speed_m_s: float
    to_speed_m_s: float
    from_amplitude_m: float
    to_amplitude_m: float


@dataclass
class Ramp:
    """Result of :func:`ramp`.

    Attributes
    ----------
    up, down : RampBranch or None (not run)
    coordinate, velocity : the recorded state and the state whose zeros define the Poincare section
    hopf_speed_up_m_s : float  [m/s], first speed of the up-ramp at which the stationary solution
        is lost: the first speed after a stationary one that is periodic, or neither without a
        decaying envelope; NaN if not seen
    nonlinear_critical_speed_m_s : float  [m/s], lowest speed of the down-ramp at which the
        oscillation it started with survives (before the first stationary speed, not counting speeds
        where it was still decaying and had fallen below DECAYED_FRACTION of the amplitude at the speed
        before); NaN if not seen
    jumps : list of Jump
    hysteresis_m_s : list of (low, high)  [m/s], runs of speeds at which the up and down ramps
        both settled (stationary or periodic) on different attractors
    interrupted : bool, stopped by Ctrl-C (the finished speeds are kept)
    errors : list of str, why the ramp stopped when a chunk of speeds failed as a whole (a worker
        process lost, a kernel error): the finished speeds are kept; listed among ``failures``
    """

    model: str
    parameter_set: str
    coordinate: str
    velocity: str
    settings: dict
    up: RampBranch | None
    down: RampBranch | None
    hopf_speed_up_m_s: float = math.nan
    nonlinear_critical_speed_m_s: float = math.nan
    jumps: list[Jump] = field(default_factory=list)
    hysteresis_m_s: list[tuple[float, float]] = field(default_factory=list)
    interrupted: bool = False
    errors: list[str] = field(default_factory=list)

    @property
    def branches(self) -> list[RampBranch]:
        return [b for b in (self.up, self.down) if b is not None]

    @property
    def failures(self) -> list[str]:
        return [f for b in self.branches for f in b.failures] + self.errors

    def to_dict(self) -> dict:
        doc = {"model": self.model, "parameter_set": self.parameter_set, "coordinate": self.coordinate,
               "velocity": self.velocity, "settings": self.settings}
        doc.update({b.direction: b.to_dict() for b in self.branches})
        doc.update({
            "hopf_speed_up_m_s": self.hopf_speed_up_m_s,
            "nonlinear_critical_speed_m_s": self.nonlinear_critical_speed_m_s,
            "jumps": [vars(j) for j in self.jumps],
            "hysteresis_m_s": [list(h) for h in self.hysteresis_m_s],
            "failures": self.failures,
            "interrupted": self.interrupted,
        })
        return doc


def ramp_speeds(vmin: float, vmax: float, step: float) -> np.ndarray:
    """Speeds vmin, vmin + step, ... up to vmax inclusive [m/s] (vmax added if the steps miss it)."""
    check_speed_range(vmin, vmax)
    if not (step > 0 and np.isfinite(step)):
        raise InputError(f"ramp step {step:g} m/s must be positive")
    if step > vmax - vmin:
        raise InputError(f"ramp step {step:g} m/s is larger than the speed range {vmin:g} to {vmax:g} m/s")
    n = int(math.floor((vmax - vmin) / step + 1e-9))
    speeds = vmin + step * np.arange(n + 1)
    if vmax - speeds[-1] > 1e-9 * step:
        speeds = np.append(speeds, vmax)
    speeds[-1] = min(speeds[-1], vmax)
    return speeds


@dataclass(frozen=True)
class _RampChunk:
    """One chunk of speeds [m/s] of one branch, from state ``x0`` (``perturb_first``: perturb it at
    the first speed), with the kernel's ramp options and solver."""

    problem: Problem  # a registered model travels by name (Dask workers rebuild it)
    speeds: list[float]
    x0: np.ndarray
    perturb_first: bool
    options: Any
    solver: Any


def _ramp_chunk(task: _RampChunk) -> _core.RampResult:
    """Run one chunk of speeds of one branch in the kernel (in a thread or a worker process)."""
    return _core.ramp(task.problem.core(), task.speeds, task.x0, perturb_first=task.perturb_first,
                      options=task.options, solver=task.solver)


def _branch(direction: str, parts: list[_core.RampResult], t_record: float, stopped: bool) -> RampBranch:
    offsets = np.cumsum([0] + [len(p.speed) for p in parts])
    cat = (lambda key, dtype=float: np.concatenate([np.asarray(getattr(p, key), dtype=dtype) for p in parts])
           if parts else np.array([], dtype=dtype))
    index = (np.concatenate([np.asarray(p.poincare_index, dtype=int) + o for p, o in zip(parts, offsets)])
             if parts else np.array([], dtype=int))
    return RampBranch(direction, cat("speed"), cat("amplitude"), cat("motion", str),
                      cat("period", int), cat("symmetric", int), cat("growth_rate"), cat("lyapunov"), cat("nfev", int),
                      [m for p in parts for m in p.message], index, cat("poincare_t"), cat("poincare_x"),
                      cat("poincare_extremum", int), t_record, stopped)


def _attractor(b: RampBranch) -> np.ndarray:
    """Amplitude of the attractor at each speed: 0 for a stationary speed (the centred equilibrium)."""
    return np.where(b.state == "stationary", 0.0, b.amplitude_m)


def _jumps(b: RampBranch) -> list[Jump]:
    """Amplitude changes between consecutive settled speeds (transient speeds skipped) that are, per
    speed step, JUMP_FACTOR times larger than the changes beside them."""
    keep = np.flatnonzero(~b.transient)
    a = _attractor(b)[keep]
    if a.size < 2:
        return []
    d = np.abs(np.diff(a)) / np.diff(keep)  # change per speed step
    out = []
    for k in range(d.size):
        dk = abs(a[k + 1] - a[k])
        if not dk > ATTRACTOR_TOL * max(a[k], a[k + 1]):
            continue
        beside = [d[j] for j in (k - 1, k + 1) if 0 <= j < d.size]
        if d[k] > JUMP_FACTOR * max(beside, default=0.0):
            i, j = keep[k], keep[k + 1]
            out.append(Jump(b.direction, float(b.speeds[i]), float(b.speeds[j]), float(a[k]), float(a[k + 1])))
    return out


def _hysteresis(up: RampBranch, down: RampBranch) -> list[tuple[float, float]]:
    """Runs of speeds where both branches settled (stationary or periodic), on different attractors."""
    du = {float(v): i for i, v in enumerate(up.speeds)}
    au_all, ad_all = _attractor(up), _attractor(down)
    settled = ("stationary", "periodic")
    rows = []
    for j, v in enumerate(down.speeds):
        i = du.get(float(v))
        if i is None or up.state[i] not in settled or down.state[j] not in settled:
            continue
        au, ad = au_all[i], ad_all[j]
        rows.append((float(v), abs(au - ad) > ATTRACTOR_TOL * max(au, ad)))
    rows.sort()
    runs: list[tuple[float, float]] = []
    start = prev = None
    for v, differ in rows + [(math.inf, False)]:
        if differ and start is None:
            start = v
        if not differ and start is not None:
            runs.append((start, prev))
            start = None
        prev = v
    return runs


def _landmarks(r: Ramp) -> None:
    r.hopf_speed_up_m_s = r.nonlinear_critical_speed_m_s = math.nan
    if r.up is not None:
        s, g = r.up.state, r.up.growth_rate_1_s
        for k in range(1, s.size):
            decaying = s[k] == "neither" and g[k] < 0  # still heading for the stationary solution
            if s[k] not in ("stationary", "failed") and not decaying and "stationary" in s[:k]:
                r.hopf_speed_up_m_s = float(r.up.speeds[k])
                break
    if r.down is not None:
        s, g, a = r.down.state, r.down.growth_rate_1_s, r.down.amplitude_m
        if s.size and s[0] not in ("stationary", "failed"):
            for k in range(1, s.size):
                if s[k] == "stationary":
                    # the last speed with a sustained oscillation: skip speeds where it was still
                    # decaying and had fallen below DECAYED_FRACTION of the amplitude before
                    last = k - 1
                    while (last > 0 and s[last] == "neither" and g[last] < 0
                           and a[last] < DECAYED_FRACTION * a[last - 1]):
                        last -= 1
                    if s[last] != "failed":
                        r.nonlinear_critical_speed_m_s = float(r.down.speeds[last])
                    break
    r.jumps = [j for b in r.branches for j in _jumps(b)]
    r.hysteresis_m_s = _hysteresis(r.up, r.down) if r.up is not None and r.down is not None else []


@dataclass(frozen=True)
class RampOptions:
    """Settings of :func:`ramp`.

    vmin_m_s, vmax_m_s, step_m_s : float  [m/s]
        The speeds vmin, vmin + step, ... vmax (:func:`ramp_speeds`).
    direction : "up", "down" or "both"
    t_settle_s, t_record_s : float  [s]
        Transient discarded and time recorded at each speed.
    coordinate : str, optional
        The recorded coordinate (None: :func:`~railhopf.analysis._common.default_coordinate`).
    init : mapping  state name -> value [SI] at the first speed (zeros elsewhere)
    perturbation : float  [unit of the coordinate]
        Offset of the coordinate from its equilibrium after a stationary speed, at the first speed and
        after a failure, so that a loss of stability shows.
    max_amplitude : float  [m or rad]
        A displacement coordinate beyond it fails the speed.
    on_failure : "stop" (the branch stops) or "continue" (it goes on from the equilibrium)
    workers : int  >= 2 runs the two branches in parallel (threads or processes)
    rtol, atol : float  tolerances of the adaptive integrator (absolute in m and rad)
    periodic_tol : float  relative tolerance of the Poincare points of a periodic motion [-]
    max_period : int  longest period (in Poincare points) classified as periodic
    chunk : int, optional  speeds per kernel call (None: from the number of speeds)
    method : "adaptive" (Dormand-Prince 5(4)), "ros34pw2" or "auto", the integrator (docs/integrators.md)
    """

    vmin_m_s: float
    vmax_m_s: float
    step_m_s: float
    direction: Literal["up", "down", "both"] = "both"
    t_settle_s: float = T_SETTLE_S
    t_record_s: float = T_RECORD_S
    coordinate: str | None = None
    init: Mapping[str, float] = field(default_factory=dict)
    perturbation: float = PERTURBATION
    max_amplitude: float = MAX_AMPLITUDE
    on_failure: Literal["stop", "continue"] = "stop"
    workers: int = WORKERS
    rtol: float = RTOL
    atol: float = ATOL
    periodic_tol: float = 1e-3
    max_period: int = 8
    chunk: int | None = None
    method: str = INTEGRATOR

    def check(self) -> np.ndarray:
        """The ramp's speeds [m/s]; one-line errors for settings out of range."""
        speeds = ramp_speeds(self.vmin_m_s, self.vmax_m_s, self.step_m_s)
        if self.direction not in ("up", "down", "both"):
            raise InputError(f"unknown direction '{self.direction}' (up, down or both)")
        if self.on_failure not in ("stop", "continue"):
            raise InputError(f"unknown on-failure '{self.on_failure}' (stop or continue)")
        if not (self.t_settle_s >= 0 and np.isfinite(self.t_settle_s)):
            raise InputError(f"t-settle {self.t_settle_s:g} s must not be negative")
        if not (self.t_record_s > 0 and np.isfinite(self.t_record_s)):
            raise InputError(f"t-record {self.t_record_s:g} s must be positive")
        if not self.max_amplitude > 0:
            raise InputError(f"max-amplitude {self.max_amplitude:g} must be positive")
        if not (self.perturbation >= 0 and np.isfinite(self.perturbation)):
            raise InputError(f"perturbation {self.perturbation:g} must not be negative")
        if self.workers < 1:
            raise InputError(f"workers = {self.workers} must be at least 1")
        check_tolerances(self.rtol, self.atol)
        check_integrator(self.method)
        if not (self.periodic_tol > 0 and self.max_period >= 1):
            raise InputError(f"periodic_tol = {self.periodic_tol:g} must be positive and max_period = "
                             f"{self.max_period} at least 1")
        return speeds


def ramp(problem: Problem, opts: RampOptions, *, progress: Callable[[str, int], None] | None = None,
         on_update: Callable[[Ramp], None] | None = None, executor: Executor | None = None,
         keep_partial: bool = True) -> Ramp:
    """Stepped speed ramp from ``vmin`` to ``vmax`` [m/s] in steps of ``step`` [m/s], up, down or both
    (:class:`RampOptions`).

    At each speed: integrate ``t_settle`` + ``t_record`` [s] from the carried state, record over
    the last ``t_record`` the Poincare points where the velocity of ``coordinate`` is zero, and
    classify the motion. The first speed starts from ``init``. After a stationary speed, at the
    first speed, and after a failure, the coordinate is set to its equilibrium value plus
    ``perturbation``, so that a loss of stability shows. A speed fails if the integration fails or
    any displacement coordinate of the model exceeds ``max_amplitude``; the branch then stops or
    goes on from the equilibrium (``on_failure``). ``progress(direction, n)``
    is called as speeds finish, ``on_update(ramp)`` with the partial result after each chunk of
    speeds. On Ctrl-C the finished speeds are kept and the result is marked ``interrupted``
    (``keep_partial=False``: the interruption is raised, for a method chain that must not use it).
    ``executor`` (e.g. a :class:`~railhopf.executors.DaskExecutor`) runs the branches' chunks
    instead of the pool chosen by ``workers``; the results are the same.
    """
    plugin, pset = problem.plugin, problem.params
    speeds = opts.check()
    vmin, vmax, step, direction = opts.vmin_m_s, opts.vmax_m_s, opts.step_m_s, opts.direction
    t_settle, t_record, init, on_failure = opts.t_settle_s, opts.t_record_s, opts.init, opts.on_failure
    max_amplitude, perturbation, rtol, atol = opts.max_amplitude, opts.perturbation, opts.rtol, opts.atol
    coordinate, workers, chunk = opts.coordinate, opts.workers, opts.chunk
    coordinate = coordinate or default_coordinate(plugin)
    velocity = plugin.velocity_of(coordinate)
    x0 = initial_state(plugin, init or {})
    core = problem.core()
    ramp_options = _core.RampOptions(
        coordinate=plugin.states.index(coordinate), velocity=plugin.states.index(velocity),
        limited=[plugin.states.index(c) for c in plugin.mode_coordinates], names=list(plugin.states),
        t_settle=t_settle, t_record=t_record, max_amplitude=max_amplitude, perturbation=perturbation,
        periodic_tol=opts.periodic_tol, max_period=opts.max_period, stop_on_failure=on_failure == "stop")
    solver = _core.Solver(method=kernel_method(opts.method), rtol=rtol, atol=atol)
    settings = {"vmin_m_s": vmin, "vmax_m_s": vmax, "step_m_s": step, "direction": direction,
                "t_settle_s": t_settle, "t_record_s": t_record, "perturbation": perturbation,
                "max_amplitude": max_amplitude, "on_failure": on_failure, "rtol": rtol, "atol": atol,
                "init": dict(init or {})}
    if opts.method != INTEGRATOR:  # recorded when not the default (the stored documents predate the option)
        settings["method"] = opts.method
    directions = ["up", "down"] if direction == "both" else [direction]
    order = {"up": speeds, "down": speeds[::-1]}
    chunk = chunk or int(np.clip(math.ceil(speeds.size / 40), 1, 10))
    # Per branch: the speeds still to run, the carried state, the perturbation flag, finished chunks.
    todo = {d: list(order[d]) for d in directions}
    state = {d: (x0, bool(np.array_equal(x0, core.equilibrium(float(order[d][0]))))) for d in directions}
    parts: dict[str, list[_core.RampResult]] = {d: [] for d in directions}
    stopped = {d: False for d in directions}
    result = Ramp(plugin.name, pset.name, coordinate, velocity, settings, None, None)

    def assemble() -> Ramp:
        for d in directions:
            setattr(result, d, _branch(d, parts[d], t_record, stopped[d]))
        _landmarks(result)
        return result

    owned = executor is None  # an executor given by the caller is the caller's to close
    if owned:
        parallel = workers >= 2 and len(directions) == 2
        executor = (ThreadPoolExecutor(2) if core.thread_safe else local_executor(2)) if parallel else SerialExecutor()
    try:
        with executor if owned else contextlib.nullcontext():
            try:
                while True:
                    live = [d for d in directions if todo[d] and not stopped[d]]
                    if not live:
                        break
                    tasks = [_RampChunk(problem, todo[d][:chunk], *state[d], ramp_options, solver) for d in live]
                    for d, out in zip(live, executor.map(_ramp_chunk, tasks)):
                        n = len(out.speed)
                        del todo[d][:n]
                        parts[d].append(out)
                        state[d] = (np.asarray(out.x_last), bool(out.perturb_next))
                        stopped[d] = bool(out.stopped)
                        if progress is not None:
                            progress(d, n)
                    if on_update is not None:
                        on_update(assemble())
            except KeyboardInterrupt:
                result.interrupted = True
                _core.request_stop()  # the other branch's thread stops too
                if not keep_partial:
                    raise
            except Exception as exc:  # noqa: BLE001 - a chunk failed as a whole: keep the finished speeds
                result.errors.append(f"ramp stopped after the speeds shown: {type(exc).__name__}: {exc}")
                _core.request_stop()
    finally:
        _core.request_stop(False)
    return assemble()
