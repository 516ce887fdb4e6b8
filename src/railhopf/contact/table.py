"""Contact tables: quantities of both wheels against the wheelset's lateral displacement.

File format (``railhopf contact --out FILE``; read by :func:`read_table`)::

    # railhopf contact table v1           (v2: the table keeps each wheel's patches apart)
    # key: value                      (provenance: profiles, radii, gauge, cant, load, materials, ...)
    y_m,roll_rad,height_m,r_left_m,...  (one line of column names, units in the names)
    -0.012,...                          (one row per lateral displacement, increasing y)

All values are SI. ``y`` is positive towards the left rail; ``contact_left_m``/``contact_right_m``
are the lateral positions of the contact points from the wheelset centre (left positive, right
negative); contact angles are positive when the normal leans towards the track centre, so on a
symmetric track ``delta_right(y) = delta_left(-y)``. ``symmetric: true`` in the header says the
right-wheel columns are the mirror of the left ones, which lets the kernel use the left columns only.
``roll_rad`` and ``height_m`` may be nan in every row (tables converted from RSGEO, which gives neither).

Version 2 (``railhopf contact --patches apart``) adds, after the v1 columns (each wheel's equivalent
contact, unchanged), the same ten quantities of each of three patch slots per wheel,
``<name>_<side>_p<k><unit>`` (k = 1, 2, 3; :data:`PATCH_SLOT_COLUMNS`): the separate contact patches
of the elastic solution, each followed from row to row in its slot, a slot without a patch
carrying no load (:func:`~railhopf.contact.elastic.patch_slots`); header ``patches: apart``. A v1
table reads as one patch per wheel, its equivalent contact.

RSGEO tables (W. Kik's program, used by Gao, Li & True) are read by :func:`read_rsgeo` and written by
:func:`write_rsgeo`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from railhopf.contact.elastic import patch_slots, solve_elastic_contact
from railhopf.contact.geometry import ContactGeometry, WheelRailPair, solve_contact
from railhopf.contact.hertz import (KALKER_RATIO_RANGE, creep_coefficients, hertz_semi_axes,
                                    kalker_coefficients, static_normal_forces)
from railhopf.errors import InputError
from railhopf.io import atomic_write, read_text

__all__ = ["ContactTable", "build_table", "write_table", "read_table", "read_rsgeo", "write_rsgeo", "kinematic_roll",
           "rescale", "table_axle_load", "flange_clearance", "SIDE_COLUMNS", "COLUMNS", "OPTIONAL_COLUMNS", "FLANGE_ANGLE",
           "PATCH_SLOTS", "PATCH_SLOT_COLUMNS", "FORMAT_LINE", "FORMAT_LINE_PATCHES",
           "DEFAULT_SHEAR_MODULUS", "DEFAULT_POISSON_RATIO"]

FORMAT_LINE = "# railhopf contact table v1"
FORMAT_LINE_PATCHES = "# railhopf contact table v2"
#: Contact angle [rad] above which a contact counts as flange contact (for the flange clearance).
FLANGE_ANGLE = 0.25
DEFAULT_SHEAR_MODULUS = 8.2677e10  # Pa, Gao, Li & True, Appendix A
DEFAULT_POISSON_RATIO = 0.28

#: Per-wheel columns; each appears as ``<name>_left<unit>`` and ``<name>_right<unit>``.
SIDE_COLUMNS = (("r", "_m"), ("delta", "_rad"), ("contact", "_m"), ("normal", "_N"), ("a", "_m"), ("b", "_m"),
                ("c11", ""), ("c22", ""), ("c23", ""), ("c33", ""))
#: Columns a table may leave out by giving nan in every row (RSGEO tables have neither); models then
#: take the wheelset roll as 0.
OPTIONAL_COLUMNS = ("roll_rad", "height_m")
COLUMNS = ("y_m", "roll_rad", "height_m") + tuple(
    f"{name}_{side}{unit}" for name, unit in SIDE_COLUMNS for side in ("left", "right"))
#: Patch slots per wheel of a v2 table, and their columns (``<name>_<side>_p<k><unit>``).
PATCH_SLOTS = 3
PATCH_SLOT_COLUMNS = tuple(f"{name}_{side}_p{k}{unit}" for k in range(1, PATCH_SLOTS + 1) for name, unit in SIDE_COLUMNS
                           for side in ("left", "right"))


@dataclass
class ContactTable:
    """A contact table: ``columns[name]`` arrays of shape (n,) over ``columns["y_m"]``.

    Attributes
    ----------
    columns : dict of str to ndarray
        The columns of :data:`COLUMNS` (SI units, named with them).
    meta : dict of str to str
        Header entries (provenance).
    jumps : list of dict
        Contact-point jumps found by the solver (empty for tables read from a file).
    geometry : ContactGeometry or None
        The rigid-contact solution the table was built from (None for tables read from a file).
    """

    columns: dict[str, np.ndarray]
    meta: dict[str, str] = field(default_factory=dict)
    jumps: list[dict] = field(default_factory=list)
    geometry: ContactGeometry | None = None

    @property
    def y(self) -> np.ndarray:
        """Lateral displacements [m]."""
        return self.columns["y_m"]

    @property
    def symmetric(self) -> bool:
        """True when the right-wheel columns mirror the left ones."""
        return self.meta.get("symmetric", "false").lower() == "true"

    @property
    def patches_apart(self) -> bool:
        """True when the table keeps each wheel's patches apart (format v2)."""
        return all(name in self.columns for name in PATCH_SLOT_COLUMNS)

    @property
    def radius_difference(self) -> np.ndarray:
        """``r_left - r_right`` [m]."""
        return self.columns["r_left_m"] - self.columns["r_right_m"]

    def flange_clearance(self) -> float | None:
        """Flange clearance [m], or None if no flange contact in range.

        A geometric (rigid-contact) quantity: the header's ``flange_clearance_m`` where the table was
        built by railhopf (elastic tables record their rigid solution's), else :func:`flange_clearance`
        of the columns.
        """
        recorded = self.meta.get("flange_clearance_m")
        if recorded is not None:
            try:
                return float(recorded)
            except ValueError:
                return None
        return flange_clearance(self)

    def creep_coefficients(self, side: str) -> tuple[np.ndarray, ...]:
        """``f11, f22 [N], f23 [N m], f33 [N m^2]`` of the ``"left"`` or ``"right"`` wheel."""
        c = self.columns
        g = float(self.meta["shear_modulus_Pa"])
        return creep_coefficients(c[f"a_{side}_m"], c[f"b_{side}_m"], c[f"c11_{side}"], c[f"c22_{side}"],
                                  c[f"c23_{side}"], c[f"c33_{side}"], g)

    def as_json(self) -> dict:
        """Columns as lists, plus ``flange_clearance_m`` and ``jumps``, for ``railhopf contact --json``."""
        out: dict = {name: self.columns[name].tolist() for name in COLUMNS}
        out["flange_clearance_m"] = self.flange_clearance()
        out["jumps"] = self.jumps
        return out


