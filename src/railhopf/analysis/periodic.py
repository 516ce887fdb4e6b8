"""Periodic orbits by multiple shooting, their Floquet multipliers, and pseudo-arclength continuation
of the branch of periodic orbits in the speed (or any model parameter).

Method (docs/continuation.md):

* Unknowns y = (x_0, ..., x_{m-1}, T, p): the states at the starts of m shooting segments [SI], the
  period T [s] and the continuation parameter p (the speed V [m/s] by default). Equations:
  phi(x_i, T/m; p) - x_{i+1 mod m} = 0 (the flow of the kernel's integrator over one segment) and the
  phase condition x_0[v] = 0, a Poincare section where the velocity v of the chosen coordinate
  vanishes (an extremum of the coordinate).
* The flow is integrated with fixed Dormand-Prince steps (a number per segment chosen from an
  adaptive run at the start of each solve and held during it), so that the discrete flow is a
  smooth function of (x, T, p) and Newton's method converges quadratically on smooth models.
  Jacobian: one kernel call per segment (``_core.shooting_segment``) integrates the flow with its
  derivative in x and V by internal differentiation (central differences of f along each stage's
  sensitivity; columns over THREADS threads); dphi/dT = f(phi) / m exactly. The monodromy matrix
  is the product of the segments' state Jacobians; its eigenvalues are the Floquet multipliers; the
  one nearest +1 is the trivial multiplier (reported, its distance from 1 is a check of the
  accuracy). Along the branch the corrector is the chord method on the last point's Jacobian.
* Continuation: Keller's pseudo-arclength method in scaled variables (states by the amplitude
  scale times the start orbit's shape, T by the start period, p by ``parameter_scale``), predictor
  along the tangent (the null vector of the (N, N+1) Jacobian), Newton corrector on the
  arclength hyperplane; the step grows after fast convergence, shrinks after slow, halves after a
  failure (Newton not converging, an integration failing) down to ``ds_min``, where the run stops
  with a status. Folds (LP): sign change of the tangent's p-component, located by the Illinois
  method on the arclength step to |t_p| < 1e-9. Period doubling (PD): sign change of
  det(M + I); Neimark-Sacker (NS): a complex pair crossing |mu| = 1; branch point (BP): a real
  multiplier through +1 without a fold (on a symmetric cycle of an odd model, x(T/2) = -x(0):
  symmetry breaking); all located by the same method on their test functions. ``switch`` follows
  the branch bifurcating at a PD (doubled period) or BP point.

References: Keller (1977), Numerical solution of bifurcation and nonlinear eigenvalue problems;
Seydel, Practical Bifurcation and Stability Analysis, 3rd ed. (2010), ch. 7; Kuznetsov, Elements of
Applied Bifurcation Theory, 3rd ed. (2004), ch. 7 and 10; Bock (1981), internal numerical
differentiation; Swift & Wiesenfeld (1984), symmetry breaking of symmetric cycles.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from railhopf import _core
from railhopf.analysis._common import (MAX_AMPLITUDE, SCAN_STEP_M_S, VMAX_M_S, VMIN_M_S, check_speed_range,
                                       default_coordinate, initial_state)
from railhopf.errors import AnalysisError, InputError
from railhopf.problem import Problem

__all__ = ["PeriodicOrbit", "ShootingProblem", "Continuation", "ContinuationBranch", "SpecialPoint",
           "periodic_orbit", "continue_orbits", "SPEED", "ContinuationOptions", "OrbitOptions", "FromHopf", "FromState",
           "FromOrbit", "FromSwitch", "Start"]

#: Name of the speed as continuation parameter.
SPEED = "speed"
#: Newton: most iterations per solve, residual tolerance (scaled by the state scales).
NEWTON_MAX_ITER = 12
NEWTON_TOL = 1e-9
#: Chord iterations of a continuation step: at most this many; the Jacobian is recomputed when the
#: residual falls by less than this factor per iteration.
CHORD_MAX_ITER = 16
CHORD_RATE = 0.5
#: Step control: the step grows x1.5 after at most CHORD_FAST chord iterations, shrinks x0.6 after
#: CHORD_SLOW or more (or a recomputed Jacobian).
CHORD_FAST = 6
CHORD_SLOW = 10
#: Location of special points: the Illinois method stops when its arclength moves by less than
#: LOCATE_TOL times the step or the solution by less than LOCATE_TOL of its scales (a test function
#: that is noisy: non-smooth contact), or after LOCATE_MAX_ITER trials.
LOCATE_TOL = 1e-7
LOCATE_MAX_ITER = 10
#: A BP is reported only where the trivial multiplier lies within this of 1 (elsewhere, e.g. on a
#: contact table's jumps, a second multiplier near +1 cannot be told from it).
BP_TRIVIAL_TOL = 1e-2
#: A fold is located when the tangent's scaled p-component is below this.
LP_TOL = 1e-9
#: Relative step of the central differences of the flow (times the scale of each unknown).
FD_STEP = 1e-5
#: Tolerances of the adaptive run that sets the number of fixed steps (and of the settling runs).
SHOOTING_RTOL = 1e-8
SHOOTING_ATOL = 1e-10
#: Fixed integration steps per period: this many times the adaptive integrator's accepted steps.
STEP_FACTOR = 1.0
#: Threads of the kernel's shooting Jacobian (its columns are split over them) unless
#: ``RAILHOPF_THREADS`` says otherwise (:func:`kernel_threads`); the study executors set that to 1
#: in their worker processes.
THREADS = min(2, os.cpu_count() or 1)


def kernel_threads() -> int:
    """Threads of the shooting Jacobian: ``RAILHOPF_THREADS`` if set (a positive integer, else a
    one-line error), else :data:`THREADS`."""
    text = os.environ.get("RAILHOPF_THREADS", "").strip()
    if not text:
        return THREADS
    if not (text.isdigit() and int(text) >= 1):
        raise InputError(f"RAILHOPF_THREADS = '{text}' must be a positive integer (threads of the shooting Jacobian)")
    return int(text)
#: Least cosine between the tangents of consecutive points; a sharper turn halves the step.
MIN_TANGENT_COS = 0.95


class _FlowError(Exception):
    """An integration of a shooting segment failed (step size underflow, model error, ...)."""


class _StopRequested(Exception):
    """The kernel stopped on ``_core.request_stop`` (a CPU budget), not on a signal: a signal's
    KeyboardInterrupt is raised by the kernel call itself."""


class ShootingProblem:
    """The multiple-shooting equations of one model: residual, Jacobian, monodromy matrix.

    ``parameter``: ``"speed"`` or the name of a model parameter (the kernel model is rebuilt per value).
    """

    def __init__(self, problem: Problem, parameter: str, velocity: int, speed: float,
                 segments: int = 1, rtol: float = SHOOTING_RTOL, atol: float = SHOOTING_ATOL):
        self.problem, self.parameter, self.v = problem, parameter, velocity
        plugin = self.plugin = problem.plugin
        self.speed, self.m, self.rtol, self.atol = speed, segments, rtol, atol
        self.n = len(plugin.states)
        self.steps = 0  # fixed steps per segment (0: adaptive)
        self.method = "dopri5"  # the kernel's integrator: dopri5, or ros34pw2 for a stiff model (docs/integrators.md)
        self.threads = kernel_threads()
        self._cores: dict[float, object] = {}
        self.nfev = 0

    def core(self, p: float):
        if self.parameter == SPEED:
            key = 0.0
            if key not in self._cores:
                self._cores[key] = self.problem.core()
            return self._cores[key]
        if p not in self._cores:
            if len(self._cores) > 8:
                self._cores.clear()
            values = dict(self.problem.values)
            values[self.parameter] = p
            self._cores[p] = self.problem.core(values)
        return self._cores[p]

    def speed_of(self, p: float) -> float:
        return p if self.parameter == SPEED else self.speed

    def flow(self, x: np.ndarray, t: float, p: float, events: list[_core.Event]) -> _core.Solution:
        """The kernel's solution from x over t [s] at parameter p with events (fixed steps when ``steps``)."""
        if not t > 0:
            raise _FlowError(f"the period became {t * self.m:.3g} s at {self.parameter} = {p:.8g}")
        solver = (_core.Solver(method=self.method, step=t / self.steps) if self.steps
                  else _core.Solver(method=self.method, rtol=self.rtol, atol=self.atol))
        sol = _core.integrate(self.core(p), self.speed_of(p), 0.0, x, t, solver=solver, events=events)
        self.nfev += int(sol.nfev)
        if sol.status != "success":
            raise _FlowError(f"integration failed at {self.parameter} = {p:.8g}: {sol.message or sol.status}")
        return sol

    def segment(self, x: np.ndarray, t: float, p: float, jacobian: bool = False, fd_step: np.ndarray | None = None):
        """The fixed-step flow over t [s] from x at parameter p and, with ``jacobian``, its derivative in x
        (and in the speed as last column when the speed is the parameter): one kernel call
        (``_core.shooting_segment``, the derivative of the discrete flow by internal differentiation)."""
        if not t > 0:
            raise _FlowError(f"the period became {t * self.m:.3g} s at {self.parameter} = {p:.8g}")
        speed_col = jacobian and self.parameter == SPEED
        r = _core.shooting_segment(
            self.core(p), self.speed_of(p), x, t, steps=self.steps, jacobian=jacobian, speed_column=speed_col,
            fd_step=[] if fd_step is None else fd_step[:self.n + (1 if speed_col else 0)], threads=self.threads,
            method=self.method)
        self.nfev += int(r.nfev)
        if r.status == "interrupted":  # a stop request (request_stop): keep the branch so far
            raise _StopRequested(f"stopped on request at {self.parameter} = {p:.8g}")
        if r.status != "success":
            raise _FlowError(f"integration failed at {self.parameter} = {p:.8g}: {r.message or r.status}")
        return np.asarray(r.x_end), np.asarray(r.jacobian)

    def phi(self, x: np.ndarray, t: float, p: float) -> np.ndarray:
        return self.segment(x, t, p)[0]

    def choose_steps(self, x0: np.ndarray, T: float, p: float) -> None:
        """Fixed steps per segment: STEP_FACTOR times the adaptive integrator's accepted steps over one period."""
        if not T > 0:
            raise _FlowError(f"the period became {T:.3g} s at {self.parameter} = {p:.8g}")
        sol = _core.integrate(self.core(p), self.speed_of(p), 0.0, x0, T,
                              solver=_core.Solver(method=self.method, rtol=self.rtol, atol=self.atol))
        if sol.status != "success":
            raise _FlowError(f"integration failed at {self.parameter} = {p:.8g}: {sol.message or sol.status}")
        self.steps = max(40, int(np.ceil(STEP_FACTOR * int(sol.naccept) / self.m)))

    def split(self, y: np.ndarray) -> tuple[list[np.ndarray], float, float]:
        n, m = self.n, self.m
        return [y[i * n:(i + 1) * n] for i in range(m)], float(y[m * n]), float(y[m * n + 1])

    def residual(self, y: np.ndarray) -> np.ndarray:
        xs, T, p = self.split(y)
        out = [self.phi(xs[i], T / self.m, p) - xs[(i + 1) % self.m] for i in range(self.m)]
        return np.concatenate(out + [np.array([xs[0][self.v]])])

    def jacobian(self, y: np.ndarray, scale: np.ndarray) -> tuple[np.ndarray, np.ndarray, list[np.ndarray]]:
        """Residual G (N,), Jacobian dG/dy (N, N+1) and the segments' state Jacobians."""
        n, m = self.n, self.m
        xs, T, p = self.split(y)
        N = m * n + 1
        G, J = np.zeros(N), np.zeros((N, N + 1))
        tau = T / m
        blocks = []
        for i in range(m):
            rows = slice(i * n, (i + 1) * n)
            hs = FD_STEP * np.append(scale[i * n:(i + 1) * n], scale[m * n + 1])
            end, D = self.segment(xs[i], tau, p, jacobian=True, fd_step=hs)
            G[rows] = end - xs[(i + 1) % m]
            B = D[:, :n]
            blocks.append(B)
            J[rows, i * n:(i + 1) * n] = B
            k = (i + 1) % m
            J[rows, k * n:(k + 1) * n] -= np.eye(n)
            J[rows, m * n] = np.asarray(self.core(p).rhs(0.0, end, self.speed_of(p))) / m
            if self.parameter == SPEED:
                J[rows, m * n + 1] = D[:, n]
            else:  # a model parameter: the kernel model is rebuilt at p +- h
                hp = hs[-1]
                J[rows, m * n + 1] = (self.phi(xs[i], tau, p + hp) - self.phi(xs[i], tau, p - hp)) / (2 * hp)
        G[m * n] = xs[0][self.v]
        J[m * n, self.v] = 1.0
        return G, J, blocks

    def amplitude(self, y: np.ndarray, k: int) -> tuple[float, np.ndarray]:
        """Largest |state k| over the orbit (at the extrema: events velocity = 0) and the extrema values."""
        xs, T, p = self.split(y)
        vals = [abs(xs[0][k])]
        ext = [xs[0][k]]
        for i in range(self.m):
            sol = self.flow(xs[i], T / self.m, p, events=[_core.Event(state=self.v)])
            xe = np.asarray(sol.x_event)
            if xe.size:
                vals.extend(np.abs(xe[:, k]))
                ext.extend(xe[:, k])
        return float(max(vals)), np.asarray(ext)


