"""The quantity computed per sample of a Monte Carlo or sensitivity study (``--quantity``).

* ``linear``: the linear critical speed [m/s] (the kernel's eigenvalue scan and bisection).
* ``nonlinear``: the nonlinear critical speed [m/s], the lowest speed with a periodic orbit
  (hunting), from the continuation of periodic orbits (:func:`~railhopf.analysis.periodic.continue_orbits`,
  its ``nonlinear_critical_speed_m_s``) where it completes, otherwise a down ramp
  (:func:`~railhopf.analysis.ramp.ramp`). With a ``start`` (the nominal parameters' lowest fold,
  :func:`fold_start`) each sample first solves for its own fold directly from the nominal fold's
  orbit and Jacobian (:func:`~railhopf.analysis.fold.fold_point`, method ``fold-direct``); where
  that fails, it continues the nominal orbit just above the fold down through its own fold in a
  few points, ending at that fold (``stop_at_fold``, method ``fold``); the value is the lower of
  that fold and the sample's Hopf point. The method of every sample is recorded
  (``fold-direct``, ``fold``, ``continuation``, ``ramp``; with the direct method's message where
  it failed) with its linear critical speed, so that a sample whose
  nonlinear critical speed lies below the linear one (a subcritical sample) is counted.
* ``hopf-type``: the sign of the first Lyapunov coefficient (or of the non-smooth c2) at the Hopf
  point, from :func:`~railhopf.analysis.normal_form.normal_form`: +1 subcritical, -1
  supercritical; "undetermined" or "degenerate" is NaN with that type recorded and counted.
* ``index:NAME``: a running-behaviour index of :mod:`railhopf.indices` (NAME one of
  :func:`~railhopf.analysis.registry.index_names`, e.g. ``index:wear_number``) on an irregular
  track at one speed (:func:`index_run`: speed, spectrum, seed, wavelengths, distance), the value
  :func:`~railhopf.analysis.response.response` gives for that speed, in the index's own unit;
  each worker synthesises the track from its seed (the same track for every sample).

Each quantity is a :class:`QuantityDef` registered once (:func:`register_quantity`, the built-in
ones at the end of this module; ``index:NAME`` follows the index registry); each sample's result a
:class:`SampleResult`: NaN with a message and a cause (the kernel's status, "non_physical",
"error", "undetermined") when it failed; ``info`` a dict (the method, the linear critical speed,
the Hopf type). The study's common inputs are a :class:`SampleStudy`. An interruption (Ctrl-C, SIGTERM) is never a
result: it is raised out of every method (no fallback runs after it), so that no value computed
after it is stored or reported.
"""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field, replace
from functools import lru_cache, partial
from typing import Any, cast

import numpy as np

from railhopf import _core
from railhopf.analysis.registry import get_index, index_names, load_entry_points
from railhopf.errors import AnalysisError, InputError, RailhopfError
from railhopf.io import raise_if_signalled
from railhopf.problem import Problem

__all__ = ["SampleStudy", "SampleResult", "QuantityDef", "register_quantity", "unregister_quantity", "get_quantity",
           "quantity_names", "study_settings", "ENTRY_POINT_GROUP", "check_quantity",
           "sample", "sample_batch", "fold_start", "RAMP_STEP_M_S", "INDEX_PREFIX", "unit_of", "index_run"]

#: Speed step [m/s] of the down ramp that stands in for a continuation that does not complete.
RAMP_STEP_M_S = 0.5
#: The down ramp starts this fraction above the sample's Hopf point.
RAMP_START_FRACTION = 0.15
#: Points of a sample's continuation from the nominal orbit above the fold at most (enough to pass a
#: fold that moved by a few tenths of a m/s; it ends at the first fold passed; a sample whose fold is
#: not passed continues its own branch from its Hopf point).
FOLD_POINTS = 16
#: Default CPU seconds a sample's continuation (and then its down ramp) may take; beyond, the kernel
#: is asked to stop and the sample is "undetermined" (e.g. a branch creeping along a non-smooth
#: feature of the model with ever smaller steps). A study parameter (``--sample-cpu``).
SAMPLE_CPU_S = 120.0
#: First arclength step of that continuation (scaled variables; periodic.continue_orbits' ds).
FOLD_DS = 0.2
#: The start orbit lies about this fraction of the speed above the nominal fold.
FOLD_START_FRACTION = 0.015


