"""Type stub of railhopf._core, the C++ kernel (cpp/bindings): integrators, linear stability, the
stepped ramp and the model classes. Checked against the compiled module by tests/test_stub.py:
names, and ``mypy.stubtest`` with tests/stubtest_allowlist.txt (pybind11's metaclass, the
constructors Python cannot call)."""
from __future__ import annotations

import typing
from collections.abc import Callable, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from railhopf._core import contact as contact
class Model:
    """
    A first-order model dx/dt = f(t, x; V) with bound parameters.
    """
    def equilibrium(self, arg0: float) -> NDArray[np.float64]:
        ...
    def outputs(self, t: ArrayLike, X: ArrayLike, V: float) -> NDArray[np.float64]:
        """
        Derived outputs along a time history, shape (len(t), n_outputs).
        """
    def rhs(self, t: float, x: Sequence[float], V: float) -> NDArray[np.float64]:
        """
        Right-hand side f(t, x; V).
        """
    @property
    def n_states(self) -> int:
        ...
    @property
    def output_names(self) -> list[str]:
        """
        Names (with units) of the derived outputs of outputs().
        """
    @property
    def thread_safe(self) -> bool:
        ...
class PythonModel(Model):
    """
    Model from a Python callable rhs(t, x, V).
    """
    def __init__(self, n_states: int, rhs: Callable[[float, NDArray[np.float64], float], ArrayLike]) -> None:
        ...
class CFunctionModel(Model):
    """
    Model from a C function exported in a PyCapsule named 'railhopf.rhs_v1'.
    """
    def __init__(self, capsule: object, n_states: int, parameters: Sequence[float]) -> None:
        ...
class Solver:
    """
    How to integrate: method 'dopri5' (adaptive Dormand-Prince 5(4) to rtol/atol, or fixed steps of `step` [s]), 'ros34pw2' (linearly implicit Rosenbrock-W of order 3 for stiff systems, adaptive or fixed), 'auto' (adaptive, dopri5 switching to ros34pw2 and back when the step is held by stability, not accuracy: docs/integrators.md) or 'rk4' (classical Runge-Kutta 4, fixed `step` required); first_step, max_step [s] of the adaptive steps (first_step 0: automatic); max_steps: the step limit (accepted and rejected), MAX_STEPS unless given.
    """
    def __init__(self, *, method: str = 'dopri5', rtol: float = 1e-08, atol: float = 1e-10, step: float = 0.0, first_step: float = 0.0, max_step: float = ..., max_steps: int = ...) -> None:
        ...
    def __eq__(self, arg0: object) -> bool:
        ...
    def __getstate__(self) -> tuple[object, ...]:
        ...
    def __setstate__(self, arg0: tuple[object, ...]) -> None:
        ...
    @property
    def method(self) -> str:
        ...
    @property
    def rtol(self) -> float:
        ...
    @property
    def atol(self) -> float:
        ...
    @property
    def step(self) -> float:
        """
        [s] fixed step, 0: adaptive
        """
    @property
    def first_step(self) -> float:
        """
        [s] 0: automatic
        """
    @property
    def max_step(self) -> float:
        """
        [s]
        """
    @property
    def max_steps(self) -> int:
        ...
class SaveAt:
    """
    What integrate() stores: the states at the sorted times t [s] (dense output), or every `every`-th step with the start and the last, or (neither given) the state reached only.
    """
    def __init__(self, *, t: Sequence[float] | None = None, every: int | None = None) -> None:
        ...
    def __eq__(self, arg0: object) -> bool:
        ...
    def __getstate__(self) -> tuple[object, ...]:
        ...
    def __setstate__(self, arg0: tuple[object, ...]) -> None:
        ...
    @property
    def t(self) -> NDArray[np.float64]:
        """
        [s] output times (empty: steps or the state reached)
        """
    @property
    def every(self) -> int:
        """
        every every-th step is stored; 0: not steps
        """
class Event:
    """
    Zero crossing of x[state] - value: direction +1 rising, -1 falling, 0 both.
    """
    def __init__(self, *, state: int, value: float = 0.0, direction: int = 0) -> None:
        ...
    def __eq__(self, arg0: object) -> bool:
        ...
    def __getstate__(self) -> tuple[object, ...]:
        ...
    def __setstate__(self, arg0: tuple[object, ...]) -> None:
        ...
    @property
    def state(self) -> int:
        """
        state index
        """
    @property
    def value(self) -> float:
        """
        [the state's unit]
        """
    @property
    def direction(self) -> int:
        """
        +1 rising, -1 falling, 0 both
        """