def _monodromy(blocks: list[np.ndarray]) -> np.ndarray:
    M = np.eye(blocks[0].shape[0])
    for B in blocks:
        M = B @ M
    return M


def _multipliers(blocks: list[np.ndarray]) -> tuple[np.ndarray, complex]:
    """Nontrivial Floquet multipliers (sorted by |mu|, descending) and the trivial one (nearest +1)."""
    mu = np.linalg.eigvals(_monodromy(blocks))
    k = int(np.argmin(np.abs(mu - 1.0)))
    rest = np.delete(mu, k)
    return rest[np.argsort(-np.abs(rest))], complex(mu[k])


@dataclass
class PeriodicOrbit:
    """A periodic orbit: x0 [SI] on the section (velocity of ``coordinate`` = 0), period_s [s],
    multipliers (nontrivial Floquet multipliers), trivial_multiplier (should be 1), residuals (Newton's
    scaled residual norms, one per iteration), status "converged" or "failed" with a message."""

    parameter: str
    parameter_value: float
    x0: np.ndarray
    period_s: float
    amplitude: float
    multipliers: np.ndarray
    trivial_multiplier: complex
    stable: bool
    residuals: list[float] = field(default_factory=list)
    status: str = "converged"
    message: str = ""


class _Newton:
    """Newton on G(y) = 0 with an optional pseudo-arclength row, in scaled variables z = y / s."""

    def __init__(self, prob: ShootingProblem, scale: np.ndarray, rscale: np.ndarray):
        self.prob, self.s, self.rs = prob, scale, rscale
        self.jacobians = 0

    def _full(self, y: np.ndarray):
        G, J, blocks = self.prob.jacobian(y, self.s)
        self.jacobians += 1
        return G / self.rs, J * self.s[None, :] / self.rs[:, None], blocks

    def solve(self, y: np.ndarray, fixed_p: bool, y_pred: np.ndarray | None = None, tangent: np.ndarray | None = None,
              max_iter: int = NEWTON_MAX_ITER, tol: float = NEWTON_TOL, chord: np.ndarray | None = None):
        """Returns (y, Js, blocks, residuals, refreshed) with Js the scaled Jacobian at the solution, or
        raises _FlowError/ArithmeticError on failure. ``chord``: a scaled Jacobian to iterate with
        (the chord method: one flow per iteration; the Jacobian is recomputed at the iterate, and
        ``refreshed`` set, when the residual falls by less than CHORD_RATE); None: Newton's method."""
        res: list[float] = []
        last_step = np.inf
        Js, blocks, fresh, refreshed = chord, None, False, False
        for it in range(max_iter + 1):
            if Js is None:
                Gs, Js, blocks = self._full(y)
                fresh = True
            else:
                Gs = self.prob.residual(y) / self.rs
                fresh = False
            if not np.all(np.isfinite(Gs)) or not np.all(np.isfinite(Js)):
                raise ArithmeticError("non-finite residual")
            norm = float(np.max(np.abs(Gs)))
            if norm < tol and (last_step < 1e3 * tol or norm < 1e-2 * tol):  # (an ill-conditioned start
                res.append(norm)                                           # next to a Hopf point)
                if not fresh:
                    _, Js, blocks = self._full(y)
                return y, Js, blocks, res, refreshed
            if not fresh and res and norm > CHORD_RATE * res[-1]:
                Gs, Js, blocks = self._full(y)  # the chord contracts too slowly: a Newton step from here
                fresh = refreshed = True
            res.append(norm)
            if it == max_iter:
                break
            if fixed_p:
                dz = np.append(np.linalg.solve(Js[:, :-1], -Gs), 0.0)
            else:
                arc = float(tangent @ ((y - y_pred) / self.s))
                dz = np.linalg.solve(np.vstack([Js, tangent]), -np.append(Gs, arc))
            last_step = float(np.max(np.abs(dz)))
            if len(res) > 3 and norm > 10 * res[-2]:
                break  # diverging
            y = y + dz * self.s
            if chord is None:
                Js = None  # Newton: the Jacobian at every iterate
        raise ArithmeticError(f"Newton did not converge in {max_iter} iterations (residual {res[-1]:.3g})")