INDEX_PREFIX = "index:"


@dataclass(frozen=True)
class SampleResult:
    """The quantity of one sample: ``value`` in the quantity's unit, NaN when it failed, with a
    ``message`` and a ``cause`` (the kernel's status, "non_physical", "error", "undetermined", a Hopf
    type); ``info`` the quantity's record (the method, the linear critical speed, the Hopf type, an
    index's normalised value and limit)."""

    value: float
    message: str = ""
    cause: str = ""
    info: dict = field(default_factory=dict)

    def __post_init__(self) -> None:  # plain types: JSON and the result store
        object.__setattr__(self, "value", float(self.value))
        object.__setattr__(self, "message", str(self.message))
        object.__setattr__(self, "cause", str(self.cause))
        object.__setattr__(self, "info", dict(self.info))

    @property
    def ok(self) -> bool:
        return math.isfinite(self.value)

    def to_json(self) -> list:
        """The result store's row: [value, message, cause, info]."""
        return [self.value, self.message, self.cause, self.info]

    @classmethod
    def from_json(cls, row: Sequence) -> SampleResult:
        value, message, cause, info = row
        return cls(value, message, cause, info)


@dataclass(frozen=True)
class QuantityDef:
    """A study quantity (``--quantity NAME``): its ``unit`` (the JSON's), ``label`` (figure axes and
    table titles), ``symbol`` (short, in the Monte Carlo table and scatter plots), the ``columns``
    of ``samples.csv`` after the varied parameters with ``cells(value, info)`` their values (value
    None where NaN), ``run_column`` its column of the sensitivity's ``runs.csv``, ``count_by`` the
    key of ``info`` whose values a Monte Carlo study counts (None: none), ``plot_unit`` the unit on
    figures where it differs (a sign: 1), ``compute(problem, settings)`` -> the
    :class:`SampleResult` of one sample's :class:`~railhopf.problem.Problem` (in a worker process: a
    module-level function, or a registration the worker makes too), ``prepare(quantity, problem,
    settings, fold=, cpu_s=, track_run=)`` -> the settings it adds to the study's (:func:`study_settings`; run once, in the
    study's process) and, for a quantity the kernel computes for many samples at once,
    ``compute_batch(models, settings, threads)`` -> the :class:`SampleResult` of each kernel model, the
    same as ``compute``'s, on ``threads`` threads of this process (:func:`sample_batch`; linear: the
    kernel's ``critical_speeds``)."""

    name: str
    unit: str
    label: str
    symbol: str
    columns: tuple[str, ...]
    cells: Callable[[float | None, Mapping], list] = field(compare=False)
    compute: Callable[[Problem, Mapping], SampleResult] = field(compare=False)
    run_column: str = ""
    count_by: str | None = None
    plot_unit: str | None = None
    prepare: Callable[..., Mapping] | None = field(default=None, compare=False)
    compute_batch: Callable[[Sequence[Any], Mapping, int], list[SampleResult]] | None = field(default=None,
                                                                                             compare=False)

    @property
    def figure_unit(self) -> str:
        return self.unit if self.plot_unit is None else self.plot_unit


_QUANTITIES: dict[str, QuantityDef] = {}
#: The entry-point group of third-party quantities (each a :class:`QuantityDef` or a list of them).
ENTRY_POINT_GROUP = "railhopf.quantities"
_PLUGINS_LOADED: list[bool] = [False]


def _quantities() -> dict[str, QuantityDef]:
    """The registry, with the installed packages' quantities loaded on the first call."""
    if not _PLUGINS_LOADED[0]:
        _PLUGINS_LOADED[0] = True
        load_entry_points(ENTRY_POINT_GROUP, QuantityDef, register_quantity)
    return _QUANTITIES


