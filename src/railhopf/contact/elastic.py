"""Elastic wheel-rail contact: the wheel sinks into the rail and every penetrated strip carries load.

The rigid solution (:func:`~railhopf.contact.geometry.solve_contact`) puts each wheel on the single
point of least vertical gap, which jumps along the wheel where two points are nearly equally close
to the rail (S1002 on 60E1 1:40 at y = 0.23 mm). Real wheels and rails deform: the wheelset sinks
into the rails by about the Hertz approach (0.05 mm under 56 kN) and every part of the wheel whose
gap is smaller than that carries load, on one patch or on several. This module solves that
problem with a strip method of the Kik-Piotrowski kind, calibrated so that an isolated patch of
constant curvatures is exactly Hertz's:

* For a wheelset pose (lateral displacement ``y``, roll, height ``z``) the undeformed wheel
  penetrates the rail by ``p(u) = max(0, -(g(u) + z))`` (vertical, at wheel point ``u``; ``g`` the
  vertical gap of :meth:`~railhopf.contact.geometry._Side.gaps`).
* A strip ``du`` carries the normal force ``dN = E* kappa(beta) p du`` along the local normal (angle
  ``delta(u)`` of the rail slope there). For a parabolic gap ``p = d - B s^2`` (``s`` along the
  tangent) the integral is ``(4/3) kappa E* d^(3/2) / sqrt(B)``; ``kappa(beta)`` is chosen so that
  this is Hertz's ``N(d)`` (:func:`~railhopf.contact.hertz.hertz_approach`), with ``beta = B / A``
  the curvature ratio of the parabola that has the penetrated region's depth and width (from
  ``int p ds`` and ``int p^2 ds``; ``A = cos(delta - roll) / (2 r)`` rolling). A local curvature
  would not do: the rail moves under the wheel grid and its spline curvature would be sampled
  elsewhere at every displacement, and a conformal strip (``B -> 0``) would carry nothing.
* The contact area is ``rho(beta)`` times the area of the penetrated region
  (``2 sqrt(p cos(delta) / A)`` per unit of tangent length), ``rho`` again chosen so that an
  isolated patch has Hertz's ``pi a b``.
* Each wheel carries half the axle load vertically, ``int cos(delta) dN = W / 2``, which fixes the
  height ``z`` for a given roll; the roll is the root of ``z_left(roll) = z_right(roll)`` (Newton
  from the rigid roll, derivatives by the envelope theorem, safeguarded by bisection).

Every quantity is an integral of a function that is continuous in ``y``, so the table is continuous
where the rigid contact jumps, and two separate patches share the load without any rule for
finding them. Tables keep one **equivalent contact** per wheel (the table format and the models
are unchanged):

* normal force and contact angle: the resultant, ``N sin(delta) = int sin(delta) dN``,
  ``N cos(delta) = int cos(delta) dN = W / 2``;
* rolling radius, contact position, wheel and rail coordinates: weighted by the normal force (the
  saturated creep force); weighting by the contact area (the linear creep force) would let a
  fading patch, whose area falls only as its depth while its load falls as depth^(3/2), swing
  the radius by 0.15 mm within 5 micrometres of displacement at the flange root;
* ellipse: the total area ``pi a b`` with Hertz's axis ratio at ``beta``, and
  Kalker's coefficients of that ellipse.

For one patch this is Hertz's contact; with two, the spin (which depends on each patch's own
angle) is taken at the resultant's angle, an approximation.

References
----------
W. Kik, J. Piotrowski, A fast, approximate method to calculate normal load at contact between wheel
and rail and creep forces during rolling, 2nd Mini Conference on Contact Mechanics and Wear of
Rail/Wheel Systems, Budapest, 1996; J. Piotrowski, H. Chollet, Wheel-rail contact models for
vehicle system dynamics including multi-point contact, Vehicle System Dynamics 43 (2005) 455-483.
K. L. Johnson, Contact Mechanics, 1985, sec. 4.2 (Hertz's elliptical contact).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from railhopf.contact.geometry import (ContactGeometry, SideContact, WheelRailPair, _Side, bracketed_newton,
                                       solve_contact)
from railhopf.contact.hertz import KALKER_RATIO_RANGE, hertz_approach, hertz_semi_axes, kalker_coefficients
from railhopf.errors import AnalysisError, InputError

__all__ = ["ElasticContact", "solve_elastic_contact", "PENETRATION_WINDOW", "PATCH_COLUMNS", "MAX_PATCHES"]

#: The quantities of a contact patch, in the kernel's order (railhopf/contact/source.hpp).
PATCH_COLUMNS = ("r", "delta", "contact", "normal", "a", "b", "c11", "c22", "c23", "c33")
#: Most patches kept apart per wheel (the kernel's kMaxPatches).
MAX_PATCHES = 3

#: Largest vertical penetration [m] looked for; a load that needs more cannot be carried.
PENETRATION_WINDOW = 1e-3
#: Convergence tolerance of the roll iteration on z_left - z_right [m].
_TOLERANCE = 1e-11
#: Curvature ratios B/A are kept in [1/_BETA_LIMIT, _BETA_LIMIT] (conformal strips at the lower end).
_BETA_LIMIT = 1e4


@dataclass(frozen=True)
class ElasticContact:
    """Elastic contact solution over lateral displacements.

    Attributes
    ----------
    geometry : ContactGeometry
        ``roll``, ``height`` (wheelset centre height, the elastic approach included, same datum as
        the rigid solution's) [m] and the equivalent :class:`SideContact` of each wheel.
    rigid : ContactGeometry
        The rigid solution at the same displacements, for comparison.
    mechanics : dict of str to dict of str to ndarray
        Per side: ``normal`` [N], ``a``, ``b`` [m] (equivalent ellipse), ``c11``, ``c22``, ``c23``, ``c33``,
        ``approach`` (largest vertical penetration [m]).
    patches : dict of str to ndarray of int, shape (n,)
        Per side: the number of separate penetrated regions.
    second_share : dict of str to ndarray, shape (n,)
        Per side: the share of the vertical load carried outside the most loaded region.
    clamped : int
        Rows whose equivalent axis ratio lay below Kalker's table (its edge values were used).
    patch_contact : dict of str to dict of str to ndarray
        Per side, the patches kept apart: arrays of shape (n, 3) (NaN where a row has fewer
        patches) of the quantities of :data:`PATCH_COLUMNS` (``r``, ``delta``, ``contact``,
        ``normal``, ``a``, ``b``, ``c11`` ... ``c33``, as the equivalent's) and ``u_wheel`` [m], in
        the order of the wheel coordinate (tread first, flange last), and ``count`` (n,): the
        patches of each row (the three most loaded if it has more).
    """

    geometry: ContactGeometry
    rigid: ContactGeometry
    mechanics: dict
    patches: dict
    second_share: dict
    clamped: int
    patch_contact: dict

    def patch_rows(self, side: str, row: int) -> np.ndarray:
        """The patches of ``side`` at ``row`` as a (patches, 10) array of :data:`PATCH_COLUMNS` (SI
        units; the kernel's order, ``_core.wheelset_patch_forces``)."""
        p = self.patch_contact[side]
        count = int(p["count"][row])
        return np.array([[p[q][row, k] for q in PATCH_COLUMNS] for k in range(count)])

    def two_point_ranges(self, share: float = 1e-3) -> list[dict]:
        """Displacement ranges where a wheel carries more than ``share`` of its load on a second patch.

        Returns a list of ``{"side", "y_from_m", "y_to_m"}``.
        """
        out = []
        y = self.geometry.y
        for side in ("left", "right"):
            on = self.second_share[side] > share
            edges = np.flatnonzero(np.diff(np.concatenate([[0], on.astype(np.int8), [0]])))
            for start, stop in zip(edges[::2], edges[1::2]):
                out.append({"side": side, "y_from_m": float(y[start]), "y_to_m": float(y[stop - 1])})
        return out


@functools.lru_cache(maxsize=4)
def _hertz_factors(poisson_ratio: float) -> tuple[np.ndarray, ...]:
    """``log(beta)`` grid and the dimensionless ``kappa``, ``rho`` and ``a/b`` of Hertz's contact.

    At ``A = 1``, ``B = beta`` (both in 1/m; the factors depend on ``beta`` only): ``kappa =
    (3/4) N sqrt(B) / (E* d^(3/2))``, ``rho = a b sqrt(A B) / d``.
    """
    log_beta = np.linspace(-math.log(_BETA_LIMIT), math.log(_BETA_LIMIT), 801)
    beta = np.exp(log_beta)
    youngs = 2.0e11
    e_star = youngs / (2.0 * (1.0 - poisson_ratio**2))
    load = 1e4
    a, b = hertz_semi_axes(np.ones_like(beta), beta, load, youngs, poisson_ratio)
    d = hertz_approach(a, b, load, youngs, poisson_ratio)
    return log_beta, 0.75 * load * np.sqrt(beta) / (e_star * d**1.5), a * b * np.sqrt(beta) / d, a / b


def _linear_integrals(p0: np.ndarray, p1: np.ndarray) -> tuple[np.ndarray, ...]:
    """Over ``t`` in [0, 1] of ``p = p0 + (p1 - p0) t``: the integrals of ``max(p, 0)``, of
    ``sqrt(max(p, 0))`` and of ``max(p, 0)^2``, and the penetrated fraction (the derivative of the
    first by a common shift of ``p0`` and ``p1``). Exact for the linear interpolant, and continuously
    differentiable in ``p0`` and ``p1``, so the tables are smooth in ``y`` whatever the wheel grid."""
    lo, hi = np.minimum(p0, p1), np.maximum(p0, p1)
    pos = np.maximum(hi, 0.0)
    span = hi - lo
    both = lo >= 0.0
    safe = np.where(span > 0.0, span, 1.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        mixed_frac = np.where(span > 0.0, pos / safe, 0.0)
        lin = np.where(both, 0.5 * (p0 + p1), 0.5 * pos * mixed_frac)
        both_sqrt = np.where(span > 1e-3 * np.maximum(hi, 1e-300),
                             (2.0 / 3.0) * (hi**1.5 - np.maximum(lo, 0.0) ** 1.5) / safe,
                             np.sqrt(np.maximum(0.5 * (lo + hi), 0.0)))
        sq = np.where(both, both_sqrt, (2.0 / 3.0) * pos**1.5 / safe)
        square = np.where(both, (p0 * p0 + p0 * p1 + p1 * p1) / 3.0, pos**3 / (3.0 * safe))
    frac = np.where(both, 1.0, mixed_frac)
    return lin, sq, square, frac


class _Strips:
    """The wheel grid intervals of one side that may penetrate, at given poses: flat arrays over
    (row, interval); node quantities are averaged over each interval."""

    def __init__(self, side: _Side, y: np.ndarray, roll: np.ndarray, e_star: float, nu: float) -> None:
        g = side.gaps(y, roll)
        gmin = np.min(g, axis=1)
        if not np.all(np.isfinite(gmin)):
            bad = y[~np.isfinite(gmin)][0]
            raise InputError(f"the {side.label} wheel and rail never touch (wheel entirely beyond the rail "
                             f"at a lateral displacement of {bad * 1e3:.3f} mm)")
        near = g < gmin[:, None] + PENETRATION_WINDOW
        if np.any(near[:, 0] | near[:, -1]):
            row = int(np.flatnonzero(near[:, 0] | near[:, -1])[0])
            raise InputError(f"the {side.label} wheel touches its rail at the edge of a profile at a lateral "
                             f"displacement of {y[row] * 1e3:.3f} mm: extend the profiles")
        pairs = near[:, :-1] & near[:, 1:]
        rows, k = np.nonzero(pairs)
        self.rows, self.k, self.n, self.gmin, self.label = rows, k, y.size, gmin, side.label
        self.g0, self.g1 = g[rows, k], g[rows, k + 1]
        du = side.uw[1] - side.uw[0]
        u = side.uw[k] + 0.5 * du                      # interval midpoints
        rr = roll[rows]
        yc = side.contact_point(u, y[rows], rr)
        self.u_wheel, self.u_rail = u, yc - side.e_r
        self.radius = side.r0 - side.wheel.height(u)
        slope = side.rail.height(self.u_rail, 1)
        self.angle = np.arctan(slope)
        self.cos, self.sin = np.cos(self.angle), np.sin(self.angle)
        self.position = yc - y[rows]
        A = 0.5 * np.cos(self.angle - rr) / self.radius
        self.A, self.du, self.e_star, self.nu = A, du, e_star, nu
        self.area_factor = 2.0 / np.sqrt(A * self.cos) * du     # m^2 per sqrt(m), times rho
        yw, zw = side.e_w + u, -side.r0 + side.wheel.height(u)
        cr, sr = np.cos(rr), np.sin(rr)
        self.dgap = (yw * cr - zw * sr) + slope * (yw * sr + zw * cr)   # d(gap)/d(roll) at the point

    def integrals(self, z: np.ndarray) -> tuple[np.ndarray, ...]:
        """Per interval, wheelset at height ``z``: the means of the (vertical) penetration, of its
        square root and of its square, and the penetrated fraction."""
        zr = z[self.rows]
        p0, p1 = -(self.g0 + zr), -(self.g1 + zr)
        wet = np.flatnonzero(np.maximum(p0, p1) > 0.0)   # the others contribute nothing
        out = [np.zeros_like(p0) for _ in range(4)]
        for full, part in zip(out, _linear_integrals(p0[wet], p1[wet])):
            full[wet] = part
        return tuple(out)

    def curvature_ratio(self, lin: np.ndarray, square: np.ndarray, group: np.ndarray | None = None,
                        groups: int | None = None) -> np.ndarray:
        """Per row (or per ``group`` of intervals, ``groups`` of them), the ratio ``B / A`` of the
        parabolic gap with the same depth and width as the penetrated region (``lin``, ``square``
        from :meth:`integrals`): for ``p = d - B s^2`` along the tangent, ``int p ds = (4/3)
        d^(3/2) / sqrt(B)`` and ``int p^2 ds = (16/15) d^(5/2) / sqrt(B)``. Integrals, so smooth in
        ``y``; a local curvature would be sampled at other points of the rail at every displacement
        and make the stiffness of a conformal strip fall to zero."""
        def total(values: np.ndarray) -> np.ndarray:
            return self.sum(values) if group is None else np.bincount(group, values, minlength=groups)

        first = total(lin * self.du)                          # int p_n ds = int p_v du
        second = total(square * self.cos * self.du)           # int p_n^2 ds
        with np.errstate(invalid="ignore", divide="ignore"):
            a_mean = total(lin * self.A) / total(lin)
            depth = 1.25 * second / first
            B = (16.0 / 9.0) * depth**3 / first**2
            beta = np.where(first > 0.0, B / a_mean, 1.0)
        return np.clip(beta, 1.0 / _BETA_LIMIT, _BETA_LIMIT)

    def factors(self, z: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Per row: Hertz's ``kappa``, ``rho`` and axis ratio ``a/b`` at :meth:`curvature_ratio`."""
        lin, _, square, _ = self.integrals(z)
        return self._factors(lin, square)

    def _factors(self, lin: np.ndarray, square: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        grid, kappa, rho, ratio = _hertz_factors(self.nu)
        log_beta = np.log(self.curvature_ratio(lin, square))
        return (np.interp(log_beta, grid, kappa), np.interp(log_beta, grid, rho), np.interp(log_beta, grid, ratio))

    def sum(self, values: np.ndarray) -> np.ndarray:
        """Per-row sums of per-interval values."""
        return np.bincount(self.rows, values, minlength=self.n)

    def vertical_load(self, z: np.ndarray) -> np.ndarray:
        """Vertical load [N] of each row with the wheelset at height ``z`` [m]."""
        lin, _, square, _ = self.integrals(z)
        kappa = self._factors(lin, square)[0]
        return self.e_star * kappa * self.sum(self.du * self.cos * lin)

    def height(self, load: float) -> tuple[np.ndarray, np.ndarray]:
        """Wheelset height [m] at which each row carries ``load`` [N] vertically, and its derivative
        by the roll [m/rad]. The load falls with the height; Newton's method with a difference
        quotient, safeguarded by bisection between the touching height and the deepest allowed."""
        hi = -self.gmin                                  # touching: no load
        lo = hi - 0.9 * PENETRATION_WINDOW
        short = self.vertical_load(lo) < load
        if np.any(short):
            raise InputError(f"the wheel load {load:.6g} N cannot be carried: the {self.label} wheel would "
                             f"penetrate its rail by more than {0.9 * PENETRATION_WINDOW * 1e3:g} mm")
        z = hi - 5e-5
        for _ in range(100):
            f = self.vertical_load(z) - load
            dz = 1e-10
            slope = (self.vertical_load(z - dz) - load - f) / dz      # > 0: load grows as z falls
            lo = np.where(f > 0.0, z, lo)
            hi = np.where(f > 0.0, hi, z)
            newton = z + f / np.where(slope > 0.0, slope, 1.0)
            z_new = np.where((slope > 0.0) & (newton >= lo) & (newton <= hi), newton, 0.5 * (lo + hi))
            converged = np.abs(f) < 1e-10 * load
            z = np.where(converged, z, z_new)
            if np.all(converged):
                break
        else:
            raise AnalysisError("the elastic contact load balance did not converge")
        weight = self.cos * self.integrals(z)[3]
        return z, -self.sum(weight * self.dgap) / self.sum(weight)


def solve_elastic_contact(pair: WheelRailPair, y: np.ndarray, *, axle_load: float, youngs_modulus: float,
                          poisson_ratio: float) -> ElasticContact:
    """Solve the elastic contact problem at the lateral displacements ``y`` (module docstring).

    Parameters
    ----------
    pair : WheelRailPair
    y : array_like, shape (n,)  [m]
        Increasing lateral displacements, positive towards the left rail.
    axle_load : float  [N]
        Static axle load; each wheel carries half of it vertically.
    youngs_modulus : float  [Pa]
    poisson_ratio : float

    Raises
    ------
    InputError
        For the rigid solver's reasons, a load that is not positive, or a contact at a profile's edge.
    AnalysisError
        If the load balance or the roll iteration does not converge.
    """
    if not (math.isfinite(axle_load) and axle_load > 0.0):
        raise InputError(f"axle load must be positive in N, got {axle_load}")
    rigid = solve_contact(pair, y)
    y = rigid.y
    reach = float(np.max(np.abs(y)))
    sides = (_Side(pair.wheel_left, pair.rail_left, pair.r0_left, pair, "left", reach),
             _Side(pair.wheel_right, pair.rail_right, pair.r0_right, pair, "right", reach))
    load = 0.5 * axle_load
    e_star = youngs_modulus / (2.0 * (1.0 - poisson_ratio**2))

    def evaluate(roll: np.ndarray, rows: np.ndarray):
        sl = _Strips(sides[0], y[rows], roll, e_star, poisson_ratio)
        sr = _Strips(sides[1], -y[rows], -roll, e_star, poisson_ratio)
        (zl, dzl), (zr, dzr) = sl.height(load), sr.height(load)
        return zl - zr, dzl + dzr, zl, (sl, sr)

    # the roll is the root of z_right - z_left, which grows with the roll (lifting the left wheel
    # unloads it), the derivative of each height from the envelope theorem; the rigid roll starts
    n = y.size

    def height_difference(rows: np.ndarray, roll: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        h, dh, _, _ = evaluate(roll, rows)
        return -h, -dh

    roll = bracketed_newton(height_difference, rigid.roll, _TOLERANCE, 1e-15, 60, lambda i: (
        f"elastic contact did not converge at y = {y[i] * 1e3:.4f} mm"))
    _, _, z, strips = evaluate(roll, np.arange(n))

    equivalents, mechanics, patches, second, patch_contact = [], {}, {}, {}, {}
    clamped = 0
    for label, st, sign in (("left", strips[0], 1.0), ("right", strips[1], -1.0)):
        lin, sq, _, _ = st.integrals(z)
        kappa, rho, axis_ratio = st.factors(z)
        normal = st.e_star * kappa[st.rows] * st.du * lin
        area = rho[st.rows] * st.area_factor * sq
        total_area = st.sum(area)

        def weighted(values: np.ndarray) -> np.ndarray:
            return st.sum(normal * values) / st.sum(normal)

        n_sin, n_cos = st.sum(normal * st.sin), st.sum(normal * st.cos)
        ab = total_area / np.pi
        ratio = axis_ratio
        a, b = np.sqrt(ab * ratio), np.sqrt(ab / ratio)
        clamped += int(np.count_nonzero(np.minimum(ratio, 1.0 / ratio) < KALKER_RATIO_RANGE[0]))
        c11, c22, c23, c33 = kalker_coefficients(a, b, poisson_ratio)
        angle = np.arctan2(n_sin, n_cos)
        radius = weighted(st.radius)
        equivalents.append(SideContact(
            u_wheel=weighted(st.u_wheel), u_rail=weighted(st.u_rail), radius=radius, angle=angle,
            position=sign * weighted(st.position), curvature_wheel=np.full(n, np.nan),
            curvature_rail=np.full(n, np.nan), curvature_rolling=np.cos(angle - sign * roll) / radius))
        mechanics[label] = {"normal": np.hypot(n_sin, n_cos), "a": a, "b": b, "c11": c11, "c22": c22,
                            "c23": c23, "c33": c33, "approach": -st.gmin - z}
        # separate penetrated regions: runs of penetrated points along each row
        on = lin > 0.0
        start = on & ~np.concatenate([[False], on[:-1] & (st.rows[1:] == st.rows[:-1])
                                      & (st.k[1:] == st.k[:-1] + 1)])
        region = np.cumsum(start) - 1
        region_load = np.bincount(region[on], (normal * st.cos)[on])
        region_row = st.rows[on][np.concatenate([[True], np.diff(region[on]) > 0])]
        patches[label] = np.bincount(region_row, minlength=n)
        largest = np.zeros(n)
        np.maximum.at(largest, region_row, region_load)
        second[label] = 1.0 - largest / n_cos
        patch_contact[label] = _patches_apart(st, z, normal, area, np.where(on, region, region_row.size),
                                              region_row, sign, poisson_ratio)
    geometry = ContactGeometry(pair, y, roll, z, equivalents[0], equivalents[1], [], rigid.rail_offset)
    return ElasticContact(geometry, rigid, mechanics, patches, second, clamped, patch_contact)


def _patches_apart(st: _Strips, z: np.ndarray, normal: np.ndarray, area: np.ndarray, region: np.ndarray,
                   region_row: np.ndarray, sign: float, poisson_ratio: float) -> dict:
    """Each separate penetrated region of one side as a patch of its own (ElasticContact.patch_contact):
    its resultant normal force and angle, its rolling radius, position and wheel coordinate weighted
    by the normal force, its area ``pi a b`` with Hertz's axis ratio at its own curvature ratio, and
    Kalker's coefficients of that ellipse (for a single region, the equivalent contact's values).
    ``region``: the region of each interval (``region_row.size`` for the unloaded ones)."""
    groups = region_row.size + 1

    def total(values: np.ndarray) -> np.ndarray:
        return np.bincount(region, values, minlength=groups)[:-1]

    lin, _, square, _ = st.integrals(z)
    grid, _, _, ratio_table = _hertz_factors(st.nu)
    ratio = np.interp(np.log(st.curvature_ratio(lin, square, region, groups)[:-1]), grid, ratio_table)
    n_sin, n_cos, load = total(normal * st.sin), total(normal * st.cos), total(normal)
    ab = total(area) / np.pi
    a, b = np.sqrt(ab * ratio), np.sqrt(ab / ratio)
    c11, c22, c23, c33 = kalker_coefficients(a, b, poisson_ratio)
    values = {"r": total(normal * st.radius) / load, "delta": np.arctan2(n_sin, n_cos),
              "contact": sign * total(normal * st.position) / load, "normal": np.hypot(n_sin, n_cos), "a": a,
              "b": b, "c11": c11, "c22": c22, "c23": c23, "c33": c33,
              "u_wheel": total(normal * st.u_wheel) / load}
    out = {q: np.full((st.n, MAX_PATCHES), np.nan) for q in values}
    out["count"] = np.zeros(st.n, dtype=int)
    for row in np.unique(region_row):
        mine = np.flatnonzero(region_row == row)
        kept = mine[np.argsort(-n_cos[mine], kind="stable")[:MAX_PATCHES]]     # the most loaded
        kept = kept[np.argsort(-values["u_wheel"][kept], kind="stable")]         # tread first
        out["count"][row] = kept.size
        for q, v in values.items():
            out[q][row, :kept.size] = v[kept]
    return out


def patch_slots(contact: ElasticContact, side: str, reach: float = 3e-3) -> dict:
    """The patches of ``side`` in slots that follow each patch from row to row, for tables (whose
    columns are interpolated along ``y``): a patch keeps the slot of the previous row's patch
    nearest to it on the wheel (within ``reach`` [m]), a new patch takes a free slot. A slot without
    a patch in a row carries no load: normal force and semi-axes 0, the other quantities those of
    the nearest row where it has one (so each column is continuous where a patch fades, its load
    going to zero with its penetration). Returns the quantities of :data:`PATCH_COLUMNS`, each of
    shape (n, MAX_PATCHES)."""
    p = contact.patch_contact[side]
    n = p["count"].size
    slot_of = np.full((n, MAX_PATCHES), -1)          # slot of each row's k-th patch
    previous = np.full(MAX_PATCHES, np.nan)          # u_wheel of each slot in the previous row
    for row in range(n):
        count = int(p["count"][row])
        current = np.full(MAX_PATCHES, np.nan)
        free = [s for s in range(MAX_PATCHES)]
        for k in np.argsort(-np.nan_to_num(p["normal"][row, :count])):   # the most loaded first
            u = p["u_wheel"][row, k]
            near = [s for s in free if np.isfinite(previous[s]) and abs(previous[s] - u) <= reach]
            empty = [s for s in free if not np.isfinite(previous[s])]
            slot = (min(near, key=lambda s: abs(previous[s] - u)) if near else empty[0] if empty
                    else free[0])
            free.remove(slot)
            slot_of[row, k] = slot
            current[slot] = u
        previous = np.where(np.isfinite(current), current, np.where(np.isnan(current) & (p["count"][row] > 0),
                                                                     np.nan, previous))
    out = {q: np.full((n, MAX_PATCHES), np.nan) for q in PATCH_COLUMNS}
    for row in range(n):
        for k in range(int(p["count"][row])):
            for q in PATCH_COLUMNS:
                out[q][row, slot_of[row, k]] = p[q][row, k]
    rows = np.arange(n)
    for s in range(MAX_PATCHES):
        present = np.isfinite(out["normal"][:, s])
        source = present if present.any() else np.isfinite(out["normal"][:, 0])
        nearest = np.flatnonzero(source)[np.abs(np.flatnonzero(source)[None, :] - rows[:, None]).argmin(axis=1)]
        for q in PATCH_COLUMNS:
            column = out[q][:, s] if present.any() else out[q][:, 0]
            held = column[nearest]
            out[q][:, s] = np.where(present, out[q][:, s], 0.0 if q in ("normal", "a", "b") else held)
    return out
