"""Contact sources for the models: the C++ ``railhopf._core.contact`` objects built from Python data.

A contact source answers, at a lateral displacement ``y`` [m] (positive towards the left rail),
the rolling radii, contact angles, contact positions, normal forces, semi-axes and Kalker
coefficients of both wheels and the wheelset roll (``lookup(y)`` for arrays, ``at(y)`` for one
value; outside the range ``lookup`` gives status 1 and NaN, ``at`` raises
``railhopf._core.ModelDomainError``, a ValueError, as the C++ ``ContactSource::at`` throws
``railhopf::ModelDomainError``).

* :func:`table_source` - a :class:`~railhopf.contact.table.ContactTable` through C2 cubic splines;
  a symmetric table hands the kernel the left wheel only (the right wheel is its mirror image).
* :func:`fit_source` - the polynomial fits (S1002CN, LMA) of the rigid-bogie paper
  ("Hopf bifurcation analysis of railway bogie", 2017), shipped in
  ``data/contact/polynomial_fits.toml``.
* :func:`linear_cone_source` - the textbook cone.

A contact source's text (``fit:NAME``, ``cone:CONICITY``, a table) is parsed once, in
:mod:`railhopf.contact.spec`, which builds the sources through these functions.

The polynomial and cone sources need constant contact mechanics (semi-axes, Kalker
coefficients, axle load); :func:`centred_mechanics` takes them from a table's centred position.
"""

from __future__ import annotations

import functools
import math
import sys
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from railhopf._paths import data_dir
from railhopf.contact.table import PATCH_SLOTS, SIDE_COLUMNS, ContactTable
from railhopf.errors import InputError

if TYPE_CHECKING:  # the compiled kernel is imported lazily so that pure-Python use works without it
    from railhopf._core import contact as _contact

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

__all__ = ["table_file", "table_source", "fit_source", "linear_cone_source", "centred_mechanics", "polynomial_fits",
           "table_from_spec", "contact_point_jumps", "fit_spec_source", "cone_spec_source", "check_cone", "spec_table",
           "table_spec_source", "table_features",
           "subsample_table"]


def _core_contact():
    from railhopf._core import contact

    return contact


def _side(table: ContactTable, side: str) -> np.ndarray:
    return np.vstack([table.columns[f"{name}_{side}{unit}"] for name, unit in SIDE_COLUMNS])


def _patches(table: ContactTable, side: str) -> np.ndarray | None:
    """The (30, n) patch-slot columns of a v2 table's wheel (None for a table of one patch per wheel)."""
    if not table.patches_apart:
        return None
    return np.vstack([table.columns[f"{name}_{side}_p{k}{unit}"] for k in range(1, PATCH_SLOTS + 1)
                      for name, unit in SIDE_COLUMNS])


def table_source(table: ContactTable, boundary: str = "not-a-knot") -> _contact.TableContact:
    """The table as a C++ ``TableContact`` (``boundary``: ``"not-a-knot"`` or ``"natural"``).

    Symmetric tables (``table.symmetric``) pass the left-wheel columns only, so the right wheel is
    evaluated at ``-y`` by the kernel; their range is then the part of the table with ``-y`` inside.
    A table that keeps the patches apart (v2) passes them too: the models then compute each patch's
    forces and sum them (railhopf/wheelset.hpp); a v1 table is one patch per wheel.
    """
    check_table(table)
    core = _core_contact()
    right = None if table.symmetric else _side(table, "right")
    right_patches = None if table.symmetric else _patches(table, "right")
    try:
        return core.TableContact(table.y, table.columns["roll_rad"], _side(table, "left"), right, boundary,
                                 left_patches=_patches(table, "left"), right_patches=right_patches)
    except ValueError as exc:
        raise InputError(f"contact table: {exc}") from None


#: Columns of a contact table that must be positive in every row (radii, normal forces, semi-axes),
#: with their largest admissible value [SI]: a 2 m wheel radius, a 1 MN wheel load, a 0.1 m patch.
POSITIVE_COLUMNS = {"r": 2.0, "normal": 1e6, "a": 0.1, "b": 0.1}


def check_table(table: ContactTable) -> None:
    """Refuse a table with a rolling radius, normal force or semi-axis that is not positive (or absurdly
    large) in some row: one line naming the column, the row's displacement and the value."""
    for name, high in POSITIVE_COLUMNS.items():
        for side in ("left", "right"):
            unit = dict(SIDE_COLUMNS)[name]
            column = table.columns.get(f"{name}_{side}{unit}")
            if column is None:
                continue
            bad = np.flatnonzero(~((column > 0) & (column <= high)))
            if bad.size:
                i = int(bad[0])
                source = table.meta.get("source") or table.meta.get("path") or "contact table"
                raise InputError(f"{source}: {name}_{side}{unit} = {column[i]:g} at y = {table.y[i]:g} m must be "
                                 f"positive and at most {high:g} (a radius, normal force or semi-axis)")