def flange_clearance(table: ContactTable) -> float | None:
    """Smallest lateral displacement [m] at which a wheel touches with its flange.

    Flange contact is taken as a contact angle above :data:`FLANGE_ANGLE` (0.25 rad, well above tread
    angles and well below flank angles). Towards the left the left wheel is checked at ``y >= 0``,
    towards the right the right wheel at ``y <= 0``; the smaller of the two distances is returned,
    or None if neither wheel reaches its flange in the table's range.
    """
    y = table.y
    found = []
    for side, mask in (("left", y >= 0.0), ("right", y <= 0.0)):
        dist = np.abs(y[mask])
        hit = table.columns[f"delta_{side}_rad"][mask] > FLANGE_ANGLE
        if np.any(hit):
            found.append(float(dist[hit].min()))
    return min(found) if found else None


def build_table(pair: WheelRailPair, y: np.ndarray, *, axle_load: float = 111720.0,
                shear_modulus: float = DEFAULT_SHEAR_MODULUS, poisson_ratio: float = DEFAULT_POISSON_RATIO,
                contact_model: str = "elastic", meta: dict[str, str] | None = None,
                patches: str = "one") -> ContactTable:
    """Solve the contact problem and the Hertz/Kalker contact mechanics at displacements ``y``.

    Parameters
    ----------
    pair : WheelRailPair
    y : ndarray, shape (n,)  [m]
    axle_load : float  [N]
        Static axle load, shared by the wheels as in :func:`~railhopf.contact.hertz.static_normal_forces`.
    shear_modulus : float  [Pa]
        Of wheel and rail (same material); Young's modulus is ``2 G (1 + nu)``.
    poisson_ratio : float
    contact_model : {"elastic", "rigid"}
        ``"elastic"`` (:mod:`railhopf.contact.elastic`): the wheelset sinks into the rails under its
        load and every penetrated strip carries load, so the table is continuous where the rigid
        contact point jumps; one equivalent contact per wheel. ``"rigid"``
        (:func:`~railhopf.contact.geometry.solve_contact`): one point per wheel, the Hertz ellipse
        at it, ``N = (W/2)/cos(delta)``.
    meta : dict, optional
        Extra header entries (e.g. ``generated_by``).
    patches : {"one", "apart"}
        ``"apart"`` (elastic contact only): the table also keeps each wheel's separate patches
        (format v2); ``"one"``: its equivalent contact only (v1).

    Returns
    -------
    ContactTable
    """
    if not (math.isfinite(shear_modulus) and shear_modulus > 0.0):
        raise InputError(f"shear modulus must be positive in Pa, got {shear_modulus}")
    if not 0.0 <= poisson_ratio < 0.5:
        raise InputError(f"Poisson ratio must lie in [0, 0.5), got {poisson_ratio}")
    if patches not in ("one", "apart"):
        raise InputError(f"patches {patches!r} must be one or apart")
    if patches == "apart" and contact_model != "elastic":
        raise InputError("patches apart need the elastic contact model (the rigid one has one point per wheel)")
    if contact_model == "rigid":
        geo = solve_contact(pair, y)
        return _table_from_geometry(geo, axle_load, shear_modulus, poisson_ratio, meta or {})
    if contact_model == "elastic":
        return _table_from_elastic(pair, y, axle_load, shear_modulus, poisson_ratio, meta or {}, patches == "apart")
    raise InputError(f"unknown contact model {contact_model!r}: expected elastic or rigid")