def _tangent(Js: np.ndarray, previous: np.ndarray) -> np.ndarray:
    """Unit null vector of Js (N, N+1) oriented along ``previous``."""
    A = np.vstack([Js, previous])
    t = np.linalg.solve(A, np.append(np.zeros(Js.shape[0]), 1.0))
    t /= np.linalg.norm(t)
    return t if t @ previous >= 0 else -t


def _section_start(prob: ShootingProblem, x: np.ndarray, p: float, t_settle: float, t_max: float):
    """Integrate from x for t_settle [s], then to the next two falling crossings of the section: the
    state there and the period guess."""
    core = prob.core(p)
    V = prob.speed_of(p)
    if t_settle > 0:
        sol = _core.integrate(core, V, 0.0, x, t_settle, solver=_core.Solver(rtol=prob.rtol, atol=prob.atol))
        if sol.status != "success":
            raise AnalysisError(f"settling run failed: {sol.message or sol.status}")
        x = np.asarray(sol.x_last)
    sol = _core.integrate(core, V, 0.0, x, t_max, solver=_core.Solver(rtol=prob.rtol, atol=prob.atol),
                          events=[_core.Event(state=prob.v, direction=-1)])
    te, xe = np.asarray(sol.t_event), np.asarray(sol.x_event)
    xq = np.asarray(core.equilibrium(V))
    if te.size >= 3 and np.linalg.norm(xe[-2] - xq) < 1e-2 * np.linalg.norm(x - xq):
        raise AnalysisError(f"no oscillation found from the initial state: the motion decays to the equilibrium "
                            f"(to {np.linalg.norm(xe[-2] - xq) / np.linalg.norm(x - xq):.2g} of the initial offset "
                            f"in {t_settle + float(te[-2]):.3g} s)")
    if te.size < 3:
        raise AnalysisError(f"no oscillation found from the initial state within {t_settle + t_max:g} s "
                            "(fewer than 3 section crossings)")
    return xe[-2].copy(), float(te[-1] - te[-2])


@dataclass(frozen=True)
class OrbitOptions:
    """Settings of :func:`periodic_orbit`: the section ``coordinate`` (None: the default ramp
    coordinate), shooting ``segments``, the tolerances ``rtol``, ``atol`` of the adaptive runs and
    Newton's residual tolerance ``tol`` (scaled by the state scales) [-]."""

    coordinate: str | None = None
    segments: int = 1
    rtol: float = SHOOTING_RTOL
    atol: float = SHOOTING_ATOL
    tol: float = NEWTON_TOL


def periodic_orbit(problem: Problem, start: FromState | FromOrbit, opts: OrbitOptions = OrbitOptions()
                   ) -> PeriodicOrbit:
    """Periodic orbit at ``start.speed`` [m/s] from a guess: the state (a vector or STATE=VALUE
    mapping) and the period [s]; without a period (or with ``t_settle_s`` > 0 s, :class:`FromState`)
    the guess is integrated first and the section crossings give x0 and T. Newton's residual history
    is in ``residuals``; a failure gives status "failed" and a message (never raises for non-convergence)."""
    plugin, speed, tol = problem.plugin, start.speed, opts.tol
    x0, t_settle = (start.init, start.t_settle_s) if isinstance(start, FromState) else (start.x0, 0.0)
    period_s = start.period_s
    coordinate = opts.coordinate or default_coordinate(plugin)
    v = plugin.states.index(plugin.velocity_of(coordinate))
    k = plugin.states.index(coordinate)
    prob = ShootingProblem(problem, SPEED, v, speed, opts.segments, opts.rtol, opts.atol)
    x = np.asarray(initial_state(plugin, x0) if isinstance(x0, Mapping) else x0, dtype=float)
    if period_s is None or t_settle > 0:
        x, period_s = _section_start(prob, x, speed, t_settle, 50.0 if period_s is None else 10 * period_s)
    try:
        y, scale, rscale = _initial_vector(prob, x, period_s, speed, k, None)
        prob.choose_steps(x, period_s, speed)
        y, Js, blocks, res, _ = _Newton(prob, scale, rscale).solve(y, fixed_p=True, tol=tol)
    except (_FlowError, _StopRequested, ArithmeticError, np.linalg.LinAlgError) as exc:
        return PeriodicOrbit(SPEED, speed, x, period_s, np.nan, np.array([]), complex(np.nan), False, [],
                             "failed", str(exc))
    mu, triv = _multipliers(blocks)
    xs, T, _ = prob.split(y)
    amp, _ = prob.amplitude(y, k)
    return PeriodicOrbit(SPEED, speed, xs[0].copy(), T, amp, mu, triv, bool(np.all(np.abs(mu) < 1)), res)