class Solution:
    """
    Result of integrate().
    """
    def __repr__(self) -> str:
        ...
    @property
    def event_direction(self) -> NDArray[np.int32]:
        """
        +1 rising, -1 falling, per event
        """
    @property
    def interrupt(self) -> typing.Any:
        """
        with keep_partial: the exception a signal handler raised, else None
        """
    @property
    def message(self) -> str:
        ...
    @property
    def naccept(self) -> int:
        """
        accepted steps
        """
    @property
    def nfev(self) -> int:
        """
        right-hand side evaluations
        """
    @property
    def njev(self) -> int:
        """
        Jacobians formed (ros34pw2; their evaluations are in nfev)
        """
    @property
    def nreject(self) -> int:
        """
        rejected steps
        """
    @property
    def nswitch(self) -> int:
        """
        switches between dopri5 and ros34pw2 (method 'auto')
        """
    @property
    def status(self) -> str:
        """
        success, step_size_underflow, non_finite_state, max_steps_reached, model_error or interrupted
        """
    @property
    def t(self) -> NDArray[np.float64]:
        """
        output times [s], shape (m,)
        """
    @property
    def t_event(self) -> NDArray[np.float64]:
        """
        event times [s]
        """
    @property
    def t_last(self) -> float:
        """
        time reached [s]
        """
    @property
    def x(self) -> NDArray[np.float64]:
        """
        states at the output times, shape (m, n_states)
        """
    @property
    def x_event(self) -> NDArray[np.float64]:
        """
        states at the events, shape (len(t_event), n_states)
        """
    @property
    def x_last(self) -> NDArray[np.float64]:
        """
        state reached
        """
class Eigensystem:
    """
    Result of eigen().
    """
    @property
    def values(self) -> NDArray[np.complex128]:
        """
        eigenvalues [1/s], shape (n,)
        """
    @property
    def vectors(self) -> NDArray[np.complex128]:
        """
        right eigenvectors as columns, shape (n, n)
        """
class CriticalSpeedResult:
    """
    Result of critical_speed().
    """
    @property
    def eigenvalue(self) -> complex:
        """
        [1/s] crossing eigenvalue, Im >= 0
        """
    @property
    def evaluations(self) -> int:
        """
        eigenvalue problems solved
        """
    @property
    def message(self) -> str:
        ...
    @property
    def mode(self) -> NDArray[np.complex128]:
        """
        right eigenvector, largest component 1
        """
    @property
    def speed(self) -> float:
        """
        [m/s], NaN unless found
        """
    @property
    def status(self) -> str:
        """
        found, no_instability, unstable_at_vmin, numerical_failure or interrupted
        """
class ModelDomainError(ValueError):
    pass
class _BuiltinModel(Model):
    """A built-in model class: its table (cpp/include/railhopf/model.hpp ModelTable) as class attributes."""
    description: typing.ClassVar[str]
    name: typing.ClassVar[str]
    output_names: typing.ClassVar[tuple[str, ...]]  # type: ignore[assignment]  # the class attribute shadows Model's property
    parameters: typing.ClassVar[tuple[tuple[str, str, str, str, tuple[str, ...]], ...]]  # (name, unit, description, check, choices)
    states: typing.ClassVar[tuple[str, ...]]
    bodies: typing.ClassVar[dict[str, str]]
    coordinates: typing.ClassVar[tuple[str, ...]]
    contact_coordinates: typing.ClassVar[tuple[str, ...]]
    default_contact: typing.ClassVar[str | None]
    default_parameter_set: typing.ClassVar[str]
    degrees_of_freedom: typing.ClassVar[int]
    ramp_coordinate: typing.ClassVar[str | None]
    uses_contact: typing.ClassVar[bool]
    parameter_model: typing.ClassVar[str]
    takes_track: typing.ClassVar[bool]
    @property
    def r0(self) -> float:
        """
        Centred rolling radius [m].
        """
class _TrackDrivenModel(_BuiltinModel):
    """A built-in model with wheel-rail contact: it takes a track input (docs/track.md)."""
    def set_track(self, track: TrackInput | None) -> None:
        """
        Drive the model by a track input (railhopf._core.TrackInput; None: the ideal track).
        """
    @property
    def wheelset_positions(self) -> list[float]:
        """
        Longitudinal positions of the wheelsets [m], forward positive.
        """
    @property
    def has_track(self) -> bool:
        ...