def _table_from_elastic(pair: WheelRailPair, y: np.ndarray, axle_load: float, shear_modulus: float,
                        poisson_ratio: float, meta: dict[str, str], apart: bool = False) -> ContactTable:
    youngs = 2.0 * shear_modulus * (1.0 + poisson_ratio)
    el = solve_elastic_contact(pair, y, axle_load=axle_load, youngs_modulus=youngs, poisson_ratio=poisson_ratio)
    geo = el.geometry
    cols: dict[str, np.ndarray] = {"y_m": geo.y, "roll_rad": geo.roll, "height_m": geo.height}
    for side, sc in (("left", geo.left), ("right", geo.right)):
        m = el.mechanics[side]
        cols.update({f"r_{side}_m": sc.radius, f"delta_{side}_rad": sc.angle, f"contact_{side}_m": sc.position,
                     f"normal_{side}_N": m["normal"], f"a_{side}_m": m["a"], f"b_{side}_m": m["b"],
                     f"c11_{side}": m["c11"], f"c22_{side}": m["c22"], f"c23_{side}": m["c23"],
                     f"c33_{side}": m["c33"]})
    if pair.symmetric and np.allclose(geo.y, -geo.y[::-1], rtol=0.0, atol=1e-12):
        # the solution is symmetric to the roll iteration's tolerance; make it exactly so
        for name, unit in SIDE_COLUMNS:
            left = cols[f"{name}_left{unit}"]
            cols[f"{name}_right{unit}"] = -left[::-1] if name == "contact" else left[::-1].copy()
        cols["roll_rad"] = 0.5 * (geo.roll - geo.roll[::-1])
        cols["height_m"] = 0.5 * (geo.height + geo.height[::-1])
    if apart:
        for side in ("left", "right"):
            slots = patch_slots(el, side)
            for k in range(PATCH_SLOTS):
                cols.update({f"{name}_{side}_p{k + 1}{unit}": slots[name][:, k] for name, unit in SIDE_COLUMNS})
        if pair.symmetric and np.allclose(geo.y, -geo.y[::-1], rtol=0.0, atol=1e-12):
            for k in range(1, PATCH_SLOTS + 1):
                for name, unit in SIDE_COLUMNS:
                    left = cols[f"{name}_left_p{k}{unit}"]
                    cols[f"{name}_right_p{k}{unit}"] = -left[::-1] if name == "contact" else left[::-1].copy()
    two_point = el.two_point_ranges()
    header = _pair_header(pair, axle_load, shear_modulus, poisson_ratio, youngs)
    header.update({
        "contact_model": "elastic: strips of the penetrated wheel carry load (Hertz-calibrated, "
                         "railhopf.contact.elastic); one equivalent contact per wheel",
        "normal_force": "resultant of the strips' normal forces; its vertical part is axle_load/2 per wheel",
        "kalker": "C11 C22 C23 from Kalker Table E.3 (1/C quadratic in nu); C33 at nu = 0.25; of the equivalent "
                  f"ellipse; axis ratios below {KALKER_RATIO_RANGE[0]} at {el.clamped} points use the values at "
                  f"{KALKER_RATIO_RANGE[0]}",
        "symmetric": "true" if pair.symmetric else "false",
        "two_point_contact": "; ".join(f"{r['side']} {r['y_from_m'] * 1e3:.3f}..{r['y_to_m'] * 1e3:.3f} mm"
                                       for r in two_point) or "none",
        "contact_jumps": "none",
        "rigid_contact_jumps": _jumps_text(el.rigid.jumps),
    })
    if apart:
        header["patches"] = ("apart: up to three patches per wheel in slots p1..p3 (railhopf.contact.elastic."
                             "patch_slots), a slot without a patch carrying no load")
    header.update(meta)
    table = ContactTable(cols, header, [], geo)
    rigid = el.rigid  # the flange clearance is a geometric (rigid) quantity
    fc = flange_clearance(ContactTable({"y_m": rigid.y, "delta_left_rad": rigid.left.angle,
                                        "delta_right_rad": rigid.right.angle}))
    table.meta["flange_clearance_m"] = "none in range" if fc is None else f"{fc:.6g}"
    return table