def register_quantity(quantity: QuantityDef, *, replace: bool = False) -> QuantityDef:
    """Add ``quantity`` to the registry (``index:NAME`` are the registered indices', not registered
    here); a name already registered is refused unless ``replace``. Returns it."""
    if not quantity.name or quantity.name.startswith(INDEX_PREFIX):
        raise InputError(f"quantity name '{quantity.name}': not empty and not {INDEX_PREFIX}...")
    if quantity.name in _QUANTITIES and not replace:
        raise InputError(f"quantity '{quantity.name}' is already registered")
    _QUANTITIES[quantity.name] = quantity
    return quantity


def quantity_names() -> tuple[str, ...]:
    """The registered quantities (besides index:NAME), in registration order."""
    return tuple(_quantities())


@dataclass(frozen=True)
class SampleStudy:
    """The common inputs of a study's samples: the ``quantity``, the nominal ``problem``, the varied
    parameter ``names`` (each sample's row gives their values) and the quantity's ``settings``
    (vmin, vmax, scan_step, tol [m/s]; cpu_s [s]; start; track_run)."""

    quantity: str
    problem: Problem
    names: tuple[str, ...]
    settings: Mapping[str, Any]

    def key_inputs(self) -> list:
        """What a sample's store key hashes besides its row: the quantity, the problem's key
        (:meth:`~railhopf.problem.Problem.key`: model, values, contact source), the names, the settings."""
        return [self.quantity, self.problem.key(), self.names, self.settings]

    def at(self, row: Any) -> Problem:
        """The problem of one sample: the varied parameters at ``row``."""
        values = dict(self.problem.values)
        values.update(zip(self.names, (float(v) for v in row)))
        return replace(self.problem, params=replace(self.problem.params, values=values))


def check_quantity(quantity: str) -> str:
    """The quantity name, or a one-line :class:`InputError`."""
    if quantity in _quantities():
        return quantity
    if quantity.startswith(INDEX_PREFIX):
        name = quantity[len(INDEX_PREFIX):].strip()
        if name not in index_names():
            raise InputError(f"--quantity {quantity}: unknown index '{name}' (one of {', '.join(index_names())})")
        return INDEX_PREFIX + name
    raise InputError(f"unknown --quantity '{quantity}' ({', '.join(_quantities())}, index:NAME)")


def get_quantity(quantity: str) -> QuantityDef:
    """The quantity ``quantity`` (checked as :func:`check_quantity`); ``index:NAME`` that of the
    registered index NAME (:mod:`railhopf.analysis.registry`) on a track run."""
    quantity = check_quantity(quantity)
    if not quantity.startswith(INDEX_PREFIX):
        return _quantities()[quantity]
    index = get_index(quantity[len(INDEX_PREFIX):])
    unit = index.unit.replace("/", "_").replace("^", "")
    return QuantityDef(quantity, index.unit, f"index {index.name}", quantity,
                       (f"{index.name}_{unit}", f"{index.name}_normalised"),
                       lambda v, info: [v, info.get("normalised")], partial(_index_sample, index.name), index.name,
                       prepare=_prepare_index)


def unregister_quantity(name: str) -> None:
    """Remove a quantity (a test's toy quantity); unknown names are ignored."""
    _QUANTITIES.pop(name, None)


def study_settings(quantity: str, problem: Problem, vmin: float, vmax: float, scan_step: float, tol: float,
                   *, fold: bool = True, cpu_s: float = SAMPLE_CPU_S, track_run: Mapping | None = None) -> dict:
    """The settings every sample of a study of ``quantity`` gets: the speed range [m/s] of the
    critical speed's scan with its ``scan_step`` and ``tol`` [m/s], and what the quantity's
    ``prepare`` adds (nonlinear: ``cpu_s``, each sample's CPU seconds, and with ``fold`` the
    nominal orbit above the fold, :func:`fold_start`; index:NAME: the checked ``track_run``)."""
    settings: dict[str, Any] = {"vmin": vmin, "vmax": vmax, "scan_step": scan_step, "tol": tol}
    q = get_quantity(quantity)
    if q.prepare is not None:
        settings.update(q.prepare(q.name, problem, settings, fold=fold, cpu_s=cpu_s, track_run=track_run))
    return settings