class TrackInput:
    """
    Track irregularities sampled every `step` [m] from `start` [m]: alignment, level, gauge [m], cross level [rad]; natural cubic splines in distance (docs/track.md).
    """
    def __init__(self, start: float, step: float, alignment: Sequence[float], level: Sequence[float], cross_level: Sequence[float], gauge: Sequence[float]) -> None:
        ...
    def at(self, s: float, V: float = 1.0) -> dict[str, tuple[float, float, float]]:
        """
        Each component's (value, rate, second rate) at distance s [m] for speed V [m/s] (rates: V d/ds, V^2 d2/ds2).
        """
    @property
    def start(self) -> float:
        """
        [m]
        """
    @property
    def end(self) -> float:
        """
        [m]
        """
    @property
    def step(self) -> float:
        """
        [m]
        """
class Srt6(_TrackDrivenModel):
    """
    linear 6-DOF two-axle bogie, car body fixed, Kalker creep, flange stops (Talingthaisong 2023)
    """
    def __init__(self, parameters: Sequence[float]) -> None:
        ...
class RigidBogie(_TrackDrivenModel):
    """
    2-DOF rigid bogie, nonlinear creep geometry and yaw damper (Hopf bifurcation analysis of railway bogie, 2017)
    """
    def __init__(self, parameters: Sequence[float]) -> None:
        ...
class Cooperrider(_TrackDrivenModel):
    """
    7-DOF two-axle bogie, tabulated S1002/60E1 contact, SHE creep (Gao, Li & True)
    """
    def __init__(self, parameters: Sequence[float], contact: contact.ContactSource) -> None:
        ...
class Car17(_TrackDrivenModel):
    """
    17-DOF four-axle car: body, 2 frames, 4 wheelsets, unloading yaw dampers, contact tables or fits, SHE creep (Dynamic performance influences on Hopf bifurcation characteristics for vehicles)
    """
    def __init__(self, parameters: Sequence[float], contact: contact.ContactSource) -> None:
        ...
    def yaw_damper_force(self, v: float) -> float:
        """
        Tension [N] of one yaw damper's damping element at elongation rate v [m/s].
        """
    @property
    def bogie_mass(self) -> float:
        """
        Mass of one bogie, frame and two wheelsets, Mb + 2 Mw [kg] (EN 14363's m_b).
        """
class Car17V(_TrackDrivenModel):
    """
    car17 with bounce and pitch of car body and frames driven by the track's level (vertical indices; Dynamic performance influences on Hopf bifurcation characteristics for vehicles)
    """
    def __init__(self, parameters: Sequence[float], contact: contact.ContactSource) -> None:
        ...
    @property
    def bogie_mass(self) -> float:
        """
        Mass of one bogie, frame and two wheelsets, Mb + 2 Mw [kg] (EN 14363's m_b).
        """
class Wheelset(_TrackDrivenModel):
    """
    single wheelset on primary springs to a steadily running frame, tabulated contact, SHE creep
    """
    def __init__(self, parameters: Sequence[float], contact: contact.ContactSource) -> None:
        ...
class Vehicle(Model):
    """
    A multibody vehicle assembled from a description (docs/vehicles.md).
    """
    takes_track: typing.ClassVar[bool]
    def __init__(self, bodies: Sequence[dict[str, object]], wheelsets: Sequence[dict[str, object]], elements: Sequence[dict[str, object]], wheel_rail: dict[str, object], sources: Sequence[contact.ContactSource], accelerations: Sequence[dict[str, object]] = ..., bogie_mass: float = ...) -> None:
        ...
    @property
    def bogie_mass(self) -> float:
        """
        Mass of one bogie, its frame, links and wheelsets [kg] (EN 14363's m_b; NaN: no frame).
        """
    @property
    def n_coordinates(self) -> int:
        ...
    @property
    def n_internal(self) -> int:
        ...
    def static_approaches(self, wheelset: int) -> tuple[float, float]:
        """
        Penetrations [m] of the left and right wheel of a wheelset at their static loads (0, 0: z and roll held).
        """
    def carries_load(self, wheelset: int) -> bool:
        """
        Whether the wheelset's z and roll are free (its wheels on their normal contact).
        """
    @property
    def r0(self) -> float:
        """
        Centred rolling radius of the first wheelset [m].
        """
    def element_forces(self, positions: Sequence[float], rates: Sequence[float]) -> NDArray[np.float64]:
        """
        Generalised forces [N, N m] of the elements on every body's x y z roll pitch yaw at the given positions and rates (6 per body; a link's rotation relative to its parent in slot 3 + axis); series elements act as their dampers alone.
        """
    def mass_matrix(self) -> NDArray[np.float64]:
        """
        The mass matrix [kg, kg m, kg m^2] in the coordinates of element_forces (6 per body; a link's rotation in slot 3 + axis, its other rows and columns zero).
        """
    def gravity_forces(self, g: float) -> NDArray[np.float64]:
        """
        Generalised gravity forces [N, N m] in the coordinates of element_forces.
        """
    def set_track(self, track: TrackInput | None) -> None:
        """
        Drive the vehicle by a track input (None: the ideal track).
        """
    @property
    def wheelset_positions(self) -> list[float]:
        """
        Longitudinal positions of the wheelsets [m], forward positive.
        """
    @property
    def has_track(self) -> bool:
        ...