#: Admissible conicity of ``cone:CONICITY`` (the tangent of the cone angle) [-].
CONICITY_RANGE = (0.0, 1.0)


def check_conicity(spec: str, text: str) -> float:
    """The conicity of ``cone:CONICITY``: a finite number in (0, 1]."""
    try:
        conicity = float(text)
    except ValueError:
        raise InputError(f"contact source '{spec}': cone:CONICITY needs a number") from None
    lo, hi = CONICITY_RANGE
    if not (math.isfinite(conicity) and lo < conicity <= hi):
        raise InputError(f"contact source '{spec}': the conicity {conicity:g} must be finite and in ({lo:g}, {hi:g}]")
    return conicity


def centred_mechanics(table: ContactTable) -> _contact.ContactMechanics:
    """Left-wheel semi-axes and Kalker coefficients at y = 0 and the table's axle load."""
    c = table.columns
    i = int(np.argmin(np.abs(table.y)))
    axle_load = float(table.meta.get("axle_load_N", 2.0 * c["normal_left_N"][i] * np.cos(c["delta_left_rad"][i])))
    return _core_contact().ContactMechanics(*(float(c[f"{q}_left{u}"][i]) for q, u in SIDE_COLUMNS[4:]),
                                            axle_load=axle_load)


def polynomial_fits() -> dict[str, dict]:
    """The shipped polynomial fits of the rigid-bogie paper: ``{"S1002CN": {...}, "LMA": {...}}`` (see the data file)."""
    with open(data_dir() / "contact" / "polynomial_fits.toml", "rb") as fh:
        return tomllib.load(fh)


def fit_source(name: str, mechanics: _contact.ContactMechanics, *, tan_delta0: float = 0.0,
                   half_distance: float = 0.75) -> _contact.PolynomialContact:
    """Polynomial contact source of the rigid-bogie paper's ``"S1002CN"`` or ``"LMA"`` fit.

    Parameters
    ----------
    name : {"S1002CN", "LMA"}
    mechanics : ContactMechanics
        Constant semi-axes, Kalker coefficients and axle load (the paper gives none).
    tan_delta0 : float
        ``tan`` of the centred contact angle; the fits give only the difference of the two wheels.
    half_distance : float  [m]
        Half the lateral distance of the contact points (positions are +/- this).
    """
    fits = polynomial_fits()
    if name not in fits:
        raise InputError(f"unknown tread fit {name!r}: expected one of {', '.join(fits)}")
    fit = fits[name]
    return _core_contact().PolynomialContact(fit["radius"], fit["tan_difference"], tan_delta0, half_distance, mechanics,
                                             -fit["y_max_m"], fit["y_max_m"])


def linear_cone_source(r0: float, conicity: float, mechanics: _contact.ContactMechanics, *, delta0: float = 0.0,
                       tan_slope: float = 0.0, half_distance: float = 0.75,
                       y_max: float = 0.01) -> _contact.PolynomialContact:
    """Linear cone: ``r = r0 +/- conicity y``, ``tan(delta) = tan(delta0) +/- tan_slope y`` for |y| <= y_max."""
    return _core_contact().linear_cone(r0, conicity, delta0, tan_slope, half_distance, mechanics, -y_max, y_max)


DEFAULT_MECHANICS_TABLE = "S1002_60E1_1in40_g1435_fb1360_r046"


def table_from_spec(spec: str) -> ContactTable:
    """The contact table named by ``spec``: a path to a railhopf table
    (``.csv``) or an RSGEO table (any other suffix), or a table shipped in ``data/contact`` (a
    railhopf table by name, ``.csv`` optional; an RSGEO table by file name)."""
    from railhopf.contact.table import read_rsgeo, read_table

    path = table_file(spec)
    return read_table(path) if path.suffix == ".csv" else read_rsgeo(path)


def table_file(spec: str) -> Path:
    """The file of the contact table named by ``spec`` (see :func:`table_from_spec`)."""
    path = Path(spec)
    if not path.exists():
        folder = data_dir() / "contact"
        path = folder / spec if path.suffix else folder / f"{spec}.csv"
        if not path.is_file():
            names = ", ".join(sorted(p.name if p.suffix != ".csv" else p.stem for p in folder.glob("S*.*")))
            raise InputError(f"unknown contact source '{spec}': not a file; shipped tables: {names}; "
                             "or fit:S1002CN, fit:LMA, cone:CONICITY")
    return path