def _prepare_nonlinear(quantity: str, problem: Problem, settings: Mapping, *, fold: bool, cpu_s: float,
                       track_run: Mapping | None) -> dict:
    start = {"start": fold_start(problem, settings["vmin"], settings["vmax"])} if fold else {}
    return {"cpu_s": float(cpu_s), **start}


def _prepare_index(quantity: str, problem: Problem, settings: Mapping, *, fold: bool, cpu_s: float,
                   track_run: Mapping | None) -> dict:
    if track_run is None:
        raise InputError(f"--quantity {quantity} needs a track run (index_run: speed, spectrum, seed, distance)")
    return {"track_run": dict(track_run)}


def unit_of(quantity: str) -> str:
    """Unit of a quantity's values."""
    return get_quantity(quantity).unit


def index_run(problem: Problem, speed: float | None, spectrum: str = "german-high", seed: int = 1,
              wavelengths: tuple[float, float] | None = None, distance: float = 1000.0,
              index: str | None = None) -> dict:
    """The settings of an index quantity's track run (checked, one-line errors): ``speed`` [m/s],
    the irregularity ``spectrum`` (railhopf.track) with its ``seed`` and ``wavelengths`` band [m],
    ``distance`` [m] evaluated after the settling distance; the track's length follows from the
    model's wheelset positions. ``index``: refused if the model has no output it is computed from."""
    from railhopf.analysis.response import SETTLE_M
    from railhopf.track import DEFAULT_WAVELENGTHS
    from railhopf.track.spectra import get_spectrum

    if speed is None:
        raise InputError("index quantities need --speed (the speed of the track run) [m/s]")
    if not (math.isfinite(speed) and speed > 0):
        raise InputError(f"--speed {speed:g} m/s must be positive")
    if not (math.isfinite(distance) and distance > 0):
        raise InputError(f"--distance {distance:g} m must be positive")
    get_spectrum(spectrum)
    plugin = problem.plugin
    core = problem.core()
    if not getattr(core, "takes_track", False):
        raise InputError(f"model '{plugin.name}' takes no track input, so it has no index quantities")
    if index is not None and not get_index(index).applies_to(core.output_names):
        raise InputError(f"model '{plugin.name}' has no output for {index} (it needs "
                         f"{'..., '.join(get_index(index).outputs)}...; "
                         "car17 and car17v have every index's outputs)")
    pos = np.asarray(core.wheelset_positions)
    length = math.ceil((SETTLE_M + distance + float(pos.max() - pos.min())) / 100.0) * 100.0
    band = tuple(float(w) for w in (wavelengths or DEFAULT_WAVELENGTHS))
    return {"speed": float(speed), "spectrum": spectrum, "seed": int(seed), "wavelengths": list(band),
            "distance": float(distance), "length": float(length)}


@lru_cache(maxsize=4)
def _track_columns(spectrum: str, seed: int, wavelengths: tuple[float, float], length: float) -> tuple:
    """(start, step, columns) of the synthesised track, cached per worker process."""
    from railhopf.track import COMPONENTS, synthesize

    track = synthesize(spectrum, length, seed, wavelengths=wavelengths)
    return (float(track.distance[0]), track.uniform_step(),
            [np.asarray(track.component(c), dtype=float).tolist() for c in COMPONENTS])


def _index_sample(name: str, problem: Problem, settings: Mapping) -> SampleResult:
    """index:NAME: the index of a run over the track of ``settings["track_run"]`` (:func:`index_run`)."""
    from railhopf.analysis.response import SAMPLE_DT_S, SETTLE_M, SpeedRun, run_speed

    s = settings["track_run"]

    start, step, columns = _track_columns(s["spectrum"], s["seed"], tuple(s["wavelengths"]), s["length"])
    res = run_speed(SpeedRun(problem, columns, start, step, s["speed"], s["distance"], SETTLE_M, SAMPLE_DT_S))
    if res["status"] != "ok":
        return SampleResult(math.nan, res["message"], res["status"])
    ix = res["indices"][name]
    info = {"normalised": ix["normalised"], "limit": ix["limit"]}
    if not math.isfinite(ix["value"]):
        return SampleResult(math.nan, f"{name} undetermined: {ix['undetermined']}", "undetermined", info)
    return SampleResult(ix["value"], info=info)