def _jumps_text(jumps: list[dict]) -> str:
    return "; ".join(f"{j['side']} at y={j['y_m'] * 1e3:.3f} mm ({j['u_from_m'] * 1e3:.2f} -> "
                     f"{j['u_to_m'] * 1e3:.2f} mm on the wheel)" for j in jumps) or "none"


def _pair_header(pair: WheelRailPair, axle_load: float, shear_modulus: float, poisson_ratio: float,
                 youngs: float) -> dict[str, str]:
    """Header entries that describe the wheel-rail pair, its load and materials."""
    return {
        "wheel_left": f"{pair.wheel_left.name} ({pair.wheel_left.source})",
        "wheel_right": f"{pair.wheel_right.name} ({pair.wheel_right.source})",
        "rail_left": f"{pair.rail_left.name} ({pair.rail_left.source})",
        "rail_right": f"{pair.rail_right.name} ({pair.rail_right.source})",
        "r0_left_m": f"{pair.r0_left:.6g}",
        "r0_right_m": f"{pair.r0_right:.6g}",
        "flange_back_m": f"{pair.flange_back:.6g}",
        "gauge_m": f"{pair.gauge:.6g}",
        "gauge_depth_m": f"{pair.gauge_depth:.6g}",
        "cant_rad": f"{pair.cant:.9g}",
        "axle_load_N": f"{axle_load:.6g}",
        "shear_modulus_Pa": f"{shear_modulus:.6g}",
        "poisson_ratio": f"{poisson_ratio:.6g}",
        "youngs_modulus_Pa": f"{youngs:.6g}",
    }


def _table_from_geometry(geo: ContactGeometry, axle_load: float, shear_modulus: float, poisson_ratio: float,
                         meta: dict[str, str]) -> ContactTable:
    youngs = 2.0 * shear_modulus * (1.0 + poisson_ratio)
    normal = static_normal_forces(axle_load, geo.left.angle, geo.right.angle)
    cols: dict[str, np.ndarray] = {"y_m": geo.y, "roll_rad": geo.roll, "height_m": geo.height}
    clamped = 0
    for side, sc, load in (("left", geo.left, normal[0]), ("right", geo.right, normal[1])):
        A = 0.5 * sc.curvature_rolling
        B = 0.5 * (sc.curvature_wheel + sc.curvature_rail)
        bad = ~(B > 0.0)
        if np.any(bad):
            raise InputError(f"conformal contact on the {side} wheel at y = {geo.y[bad][0] * 1e3:.3f} mm "
                             "(wheel hollower than the rail): Hertz theory does not apply")
        a, b = hertz_semi_axes(A, B, load, youngs, poisson_ratio)
        c11, c22, c23, c33 = kalker_coefficients(a, b, poisson_ratio)
        clamped += int(np.count_nonzero(np.minimum(a / b, b / a) < KALKER_RATIO_RANGE[0]))
        cols.update({f"r_{side}_m": sc.radius, f"delta_{side}_rad": sc.angle, f"contact_{side}_m": sc.position,
                     f"normal_{side}_N": load, f"a_{side}_m": a, f"b_{side}_m": b, f"c11_{side}": c11,
                     f"c22_{side}": c22, f"c23_{side}": c23, f"c33_{side}": c33})
    pair = geo.pair
    header = _pair_header(pair, axle_load, shear_modulus, poisson_ratio, youngs)
    header.update({
        "contact_model": "rigid: one point per wheel, Hertz ellipse at it",
        "normal_force": "N = (axle_load/2)/cos(delta) per wheel",
        "kalker": "C11 C22 C23 from Kalker Table E.3 (1/C quadratic in nu); C33 at nu = 0.25; "
                  f"axis ratios below {KALKER_RATIO_RANGE[0]} at {clamped} points use the values at "
                  f"{KALKER_RATIO_RANGE[0]}",
        "symmetric": "true" if pair.symmetric else "false",
        "contact_jumps": _jumps_text(geo.jumps),
    })
    header.update(meta)
    table = ContactTable(cols, header, geo.jumps, geo)
    fc = flange_clearance(table)
    table.meta["flange_clearance_m"] = "none in range" if fc is None else f"{fc:.6g}"
    return table