def _initial_vector(prob: ShootingProblem, x0: np.ndarray, T: float, p: float, k: int,
                    amplitude_scale: float | None, parameter_scale: float | None = None):
    """Unknown vector of the segments' starts along the orbit from x0, with the variable and residual
    scales (states: amplitude scale times the orbit's shape; T: the period; p: parameter_scale)."""
    m = prob.m
    xs = [x0.copy()]
    sol = _core.integrate(prob.core(p), prob.speed_of(p), 0.0, x0, T,
                          solver=_core.Solver(rtol=prob.rtol, atol=prob.atol),
                          save_at=_core.SaveAt(t=np.linspace(0, T, 8 * m + 1)))
    if sol.status != "success":
        raise _FlowError(f"integration failed: {sol.message or sol.status}")
    X = np.asarray(sol.x)
    for i in range(1, m):
        xs.append(X[8 * i].copy())
    shape = X.max(axis=0) - X.min(axis=0)
    ref = max(shape[k], 1e-300)
    shape = np.maximum(shape / ref, 1e-3 * shape.max() / ref)
    amp = amplitude_scale if amplitude_scale else 10 * max(abs(X[:, k]).max(), 1e-12)
    sx = np.tile(shape * amp, m)
    ps = parameter_scale if parameter_scale else max(1e-2 * abs(p), 1e-6)
    scale = np.concatenate([sx, [T, ps]])
    rscale = np.concatenate([sx, [sx[prob.v]]])
    return np.concatenate(xs + [np.array([T, p])]), scale, rscale


@dataclass
class ContinuationBranch:
    """A branch: kind "periodic" or "equilibrium"; per point the parameter value, speed [m/s],
    amplitude of the coordinate [its unit] (0 on the equilibrium), period [s] (NaN on the equilibrium),
    stable, max |nontrivial Floquet multiplier| (periodic; NaN on the equilibrium, whose stability is
    the largest eigenvalue real part ``max_real_eigenvalue`` [1/s]), the trivial multiplier's
    distance from 1, the states x0 on the section and the Newton iterations."""

    kind: str
    parameter_values: np.ndarray
    speed_m_s: np.ndarray
    amplitude: np.ndarray
    period_s: np.ndarray
    stable: np.ndarray
    max_abs_multiplier: np.ndarray
    max_real_eigenvalue: np.ndarray
    trivial_multiplier_error: np.ndarray
    multipliers: list[np.ndarray]
    x0: np.ndarray
    newton_iterations: np.ndarray

    def to_dict(self) -> dict:
        return {"kind": self.kind, "parameter_values": self.parameter_values, "speed_m_s": self.speed_m_s,
                "amplitude": self.amplitude, "period_s": self.period_s, "stable": self.stable.astype(bool).tolist(),
                "max_abs_multiplier": self.max_abs_multiplier, "max_real_eigenvalue": self.max_real_eigenvalue,
                "trivial_multiplier_error": self.trivial_multiplier_error,
                "newton_iterations": self.newton_iterations}


@dataclass
class SpecialPoint:
    """A special point: type "H" (Hopf), "LP" (fold of cycles), "PD" (period doubling), "NS"
    (Neimark-Sacker), "BP" (branch point: a multiplier through +1 without a fold; on a symmetric cycle
    the symmetry-breaking pitchfork), "EP" (end point: the last orbit inside the parameter's admissible
    range), with its parameter value, speed [m/s], amplitude, period [s],
    multipliers, the state on the section and (PD, BP) the critical multiplier's eigenvector, the
    start of :func:`continue_orbits` with ``switch``."""

    type: str
    parameter_value: float
    speed_m_s: float
    amplitude: float
    period_s: float
    multipliers: np.ndarray = field(default_factory=lambda: np.array([]))
    x0: np.ndarray = field(default_factory=lambda: np.array([]))  # the orbit's state on the section
    eigenvector: np.ndarray = field(default_factory=lambda: np.array([]))  # of the critical multiplier (PD, BP)
    symmetric: bool | None = None  # BP: the cycle is symmetric, x(t + T/2) = -x(t) (symmetry breaking)

    def to_dict(self) -> dict:
        return {"type": self.type, "parameter_value": self.parameter_value, "speed_m_s": self.speed_m_s,
                "amplitude": self.amplitude, "period_s": self.period_s,
                "multipliers_re": self.multipliers.real, "multipliers_im": self.multipliers.imag,
                "symmetric": self.symmetric}


@dataclass
class Continuation:
    """Result of :func:`continue_orbits`: branches (periodic first, then equilibrium), special points,
    the nonlinear critical speed [m/s] (the lowest speed with a periodic orbit on the branch: its
    lowest fold, or the Hopf point when every fold lies above it),
    the Hopf speed [m/s], the bifurcation type at the Hopf point, status ("completed": left the range
    or returned to a Hopf point; "fold": ended at its first fold (``stop_at_fold``); "parameter_bound": the next point left the parameter's admissible range,
    the last one is an "EP" point; "amplitude_limit", "max_points", "step_too_small", "interrupted" (a
    signal), "stopped" (a stop request, ``_core.request_stop``: a CPU budget), "failed"), a message, the
    right-hand side evaluations and the continuation parameter's unit."""

    model: str
    parameter_set: str
    parameter: str
    coordinate: str
    branches: list[ContinuationBranch]
    points: list[SpecialPoint]
    nonlinear_critical_speed_m_s: float
    hopf_speed_m_s: float
    bifurcation: str
    status: str
    message: str = ""
    nfev: int = 0
    parameter_unit: str = "m/s"

    @property
    def periodic(self) -> ContinuationBranch:
        return self.branches[0]

    def to_dict(self) -> dict:
        return {"model": self.model, "parameter_set": self.parameter_set, "parameter": self.parameter,
                "coordinate": self.coordinate, "branches": [b.to_dict() for b in self.branches],
                "points": [p.to_dict() for p in self.points],
                "nonlinear_critical_speed_m_s": self.nonlinear_critical_speed_m_s,
                "hopf_speed_m_s": self.hopf_speed_m_s, "bifurcation": self.bifurcation,
                "status": self.status, "message": self.message, "nfev": self.nfev,
                "parameter_unit": self.parameter_unit}


@dataclass
class _Point:
    y: np.ndarray
    t: np.ndarray  # tangent in scaled variables
    mu: np.ndarray
    triv: complex
    amp: float
    iters: int
    J: np.ndarray  # scaled Jacobian at the point (the next step's chord)
    refreshed: bool = False  # the corrector had to recompute the Jacobian
    M: np.ndarray | None = None  # monodromy matrix


def _pd_test(mu: np.ndarray) -> float:
    return float(np.real(np.prod(mu + 1.0)))


def _bp_test(mu: np.ndarray) -> float:
    return float(np.real(np.prod(mu - 1.0)))


def _pairs(mu: np.ndarray) -> int:
    return int((mu.imag > 1e-9 * np.maximum(1.0, np.abs(mu))).sum())


def _ns_test(mu: np.ndarray) -> float:
    """Product over complex pairs (Im > 0) of (|mu|^2 - 1): changes sign when a pair crosses |mu| = 1."""
    pairs = mu[mu.imag > 1e-9 * np.maximum(1.0, np.abs(mu))]
    return float(np.prod(np.abs(pairs) ** 2 - 1.0)) if pairs.size else 1.0