class WheelsetVertical(_TrackDrivenModel):
    """
    one wheelset bouncing and rolling on Hertz normal contact over a moving (flexible) or rigid track, with its carried mass on the primary suspension (P2 force, Jenkins et al. 1974)
    """
    def __init__(self, parameters: Sequence[float]) -> None:
        ...
    @property
    def static_wheel_load(self) -> float:
        """
        Static load of each wheel, (Mc + Mw) g / 2 [N].
        """
    @property
    def static_patch(self) -> tuple[float, float, float, float]:
        """
        Hertz patch under the static load: semi-axes a (rolling), b (lateral), approach d0 and the largest admitted penetration [m].
        """
    @property
    def p2_parameters(self) -> tuple[float, float, float, float]:
        """
        Masses, stiffness and damping of Jenkins et al. (1974)'s P2 formula per wheel: unsprung mass Mw / 2 [kg] and the one-mass equivalent of the rail's track column, Mt [kg], Kt [N/m], Ct [N s/m].
        """
class PluginModel(Model):
    """
    A model from a compiled plugin through the C ABI version 3 (railhopf/plugin.h).
    """
    def __init__(self, capsule: object, parameters: Sequence[float], contact: contact.ContactSource | None = None) -> None:
        ...
    @property
    def r0(self) -> float:
        """
        Centred rolling radius of the contact source [m] (0 without contact).
        """
    @property
    def takes_track(self) -> bool:
        """
        The plugin declares its wheelsets (ABI 3): it runs on a track input.
        """
    def set_track(self, track: TrackInput | None) -> None:
        """
        Drive the model by a track input (None: the ideal track).
        """
    @property
    def wheelset_positions(self) -> list[float]:
        """
        Longitudinal positions of the wheelsets [m], forward positive (empty: no track input).
        """
    @property
    def has_track(self) -> bool:
        ...
class RampOptions:
    """
    Settings of ramp() per speed (railhopf/ramp.hpp): record the Poincare points of state `coordinate` (state `velocity` = 0) over t_record [s] after t_settle [s]; `limited` states checked against max_amplitude [m or rad]; `names` of the states for messages; perturbation of the coordinate after a stationary speed; periodic_tol relative; max_period [cycles]; stop_on_failure, else go on from the equilibrium.
    """
    def __init__(self, *, coordinate: int, velocity: int, limited: Sequence[int] = ..., names: Sequence[str] = ..., t_settle: float = 20.0, t_record: float = 10.0, max_amplitude: float = 0.05, perturbation: float = 0.0001, periodic_tol: float = 0.001, max_period: int = 8, stop_on_failure: bool = True) -> None:
        ...
    def __getstate__(self) -> tuple[object, ...]:
        ...
    def __setstate__(self, arg0: tuple[object, ...]) -> None:
        ...
    @property
    def coordinate(self) -> int:
        ...
    @property
    def velocity(self) -> int:
        ...
    @property
    def limited(self) -> list[int]:
        ...
    @property
    def names(self) -> list[str]:
        ...
    @property
    def t_settle(self) -> float:
        """
        [s]
        """
    @property
    def t_record(self) -> float:
        """
        [s]
        """
    @property
    def max_amplitude(self) -> float:
        ...
    @property
    def perturbation(self) -> float:
        ...
    @property
    def periodic_tol(self) -> float:
        ...
    @property
    def max_period(self) -> int:
        ...
    @property
    def stop_on_failure(self) -> bool:
        ...