def write_table(table: ContactTable, path: str | Path) -> None:
    """Write ``table`` to ``path`` in the format of the module docstring, atomically."""
    path = Path(path)
    names = COLUMNS + (PATCH_SLOT_COLUMNS if table.patches_apart else ())
    lines = [FORMAT_LINE_PATCHES if table.patches_apart else FORMAT_LINE]
    lines += [f"# {key}: {str(value).replace(chr(10), ' ')}" for key, value in table.meta.items()]
    lines.append(",".join(names))
    data = np.column_stack([table.columns[name] for name in names])
    lines += [",".join(f"{v:.12g}" for v in row) for row in data]
    text = "\n".join(lines) + "\n"
    atomic_write(path, lambda f: f.write(text))


#: Largest |lateral displacement| [m] and |value| (any unit) a table may hold: beyond, not physical.
MAX_DISPLACEMENT = 1.0
MAX_VALUE = 1e12
#: Smallest contact semi-axis [m] of an RSGEO row (C33 comes from the axis ratio).
MIN_SEMI_AXIS = 1e-6


def _check_rows(path: Path, y: np.ndarray, data: np.ndarray, first_line: int) -> None:
    if y.size < 4:
        raise InputError(f"{path}: a contact table needs at least 4 rows, found {y.size}")
    bad = np.nonzero(~np.all(np.isfinite(data), axis=1))[0]
    if bad.size:
        raise InputError(f"{path}:{first_line + bad[0]}: non-finite value")
    bad = np.nonzero(np.any(np.abs(data) > MAX_VALUE, axis=1) | (np.abs(y) > MAX_DISPLACEMENT))[0]
    if bad.size:
        raise InputError(f"{path}:{first_line + bad[0]}: value beyond {MAX_VALUE:g} or lateral displacement beyond "
                         f"{MAX_DISPLACEMENT:g} m: not a physical contact table")
    bad = np.nonzero(np.diff(y) <= 0.0)[0]
    if bad.size:
        raise InputError(f"{path}:{first_line + bad[0] + 1}: lateral displacements must increase")


def read_table(path: str | Path) -> ContactTable:
    """Read a table written by :func:`write_table`.

    Raises
    ------
    InputError
        If the file is missing, not in this format, lacks a column, or has a malformed,
        non-finite or non-increasing row (the message names the file and line).
    """
    path = Path(path)
    text = read_text(path, "contact table")
    lines = text.splitlines()
    if not lines or lines[0].strip() not in (FORMAT_LINE, FORMAT_LINE_PATCHES):
        raise InputError(f"{path}:1: not a railhopf contact table (expected {FORMAT_LINE!r} or "
                         f"{FORMAT_LINE_PATCHES!r})")
    expected = COLUMNS + (PATCH_SLOT_COLUMNS if lines[0].strip() == FORMAT_LINE_PATCHES else ())
    meta: dict[str, str] = {}
    i = 1
    while i < len(lines) and lines[i].startswith("#"):
        key, _, value = lines[i][1:].partition(":")
        meta[key.strip()] = value.strip()
        i += 1
    if i >= len(lines):
        raise InputError(f"{path}: no column names")
    names = [n.strip() for n in lines[i].split(",")]
    missing = [n for n in expected if n not in names]
    if missing:
        raise InputError(f"{path}:{i + 1}: missing columns {', '.join(missing[:4])}"
                         + (f" and {len(missing) - 4} more" if len(missing) > 4 else ""))
    rows = []
    for lineno, line in enumerate(lines[i + 1:], start=i + 2):
        if not line.strip():
            continue
        try:
            values = [float(v) for v in line.split(",")]
        except ValueError:
            raise InputError(f"{path}:{lineno}: malformed row") from None
        if len(values) != len(names):
            raise InputError(f"{path}:{lineno}: expected {len(names)} values, got {len(values)}")
        rows.append(values)
    data = np.array(rows, dtype=float).reshape(-1, len(names))
    optional = [names.index(n) for n in OPTIONAL_COLUMNS]
    _check_rows(path, data[:, names.index("y_m")], np.delete(data, optional, axis=1), i + 2)
    for k in optional:
        missing_rows = np.isnan(data[:, k])
        if missing_rows.any() and not missing_rows.all():
            raise InputError(f"{path}:{i + 2 + int(np.argmax(missing_rows != missing_rows[0]))}: {names[k]} "
                             "must be given in every row or in none (nan)")
    columns = {n: data[:, names.index(n)].copy() for n in expected}
    if "shear_modulus_Pa" not in meta:
        raise InputError(f"{path}: header lacks shear_modulus_Pa")
    return ContactTable(columns, meta)