@dataclass(frozen=True)
class FromHopf:
    """Start at the Hopf point in [vmin, vmax] (speed continuation only): the normal form's amplitude
    law seeds the first orbit at |V - Vc| = ``offset`` Vc [-] on the side where the branch exists."""

    offset: float = 1e-3


@dataclass(frozen=True)
class FromState:
    """Start from a periodic orbit near state ``init`` (a state vector or STATE=VALUE mapping [SI]) at
    ``speed`` [m/s], integrated for ``t_settle_s`` [s] first; x0 and the period from the section
    crossings (``period_s`` [s]: a guess, without settling the orbit's own period)."""

    speed: float
    init: Any
    t_settle_s: float = 0.0
    period_s: float | None = None


@dataclass(frozen=True)
class FromOrbit:
    """Start from a periodic orbit: state ``x0`` [SI] on the section at ``speed`` [m/s] with period
    ``period_s`` [s] (Newton from there, no integration first)."""

    speed: float
    x0: Any
    period_s: float


@dataclass(frozen=True)
class FromSwitch:
    """Follow the branch bifurcating at ``point``, a PD or BP point of an earlier run (one segment) of
    the same problem: the period-doubled or the asymmetric branch, along +eigenvector for direction +1.
    ``speed`` [m/s]: the speed of a continuation in a model parameter."""

    point: SpecialPoint
    speed: float | None = None


Start = FromHopf | FromState | FromOrbit | FromSwitch


@dataclass(frozen=True)
class ContinuationOptions:
    """Settings of :func:`continue_orbits`.

    vmin_m_s, vmax_m_s : float  [m/s]
        Range of the Hopf-point search, and of a continuation in the speed.
    parameter : str  "speed" or a model parameter by name
    pmin, pmax : float, optional  [its unit]
        Range of a continuation in a model parameter (default: 0 to twice its value; above 0 for a
        positive one).
    coordinate : str, optional  the state whose extremum is the Poincare section (default ramp coordinate)
    direction : int  -1: towards decreasing p (a start from the Hopf point takes the branch's side)
    segments : int  shooting segments
    ds, ds_min, ds_max : float  first, least and largest arclength step (scaled variables) [-]
    max_points : int  points on the branch at most
    amplitude_scale, parameter_scale : float, optional  scales of the amplitude [m or rad] and of p
    max_amplitude : float  [m or rad], the branch stops beyond this amplitude
    rtol, atol : float  tolerances of the adaptive runs that fix the step counts
    equilibrium_points : int  values at which the equilibrium branch and its stability are sampled
    stop_at_fold : bool  end the branch at its first fold (LP), located (status "fold"): a study's
        sample that needs that fold only
    """

    vmin_m_s: float = VMIN_M_S
    vmax_m_s: float = VMAX_M_S
    parameter: str = SPEED
    pmin: float | None = None
    pmax: float | None = None
    coordinate: str | None = None
    direction: int = -1
    segments: int = 1
    ds: float = 0.05
    ds_min: float = 1e-6
    ds_max: float = 1.0
    max_points: int = 400
    amplitude_scale: float | None = None
    parameter_scale: float | None = None
    max_amplitude: float = MAX_AMPLITUDE
    rtol: float = SHOOTING_RTOL
    atol: float = SHOOTING_ATOL
    equilibrium_points: int = 61
    stop_at_fold: bool = False

    def check(self) -> None:
        check_speed_range(self.vmin_m_s, self.vmax_m_s)
        if not (self.ds > 0 and self.ds_min > 0 and self.ds_max >= self.ds >= self.ds_min):
            raise InputError(f"steps must satisfy 0 < ds_min <= ds <= ds_max (ds_min {self.ds_min:g}, ds {self.ds:g}, "
                             f"ds_max {self.ds_max:g})")
        if self.segments < 1:
            raise InputError(f"segments = {self.segments} must be at least 1")


def continue_orbits(problem: Problem, start: Start = FromHopf(), opts: ContinuationOptions = ContinuationOptions(),
                    *, progress: Callable[[int, float, float], None] | None = None,
                    keep_partial: bool = True) -> Continuation:
    """Continue the branch of periodic orbits of ``problem`` in ``opts.parameter`` (the speed [m/s] by
    default, or a model parameter by name, within [pmin, pmax]) from ``start``: the Hopf point in
    [vmin, vmax] (:class:`FromHopf`), a state (:class:`FromState`), an orbit (:class:`FromOrbit`) or
    the branch bifurcating at a PD or BP point of an earlier run (:class:`FromSwitch`). The
    equilibrium branch with its eigenvalue stability is sampled at ``equilibrium_points`` values.
    ``progress(points, p, amplitude)`` after each point. See the module docstring for the method and
    the special points. On Ctrl-C/SIGTERM the branch so far is returned with status "interrupted"
    (``keep_partial``), or the interruption raised (``keep_partial=False``: a method chain that must
    not fall back on it).

    Raises :class:`InputError` for a parameter not in the model's set, an empty range, no start;
    :class:`AnalysisError` if there is no Hopf point or the first orbit does not converge.
    """
    run = _setup(problem, start, opts)
    p_start, x_start, T_start = _first_orbit(run, start)
    pts = [_first_point(run, start, p_start, x_start, T_start)]
    specials: list[SpecialPoint] = []
    if np.isfinite(run.hopf):
        specials.append(SpecialPoint("H", run.hopf if run.parameter == SPEED else p_start, run.hopf, 0.0,
                                     T_start if run.from_hopf else np.nan))
    status, message = _march(run, pts, specials, progress, keep_partial)
    return _result(run, pts, specials, status, message)


@dataclass
class _Run:
    """A continuation's set-up: the problem, settings, the shooting problem, the coordinate's state and
    velocity indices, the parameter's range and declaration, the Hopf point and normal form; after the
    first point its Newton solver and variable scales."""

    problem: Problem
    opts: ContinuationOptions
    parameter: str
    prob: ShootingProblem
    k: int
    v: int
    coordinate: str
    lo: float
    hi: float
    declared: Any
    from_hopf: bool
    direction: int
    hopf: float = np.nan
    bifurcation: str = "none"
    nf: Any = None
    newton: Any = None
    scale: np.ndarray | None = None
    skip_first: int = 0

    def correct(self, base: _Point, step: float) -> _Point:
        """The predictor along the tangent and the chord corrector on the arclength hyperplane."""
        prob, k = self.prob, self.k
        y_pred = base.y + step * base.t * self.scale
        prob.choose_steps(*_xTp(prob, y_pred))
        y1, Js1, bl, rs, fresh = self.newton.solve(y_pred.copy(), fixed_p=False, y_pred=y_pred, tangent=base.t,
                                                   max_iter=CHORD_MAX_ITER, chord=base.J)
        t1 = _tangent(Js1, base.t)
        mu1, tr1 = _multipliers(bl)
        return _Point(y1, t1, mu1, tr1, prob.amplitude(y1, k)[0], len(rs) - 1, Js1, fresh, _monodromy(bl))

    def locate(self, base: _Point, step: float, f: Callable[[_Point], float], f0: float, f1: float,
               ftol: float) -> _Point:
        """Illinois method on the arclength step for the zero of f between base (f0) and base + step (f1)."""
        a, b, fa, fb = 0.0, step, f0, f1
        best = None
        y_prev = np.full(base.y.size, np.inf)
        for _ in range(LOCATE_MAX_ITER):
            c = b - fb * (b - a) / (fb - fa)
            best = self.correct(base, c)
            fc = f(best)
            moved = float(np.max(np.abs(best.y - y_prev) / self.scale))
            y_prev = best.y
            if abs(fc) < ftol or abs(c - b) < LOCATE_TOL * abs(step) or moved < LOCATE_TOL:
                break
            if np.sign(fc) != np.sign(fb):
                a, fa = b, fb
            else:
                fa /= 2
            b, fb = c, fc
        return best