class RampResult:
    """
    Result of ramp() (picklable: chunks run in worker processes).
    """
    def __getstate__(self) -> tuple[object, ...]:
        ...
    def __setstate__(self, arg0: tuple[object, ...]) -> None:
        ...
    @property
    def amplitude(self) -> NDArray[np.float64]:
        """
        max |coordinate| over the record [its unit]
        """
    @property
    def growth_rate(self) -> NDArray[np.float64]:
        """
        [1/s] of the envelope over the record
        """
    @property
    def lyapunov(self) -> NDArray[np.float64]:
        """
        [1/s] largest exponent of an irregular motion, else NaN
        """
    @property
    def message(self) -> list[str]:
        """
        per speed, empty on success
        """
    @property
    def motion(self) -> list[str]:
        """
        stationary, periodic, neither or failed, per speed
        """
    @property
    def nfev(self) -> NDArray[np.int64]:
        """
        right-hand side evaluations per speed
        """
    @property
    def period(self) -> NDArray[np.int32]:
        """
        cycles per period of a periodic motion, else 0
        """
    @property
    def perturb_next(self) -> bool:
        """
        the last speed was stationary or failed
        """
    @property
    def poincare_extremum(self) -> NDArray[np.int32]:
        """
        +1 maximum, -1 minimum
        """
    @property
    def poincare_index(self) -> NDArray[np.int32]:
        """
        speed index of each Poincare point
        """
    @property
    def poincare_t(self) -> NDArray[np.float64]:
        """
        [s] from the start of the record
        """
    @property
    def poincare_x(self) -> NDArray[np.float64]:
        """
        coordinate at the Poincare points
        """
    @property
    def speed(self) -> NDArray[np.float64]:
        """
        [m/s] the speeds run, in order
        """
    @property
    def status(self) -> list[str]:
        """
        integrator status name, or amplitude_limit, per speed
        """
    @property
    def stopped(self) -> bool:
        """
        stopped at a failed or interrupted speed
        """
    @property
    def symmetric(self) -> NDArray[np.int32]:
        """
        1 symmetric oscillation, 0 not, -1 none
        """
    @property
    def x_last(self) -> NDArray[np.float64]:
        """
        state to carry on to the next speed
        """
class SpeedRamp(Model):
    """
    A model integrated at the speed V(t) = v_start + rate t [m/s] (rate in m/s^2).
    """
    def __init__(self, model: Model, v_start: float, rate: float) -> None:
        ...
    def speed(self, t: float) -> float:
        """
        Speed [m/s] at time t [s].
        """
def critical_speed(model: Model, vmin: float, vmax: float, *, scan_step: float, tol: float) -> CriticalSpeedResult:
    """
    Lowest speed in [vmin, vmax] [m/s] where an eigenvalue crosses into the right half-plane: scanned in steps of scan_step [m/s], refined by the Illinois method to tol [m/s].
    """
def critical_speeds(models: Sequence[Model], vmin: float, vmax: float, *, scan_step: float, tol: float, threads: int = 1) -> list[CriticalSpeedResult]:
    """
    critical_speed of every model (its speed and crossing eigenvalue, no mode) on up to `threads` threads (one for models that are not thread-safe), the GIL released: the results in the order of `models`, each equal to critical_speed's, whatever the number of threads. A signal stops every thread before its next model and is raised.
    """
def eigen(model: Model, V: float) -> Eigensystem:
    """
    Eigenvalues and right eigenvectors of the Jacobian at the equilibrium.
    """
def integrate(model: Model, V: float, t0: float, x0: Sequence[float], t1: float, *, solver: Solver = ..., save_at: SaveAt = ..., events: Sequence[Event] = ..., keep_partial: bool = False) -> Solution:
    """
    Integrate from t0 to t1 [s] at speed V [m/s] by `solver`, storing the states `save_at` says (default: the state reached only); `events`: zero crossings located on the dense output. On a signal the handler's exception is raised, or with keep_partial the solution so far is returned with status 'interrupted' and the exception as `interrupt`.
    """
def jacobian(model: Model, V: float, x: Sequence[float], *, t: float = 0.0) -> NDArray[np.float64]:
    """
    Jacobian df/dx at (t, x; V) by Richardson-extrapolated central differences, shape (n, n).
    """
def ramp(model: Model, speeds: Sequence[float], x0: Sequence[float], *, perturb_first: bool, options: RampOptions, solver: Solver = ...) -> RampResult:
    """
    Stepped speed ramp through `speeds` [m/s] from x0: per speed integrate t_settle + t_record [s] by `solver`, record the Poincare points, classify the motion, carry the state on (railhopf/ramp.hpp, RampOptions).
    """