#: RSGEO columns used (0-based) after the quoted names: y, N, delta, a, b, contact, r, c11, c22, c23.
_RSGEO_FIELDS = ("y_m", "normal", "delta", "a", "b", "contact", "r", "c11", "c22", "c23")


def read_rsgeo(path: str | Path, *, shear_modulus: float = DEFAULT_SHEAR_MODULUS,
               poisson_ratio: float = 0.25) -> ContactTable:
    """Read an RSGEO contact table for the left wheel and mirror it for the right wheel.

    The file holds a comment line, a line of quoted column names, then whitespace-separated rows:
    lateral displacement [m], "Normalforce" [N], contact angle [rad], semi-axes a and b [m], lateral
    contact-point position plus half the contact distance [m], rolling radius [m], Kalker c11, c22,
    c23, then further columns that are ignored. The right wheel is the mirror image
    (``q_right(y) = q_left(-y)``, contact position negated). The table is given on the union of the
    file's displacements and their mirror images within the range covered on both sides; where a
    mirror image is not a row of the file (rows added on one side only, e.g. at a contact jump),
    the left wheel's value there is interpolated linearly between its neighbouring rows.

    RSGEO's "Normalforce" column is the wheel load Q times cos(delta) (in DYTSI's table Q = W / 2
    = 66.668 kN in every row, to 1e-10): the normal force is taken from the wheel's vertical
    equilibrium, N = Q / cos(delta) (docs/contact.md); a column that is not of that form is
    refused. RSGEO gives no roll angle: it is computed from the table's contact points and angles
    (:func:`kinematic_roll`). RSGEO gives no C33, which is taken from Kalker's table at
    ``poisson_ratio`` (0.25, where C33 is tabulated).
    """
    path = Path(path)
    lines = read_text(path, "RSGEO table").splitlines()
    if len(lines) < 3 or '"' not in lines[1]:
        raise InputError(f"{path}:2: not an RSGEO table (expected a comment line and a line of quoted names)")
    rows = []
    for lineno, line in enumerate(lines[2:], start=3):
        if not line.strip():
            continue
        try:
            values = [float(v.replace("D", "E").replace("d", "e")) for v in line.split()]
        except ValueError:
            raise InputError(f"{path}:{lineno}: malformed row") from None
        if len(values) < len(_RSGEO_FIELDS):
            raise InputError(f"{path}:{lineno}: expected at least {len(_RSGEO_FIELDS)} values, got {len(values)}")
        rows.append(values[: len(_RSGEO_FIELDS)])
    data = np.array(rows, dtype=float).reshape(-1, len(_RSGEO_FIELDS))
    y = data[:, 0]
    _check_rows(path, y, data, 3)
    bad = np.nonzero(~(np.all(data[:, [3, 4]] >= MIN_SEMI_AXIS, axis=1) & (data[:, 6] > 0)))[0]  # a, b, r
    if bad.size:
        raise InputError(f"{path}:{3 + bad[0]}: semi-axes a, b must be at least {MIN_SEMI_AXIS:g} m and the radius "
                         "r positive")
    y_max = min(-y[0], y[-1])
    if y_max <= 0.0:
        raise InputError(f"{path}: RSGEO displacements must span both sides of 0 to mirror the right wheel")
    tol = 1e-9  # m: displacements closer than this are the same row
    grid = np.sort(np.concatenate([y, -y]))
    grid = grid[np.concatenate([[True], np.diff(grid) > tol])]
    grid = grid[np.abs(grid) <= y_max + tol]
    left = dict(zip(_RSGEO_FIELDS[1:], data[:, 1:].T))
    load = left["normal"] / np.cos(left["delta"])  # the wheel load Q in every row
    q0 = float(np.median(load))
    spread = float(np.max(np.abs(load - q0)) / q0) if q0 > 0 else np.inf
    if not spread <= 1e-4:
        raise InputError(f"{path}: the RSGEO normal-force column is not the wheel load times cos(delta) (its ratio "
                         f"to cos(delta) varies by {spread:.2g} of its median): its meaning is unknown")
    left["normal"] = q0 / np.cos(left["delta"])
    left["c33"] = kalker_coefficients(left["a"], left["b"], poisson_ratio)[3]
    cols = {"y_m": grid, "roll_rad": np.full_like(grid, np.nan), "height_m": np.full_like(grid, np.nan)}
    for side, at, sign in (("left", grid, 1.0), ("right", -grid, -1.0)):
        q = {name: np.interp(at, y, values) for name, values in left.items()}
        cols.update({f"r_{side}_m": q["r"], f"delta_{side}_rad": q["delta"], f"contact_{side}_m": sign * q["contact"],
                     f"normal_{side}_N": q["normal"], f"a_{side}_m": q["a"], f"b_{side}_m": q["b"],
                     f"c11_{side}": q["c11"], f"c22_{side}": q["c22"], f"c23_{side}": q["c23"],
                     f"c33_{side}": q["c33"]})
    cols["roll_rad"] = kinematic_roll(cols)
    meta = {"source": f"RSGEO table {path}", "title": lines[0].strip(), "symmetric": "true",
            "shear_modulus_Pa": f"{shear_modulus:.6g}", "poisson_ratio": f"{poisson_ratio:.6g}",
            "roll": "not in RSGEO tables: from the contact points and angles (rigid-wheelset kinematics, "
                    "railhopf.contact.table.kinematic_roll)",
            "normal": f"N = Q / cos(delta), Q = {q0:.6g} N (RSGEO's column is Q cos(delta))",
            "kalker": f"C33 from Kalker Table E.3 at nu = {poisson_ratio}"}
    return ContactTable(cols, meta)


