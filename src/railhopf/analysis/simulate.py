"""Time simulation of a model at constant speed."""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from railhopf import _core
from railhopf.analysis._common import ATOL, INTEGRATORS, RTOL, check_tolerances, initial_state, kernel_method
from railhopf.errors import AnalysisError, InputError
from railhopf.problem import Problem

__all__ = ["SimulateOptions", "Simulation", "simulate", "simulate_chunks", "Chunk", "SimulationSummary",
           "DIVERGENCE_BOUND", "MAX_HISTORY_POINTS", "CHUNK_POINTS", "output_points", "LiftOffWatch", "LIFTOFF_LIMIT_S"]

#: Output points per kernel call of a simulation computed in pieces (bounds its memory).
CHUNK_POINTS = 100_000
#: Most output points :func:`simulate` returns in memory; longer runs go through :func:`simulate_chunks`.
MAX_HISTORY_POINTS = 2_000_000
#: A mode coordinate (displacement [m] or angle [rad]) beyond this marks a diverged run.
DIVERGENCE_BOUND = 1.0
#: Output step [s] and RK4 step [s] unless given.
OUTPUT_DT_S = 1e-3
RK4_DT_S = 1e-4
#: Longest loss of contact [s] of a wheel that carries its load (a penetration output ``d<wheel>_m``)
#: before a simulation reports a derailment risk (as ``railhopf joint``).
LIFTOFF_LIMIT_S = 0.01
#: Classical RK4 is stable for |h lambda| up to about 2.785 (real axis); larger fixed steps are refused.
RK4_STABILITY = 2.785


@dataclass
class Simulation:
    """A time history.

    t : ndarray, shape (m,)  [s]
    x : ndarray, shape (m, n_states)  [SI units of each state]
    outputs : dict name -> ndarray, shape (m,), the model's derived quantities (e.g. wheel loads
        ``Q1L_N`` and guiding forces ``Y1L_N`` [N]); empty for models without outputs
    """

    model: str
    parameter_set: str
    speed_m_s: float
    method: str
    state_names: tuple[str, ...]
    t: np.ndarray
    x: np.ndarray
    nfev: int
    outputs: dict[str, np.ndarray] = field(default_factory=dict)

    def state(self, name: str) -> np.ndarray:
        """Time series of one state."""
        try:
            return self.x[:, self.state_names.index(name)]
        except ValueError:
            raise InputError(f"unknown state '{name}'; states: {', '.join(self.state_names)}") from None

    status: str = "success"  # or "diverged" (kept with allow_divergence)
    message: str = ""

    def derailment_quotients(self) -> dict[str, np.ndarray]:
        """|Y|/Q of every wheel with guiding force Y<wheel>_N and wheel load Q<wheel>_N outputs."""
        return derailment_quotients(self.outputs)

    def amplitude(self, name: str, t_from: float = 0.0) -> float:
        """Largest |value| of state ``name`` from time ``t_from`` on."""
        return float(np.max(np.abs(self.state(name)[self.t >= t_from])))


