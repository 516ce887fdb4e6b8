"""The fold (LP) of a branch of periodic orbits solved for directly, from a nearby fold.

Method (docs/continuation.md, "The fold directly"): near a fold in the speed V the branch is a
regular curve in the orbit's amplitude a = x0[k] (the coordinate's extremum on the section), and
the lowest fold of a branch is a minimum of V(a). For a given a, the single-shooting equations
phi(x0, T; V) - x0 = 0 and the phase condition x0[v] = 0, bordered by the amplitude row
x0[k] - a = 0, are n + 2 equations in (x0, T, V) whose Jacobian is regular at the fold (the speed
column fills the null direction of the orbit's own Jacobian). They are solved by a quasi-Newton
method that starts from the Jacobian of a nearby fold (the nominal parameters', :func:`fold_guess`:
one kernel shooting derivative for the whole study), improves it by Broyden's rank-one update after
every step, and replaces it by one shooting derivative at the current orbit when the residual falls
slowly, so that a solve costs residuals (one kernel integration each) rather than derivatives. The minimum of V(a) is located by Brent's method (parabolic steps with golden-section
safeguards, Brent 1973, ch. 5) on those solves; since V is stationary there, an error da in the amplitude moves the fold
speed by O(da^2) only. The result is the fold's speed, orbit and period, or status "failed" with a
message (a caller falls back on the continuation).

References: Brent, Algorithms for Minimization without Derivatives (1973), ch. 5; Seydel,
Practical Bifurcation and Stability Analysis, 3rd ed. (2010), sec. 5.4 and 7.6 (bordered
systems, the turning point as an extremum of the parameter); Govaerts, Numerical Methods for
Bifurcations of Dynamical Equilibria (2000), ch. 3.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.linalg
import scipy.optimize

from railhopf.analysis.periodic import (SPEED, ShootingProblem, SpecialPoint, _FlowError, _initial_vector,
                                       _StopRequested)
from railhopf.errors import AnalysisError
from railhopf.problem import Problem

__all__ = ["FoldOptions", "FoldResult", "fold_guess", "fold_point"]

#: The first three amplitudes lie this fraction of the guess's amplitude apart.
AMPLITUDE_STEP = 0.005
#: Residual tolerance of the orbit solves (scaled, as periodic.NEWTON_TOL).
FOLD_NEWTON_TOL = 1e-8
#: A minimum farther than this fraction of the guess's amplitude from it is not the guess's fold.
MAX_AMPLITUDE_CHANGE = 0.5
#: Quasi-Newton iterations per amplitude at most; the matrix is replaced by a shooting derivative
#: (at most MAX_REFRESH times per solve) when the residual falls by less than CHORD_RATE per iteration.
CHORD_MAX_ITER = 30
CHORD_RATE = 0.6
MAX_REFRESH = 2
#: Largest quasi-Newton step in scaled variables (the scales: the orbit's amplitude times 10, the
#: period, 1 % of the speed); a longer step is shortened to it.
MAX_STEP = 5.0
#: The bracket search downhill from the guess: steps grow at most this factor, at most this many steps.
BRACKET_GROWTH = 4.0
BRACKET_STEPS = 12


@dataclass(frozen=True)
class FoldOptions:
    """Settings of :func:`fold_point`: ``amplitude_rtol`` the relative tolerance of the fold's
    amplitude (the speed's error is of its square), ``max_solves`` steps of Brent's method at most, Newton's residual
    tolerance ``tol`` (scaled; 1e-8 moves the fold speed by below 1e-6 m/s on cooperrider) [-], ``threads`` of the shooting derivative (None: the kernel default)."""

    amplitude_rtol: float = 1e-5
    max_solves: int = 40
    tol: float = FOLD_NEWTON_TOL
    threads: int | None = None


@dataclass
class FoldResult:
    """The fold: ``speed_m_s`` [m/s], the orbit's state ``x0`` [SI] on the section, ``period_s`` [s],
    ``amplitude`` (x0 of the coordinate [its unit]), ``status`` "converged" or "failed" with a ``message``; the orbit solves, residuals (kernel
    integrations) and shooting derivatives it took."""

    speed_m_s: float
    x0: np.ndarray
    period_s: float
    amplitude: float
    status: str = "converged"
    message: str = ""
    solves: int = 0
    residuals: int = 0
    jacobians: int = 0
    history: list[tuple[float, float]] = field(default_factory=list)  # (amplitude, speed [m/s]) per solve


def fold_guess(problem: Problem, point: SpecialPoint, coordinate: str) -> dict:
    """What :func:`fold_point` starts from, made once from a located fold ``point`` (LP) of
    ``problem``'s speed continuation on the section of ``coordinate``: the orbit, the fixed step
    count, the variable scales and the bordered Jacobian there, as plain lists (a study's settings)."""
    plugin = problem.plugin
    k = plugin.states.index(coordinate)
    v = plugin.states.index(plugin.velocity_of(coordinate))
    x0, T, V = np.asarray(point.x0, float), float(point.period_s), float(point.speed_m_s)
    prob = ShootingProblem(problem, SPEED, v, V)
    prob.choose_steps(x0, T, V)
    y, scale, _ = _initial_vector(prob, x0, T, V, k, None)
    _, J, _ = prob.jacobian(y, scale)
    return {"x0": x0.tolist(), "period": T, "speed": V, "k": k, "v": v, "steps": prob.steps,
            "scale": scale.tolist(), "jacobian": _bordered(J, k).tolist()}


def _bordered(J: np.ndarray, k: int) -> np.ndarray:
    """The shooting Jacobian (n + 1, n + 2) in (x0, T, V) bordered by the amplitude row d x0[k]."""
    row = np.zeros(J.shape[1])
    row[k] = 1.0
    return np.vstack([J, row])


class _Solver:
    """Orbit solves at given amplitudes by a quasi-Newton method on the bordered Jacobian (scaled
    variables): the nominal fold's matrix, improved by Broyden's rank-one update after every step
    (kept from one solve to the next) and replaced by one shooting derivative at the current orbit
    when the residual still falls too slowly."""

    def __init__(self, prob: ShootingProblem, guess: dict, opts: FoldOptions):
        self.prob, self.opts, self.k = prob, opts, int(guess["k"])
        self.s = np.asarray(guess["scale"], float)
        n = prob.n
        self.rs = np.concatenate([self.s[:n], [self.s[prob.v], self.s[self.k]]])
        self._factor(self._scaled(np.asarray(guess["jacobian"], float)))
        self.residuals = self.jacobians = 0

    def _scaled(self, A: np.ndarray) -> np.ndarray:
        return A * self.s[None, :] / self.rs[:, None]

    def _factor(self, B: np.ndarray) -> None:
        self.B = B
        self.lu = scipy.linalg.lu_factor(B)

    def _residual(self, y: np.ndarray, a: float) -> np.ndarray:
        self.residuals += 1
        r = np.append(self.prob.residual(y), y[self.k] - a) / self.rs
        if not np.all(np.isfinite(r)):
            raise ArithmeticError("non-finite residual")
        return r

    def refresh(self, y: np.ndarray) -> None:
        """The matrix from one shooting derivative at y."""
        _, J, _ = self.prob.jacobian(y, self.s)
        self.jacobians += 1
        self._factor(self._scaled(_bordered(J, self.k)))

    def solve(self, y: np.ndarray, a: float) -> np.ndarray:
        """The orbit at amplitude a from the guess y (x0, T, V); raises ArithmeticError if it does not converge."""
        y = y.copy()
        y[self.k] = a
        r = self._residual(y, a)
        last, refreshes = np.inf, 0
        for _ in range(CHORD_MAX_ITER):
            norm = float(np.max(np.abs(r)))
            if norm < self.opts.tol:
                return y
            if norm > CHORD_RATE * last:
                if refreshes == MAX_REFRESH:
                    raise ArithmeticError(f"the quasi-Newton iteration stalls (residual {norm:.3g})")
                self.refresh(y)  # slow contraction or a bad secant update: the matrix at this orbit
                refreshes += 1
            last = norm
            dz = -scipy.linalg.lu_solve(self.lu, r)
            dz *= min(1.0, MAX_STEP / float(np.max(np.abs(dz))))  # damped: never far beyond the scales
            y = y + dz * self.s
            r = self._residual(y, a)
            # Broyden: B dz = -r_old, so the secant condition B' dz = r - r_old adds r dz^T / |dz|^2
            self._factor(self.B + np.outer(r, dz) / float(dz @ dz))
        raise ArithmeticError(f"no orbit in {CHORD_MAX_ITER} iterations (residual {last:.3g})")

    def tangent(self) -> np.ndarray:
        """d(x0, T, V)/da of the current matrix (a predictor)."""
        e = np.zeros(self.rs.size)
        e[-1] = 1.0 / self.rs[-1]
        return scipy.linalg.lu_solve(self.lu, e) * self.s


def fold_point(problem: Problem, guess: dict, opts: FoldOptions = FoldOptions()) -> FoldResult:
    """The fold of ``problem``'s branch of periodic orbits nearest the fold of :func:`fold_guess`
    (a minimum of the speed along the branch), see the module docstring."""
    prob = ShootingProblem(problem, SPEED, int(guess["v"]), float(guess["speed"]))
    if opts.threads is not None:
        prob.threads = opts.threads
    prob.steps = int(guess["steps"])
    solver = _Solver(prob, guess, opts)
    y0 = np.concatenate([np.asarray(guess["x0"], float), [guess["period"], guess["speed"]]])
    a0 = float(y0[solver.k])
    h = AMPLITUDE_STEP * abs(a0)
    history: list[tuple[float, float]] = []
    orbits: dict[float, np.ndarray] = {}

    def at(a: float, start: np.ndarray | None = None) -> float:
        """V(a) [m/s]: the orbit at amplitude a, from the nearest solved one along the matrix's tangent."""
        a = float(a)
        if start is None:
            near = min(orbits, key=lambda b: abs(b - a))
            start = orbits[near] + (a - near) * solver.tangent()
        y = solver.solve(start, a)
        orbits[a] = y
        history.append((a, float(y[-1])))
        return float(y[-1])

    try:
        at(a0, y0)
        best = _minimum(at, a0, h, opts)
        if best not in orbits:
            at(best)
    except (_FlowError, _StopRequested, ArithmeticError, ValueError, np.linalg.LinAlgError, AnalysisError) as exc:
        return _failed(guess, str(exc), solver, history)
    if not abs(best - a0) < MAX_AMPLITUDE_CHANGE * abs(a0):
        return _failed(guess, f"the minimum of the speed along the branch moved to amplitude {best:.4g}, "
                              f"beyond {MAX_AMPLITUDE_CHANGE:.0%} from the guess's {a0:.4g}", solver, history)
    y = orbits[best]
    return FoldResult(float(y[-1]), y[:prob.n].copy(), float(y[prob.n]), best, solves=len(history), residuals=solver.residuals, jacobians=solver.jacobians, history=history)


def _minimum(at: Any, a0: float, h: float, opts: FoldOptions) -> float:
    """The amplitude of the minimum of V(a) [m/s] by Brent's method (parabolic steps with golden-section
    safeguards) from the bracket search downhill of (a0, a0 + h); raises ArithmeticError if there is
    no bracket or it does not settle."""
    try:
        bracket = scipy.optimize.bracket(at, a0, a0 + h, grow_limit=BRACKET_GROWTH, maxiter=BRACKET_STEPS)[:3]
    except RuntimeError as exc:  # scipy's BracketError: V falls along the branch as far as it searched
        raise ArithmeticError(f"no minimum of the speed within {BRACKET_STEPS} steps of the guess's amplitude") from exc
    r = scipy.optimize.minimize_scalar(at, bracket=bracket, method="brent",
                                       options={"xtol": opts.amplitude_rtol, "maxiter": opts.max_solves})
    if not r.success:
        raise ArithmeticError(f"the fold's amplitude did not settle in {opts.max_solves} steps ({r.message})")
    return float(r.x)


def _failed(guess: dict, message: str, solver: _Solver, history: list) -> FoldResult:
    return FoldResult(np.nan, np.asarray(guess["x0"], float), np.nan, np.nan, "failed", message,
                      len(history), solver.residuals, solver.jacobians, history)