def fold_start(problem: Problem, vmin: float, vmax: float) -> dict | None:
    """The start orbit of :func:`sample`'s fold method from the nominal parameters' continuation
    from the Hopf point: the orbit on the branch just beyond its lowest fold (LP), on the side away
    from the fold, as {"speed", "x0", "period", "fold_m_s", "points", "ds", "fold"} ("fold": the
    direct solver's start at the fold, :func:`~railhopf.analysis.fold.fold_guess`); None without a fold
    (each sample then continues its own branch from its Hopf point), also where the nominal Hopf
    point has no branch to continue (degenerate or undetermined: each sample then falls back on its
    down ramp)."""
    from railhopf.analysis.fold import fold_guess
    from railhopf.analysis.periodic import ContinuationOptions, FromHopf, continue_orbits

    raise_if_signalled()
    try:
        c = continue_orbits(problem, FromHopf(), ContinuationOptions(vmin, vmax), keep_partial=False)
    except AnalysisError:
        return None
    folds = [p for p in c.points if p.type == "LP"]
    if not folds:
        return None
    fold = min(folds, key=lambda p: p.speed_m_s)
    b = c.periodic
    k = int(np.argmin(np.abs(b.speed_m_s - fold.speed_m_s) + 1e9 * (b.speed_m_s < fold.speed_m_s)))
    after = np.arange(b.speed_m_s.size) > k  # the branch beyond the fold, going up in speed
    target = fold.speed_m_s * (1 + FOLD_START_FRACTION)
    cand = np.flatnonzero(after & (b.speed_m_s > fold.speed_m_s))
    if cand.size == 0:
        return None
    j = int(cand[np.argmin(np.abs(b.speed_m_s[cand] - target))])
    return {"speed": float(b.speed_m_s[j]), "x0": [float(v) for v in b.x0[j]], "period": float(b.period_s[j]),
            "fold_m_s": float(fold.speed_m_s), "points": FOLD_POINTS, "ds": FOLD_DS,
            "fold": fold_guess(problem, fold, c.coordinate)}


@contextmanager
def cpu_limit(seconds: float | None) -> Iterator[list[bool]]:
    """Ask the kernel to stop (``_core.request_stop``) once this process has used ``seconds`` of
    CPU time in the block (a paused process uses none); yields [hit]. The request is cleared on exit."""
    hit = [False]
    if seconds is None:
        yield hit
        return
    start, done = time.process_time(), threading.Event()

    def watch() -> None:
        while not done.wait(0.1):
            if time.process_time() - start > seconds:
                hit[0] = True
                _core.request_stop()
                return

    thread = threading.Thread(target=watch, daemon=True)
    thread.start()
    try:
        yield hit
    finally:
        done.set()
        try:
            thread.join()
        finally:
            if hit[0]:
                _core.request_stop(False)


def _linear(problem: Problem, s: Mapping) -> SampleResult:
    """linear: the kernel's eigenvalue scan and bisection."""
    r = _core.critical_speed(problem.core(), s["vmin"], s["vmax"], scan_step=s["scan_step"], tol=s["tol"])
    return _linear_result(r)


def _linear_result(r: Any) -> SampleResult:
    return SampleResult(r.speed) if r.status == "found" else SampleResult(math.nan, r.message, r.status)


def _linear_batch(models: Sequence[Any], s: Mapping, threads: int) -> list[SampleResult]:
    """linear, many samples: the kernel's critical_speeds (each result critical_speed's) on ``threads`` threads."""
    found = _core.critical_speeds(list(models), s["vmin"], s["vmax"], scan_step=s["scan_step"], tol=s["tol"],
                                  threads=threads)
    return [_linear_result(r) for r in found]