def kinematic_roll(columns: dict[str, np.ndarray]) -> np.ndarray:
    """Roll [rad] of a rigid wheelset from its table's contact points and angles, for tables without one.

    Rolling on both rails, the wheel's material point at each contact (lateral position p, depth r
    below the axle) moves along the common tangent: with the track-frame normal (-s sin delta,
    cos delta) of wheel s (left +1, right -1), lateral motion dy, roll dphi and heave dh,
    -s sin(delta) (dy + r dphi) + cos(delta) (dh + p dphi) = 0 on both wheels, whence
    dphi/dy = (tan dL + tan dR) / (pL - pR - rL tan dL - rR tan dR). Integrated by the trapezoidal
    rule from roll 0 at y = 0 (a symmetric pair). On railhopf's rigid S1002 / 60E1 table this
    reproduces the solver's roll to 1e-7 rad on the tread and 1.1e-4 rad across the flange jump
    (tests/contact/test_table.py).
    """
    from scipy.integrate import cumulative_trapezoid

    y = columns["y_m"]
    tl, tr = np.tan(columns["delta_left_rad"]), np.tan(columns["delta_right_rad"])
    slope = (tl + tr) / (columns["contact_left_m"] - columns["contact_right_m"]
                         - columns["r_left_m"] * tl - columns["r_right_m"] * tr)
    roll = cumulative_trapezoid(slope, y, initial=0.0)
    return roll - np.interp(0.0, y, roll)