def _setup(problem: Problem, start: Start, opts: ContinuationOptions) -> _Run:
    """Check the settings and the start; the range of the parameter, the shooting problem, the Hopf point."""
    opts.check()
    plugin, pset, parameter = problem.plugin, problem.params, opts.parameter
    from_hopf = isinstance(start, FromHopf)
    if parameter != SPEED and parameter not in pset.values:
        raise InputError(f"unknown continuation parameter '{parameter}' for model '{plugin.name}' (speed or one of: "
                         f"{', '.join(pset.values)})")
    coordinate = opts.coordinate or default_coordinate(plugin)
    if coordinate not in plugin.states:
        raise InputError(f"unknown coordinate '{coordinate}' for model '{plugin.name}'; states: "
                         f"{', '.join(plugin.states)}")
    v = plugin.states.index(plugin.velocity_of(coordinate))
    k = plugin.states.index(coordinate)
    declared = next((q for q in plugin.parameters if q.name == parameter), None)
    lo, hi = _parameter_range(problem, opts, declared)
    speed = None if from_hopf else start.speed
    if parameter != SPEED and speed is None:
        raise InputError("a continuation in a model parameter needs the speed (--from-speed V)")
    prob = ShootingProblem(problem, parameter, v, speed if speed is not None else opts.vmin_m_s, opts.segments,
                           opts.rtol, opts.atol)
    run = _Run(problem, opts, parameter, prob, k, v, coordinate, lo, hi, declared, from_hopf, opts.direction)
    _hopf(run)
    return run


def _parameter_range(problem: Problem, opts: ContinuationOptions, declared: Any) -> tuple[float, float]:
    """[lo, hi] of the continuation parameter: the speed range, or [pmin, pmax] (default: 0 to twice
    its value, above 0 for a positive parameter), checked against the parameter's admissible range."""
    parameter, pmin, pmax = opts.parameter, opts.pmin, opts.pmax
    if parameter == SPEED:
        return opts.vmin_m_s, opts.vmax_m_s
    from railhopf.admissible import check_parameter_range

    if declared is not None:
        check_parameter_range(declared, pmin, pmax)
    p0v = problem.values[parameter]
    lo = pmin if pmin is not None else p0v - abs(p0v)
    hi = pmax if pmax is not None else p0v + abs(p0v)
    if declared is not None and declared.constraint == "positive" and pmin is None:
        lo = max(lo, 1e-3 * abs(p0v))  # the equilibrium branch is sampled from lo: not at 0
    if not lo < hi:
        raise InputError(f"empty range of {parameter}: {lo:g} to {hi:g}")
    return lo, hi


def _hopf(run: _Run) -> None:
    """The Hopf point in [vmin, vmax] and, for a start there, its normal form (speed only)."""
    from railhopf.analysis.normal_form import NormalFormOptions, normal_form

    vmin, vmax, plugin = run.opts.vmin_m_s, run.opts.vmax_m_s, run.problem.plugin
    if run.parameter != SPEED:
        if run.from_hopf:
            raise InputError("starting from the Hopf point needs the speed as continuation parameter")
        return
    r = _core.critical_speed(run.prob.core(vmin), vmin, vmax, scan_step=SCAN_STEP_M_S, tol=1e-9)
    if r.status == "found":
        run.hopf = float(r.speed)
        if run.from_hopf:
            run.nf = normal_form(run.problem, NormalFormOptions(vmin, vmax, run.coordinate))
            run.bifurcation = run.nf.bifurcation
    elif run.from_hopf:
        raise AnalysisError(f"no Hopf point of {plugin.name} in {vmin:g} to {vmax:g} m/s: {r.message}")


def _first_orbit(run: _Run, start: Start) -> tuple[float, np.ndarray, float]:
    """The guess of the first orbit: parameter value, state on the section [SI] and period [s]."""
    prob, plugin, parameter = run.prob, run.problem.plugin, run.parameter
    if isinstance(start, FromSwitch):
        point = start.point
        if point.type not in ("PD", "BP") or point.eigenvector.size != prob.n or point.parameter_value is None:
            raise InputError(f"branch switching needs a PD or BP point with its eigenvector (got {point.type})")
        p_start, x_start, T_start = float(point.parameter_value), np.asarray(point.x0, float), point.period_s
    elif isinstance(start, FromHopf):
        p_start, x_start, T_start = _hopf_orbit(run, start.offset)
    else:
        if start.speed is None or (start.init if isinstance(start, FromState) else start.x0) is None:
            raise InputError("give either the Hopf start or a speed and an initial state")
        init, t_settle = (start.init, start.t_settle_s) if isinstance(start, FromState) else (start.x0, 0.0)
        period_s = start.period_s
        p_start = float(start.speed) if parameter == SPEED else float(run.problem.values[parameter])
        x = np.asarray(initial_state(plugin, init) if isinstance(init, Mapping) else init, dtype=float)
        if period_s is None or t_settle > 0:
            x_start, T_start = _section_start(prob, x, p_start, t_settle, 50.0 if period_s is None else 10 * period_s)
        else:
            x_start, T_start = x, float(period_s)
    if not run.lo <= p_start <= run.hi:
        raise InputError(f"start {parameter} = {p_start:g} lies outside the range {run.lo:g} to {run.hi:g}")
    return p_start, x_start, T_start


def _hopf_orbit(run: _Run, offset: float) -> tuple[float, np.ndarray, float]:
    """The first orbit from the normal form's amplitude law at |V - Vc| = offset Vc on the branch's side."""
    from railhopf.analysis.normal_form import hopf_point

    nf, hopf, v, k = run.nf, run.hopf, run.v, run.k
    assert nf is not None
    if nf.bifurcation in ("supercritical", "subcritical"):
        side = 1.0 if nf.bifurcation == "supercritical" else -1.0
    else:
        raise AnalysisError(f"the Hopf bifurcation of {run.problem.plugin.name} at {hopf:.6g} m/s is {nf.bifurcation}"
                            f"{': ' + nf.undetermined_reason if nf.undetermined_reason else ''}; start from a "
                            "speed and state instead")
    core = run.prob.core(hopf)
    xe = np.asarray(core.equilibrium(hopf))
    hp = hopf_point(np.asarray(_core.jacobian(core, hopf, xe)))
    p_start = hopf + side * offset * hopf
    a = float(nf.amplitude(p_start))
    theta = np.pi / 2 - np.angle(hp.q[v])
    shape = (hp.q * np.exp(1j * theta)).real / abs(hp.q[k])
    x_start = np.asarray(core.equilibrium(p_start)) + a * shape
    x_start[v] = 0.0
    run.direction = int(side)
    return p_start, x_start, 2 * np.pi / hp.omega