def _nonlinear_sample(problem: Problem, s: Mapping) -> SampleResult:
    """nonlinear: the sample's linear critical speed, then :func:`_nonlinear` from it."""
    linear = _linear(problem, s)
    return _nonlinear(problem, s, linear.value) if linear.ok else linear


def _nonlinear(problem: Problem, s: Mapping, hopf: float) -> SampleResult:
    from railhopf.analysis.fold import fold_point
    from railhopf.analysis.periodic import ContinuationOptions, FromHopf, FromOrbit, continue_orbits
    from railhopf.analysis.ramp import RampOptions, ramp

    info: dict[str, Any] = {"linear_m_s": hopf}
    start = s.get("start")
    budget = s.get("cpu_s", SAMPLE_CPU_S)
    if start and start.get("fold"):
        with cpu_limit(budget):
            direct = fold_point(problem, start["fold"])
        if direct.status == "converged" and s["vmin"] <= direct.speed_m_s <= s["vmax"]:
            return SampleResult(min(hopf, direct.speed_m_s),
                                info={**info, "method": "fold-direct", "fold_m_s": direct.speed_m_s})
        info["fold_direct"] = direct.message or f"fold at {direct.speed_m_s:.6g} m/s outside the speed range"
    if start:
        try:
            with cpu_limit(budget):
                c = continue_orbits(problem, FromOrbit(start["speed"], np.array(start["x0"]), start["period"]),
                                    ContinuationOptions(s["vmin"], s["vmax"], direction=-1, max_points=start["points"],
                                                        ds=start["ds"], stop_at_fold=True), keep_partial=False)
            folds = [p.speed_m_s for p in c.points if p.type == "LP"]
            if folds:
                return SampleResult(min(hopf, min(folds)), info={**info, "method": "fold", "fold_m_s": min(folds)})
        except (AnalysisError, ArithmeticError, ValueError, np.linalg.LinAlgError):
            pass  # no orbit near the nominal one: the sample's own branch
    why = ""
    try:
        with cpu_limit(budget) as hit:
            c = continue_orbits(problem, FromHopf(), ContinuationOptions(s["vmin"], s["vmax"]), keep_partial=False)
        if c.status in ("completed", "amplitude_limit") and math.isfinite(c.nonlinear_critical_speed_m_s):
            return SampleResult(c.nonlinear_critical_speed_m_s, info={**info, "method": "continuation"})
        why = f"continuation {c.status}" + (f" (over {budget:.0f} s of CPU time)" if hit[0] else f": {c.message}")
    except (AnalysisError, ArithmeticError, ValueError, np.linalg.LinAlgError) as exc:
        # ValueError: a Newton step of the continuation gave a negative period (seen on rigid-bogie)
        why = f"continuation: {type(exc).__name__}: {exc}"
    top = min(s["vmax"], hopf * (1 + RAMP_START_FRACTION))
    with cpu_limit(budget) as hit:
        r = ramp(problem, RampOptions(s["vmin"], top, RAMP_STEP_M_S, direction="down", workers=1), keep_partial=False)
    v = float(r.nonlinear_critical_speed_m_s)
    if math.isfinite(v) and not hit[0]:
        return SampleResult(v, info={**info, "method": "ramp", "continuation": why})
    ramp_why = f"over {budget:.0f} s of CPU time" if hit[0] else "kept no oscillation"
    return SampleResult(math.nan, f"no nonlinear critical speed ({why}; the down ramp from {top:.4g} m/s {ramp_why})",
                        "undetermined", {**info, "method": "undetermined"})


def _hopf_type(problem: Problem, s: Mapping) -> SampleResult:
    from railhopf.analysis.normal_form import NormalFormOptions, normal_form

    nf = normal_form(problem, NormalFormOptions(s["vmin"], s["vmax"]))
    info = {"type": nf.bifurcation, "linear_m_s": nf.critical_speed_m_s,
            "l1": nf.first_lyapunov_coefficient, "c2": nf.c2}
    if nf.bifurcation == "subcritical":
        return SampleResult(1.0, info=info)
    if nf.bifurcation == "supercritical":
        return SampleResult(-1.0, info=info)
    return SampleResult(math.nan, f"Hopf type {nf.bifurcation}: {nf.undetermined_reason or ''}".rstrip(": "),
                        nf.bifurcation, info)