def derailment_quotients(outputs: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
    """|Y|/Q of every wheel with guiding force Y<wheel>_N and wheel load Q<wheel>_N outputs (0 where the wheel
    carries no load: lifted off, it has no guiding force either)."""
    return {f"YQ{k[1:-2]}": np.divide(np.abs(v), q, out=np.zeros(np.shape(v)), where=q > 0)
            for k, v in outputs.items() if k.startswith("Y") and (q := outputs.get("Q" + k[1:])) is not None}


@dataclass
class Chunk:
    """A piece of a time history: t (m,) [s], x (m, n_states), outputs name -> (m,); ``status`` is
    "running" except on the last piece ("success", "diverged" or "interrupted"), ``message`` says why."""

    t: np.ndarray
    x: np.ndarray
    outputs: dict[str, np.ndarray]
    nfev: int
    status: str = "running"
    message: str = ""


class LiftOffWatch:
    """The losses of contact (negative penetration, ends interpolated linearly) of the wheels with a
    penetration output ``d<wheel>_m``, piece by piece: ``count`` of them, and ``risk``, the first one
    longer than ``limit_s`` [s]: (wheel, start [s], duration [s], position [m] = speed x start)."""

    def __init__(self, speed_m_s: float, limit_s: float = LIFTOFF_LIMIT_S):
        self.speed, self.limit = speed_m_s, limit_s
        self.count = 0
        self.risk: tuple[str, float, float, float] | None = None
        self._last: dict[str, tuple[float, float]] = {}
        self._start: dict[str, float] = {}

    def add(self, t: np.ndarray, outputs: Mapping[str, np.ndarray]) -> None:
        for key, d in outputs.items():
            if not (key.startswith("d") and key.endswith("_m")) or not t.size:
                continue
            wheel = key[1:-2]
            tt, dd = (np.r_[self._last[wheel][0], t], np.r_[self._last[wheel][1], d]) if wheel in self._last else (t, d)
            if wheel not in self._last and dd[0] < 0:
                self._begin(wheel, float(tt[0]))
            self._last[wheel] = (float(t[-1]), float(d[-1]))
            off = dd < 0
            for i in np.flatnonzero(off[1:] != off[:-1]) + 1:
                tc = float(tt[i - 1] + (tt[i] - tt[i - 1]) * dd[i - 1] / (dd[i - 1] - dd[i]))
                if off[i]:
                    self._begin(wheel, tc)
                else:
                    self._check(wheel, self._start.pop(wheel), tc)
            if wheel in self._start:  # still off at the end of the piece
                self._check(wheel, self._start[wheel], float(t[-1]))

    def _begin(self, wheel: str, t: float) -> None:
        self._start[wheel] = t
        self.count += 1

    def _check(self, wheel: str, start: float, end: float) -> None:
        if self.risk is None and end - start > self.limit:
            self.risk = (wheel, start, end - start, self.speed * start)

    def message(self) -> str:
        """The derailment risk in one line ("" without one)."""
        if self.risk is None:
            return ""
        wheel, start, duration, position = self.risk
        return (f"derailment risk: wheel {wheel} lifted off for more than {self.limit * 1e3:.3g} ms ({duration * 1e3:.3g} "
                f"ms seen) from t = {start:.6g} s, {position:.6g} m along the track")


class SimulationSummary:
    """Amplitudes, final state and output ranges of a simulation accumulated piece by piece
    (the CLI's summary without holding the history); ``liftoff`` the losses of contact."""

    def __init__(self, state_names: tuple[str, ...], t_from: float, liftoff: LiftOffWatch | None = None):
        self.state_names, self.t_from = state_names, t_from
        self.liftoff = liftoff or LiftOffWatch(0.0)
        n = len(state_names)
        self.max_abs = np.zeros(n)
        self.max_abs_late = np.zeros(n)
        self.ranges: dict[str, list[float]] = {}
        self.points = self.nfev = 0
        self.final_state = np.zeros(n)
        self.t_last = 0.0
        self.status, self.message = "running", ""

    def add(self, c: Chunk) -> None:
        self.points += c.t.size
        self.nfev += c.nfev
        self.status, self.message = c.status, c.message
        if not c.t.size:
            return
        self.liftoff.add(c.t, c.outputs)
        late = c.t >= self.t_from
        a = np.abs(c.x)
        self.max_abs = np.fmax(self.max_abs, a.max(axis=0))
        if late.any():
            self.max_abs_late = np.fmax(self.max_abs_late, a[late].max(axis=0))
            for k, v in {**c.outputs, **derailment_quotients(c.outputs)}.items():
                lo, hi = float(np.min(v[late])), float(np.max(v[late]))
                old = self.ranges.get(k, [lo, hi])
                self.ranges[k] = [min(lo, old[0]), max(hi, old[1])]
        self.final_state = c.x[-1].copy()
        self.t_last = float(c.t[-1])


def output_points(t_end: float, output_dt: float) -> int:
    """Number of output points of a simulation to ``t_end`` [s] every ``output_dt`` [s]."""
    return int(np.floor(t_end / output_dt + 1e-9)) + 1 + (1 if np.floor(t_end / output_dt + 1e-9) * output_dt < t_end else 0)


def _check_settings(speed, t_end, output_dt, method, dt, rtol, atol) -> None:
    if not (speed > 0 and np.isfinite(speed)):
        raise InputError(f"speed {speed:g} m/s must be positive")
    if not (t_end > 0 and np.isfinite(t_end)):
        raise InputError(f"t-end {t_end:g} s must be positive")
    if not (output_dt > 0 and np.isfinite(output_dt)):
        raise InputError(f"output step {output_dt:g} s must be positive")
    if method not in INTEGRATORS + ("rk4",):
        raise InputError(f"unknown method '{method}' ({', '.join(INTEGRATORS + ('rk4',))})")
    if method == "rk4" and not (dt > 0 and np.isfinite(dt)):
        raise InputError(f"step {dt:g} s must be positive")
    if method == "rk4" and output_dt > dt and abs(output_dt / dt - round(output_dt / dt)) > 1e-9 * output_dt / dt:
        # (an output step below the RK4 step gives a point every step)
        raise InputError(f"output step {output_dt:g} s must be a whole multiple of the RK4 step {dt:g} s")
    check_tolerances(rtol, atol)


@dataclass(frozen=True)
class SimulateOptions:
    """Settings of :func:`simulate` and :func:`simulate_chunks`.

    speed_m_s : float  [m/s], the constant speed
    t_end_s : float  [s], the end time
    init : mapping  state name -> initial value [SI] added to the model's equilibrium (zero for most
        models; the static deflections of wheelset-vertical), the equilibrium elsewhere
    method : "adaptive" (Dormand-Prince 5(4), ``rtol``/``atol``, dense output), "ros34pw2"
        (Rosenbrock-W, stiff systems), "auto" (the two switched as the stiffness asks,
        docs/integrators.md) or "rk4" (classical Runge-Kutta 4 with step ``dt_s``, as in
        Talingthaisong et al. (2023))
    output_dt_s : float  [s], output step
    dt_s : float  [s], RK4 step
    rtol, atol : float  relative and absolute (m, rad) tolerances of the adaptive integrator
    bound : float  [m or rad], a mode coordinate beyond it is a divergence
    chunk_points : int  output points per piece of :func:`simulate_chunks`
    allow_divergence : bool  :func:`simulate` keeps a diverged run (status "diverged") instead of raising
    """

    speed_m_s: float
    t_end_s: float
    init: Mapping[str, float] = field(default_factory=dict)
    method: Literal["adaptive", "ros34pw2", "auto", "rk4"] = "adaptive"
    output_dt_s: float = OUTPUT_DT_S
    dt_s: float = RK4_DT_S
    rtol: float = RTOL
    atol: float = ATOL
    bound: float = DIVERGENCE_BOUND
    chunk_points: int = CHUNK_POINTS
    allow_divergence: bool = False


def simulate_chunks(problem: Problem, opts: SimulateOptions) -> Iterator[Chunk]:
    """The time history of :func:`simulate` in pieces of at most ``chunk_points`` output points
    (bounded memory whatever ``t_end``; a run of one piece is the same as one kernel call).

    The run stops early with status "diverged" at the first output point where a state is not
    finite or a mode coordinate exceeds ``bound`` [m or rad] (that point included). On Ctrl-C or
    SIGTERM the last piece holds the points computed so far, status "interrupted", and the
    interruption is raised when the next piece is asked for. A fixed RK4 step above the stability
    limit of the linearised model (2.785 / max |eigenvalue|) is refused.
    """
    speed, t_end, init, method = opts.speed_m_s, opts.t_end_s, opts.init, opts.method
    output_dt, dt, rtol, atol = opts.output_dt_s, opts.dt_s, opts.rtol, opts.atol
    bound, chunk_points = opts.bound, opts.chunk_points
    _check_settings(speed, t_end, output_dt, method, dt, rtol, atol)
    plugin = problem.plugin
    offset = initial_state(plugin, init or {})
    core = problem.core()
    x = np.asarray(core.equilibrium(float(speed))) + offset  # init: displacements from the static equilibrium
    if method == "rk4":
        ev = np.asarray(_core.eigen(core, float(speed)).values)
        fastest = float(np.max(np.abs(ev))) if ev.size else 0.0
        if np.isfinite(fastest) and dt * fastest > RK4_STABILITY:
            raise InputError(f"RK4 step {dt:g} s is above the stability limit {RK4_STABILITY / fastest:.3g} s of "
                             f"{plugin.name} at {speed:g} m/s (fastest eigenvalue |lambda| = {fastest:.4g} 1/s)")
    n_out = int(np.floor(t_end / output_dt + 1e-9))
    size = n_out + 1 + (1 if n_out * output_dt < t_end else 0)  # output times k output_dt, then t_end

    def grid(a: int, b: int) -> np.ndarray:
        """Output times a..b (inclusive) of the grid, made piece by piece (it may not fit in memory)."""
        t = np.arange(a, b + 1) * output_dt
        if b == size - 1 and size > n_out + 1:
            t[-1] = t_end
        return t

    limited = [plugin.states.index(c) for c in plugin.mode_coordinates]
    names = core.output_names
    every = max(1, int(round(output_dt / dt)))
    first, t0 = 0, 0.0
    while first < size:
        last = min(size - 1, first + chunk_points - 1)
        if method != "rk4":
            times = grid(first, last)
            t1 = float(times[-1]) if last < size - 1 else t_end
            sol = _core.integrate(core, speed, t0, x, t1,
                                  solver=_core.Solver(method=kernel_method(method), rtol=rtol, atol=atol),
                                  save_at=_core.SaveAt(t=times), keep_partial=True)
        else:
            steps = every * (last - first + (0 if first == 0 else 1)) if last < size - 1 else None
            t1 = t0 + steps * dt if steps is not None else t_end
            sol = _core.integrate(core, speed, t0, x, t1, solver=_core.Solver(method="rk4", step=dt),
                                  save_at=_core.SaveAt(every=every), keep_partial=True)
        t, xs = np.asarray(sol.t), np.asarray(sol.x)
        if first > 0 and method == "rk4":
            t, xs = t[1:], xs[1:]  # the start point was the last point of the previous piece
        status, message = sol.status, sol.message
        bad = ~np.isfinite(xs).all(axis=1) | (np.abs(xs[:, limited]) > bound).any(axis=1)
        if bad.any():
            k = int(np.argmax(bad))
            over = ~np.isfinite(xs[k])
            over[limited] |= np.abs(xs[k, limited]) > bound
            j = int(np.argmax(over))
            t, xs = t[: k + 1], xs[: k + 1]
            state = plugin.states[j]
            status, message = "diverged", (f"diverged at t = {t[-1]:.6g} s: {state} = {xs[-1, j]:.3g} "
                                           f"{plugin.unit_of(state)}, beyond the bound of {bound:g} {plugin.unit_of(state)}")
        elif status == "non_finite_state":
            status, message = "diverged", f"diverged: {message}"
        elif status not in ("success", "interrupted"):  # the history so far is kept, marked failed
            status, message = "failed", f"integration of {plugin.name} at {speed:g} m/s failed: {message}"
        values = core.outputs(t, xs, speed) if names and t.size else np.zeros((t.size, len(names)))
        done = status != "success" or last == size - 1
        chunk = Chunk(t, xs, {n: values[:, i] for i, n in enumerate(names)}, int(sol.nfev),
                      status if done else "running", message if done else "")
        yield chunk
        if status == "interrupted":
            raise sol.interrupt or KeyboardInterrupt()
        if done:
            return
        first, t0, x = last + 1, float(sol.t_last), np.asarray(sol.x_last)


def simulate(problem: Problem, opts: SimulateOptions) -> Simulation:
    """Integrate from the state ``init`` (zeros elsewhere) at constant speed [m/s] to ``t_end`` [s].

    ``method="adaptive"``: Dormand-Prince 5(4) with tolerances ``rtol``/``atol``, output every
    ``output_dt`` by dense output (``"ros34pw2"``, ``"auto"``: the stiff integrator, or the two
    switched, docs/integrators.md). ``method="rk4"``: classical Runge-Kutta 4 with step ``dt``
    (as in Talingthaisong et al. 2023), output every ``output_dt``. An integrator failure ends the history where it
    happened with status "failed" and the integrator's message. Raises :class:`AnalysisError` on
    divergence (a mode coordinate beyond ``DIVERGENCE_BOUND`` m or rad) unless ``allow_divergence``
    (the result then has status "diverged" and ends there). Histories beyond ``MAX_HISTORY_POINTS``
    points are refused: use :func:`simulate_chunks`.
    """
    speed, t_end, output_dt = opts.speed_m_s, opts.t_end_s, opts.output_dt_s
    _check_settings(speed, t_end, output_dt, opts.method, opts.dt_s, opts.rtol, opts.atol)
    points = output_points(t_end, output_dt)
    if points > MAX_HISTORY_POINTS:
        raise InputError(f"t-end/output-dt = {points} output points exceed {MAX_HISTORY_POINTS} held in memory; "
                         "raise the output step or stream the history (simulate_chunks, or `railhopf simulate --out`)")
    plugin, pset = problem.plugin, problem.params
    chunks = list(simulate_chunks(problem, opts))
    last = chunks[-1]
    if last.status == "diverged" and not opts.allow_divergence:
        raise AnalysisError(f"simulation of {plugin.name} at {speed:g} m/s {last.message}")
    outputs = {k: np.concatenate([c.outputs[k] for c in chunks]) for k in last.outputs}
    return Simulation(plugin.name, pset.name, speed, opts.method, plugin.states, np.concatenate([c.t for c in chunks]),
                      np.concatenate([c.x for c in chunks]), sum(c.nfev for c in chunks), outputs,
                      "success" if last.status == "success" else last.status, last.message)