def _first_point(run: _Run, start: Start, p_start: float, x_start: np.ndarray, T_start: float) -> _Point:
    """Newton on the first orbit (or the switching point), its tangent and multipliers; sets the
    run's solver and scales."""
    prob, k, opts, name = run.prob, run.k, run.opts, run.problem.plugin.name
    switch = start.point if isinstance(start, FromSwitch) else None
    amplitude_scale = opts.amplitude_scale
    try:
        if amplitude_scale is None and not run.from_hopf:  # a finite cycle: its own amplitude
            xq = np.asarray(prob.core(p_start).equilibrium(prob.speed_of(p_start)))
            amplitude_scale = max(abs(x_start[k] - xq[k]), 1e-12)
        if switch is not None and switch.type == "PD":
            prob.m = 2  # the period-doubled orbit: two segments of the old period
            T_start = 2 * T_start
        y, scale, rscale = _initial_vector(prob, x_start, T_start, p_start, k, amplitude_scale, opts.parameter_scale)
        if switch is not None:  # the new branch moves along the eigenvector: scale the states by it too
            nm = prob.m * prob.n
            sv = np.abs(np.tile(switch.eigenvector, prob.m)) / np.abs(switch.eigenvector).max() * scale[:nm].max()
            scale[:nm] = np.maximum(scale[:nm], sv)
            rscale = np.append(scale[:nm], scale[prob.v])
        prob.choose_steps(x_start, T_start, p_start)
        newton = _Newton(prob, scale, rscale)
        if switch is None:
            y, Js, blocks, res, _ = newton.solve(y, fixed_p=True)
        else:
            y, Js, blocks, tan = _switch_start(prob, newton, switch, x_start, T_start, p_start, run.direction)
            res = [0.0]
    except (_FlowError, _StopRequested, ArithmeticError, np.linalg.LinAlgError) as exc:
        raise AnalysisError(f"the first periodic orbit of {name} at {run.parameter} = {p_start:.6g} did not "
                            f"converge: {exc}") from None
    xq = np.asarray(prob.core(p_start).equilibrium(prob.speed_of(p_start)))
    if np.max(np.abs(y[:prob.n] - xq) / scale[:prob.n]) < 1e-6:
        raise AnalysisError(f"the first periodic orbit of {name} at {run.parameter} = {p_start:.6g} collapsed "
                            "onto the equilibrium (no cycle near the start)")
    if switch is None:
        t0 = np.zeros(len(y))
        t0[-1] = float(run.direction)
        tan = _tangent(Js, t0)
    run.newton, run.scale, run.skip_first = newton, scale, 1 if switch is not None else 0
    mu, triv = _multipliers(blocks)
    return _Point(y, tan, mu, triv, prob.amplitude(y, k)[0], len(res) - 1, Js)


def _march(run: _Run, pts: list[_Point], specials: list[SpecialPoint],
           progress: Callable[[int, float, float], None] | None, keep_partial: bool) -> tuple[str, str]:
    """Predictor-corrector steps along the branch until it ends; (status, message)."""
    opts = run.opts
    status, message = "max_points", f"stopped after {opts.max_points} points"
    h = opts.ds
    try:
        while len(pts) < opts.max_points:
            if progress is not None:
                progress(len(pts), float(pts[-1].y[-1]), pts[-1].amp)
            base = pts[-1]
            nxt, h, stop = _step(run, base, h)
            if stop is None and nxt is not None:
                _locate_specials(run, base, nxt, h, len(pts), specials)
                stop = _end_point(run, pts, nxt, specials)
                if stop is None:
                    pts.append(nxt)
                    h = _adapt(opts, h, nxt)
                    stop = _finished(run, pts, nxt)
                if stop is None and opts.stop_at_fold and any(q.type == "LP" for q in specials):
                    stop = ("fold", f"stopped at the first fold, after {len(pts)} points")
            if stop is not None:
                status, message = stop
                break
    except _StopRequested:
        status, message = "stopped", f"stopped on request after {len(pts)} points"
    except KeyboardInterrupt:
        if not keep_partial:
            raise
        status, message = "interrupted", f"interrupted after {len(pts)} points"
    return status, message


def _step(run: _Run, base: _Point, h: float) -> tuple[_Point | None, float, tuple[str, str] | None]:
    """One predictor-corrector step of arclength h: (the next point or None to retry, the step, a stop)."""
    ds_min = run.opts.ds_min
    try:
        nxt = run.correct(base, h)
    except (_FlowError, ArithmeticError, np.linalg.LinAlgError) as exc:
        h /= 2
        if h < ds_min:
            return None, h, ("step_too_small", f"the step fell below {ds_min:g} at {run.parameter} = "
                                               f"{base.y[-1]:.6g}: {exc}")
        return None, h, None
    if float(base.t @ nxt.t) < MIN_TANGENT_COS and h > ds_min:
        return None, h / 2, None  # the tangent turned too far: the step jumped over a bend (or onto another branch)
    if not 0.1 < nxt.amp / max(base.amp, 1e-300) < 10 and h > ds_min:
        return None, h / 2, None  # the amplitude jumped tenfold: the corrector fell onto another solution
    return nxt, h, None


def _adapt(opts: ContinuationOptions, h: float, nxt: _Point) -> float:
    """Step control: grow after fast convergence, shrink after slow or a recomputed Jacobian."""
    if nxt.iters <= CHORD_FAST and not nxt.refreshed:
        return min(h * 1.5, opts.ds_max)
    if nxt.iters >= CHORD_SLOW or nxt.refreshed:
        return max(h * 0.6, opts.ds_min)
    return h


def _locate_specials(run: _Run, base: _Point, nxt: _Point, h: float, count: int,
                     specials: list[SpecialPoint]) -> None:
    """The special points (LP, PD, NS, BP) between base and nxt, located and appended to ``specials``."""
    tp0, tp1 = base.t[-1], nxt.t[-1]
    found = []
    if np.sign(tp0) != np.sign(tp1) and tp0 != 0:
        found.append(("LP", lambda q: float(q.t[-1]), tp0, tp1, LP_TOL))
    for name, test in (("PD", _pd_test), ("NS", _ns_test), ("BP", _bp_test)):
        a0, a1 = test(base.mu), test(nxt.mu)
        if np.sign(a0) != np.sign(a1) and a0 != 0 and count > run.skip_first:
            if name == "NS" and not (0 < _pairs(base.mu) == _pairs(nxt.mu)):
                continue  # a pair turning real (or born) changes the product, not a crossing
            if name == "BP" and found and found[0][0] == "LP":
                continue  # at a fold a multiplier passes +1 too
            if name == "BP" and max(abs(base.triv - 1), abs(nxt.triv - 1)) > BP_TRIVIAL_TOL:
                continue  # the trivial multiplier is too far from 1 to tell a second one near +1
            found.append((name, lambda q, t=test: t(q.mu), a0, a1, 1e-11))
    for name, f, f0, f1, ftol in found:
        try:
            q = run.locate(base, h, f, f0, f1, ftol)
        except (_FlowError, ArithmeticError, np.linalg.LinAlgError):
            q = nxt
        specials.append(_special(run.prob, name, q))


def _end_point(run: _Run, pts: list[_Point], nxt: _Point, specials: list[SpecialPoint]) -> tuple[str, str] | None:
    """Where the next point leaves the parameter's admissible range: the last point as an "EP"."""
    p = float(nxt.y[-1])
    why = run.declared.check(p) if run.declared is not None else None
    if not why:
        return None
    last = pts[-1]
    specials.append(SpecialPoint("EP", float(last.y[-1]), run.prob.speed_of(float(last.y[-1])), last.amp,
                                 float(last.y[-2]), last.mu))
    return "parameter_bound", (f"stopped at the admissible bound of {run.parameter}: the next point, "
                               f"{run.parameter} = {p:.6g}, {why}")