def plugin_table(capsule: object) -> dict[str, object]:
    """
    The table a plugin's railhopf_model declares: name, description, states, parameters (name, unit, description, check), outputs, coordinates, contact_coordinates, uses_contact.
    """
class ShootingResult:
    """
    Result of shooting_segment().
    """
    @property
    def x_end(self) -> NDArray[np.float64]:
        """
        state at tau, shape (n_states,); empty on failure
        """
    @property
    def jacobian(self) -> NDArray[np.float64]:
        """
        d x_end / d x0 (n, n), with the speed column d x_end / d V [state unit s/m] (n, n + 1); shape (0, 0) without jacobian or on failure
        """
    @property
    def status(self) -> str:
        """
        the integrator's status name
        """
    @property
    def message(self) -> str:
        ...
    @property
    def nfev(self) -> int:
        """
        right-hand side evaluations of the model
        """
def shooting_segment(model: Model, V: float, x0: Sequence[float], tau: float, *, steps: int, jacobian: bool = False, speed_column: bool = False, fd_step: Sequence[float] = ..., threads: int = 1, method: str = 'dopri5') -> ShootingResult:
    """
    Fixed-step Dormand-Prince (or, method 'ros34pw2', Rosenbrock-W) flow over tau [s] in `steps` steps from x0 at speed V [m/s] (integrate()'s step loop); with `jacobian` its derivative d x_end / d x0, with `speed_column` also d x_end / d V: the derivative of the discrete flow by central differences of f along each stage's sensitivity (fd_step per column; ros34pw2: central differences of the flow), columns split over up to `threads` threads.
    """
def request_stop(stop: bool = True) -> None:
    """
    Ask running kernel calls (any thread) to stop; request_stop(False) clears the request.
    """
PLUGIN_ABI: int  # version of the C ABI (railhopf/plugin.h)
MAX_STEPS: int  # the kernel's step limit (kMaxSteps, cpp/include/railhopf/integrate.hpp)
class CreepPatch:
    """
    One contact patch: semi-axes a (rolling direction), b [m], normal load [N], friction coefficient, shear modulus G [Pa] and Kalker's coefficients C11, C22, C23, C33 [-].
    """
    def __init__(self, a: float, b: float, normal_force: float, mu: float, G: float, c11: float, c22: float, c23: float, c33: float = 0.0) -> None:
        ...
    @property
    def a(self) -> float:
        ...
    @property
    def b(self) -> float:
        ...
    @property
    def normal_force(self) -> float:
        ...
    @property
    def mu(self) -> float:
        ...
    @property
    def G(self) -> float:
        ...
    @property
    def c11(self) -> float:
        ...
    @property
    def c22(self) -> float:
        ...
    @property
    def c23(self) -> float:
        ...
    @property
    def c33(self) -> float:
        ...
class PolachFriction:
    """
    Polach (2005)'s adhesion parameters: kA, kS [-] (reduction of the Kalker slope in the adhesion and slip areas), A [-] (mu at infinite slip speed over mu0), B [s/m] (rate of the fall). Defaults: Polach (1999), no reduction, constant friction.
    """
    def __init__(self, kA: float = 1.0, kS: float = 1.0, A: float = 1.0, B: float = 0.0) -> None:
        ...
    @property
    def kA(self) -> float:
        ...
    @property
    def kS(self) -> float:
        ...
    @property
    def A(self) -> float:
        ...
    @property
    def B(self) -> float:
        ...
creep_laws: tuple[str, ...]  # the creep laws, in the order of the models' `creep` codes
def creep_forces(law: str, patch: CreepPatch, xi_x: ArrayLike, xi_y: ArrayLike, xi_sp: ArrayLike, *, grid: tuple[int, int] | None = None, speed: float = 0.0, friction: PolachFriction = ...) -> NDArray[np.float64]:
    """
    Creep forces Fx, Fy [N] and spin moment Mz [N m] of a patch under a law: an (n, 3) array.
    """
def wheelset_patch_forces(left: ArrayLike, right: ArrayLike, *, roll: float, r0: float, speed: float, yaw: float = 0.0, yaw_rate: float = 0.0, lateral_velocity: float = 0.0, spin: float = 0.0, free_rotation: bool = False, G: float, mu: float, law: str) -> dict:
    """
    Wheel-rail forces of a wheelset whose wheels touch on the given patches, each patch's creepages and forces summed per wheel.
    """
def wheelset_forces_cost(source: contact.ContactSource, law: str, n: int, y_max: float, speed: float) -> float:
    """
    Mean cost [ns] of one wheel-rail force evaluation of a wheelset under a creep law.
    """