def _reference_mechanics():
    """Constant contact mechanics, centred contact angle [rad] and half contact distance [m] of fits
    and cones: the S1002/60E1 1:40 table at r0 = 0.46 m at its centred row."""
    from railhopf.contact.table import read_table

    ref = read_table(data_dir() / "contact" / f"{DEFAULT_MECHANICS_TABLE}.csv")
    i = int(np.argmin(np.abs(ref.y)))
    return centred_mechanics(ref), float(ref.columns["delta_left_rad"][i]), float(ref.columns["contact_left_m"][i])


def fit_spec_source(spec) -> _contact.PolynomialContact:
    """The source of ``fit:NAME`` (a :class:`~railhopf.contact.spec.ContactSpec`): the polynomial fit."""
    mech, delta0, half = _reference_mechanics()
    return fit_source(spec.argument, mech, tan_delta0=float(np.tan(delta0)), half_distance=half)


def check_cone(spec) -> None:
    """Refuse ``cone:CONICITY`` with a conicity that is not a number in (0, 1]."""
    check_conicity(spec.text, spec.argument)


def cone_spec_source(spec) -> _contact.PolynomialContact:
    """The source of ``cone:CONICITY``: the linear cone at r0 = 0.46 m."""
    conicity = check_conicity(spec.text, spec.argument)
    mech, delta0, half = _reference_mechanics()
    return linear_cone_source(0.46, conicity, mech, delta0=delta0, half_distance=half)


def spec_table(spec) -> ContactTable:
    """The table of a table spec (:func:`table_from_spec` of its argument)."""
    return table_from_spec(spec.argument)


def table_spec_source(spec) -> _contact.TableContact:
    """The source of a table spec: the table through C2 cubic splines."""
    return table_source(spec_table(spec))


def contact_point_jumps(table: ContactTable, jump: float = 1e-3) -> set[float]:
    """Lateral displacements [m] (rounded to 1e-12 m) between neighbouring rows of ``table`` at which
    a wheel's contact position changes by more than ``jump`` [m] (two-point contact)."""
    y = table.y
    found = set()
    for side in ("left", "right"):
        column = table.columns.get(f"contact_{side}_m")
        if column is None:
            continue
        for i in np.nonzero(np.abs(np.diff(column)) > jump)[0]:
            found.add(round(float(0.5 * (y[i] + y[i + 1])), 12))
    return found


#: Columns whose jumps and kinks :func:`table_features` looks for.
FEATURE_COLUMNS = ("r_left_m", "r_right_m", "delta_left_rad", "delta_right_rad", "contact_left_m", "contact_right_m")


def table_features(table: ContactTable, jump: float = 1e-3, kink: float = 10.0) -> np.ndarray:
    """Lateral displacements [m] where the table's contact functions are not smooth, sorted.

    * **Jumps**: a contact position changes by more than ``jump`` [m] between neighbouring rows
      (two-point contact; the middle of the two rows).
    * **Kinks**: at a row the slope of a column of :data:`FEATURE_COLUMNS` changes by more than
      ``kink`` times both the change two rows before and two rows after, and ``kink`` times its
      median change over the table (a slope discontinuity stands out of its smooth neighbours), with
      a second difference above 1e-9 of the column's largest value (not the rounding of a file).
    """
    y = table.y
    found = contact_point_jumps(table, jump)
    for name in FEATURE_COLUMNS:
        f = table.columns[name]
        change = np.abs(np.diff(np.diff(f) / np.diff(y)))  # at rows 1 .. n-2
        if change.size < 5:
            continue
        pad = np.concatenate([[np.inf, np.inf], change, [np.inf, np.inf]])
        neighbours = np.minimum(pad[:-4], pad[4:])
        median = float(np.median(change))
        above_rounding = np.abs(np.diff(f, 2)) > 1e-9 * float(np.max(np.abs(f)))  # not the digits of the file
        for i in np.nonzero((change > kink * neighbours) & (change > kink * median) & above_rounding)[0]:
            found.add(round(float(y[i + 1]), 12))
    return np.array(sorted(found))


def subsample_table(table: ContactTable, every: int, keep: float = 0.0) -> ContactTable:
    """Every ``every``-th row of ``table``, keeping the row nearest ``keep`` [m] (and so, on a
    symmetric grid, the centred row and the mirror images)."""
    if every < 1:
        raise InputError(f"a table subsample takes every n-th row with n >= 1, got {every}")
    first = int(np.argmin(np.abs(table.y - keep))) % every
    rows = slice(first, None, every)
    if table.y[rows].size < 4:
        raise InputError(f"every {every}th row of the contact table leaves fewer than 4 rows")
    meta = dict(table.meta, subsampled=f"every {every}th row of the table")
    return ContactTable({name: values[rows].copy() for name, values in table.columns.items()}, meta)