def _finished(run: _Run, pts: list[_Point], nxt: _Point) -> tuple[str, str] | None:
    """Whether the branch ends at ``nxt``: out of the range, beyond the amplitude, back at the equilibrium."""
    p, parameter, max_amplitude = float(nxt.y[-1]), run.parameter, run.opts.max_amplitude
    if not run.lo <= p <= run.hi:
        return "completed", f"left the range {run.lo:g} to {run.hi:g} at {parameter} = {p:.6g}"
    if nxt.amp > max_amplitude:
        return "amplitude_limit", f"amplitude {nxt.amp:.4g} beyond {max_amplitude:g} at {parameter} = {p:.6g}"
    if nxt.amp < (0.5 * pts[0].amp if run.from_hopf else 0.02 * max(q.amp for q in pts)) and len(pts) > 3:
        return "completed", f"returned to the equilibrium (a Hopf point) at {parameter} = {p:.6g}"
    return None


def _result(run: _Run, pts: list[_Point], specials: list[SpecialPoint], status: str, message: str) -> Continuation:
    """The branches, the special points in order and the nonlinear critical speed."""
    prob, parameter, hopf, plugin = run.prob, run.parameter, run.hopf, run.problem.plugin
    branch = _periodic_branch(prob, pts)
    eq = _equilibrium_branch(prob, run.lo, run.hi, run.opts.equilibrium_points, hopf)
    # the lowest speed with a periodic orbit: the lowest fold of a subcritical branch, the Hopf
    # point of a supercritical one (its folds lie above it)
    cand = list(branch.speed_m_s) + [s.speed_m_s for s in specials if s.type == "LP"] + (
        [hopf] if run.from_hopf else [])
    ncs = float(np.min(cand)) if parameter == SPEED and cand else np.nan
    specials.sort(key=lambda s: (s.type != "H", s.parameter_value))
    unit = "m/s" if parameter == SPEED else next(q.unit for q in plugin.parameters if q.name == parameter)
    return Continuation(plugin.name, run.problem.params.name, parameter, run.coordinate, [branch, eq], specials, ncs,
                        hopf, run.bifurcation, status, message, prob.nfev, unit)


def _switch_start(prob: ShootingProblem, newton: _Newton, point: SpecialPoint, x0: np.ndarray, T: float, p: float,
                  direction: int):
    """The bifurcation point as the first point of the bifurcating branch and the tangent there: the
    critical eigenvector v (PD: +v and -v on the two segments of the doubled period, the old orbit
    taken twice; BP: v), plus the time shift that keeps it on the section, T and p fixed
    (Kuznetsov 2004, sec. 10.3; Seydel 2010, sec. 5.6)."""
    m, n = prob.m, prob.n
    y = np.concatenate([x0] * m + [np.array([T, p])])
    if m == 2:
        y[n:2 * n] = prob.phi(x0, T / 2, p)  # the old orbit after one old period (x0 up to its accuracy)
    _, Js, blocks = newton._full(y)
    v = point.eigenvector
    f0 = np.asarray(prob.core(p).rhs(0.0, x0, prob.speed_of(p)))
    phi = np.concatenate([v, -v] if m == 2 else [v])
    shift = np.concatenate([f0] * m)
    phi = phi - phi[prob.v] / shift[prob.v] * shift
    tan = np.append(phi, [0.0, 0.0]) / newton.s
    tan *= (1.0 if direction >= 0 else -1.0) / np.linalg.norm(tan)
    return y, Js, blocks, tan


def _special(prob: ShootingProblem, name: str, q: _Point) -> SpecialPoint:
    """The special point ``name`` at q, with the critical eigenvector (PD: multiplier nearest -1; BP:
    nearest +1 apart from the trivial one, whose eigenvector is the flow f(x0)) and, for a BP, whether
    the cycle is symmetric (an odd right-hand side with x(T/2) = -x(0))."""
    xs, T, p = prob.split(q.y)
    sp = SpecialPoint(name, p, prob.speed_of(p), q.amp, T, q.mu, xs[0].copy())
    if name in ("PD", "BP") and q.M is not None and prob.m == 1:
        lam, vec = np.linalg.eig(q.M)
        if name == "PD":
            j = int(np.argmin(np.abs(lam + 1.0)))
        else:
            f0 = np.asarray(prob.core(p).rhs(0.0, xs[0], prob.speed_of(p)))
            f0 = f0 / np.linalg.norm(f0)
            near = np.argsort(np.abs(lam - 1.0))[:2]
            j = int(min(near, key=lambda i: abs(np.vdot(vec[:, i], f0))))
            xh = prob.segment(xs[0], T / 2, p)[0]
            core, V = prob.core(p), prob.speed_of(p)
            odd = np.allclose(np.asarray(core.rhs(0.0, -xs[0], V)), -np.asarray(core.rhs(0.0, xs[0], V)),
                              rtol=1e-9, atol=1e-12 * np.abs(f0).max())
            sp.symmetric = bool(odd and np.allclose(np.asarray(core.equilibrium(V)), 0.0)
                                and np.max(np.abs(xh + xs[0])) < 1e-5 * np.max(np.abs(xs[0])))
        v = np.real(vec[:, j] * np.exp(-1j * np.angle(vec[np.argmax(np.abs(vec[:, j])), j])))
        sp.eigenvector = v / np.linalg.norm(v)
    return sp


def _xTp(prob: ShootingProblem, y: np.ndarray):
    xs, T, p = prob.split(y)
    return xs[0], T, p


def _periodic_branch(prob: ShootingProblem, pts: list[_Point]) -> ContinuationBranch:
    p = np.array([q.y[-1] for q in pts])
    mx = np.array([np.max(np.abs(q.mu)) if q.mu.size else 0.0 for q in pts])
    return ContinuationBranch(
        "periodic", p, np.array([prob.speed_of(float(x)) for x in p]), np.array([q.amp for q in pts]),
        np.array([q.y[-2] for q in pts]), mx < 1.0, mx, np.full(p.size, np.nan),
        np.array([abs(q.triv - 1.0) for q in pts]), [q.mu for q in pts],
        np.array([prob.split(q.y)[0][0] for q in pts]), np.array([q.iters for q in pts]))


def _equilibrium_branch(prob: ShootingProblem, lo: float, hi: float, count: int, hopf: float) -> ContinuationBranch:
    """The equilibrium over [lo, hi] with the largest eigenvalue real part [1/s] as its stability."""
    p = np.linspace(lo, hi, max(count, 2))
    if np.isfinite(hopf) and lo < hopf < hi:
        p = np.sort(np.append(p, hopf))
    re = np.full(p.size, np.nan)
    x0 = np.zeros((p.size, prob.n))
    for i, val in enumerate(p):
        core = prob.core(float(val))
        V = prob.speed_of(float(val))
        x0[i] = np.asarray(core.equilibrium(V))
        re[i] = float(np.max(np.asarray(_core.eigen(core, V).values).real))
    nan = np.full(p.size, np.nan)
    return ContinuationBranch("equilibrium", p, np.array([prob.speed_of(float(x)) for x in p]), np.zeros(p.size),
                              nan, re < 0, nan, re, nan, [], x0, np.zeros(p.size, dtype=int))