def write_rsgeo(table: ContactTable, path: str | Path) -> None:
    """Write the left wheel of a symmetric ``table`` as an RSGEO table, atomically.

    The layout :func:`read_rsgeo` reads (and DYTSI's ``RSGEO.dat`` has): a title line, a line of
    quoted column names, then one row per displacement: y [m], "Normalforce" (the wheel load times
    cos(delta), as RSGEO has it) [N], contact angle
    [rad], semi-axes a, b [m], lateral contact position [m], rolling radius [m], Kalker c11, c22,
    c23. RSGEO holds one wheel, so the right wheel must be the left one's mirror image.

    Raises
    ------
    InputError
        If the table is not symmetric (``symmetric: true`` in its header).
    """
    if not table.symmetric:
        raise InputError(f"{path}: an RSGEO table holds the left wheel only; this table's wheels are not mirror "
                         "images (symmetric: false)")
    c = table.columns
    names = ("y", "Normalforce", "delta", "a", "b", "contact", "r", "c11", "c22", "c23")
    cols = ("y_m", "rsgeo_normal", "delta_left_rad", "a_left_m", "b_left_m", "contact_left_m", "r_left_m",
            "c11_left", "c22_left", "c23_left")
    # RSGEO's "Normalforce" is the wheel load times cos(delta), Q cos(delta) = N cos^2(delta) (read_rsgeo)
    c = {**c, "rsgeo_normal": c["normal_left_N"] * np.cos(c["delta_left_rad"]) ** 2}
    title = f"RSGEO contact table of the left wheel written by railhopf: {table.meta.get('wheel_left', '')} on " \
            f"{table.meta.get('rail_left', '')}, axle load {table.meta.get('axle_load_N', '?')} N"
    lines = [title.replace("\n", " "), "\t".join(f'"{n}"' for n in names)]
    lines += [" ".join(f"{v:.10e}" for v in row) for row in np.column_stack([c[k] for k in cols])]
    text = "\n".join(lines) + "\n"
    atomic_write(path, lambda f: f.write(text))


def table_axle_load(table: ContactTable) -> float:
    """Static axle load [N] a table's normal forces carry: sum of N cos(delta) of both wheels at y = 0."""
    c = table.columns
    i = int(np.argmin(np.abs(table.y)))
    return float(sum(c[f"normal_{side}_N"][i] * np.cos(c[f"delta_{side}_rad"][i]) for side in ("left", "right")))


def _wheels_and_patches(table: ContactTable) -> list[str]:
    """The column infixes of each wheel and, in a v2 table, of each of its patch slots."""
    slots = [f"{side}_p{k}" for k in range(1, PATCH_SLOTS + 1) for side in ("left", "right")]
    return ["left", "right"] + (slots if table.patches_apart else [])


def rescale(table: ContactTable, *, axle_load_N: float | None = None, centred_radius_m: float | None = None
            ) -> ContactTable:
    """The same wheel-rail pair under another axle load or with another wheel radius.

    ``axle_load_N``: the normal forces are scaled by k = W / W_table (:func:`table_axle_load`) and the
    contact semi-axes by k^(1/3) (Hertz, at unchanged curvatures); Kalker's coefficients depend on
    the axis ratio only and are kept. ``centred_radius_m``: both wheels' rolling radii are shifted
    so that their mean at y = 0 is this value (the contact geometry across the track does not
    depend on the wheel radius; its effect on the semi-axes through the rolling-direction
    curvature 1/r is neglected). Returns a new table with the changes noted in its header.
    """
    c = {name: values.copy() for name, values in table.columns.items()}
    meta = dict(table.meta)
    notes = []
    if axle_load_N is not None:
        if not axle_load_N > 0.0:
            raise InputError(f"axle load must be positive, got {axle_load_N} N")
        w_table = table_axle_load(table)
        k = axle_load_N / w_table
        for side in _wheels_and_patches(table):
            c[f"normal_{side}_N"] *= k
            c[f"a_{side}_m"] *= k ** (1 / 3)
            c[f"b_{side}_m"] *= k ** (1 / 3)
        meta["axle_load_N"] = f"{axle_load_N:.6g}"
        notes.append(f"normal forces x {k:.6g} and semi-axes x {k ** (1 / 3):.6g} from the table's axle load "
                     f"{w_table:.6g} N (Hertz)")
    if centred_radius_m is not None:
        if not centred_radius_m > 0.0:
            raise InputError(f"centred rolling radius must be positive, got {centred_radius_m} m")
        i = int(np.argmin(np.abs(table.y)))
        shift = centred_radius_m - 0.5 * (c["r_left_m"][i] + c["r_right_m"][i])
        for side in _wheels_and_patches(table):
            c[f"r_{side}_m"] += shift
        notes.append(f"rolling radii shifted by {shift * 1e3:+.4f} mm to a centred radius of {centred_radius_m:.6g} m")
    if notes:
        meta["rescaled"] = "; ".join(notes)
    return ContactTable(c, meta)