def sample(study: SampleStudy, row: Any) -> SampleResult:
    """The quantity of one sample (runs in a worker process, local or Dask: the model plugin is
    looked up by name and cached per process, the quantity in the registry): the study's problem
    with the varied parameters at ``row``; a sample whose computation raises is a counted failure
    (cause "error"), not a failed task."""
    raise_if_signalled()
    return _sample(study, row)


def _non_physical(study: SampleStudy, row: Any) -> SampleResult | None:
    """The failure of a sample whose draw flipped the sign of a parameter, else None."""
    base = study.problem.values
    bad = [f"{n} = {v:g}" for n, v in zip(study.names, row) if v * base[n] < 0]
    return SampleResult(math.nan, f"non-physical sample ({', '.join(bad)})", "non_physical") if bad else None


def _error(exc: BaseException) -> SampleResult:
    return SampleResult(math.nan, f"{type(exc).__name__}: {' '.join(str(exc).split())}", "error")


def _sample(study: SampleStudy, row: Any) -> SampleResult:
    failed = _non_physical(study, row)
    if failed is not None:
        return failed
    try:
        return get_quantity(study.quantity).compute(study.at(row), study.settings)
    except (KeyboardInterrupt, MemoryError):
        raise
    except (RailhopfError, Exception) as exc:  # noqa: BLE001 - a numerical failure of one sample
        return _error(exc)


def sample_batch(study: SampleStudy, rows: Sequence[Any], threads: int = 1) -> list[SampleResult]:
    """The quantity of many samples at once, in this process, for a quantity with ``compute_batch``:
    each result equal to :func:`sample`'s for its row, whatever ``threads`` (the kernel's threads,
    the GIL released). A sample whose model cannot be built is a counted failure (cause "error")."""
    raise_if_signalled()
    compute = get_quantity(study.quantity).compute_batch
    if compute is None:
        raise InputError(f"quantity '{study.quantity}' is not computed in batches")
    problem, names = study.problem, study.names
    out: list[SampleResult | None] = []
    models, where = [], []
    for row in rows:
        failed = _non_physical(study, row)
        if failed is None:
            values = dict(problem.values)
            values.update(zip(names, (float(v) for v in row)))
            try:
                models.append(problem.core(values))
                where.append(len(out))
            except (RailhopfError, Exception) as exc:  # noqa: BLE001 - one sample's model is refused
                failed = _error(exc)
        out.append(failed)
    for i, r in zip(where, compute(models, study.settings, threads) if models else []):
        out[i] = r
    return cast(list[SampleResult], out)  # every row has its result


# ------------------------------------------------------------------------------------------------
# The built-in quantities (index:NAME: every registered index, railhopf.analysis.registry).
for _quantity in (
    QuantityDef("linear", "m/s", "linear critical speed", "Vc", ("critical_speed_m_s",), lambda v, info: [v],
                _linear, "critical_speed_m_s", compute_batch=_linear_batch),
    QuantityDef("nonlinear", "m/s", "nonlinear critical speed", "nonlinear Vc",
                ("nonlinear_critical_speed_m_s", "linear_critical_speed_m_s", "method"),
                lambda v, info: [v, info.get("linear_m_s"), info.get("method", "")], _nonlinear_sample,
                "nonlinear_critical_speed_m_s", "method", prepare=_prepare_nonlinear),
    QuantityDef("hopf-type", "sign of l1", "Hopf type (sign of l1)", "sign of l1",
                ("hopf_sign", "hopf_type", "linear_critical_speed_m_s"),
                lambda v, info: [v, info.get("type", ""), info.get("linear_m_s")], _hopf_type, "hopf_sign", "type", "1"),
):
    register_quantity(_quantity)
del _quantity
