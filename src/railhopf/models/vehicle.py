"""Vehicle descriptions: a rail vehicle as data (TOML), assembled by the kernel's generic multibody
model (``railhopf._core.Vehicle``, ``cpp/include/railhopf/vehicle/``). Schema: ``docs/vehicles.md``.

:func:`load_description` reads and validates a file into a :class:`Description`; a bad
description is one :class:`~railhopf.errors.InputError` naming file, line and key.
:class:`VehiclePlugin` makes a description a model: its parameters are the values of the bodies
(``car.mass``, ``car.Ixx``), the element groups (``primary.kx``, ``yaw_damper.F0``) and the
wheel-rail contact (``G``, ``mu``, ``creep``, ``spin``), so ``--set primary.kx=...`` works as for
any model.
"""

from __future__ import annotations

import functools
import math
import re
import sys
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from railhopf import _core
from railhopf.errors import InputError
from railhopf.io import read_text
from railhopf.models.base import ModelPlugin, Parameter

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

__all__ = ["Description", "VehiclePlugin", "load_description", "description_plugin", "shipped_descriptions",
           "static_equilibrium", "StaticEquilibrium", "DOFS", "TRACK"]

#: The six coordinates of a body, in kernel order, and the prefixes of their state names.
DOFS = ("x", "y", "z", "roll", "pitch", "yaw")
_PREFIX = {"x": "x", "y": "y", "z": "z", "roll": "phi", "pitch": "theta", "yaw": "psi"}
_MOTION = {"x": "longitudinal", "y": "lateral", "z": "vertical", "roll": "roll", "pitch": "pitch", "yaw": "yaw"}
#: The name of the track frame (fixed; the car body's reference moving along the track at constant speed).
TRACK = "track"

#: Element kinds, their kernel codes and their values (key, unit, constraint, default).
_KINDS: dict[str, tuple[int, tuple[tuple[str, str, str, float | None], ...]]] = {
    "spring-damper": (0, (("kx", "N/m", "nonnegative", 0.0), ("ky", "N/m", "nonnegative", 0.0),
                          ("kz", "N/m", "nonnegative", 0.0), ("cx", "N s/m", "nonnegative", 0.0),
                          ("cy", "N s/m", "nonnegative", 0.0), ("cz", "N s/m", "nonnegative", 0.0))),
    "series": (1, (("k", "N/m", "nonnegative", 0.0), ("c", "N s/m", "nonnegative", None),
                   ("F0", "N", "nonnegative", None), ("v0", "m/s", "positive", None),
                   ("c2", "N s/m", "nonnegative", None))),
    "spring-table": (2, ()),
    "damper-table": (3, ()),
    "anti-roll-bar": (4, (("k", "N m/rad", "nonnegative", 0.0), ("c", "N m s/rad", "nonnegative", 0.0))),
}
_WHEEL_RAIL = (("G", "Pa", "positive", "shear modulus of wheel and rail"),
               ("mu", "1", "positive", "adhesion coefficient"),
               ("creep", "1", "choice", "the creep law: linear (Kalker), she (Shen-Hedrick-Elkins), fastsim (Kalker "
                "1982) or polach (Polach 1999); docs/creep.md"),
               ("spin", "1", "nonnegative", "wheelset rotation: 0 held at V/r0, 1 free quasi-static, 2 free dynamic"))
#: The linear wheelset on a cone (``law = "linear"``; Garg & Dukkipati 1984, ch. 7, as srt6).
_LINEAR = (("lam", "1", "nonnegative", "equivalent conicity"), ("WA", "N", "nonnegative", "axle load"),
           ("f11", "N", "nonnegative", "lateral creep coefficient"),
           ("f12", "N m", "nonnegative", "lateral/spin creep coefficient"),
           ("f22", "N m^2", "nonnegative", "spin creep coefficient"),
           ("f33", "N", "nonnegative", "longitudinal creep coefficient"))
#: Wheelsets with free z and roll: each wheel's normal contact (railhopf/vehicle/wheel_load.hpp).
_NORMAL = (("E", "Pa", "positive", "Young's modulus of wheel and rail (Hertz's normal contact)", None),
           ("nu", "1", "nonnegative", "Poisson ratio of wheel and rail", None),
           ("load_limit", "1", "positive", "largest wheel load admitted by the normal-contact law, in static loads", None),
           ("static_approach", "m", "nonnegative", "static approach q0 of N = N0 (d / q0)^(3/2) (0: Hertz's from the "
            "contact table's patch)", 0.0))
#: The moving track's vertical column under each wheel (``track_model = "moving"``, railhopf/moving_track.hpp).
_TRACK = (("mr", "kg", "positive", "rail mass per wheel"), ("ms", "kg", "positive", "sleeper mass per wheel"),
          ("kpad", "N/m", "positive", "vertical pad stiffness per wheel"),
          ("cpad", "N s/m", "nonnegative", "vertical pad damping per wheel"),
          ("kbal", "N/m", "positive", "vertical ballast stiffness per wheel"),
          ("cbal", "N s/m", "nonnegative", "vertical ballast damping per wheel"))
_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_-]*$")


@dataclass(frozen=True)
class Body:
    """A rigid body (or wheelset): rest position of its centre of gravity [m], named points [m]
    (positions in the vehicle frame), free coordinates (of :data:`DOFS`)."""

    name: str
    cg: tuple[float, float, float]
    free: tuple[str, ...]
    points: dict[str, tuple[float, float, float]]
    full_tensor: bool = False
    wheelset: bool = False
    radius: float = math.nan  #: nominal rolling radius (wheelsets) [m]
    half_gauge: float = math.nan  #: half distance of the contact points (wheelsets) [m]
    contact: str | None = None  #: the wheelset's own contact source
    role: str = ""  #: "car body" or "frame": which acceleration outputs it gives (docs/vehicles.md)
    parent: str = ""  #: a link: the body it pivots on (docs/vehicles.md, "Links")
    pivot: str = ""  #: a link: the point of its parent it pivots about


@dataclass(frozen=True)
class Element:
    """A force element: its kind, the points it joins (``body.point`` or ``track``), its direction
    (1-D kinds), the group whose values it takes, its characteristic table (x [m or m/s], force [N])."""

    name: str
    kind: str
    a: str
    b: str
    group: str
    direction: tuple[float, float, float] = (1.0, 0.0, 0.0)
    table: tuple[tuple[float, ...], tuple[float, ...]] = ((), ())
    law: str = ""  #: series elements: "linear" (c) or "unloading" (F0, v0, c2)


@dataclass(frozen=True)
class Description:
    """A validated vehicle description."""

    path: str
    name: str
    description: str
    contact: str | None
    bodies: tuple[Body, ...]
    elements: tuple[Element, ...]
    parameters: tuple[Parameter, ...]
    values: dict[str, float]
    sources: dict[str, str] = field(default_factory=dict)
    gyroscopic: bool = True
    gravity: float = 9.81
    law: str = "contact"  #: wheel-rail forces: "contact" (a contact source per wheelset) or "linear" (a cone)
    track_model: str = "rigid"  #: "rigid" or "moving" (under the wheelsets with free z and roll)

    def body(self, name: str) -> Body:
        return next(b for b in self.bodies if b.name == name)

    @property
    def wheelsets(self) -> tuple[Body, ...]:
        return tuple(b for b in self.bodies if b.wheelset)

    @property
    def loaded(self) -> tuple[Body, ...]:
        """The wheelsets whose z and roll are free: they carry their load on their wheels' normal contact."""
        return tuple(b for b in self.wheelsets if "z" in b.free)

    def states(self) -> tuple[str, ...]:
        """State names: coordinates (``y_frame``, ``psi_w1``), their rates (``d`` + name), the series
        elements' internal states (``s_<element>``), the spins (``omega_<wheelset>``)."""
        coords = self.coordinates()
        internal = tuple(f"s_{e.name}" for e in self.elements if e.kind == "series")
        track = tuple(f"{q}_{w.name}{side}" for w in self.loaded for side in "LR" for q in ("zr", "dzr", "zs", "dzs")
                      ) if self.track_model == "moving" else ()
        return (coords + tuple("d" + c for c in coords) + internal + tuple(f"omega_{w.name}" for w in self.wheelsets)
                + track)

    def coordinates(self) -> tuple[str, ...]:
        return tuple(f"{_PREFIX[d]}_{b.name}" for b in self.bodies for d in DOFS if d in b.free)


# --- reading -------------------------------------------------------------------------------------


class _Reader:
    """Reads one description file; every error names file, line and key."""

    def __init__(self, path: Path, text: str) -> None:
        self.path, self.lines = path, text.splitlines()
        self.parameters: list[Parameter] = []
        self.values: dict[str, float] = {}
        self.sources: dict[str, str] = {}

    def fail(self, where: tuple[str, ...], key: str, why: str) -> InputError:
        return InputError(f"{self.path}:{self.line_of(where, key)}: {key}: {why}")

    def line_of(self, where: tuple[str, ...], key: str) -> int:
        """The line of ``key`` in the table ``where`` (header words, e.g. ("body", "car")): the first
        line starting with the key after the table's header (or after ``name = "..."`` of an array entry)."""
        start = 0
        for word in where:
            for i in range(start, len(self.lines)):
                line = self.lines[i].strip()
                if (line.startswith("[") and word in line) or re.match(rf'^name\s*=\s*"{re.escape(word)}"', line):
                    start = i
                    break
        leaf = key.split(".")[-1]
        for i in range(start, len(self.lines)):
            if re.match(rf'^\s*"?{re.escape(leaf)}"?\s*=', self.lines[i]):
                return i + 1
        return start + 1

    def value(self, table: Mapping[str, Any], where: tuple[str, ...], key: str, unit: str,
              default: float | list | None = None) -> Any:
        """The ``{ value, unit, source }`` entry ``key`` of ``table`` in ``unit`` (a number or a list of numbers)."""
        entry = table.get(key)
        if entry is None:
            if default is None:
                raise self.fail(where, key, f"missing (a value in {unit})")
            return default
        if not isinstance(entry, dict) or "value" not in entry:
            raise self.fail(where, key, f"must be a table {{ value = ..., unit = \"{unit}\" }}, got {entry!r}")
        if entry.get("unit") != unit:
            raise self.fail(where, key, f"has unit {entry.get('unit')!r}, expected {unit!r}")
        value = entry["value"]
        flat = np.ravel(np.asarray(value, dtype=object)) if isinstance(value, list) else [value]
        if any(isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) for v in flat):
            raise self.fail(where, key, f"{value!r} is not a finite number")
        return value

    def parameter(self, table: Mapping[str, Any], where: tuple[str, ...], key: str, name: str, unit: str,
                  constraint: str, description: str, default: float | None = None) -> float:
        """Read a scalar value as the model parameter ``name``, checked against ``constraint``."""
        choices = tuple(_core.creep_laws) if constraint == "choice" else ()
        entry = table.get(key)
        if choices and isinstance(entry, dict) and isinstance(entry.get("value"), str):  # a choice by its name
            if entry["value"] not in choices:
                raise self.fail(where, key, f"{entry['value']!r} is not one of {', '.join(choices)}")
            table = {**table, key: {**entry, "value": choices.index(entry["value"])}}
        value = float(self.value(table, where, key, unit, default))
        par = Parameter(name, unit, description, constraint, choices)  # type: ignore[arg-type]
        why = par.check(value)
        if why:
            raise self.fail(where, key, f"{value:g} {unit} {why}")
        self.parameters.append(par)
        self.values[name] = value
        entry = table.get(key)
        self.sources[name] = str(entry.get("source", "")) if isinstance(entry, dict) else "default"
        return value


def _name(reader: _Reader, where: tuple[str, ...], table: Mapping[str, Any], taken: set[str]) -> str:
    name = table.get("name")
    if not isinstance(name, str) or not _NAME.match(name):
        raise reader.fail(where, "name", f"{name!r} is not a name (a letter, then letters, digits, _ or -)")
    if name in taken or name == TRACK:
        lines = [i + 1 for i, line in enumerate(reader.lines) if re.match(rf'^\s*name\s*=\s*"{re.escape(name)}"', line)]
        raise InputError(f"{reader.path}:{lines[-1] if lines else 1}: name: duplicate name '{name}'")
    taken.add(name)
    return name


def _vector(reader: _Reader, table: Mapping[str, Any], where: tuple[str, ...], key: str) -> tuple[float, float, float]:
    v = reader.value(table, where, key, "m")
    if not (isinstance(v, list) and len(v) == 3):
        raise reader.fail(where, key, f"must be three coordinates x, y, z [m], got {v!r}")
    return (float(v[0]), float(v[1]), float(v[2]))


def _inertia(reader: _Reader, table: Mapping[str, Any], where: tuple[str, ...], name: str) -> bool:
    """Read the inertia (principal Ixx Iyy Izz, or the full symmetric tensor) as parameters; True if full."""
    raw = reader.value(table, where, "inertia", "kg m^2")
    full = isinstance(raw, list) and len(raw) == 3 and all(isinstance(r, list) for r in raw)
    if full:
        M = np.asarray(raw, dtype=float)
        if M.shape != (3, 3) or not np.allclose(M, M.T, rtol=0, atol=1e-12 * np.abs(M).max()):
            raise reader.fail(where, "inertia", "a full tensor must be a symmetric 3 x 3 matrix [kg m^2]")
        principal = np.linalg.eigvalsh(M)
        entries = {"Ixx": M[0, 0], "Iyy": M[1, 1], "Izz": M[2, 2], "Ixy": M[0, 1], "Ixz": M[0, 2], "Iyz": M[1, 2]}
    elif isinstance(raw, list) and len(raw) == 3:
        principal = np.asarray(raw, dtype=float)
        entries = {"Ixx": principal[0], "Iyy": principal[1], "Izz": principal[2]}
    else:
        raise reader.fail(where, "inertia", f"must be the principal moments [Ixx, Iyy, Izz] or a 3 x 3 tensor, got {raw!r}")
    why = _triangle(principal)
    if why:
        raise reader.fail(where, "inertia", why)
    source = str(table["inertia"].get("source", ""))
    for key, value in entries.items():
        constraint = "positive" if key in ("Ixx", "Iyy", "Izz") else "any"
        reader.parameters.append(Parameter(f"{name}.{key}", "kg m^2", f"{name}: inertia {key}", constraint))
        reader.values[f"{name}.{key}"] = float(value)
        reader.sources[f"{name}.{key}"] = source
    return full


def _triangle(principal: np.ndarray) -> str | None:
    """Why principal moments of inertia are not those of a body (positive, each at most the sum of the others)."""
    a, b, c = (float(v) for v in principal)
    if min(a, b, c) <= 0:
        return f"principal moments {a:g}, {b:g}, {c:g} kg m^2 must be positive"
    for i, (x, y, z) in enumerate(((a, b, c), (b, c, a), (c, a, b))):
        if x > (y + z) * (1 + 1e-12):
            return (f"principal moments {a:g}, {b:g}, {c:g} kg m^2 violate the triangle inequality "
                    f"({'xyz'[i]}: {x:g} > {y:g} + {z:g})")
    return None


#: A link's rotation axis and its coordinate.
_LINK_AXES = {"x": "roll", "y": "pitch", "z": "yaw"}


def _link(reader: _Reader, table: Mapping[str, Any], where: tuple[str, ...], bodies: Mapping[str, Body]
          ) -> tuple[list[str], dict[str, Any]]:
    """A link's parent (a body, not a wheelset or link), pivot (a point of the parent) and axis: its one
    coordinate (the rotation about the axis) and the Body fields."""
    parent = table.get("parent")
    if not isinstance(parent, str) or parent not in bodies or bodies[parent].wheelset or bodies[parent].parent:
        names = [b.name for b in bodies.values() if not (b.wheelset or b.parent)]
        raise reader.fail(where, "parent", f"{parent!r} names no body a link can pivot on (bodies: {', '.join(names)})")
    pivot = table.get("pivot")
    points = bodies[parent].points
    if not isinstance(pivot, str) or pivot not in points:
        raise reader.fail(where, "pivot", f"{pivot!r} is no point of body '{parent}' (points: {', '.join(points)})")
    axis = table.get("axis")
    if axis not in _LINK_AXES:
        raise reader.fail(where, "axis", f"{axis!r} must be x, y or z (the link rotates about it through its pivot)")
    if "free" in table:
        raise reader.fail(where, "free", f"a link has one coordinate, its rotation about its axis ({axis}); no 'free'")
    return [_LINK_AXES[axis]], {"parent": parent, "pivot": pivot}


def _body(reader: _Reader, table: Mapping[str, Any], taken: set[str], wheelset: bool,
          links_to: Mapping[str, Body] | None = None) -> Body:
    kind = "wheelset" if wheelset else "link" if links_to is not None else "body"
    name = _name(reader, (kind,), table, taken)
    where = (kind, name)
    reader.parameter(table, where, "mass", f"{name}.mass", "kg", "positive", f"{name}: mass")
    full = _inertia(reader, table, where, name)
    cg = _vector(reader, table, where, "cg")
    extra: dict[str, Any] = {}
    if links_to is not None:
        free, link = _link(reader, table, where, links_to)
        extra.update(link)
    else:
        free = table.get("free", [])
    if not isinstance(free, list) or any(d not in DOFS for d in free) or len(set(free)) != len(free):
        raise reader.fail(where, "free", f"{free!r} must list distinct coordinates of {', '.join(DOFS)}")
    points: dict[str, tuple[float, float, float]] = {"cg": cg}
    raw_points = table.get("points", {})
    if not isinstance(raw_points, dict):
        raise reader.fail(where, "points", "must be a table of named points { value = [x, y, z], unit = \"m\" }")
    for key in raw_points:
        if key in points:
            raise reader.fail(where, key, f"duplicate point name '{key}'")
        points[key] = _vector(reader, raw_points, where, key)
        for axis, value in zip("xyz", points[key]):  # a parameter: --set car.d1l.y=1.65 moves the point
            par = f"{name}.{key}.{axis}"
            reader.parameters.append(Parameter(par, "m", f"{name}: point {key}, {axis} coordinate", "any"))
            reader.values[par] = value
            reader.sources[par] = str(raw_points[key].get("source", ""))
    role = table.get("role", "")
    if role not in ("", "car body", "frame") or (role and (wheelset or links_to is not None)):
        raise reader.fail(where, "role", f"{role!r} must be 'car body' or 'frame' (bodies only)")
    extra["role"] = role
    if wheelset:
        extra["radius"] = float(reader.value(table, where, "radius", "m"))
        extra["half_gauge"] = float(reader.value(table, where, "half_gauge", "m"))
        for key in ("radius", "half_gauge"):
            if not extra[key] > 0:
                raise reader.fail(where, key, f"{extra[key]:g} m must be positive")
        contact = table.get("contact")
        if contact is not None and not isinstance(contact, str):
            raise reader.fail(where, "contact", f"must name a contact source, got {contact!r}")
        extra["contact"] = contact
        if ("z" in free) != ("roll" in free):
            raise reader.fail(where, "free", f"a wheelset's 'z' and 'roll' are free together (on its wheels' normal "
                              f"contact) or held together, got {free!r}")
    return Body(name, cg, tuple(d for d in DOFS if d in free), points, full, wheelset, **extra)


def _group_values(reader: _Reader, table: Mapping[str, Any], where: tuple[str, ...], group: str, kind: str) -> str:
    """Read the values of one group (or ungrouped element) of ``kind`` as parameters ``group.key``; its damper law."""
    _, keys = _KINDS[kind]
    law = ""
    if kind == "series":
        law = "unloading" if "F0" in table else "linear"
        if "table" in table:
            law = "table"
        needed = {"linear": ("k", "c"), "unloading": ("k", "F0", "v0", "c2"), "table": ("k",)}[law]
        keys = tuple(k for k in keys if k[0] in needed)
    allowed = {k[0] for k in _KINDS[kind][1]} | {"kind", "name", "group", "a", "b", "direction", "table", "source"}
    for key in table:
        if key not in allowed:
            raise reader.fail(where, key, f"unknown key for a {kind} element (keys: {', '.join(sorted(allowed))})")
    for key, unit, constraint, default in keys:
        reader.parameter(table, where, key, f"{group}.{key}", unit, constraint, f"{group}: {kind} {key}",
                         default if kind != "series" or key == "k" else None)
    return law


def _table(reader: _Reader, table: Mapping[str, Any], where: tuple[str, ...], kind: str, law: str
           ) -> tuple[tuple[float, ...], tuple[float, ...]]:
    if kind not in ("spring-table", "damper-table") and law != "table":
        return (), ()
    raw = table.get("table")
    xunit = "m" if kind == "spring-table" else "m/s"
    if not isinstance(raw, dict):
        raise reader.fail(where, "table", f"missing: a characteristic {{ x = [...], force = [...], unit = \"{xunit}, N\" }}")
    if raw.get("unit") != f"{xunit}, N":
        raise reader.fail(where, "table", f"has unit {raw.get('unit')!r}, expected '{xunit}, N'")
    x, f = raw.get("x"), raw.get("force")
    if not (isinstance(x, list) and isinstance(f, list) and len(x) == len(f) >= 2):
        raise reader.fail(where, "table", "x and force must be lists of the same length (at least 2)")
    xs, fs = np.asarray(x, dtype=float), np.asarray(f, dtype=float)
    if np.any(np.diff(xs) <= 0):
        i = int(np.argmax(np.diff(xs) <= 0))
        raise reader.fail(where, "table", f"x must increase strictly: {xs[i]:g} then {xs[i + 1]:g} {xunit}")
    strict = law == "table"  # a damper in series must be invertible
    bad = np.diff(fs) <= 0 if strict else np.diff(fs) < 0
    if np.any(bad):
        i = int(np.argmax(bad))
        need = "increase strictly (a damper in series must be invertible)" if strict else "not decrease (a passive element)"
        raise reader.fail(where, "table", f"force must {need}: {fs[i]:g} then {fs[i + 1]:g} N at x = {xs[i]:g}, {xs[i + 1]:g}")
    return tuple(xs.tolist()), tuple(fs.tolist())


def _endpoint(reader: _Reader, where: tuple[str, ...], key: str, ref: Any, bodies: Mapping[str, Body]) -> str:
    if ref == TRACK:
        return ref
    body, _, point = str(ref).partition(".")
    if not isinstance(ref, str) or body not in bodies:
        raise reader.fail(where, key, f"{ref!r} names no body (bodies: {', '.join([TRACK, *bodies])})")
    if point and point not in bodies[body].points:
        raise reader.fail(where, key, f"body '{body}' has no point '{point}' (points: {', '.join(bodies[body].points)})")
    return ref


def _direction(reader: _Reader, table: Mapping[str, Any], where: tuple[str, ...]) -> tuple[float, float, float]:
    raw = table.get("direction", "x")
    axes = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}
    if isinstance(raw, str) and raw in axes:
        return axes[raw]
    v = np.asarray(raw, dtype=float) if isinstance(raw, list) and len(raw) == 3 else None
    if v is None or not np.linalg.norm(v) > 0:
        raise reader.fail(where, "direction", f"{raw!r} must be x, y, z or a nonzero vector [x, y, z]")
    v = v / np.linalg.norm(v)
    return (float(v[0]), float(v[1]), float(v[2]))


def _elements(reader: _Reader, doc: Mapping[str, Any], bodies: Mapping[str, Body], taken: set[str]) -> tuple[Element, ...]:
    groups = doc.get("groups", {})
    if not isinstance(groups, dict):
        raise reader.fail(("groups",), "groups", "must be a table of named groups")
    laws: dict[str, tuple[str, str, tuple]] = {}
    for gname, gtable in groups.items():
        where = (f"groups.{gname}",)
        if gname in taken or not _NAME.match(gname):
            raise reader.fail(where, gname, f"duplicate or invalid group name '{gname}'")
        taken.add(gname)
        kind = gtable.get("kind")
        if kind not in _KINDS:
            raise reader.fail(where, "kind", f"{kind!r} is not an element kind ({', '.join(_KINDS)})")
        law = _group_values(reader, gtable, where, gname, kind)
        laws[gname] = (kind, law, _table(reader, gtable, where, kind, law))
    out = []
    used: set[str] = set()
    for table in doc.get("element", []):
        name = _name(reader, ("element",), table, taken)
        where = ("element", name)
        group = table.get("group")
        if group is None:
            kind = table.get("kind")
            if kind not in _KINDS:
                raise reader.fail(where, "kind", f"{kind!r} is not an element kind ({', '.join(_KINDS)})")
            law = _group_values(reader, table, where, name, kind)
            laws[name] = (kind, law, _table(reader, table, where, kind, law))
            group = name
        elif group not in groups:
            raise reader.fail(where, "group", f"unknown group '{group}' (groups: {', '.join(groups) or 'none'})")
        kind, law, characteristic = laws[group]
        a = _endpoint(reader, where, "a", table.get("a"), bodies)
        b = _endpoint(reader, where, "b", table.get("b"), bodies)
        if a.partition(".")[0] == b.partition(".")[0]:
            raise reader.fail(where, "b", f"joins body '{a.partition('.')[0]}' to itself")
        used.update({a.partition(".")[0], b.partition(".")[0]})
        out.append(Element(name, kind, a, b, group, _direction(reader, table, where), characteristic, law))
    used.update(b.parent for b in bodies.values() if b.parent)  # a parent is connected to its links
    for body in bodies.values():
        if not body.wheelset and body.name not in used:
            raise reader.fail(("body", body.name), "name", f"body '{body.name}' is connected to nothing")
    return tuple(out)


def load_description(path: str | Path) -> Description:
    """Read and validate the vehicle description ``path`` (docs/vehicles.md)."""
    path = Path(path)
    text = read_text(path, "vehicle description")
    try:
        doc = tomllib.loads(text)
    except (tomllib.TOMLDecodeError, ValueError, RecursionError) as exc:
        raise InputError(f"cannot read vehicle description '{path}': {exc}") from None
    reader = _Reader(path, text)
    name = doc.get("name", path.stem)
    if not isinstance(name, str) or not _NAME.match(name):
        raise reader.fail((), "name", f"{name!r} is not a name")
    contact = doc.get("contact")
    if contact is not None and not isinstance(contact, str):
        raise reader.fail((), "contact", f"must name a contact source, got {contact!r}")
    taken: set[str] = set()
    bodies = [_body(reader, t, taken, False) for t in doc.get("body", [])]
    bodies += [_body(reader, t, taken, False, {b.name: b for b in bodies}) for t in doc.get("link", [])]
    bodies += [_body(reader, t, taken, True) for t in doc.get("wheelset", [])]
    if not any(b.wheelset for b in bodies):
        raise reader.fail((), "wheelset", "a vehicle needs at least one [[wheelset]]")
    cars = [b.name for b in bodies if b.role == "car body"]
    if len(cars) > 1:
        raise reader.fail(("body", cars[1]), "role", f"a second car body ('{cars[1]}' after '{cars[0]}')")
    wheel_rail = doc.get("wheel_rail", {})
    law = wheel_rail.get("law", "contact")
    if law not in ("contact", "linear"):
        raise reader.fail(("wheel_rail",), "law", f"{law!r} must be 'contact' (contact sources) or 'linear' (a cone)")
    if law == "contact" and contact is None and any(b.contact is None for b in bodies if b.wheelset):
        raise reader.fail((), "contact", "missing: the contact source of the wheelsets that name none")
    for key, unit, constraint, meaning in _WHEEL_RAIL if law == "contact" else _LINEAR:
        reader.parameter(wheel_rail, ("wheel_rail",), key, key, unit, constraint, meaning)
    gyroscopic = wheel_rail.get("gyroscopic", True)
    if not isinstance(gyroscopic, bool):
        raise reader.fail(("wheel_rail",), "gyroscopic", f"must be true or false, got {gyroscopic!r}")
    gravity = float(reader.value(doc, (), "gravity", "m/s^2", 9.81))
    track_model = _wheel_loads(reader, doc, wheel_rail, bodies, law)
    elements = _elements(reader, doc, {b.name: b for b in bodies}, taken)
    return Description(str(path), name, str(doc.get("description", "")), contact, tuple(bodies), elements,
                       tuple(reader.parameters), dict(reader.values), dict(reader.sources), gyroscopic, gravity, law,
                       track_model)


def _wheel_loads(reader: _Reader, doc: Mapping[str, Any], wheel_rail: Mapping[str, Any], bodies: list[Body],
                 law: str) -> str:
    """The normal contact of wheelsets with free z and roll (``[wheel_rail]`` E, nu, load_limit,
    static_approach) and the track under them (``track_model``, ``[track]``); returns the track model."""
    loaded = [b for b in bodies if b.wheelset and "z" in b.free]
    known = {k for k, *_ in _WHEEL_RAIL + _LINEAR + _NORMAL} | {"law", "gyroscopic"}
    for key in wheel_rail:
        if key not in known:
            raise reader.fail(("wheel_rail",), key, f"unknown key (one of {', '.join(sorted(known))})")
    track_model = doc.get("track_model", "rigid")
    if track_model not in ("rigid", "moving"):
        raise reader.fail((), "track_model", f"{track_model!r} must be 'rigid' or 'moving'")
    if track_model == "rigid" and "track" in doc:
        raise reader.fail(("track",), "track", "a [track] table needs track_model = 'moving' (at the top of the file)")
    if not loaded:
        if track_model == "moving":
            raise reader.fail((), "track_model", "'moving' needs wheelsets with free z and roll")
        return track_model
    if law != "contact":
        raise reader.fail(("wheelset", loaded[0].name), "free", "free z and roll need contact sources (law = 'contact')")
    for key, unit, constraint, meaning, default in _NORMAL:
        reader.parameter(wheel_rail, ("wheel_rail",), key, key, unit, constraint, meaning, default)
    if track_model == "moving":
        track = doc.get("track")
        if not isinstance(track, dict):
            raise reader.fail((), "track_model", "'moving' needs a [track] table (mr, ms, kpad, cpad, kbal, cbal)")
        for key, unit, constraint, meaning in _TRACK:
            reader.parameter(track, ("track",), key, f"track.{key}", unit, constraint, f"moving track: {meaning}")
    return track_model


# --- the model -----------------------------------------------------------------------------------


def acceleration_outputs(d: Description) -> list[dict]:
    """The acceleration outputs [m/s^2] the running-behaviour indices read (as car17's): of the body with
    role "car body" laterally (and vertically, if its z is free) at its centre and above each "frame"
    (``ay_body_centre``, ``ay_body_bogie<m>``, ``az_...``), of each frame laterally at its centre (``ay_frame<m>``)."""
    index = {b.name: i for i, b in enumerate(d.bodies)}
    frames = [b for b in d.bodies if b.role == "frame"]
    out = []
    for car in (b for b in d.bodies if b.role == "car body"):
        for q, axis in (("ay", 1), ("az", 2)):
            if q == "az" and "z" not in car.free:
                continue
            out.append({"name": f"{q}_body_centre_m/s^2", "body": index[car.name], "r": [0.0, 0.0, 0.0], "axis": axis})
            out += [{"name": f"{q}_body_bogie{m}_m/s^2", "body": index[car.name], "r": [f.cg[0] - car.cg[0], 0.0, 0.0],
                     "axis": axis} for m, f in enumerate(frames, 1)]
    out += [{"name": f"ay_frame{m}_m/s^2", "body": index[f.name], "r": [0.0, 0.0, 0.0], "axis": 1}
            for m, f in enumerate(frames, 1)]
    return out


def _point(d: Description, values: Mapping[str, float], body: str, point: str) -> list[float]:
    """The rest position [m] of ``body.point``: its parameters ``body.point.x`` ... (the centre of gravity: the file's)."""
    if point == "cg":
        return list(d.body(body).cg)
    return [values[f"{body}.{point}.{axis}"] for axis in "xyz"]


def bogie_mass(d: Description, values: Mapping[str, float]) -> float:
    """Mass of the first bogie [kg]: the first body with role "frame", its links and the wheelsets an element
    joins to them (EN 14363's m_b); NaN without a frame."""
    frame = next((b.name for b in d.bodies if b.role == "frame"), None)
    if frame is None:
        return math.nan
    bogie = {frame} | {b.name for b in d.bodies if b.parent == frame}
    for e in d.elements:
        ends = {e.a.partition(".")[0], e.b.partition(".")[0]}
        if ends & bogie:
            bogie |= {n for n in ends if n != TRACK and d.body(n).wheelset}
    return sum(values[f"{n}.mass"] for n in bogie)


def _kernel_bodies(d: Description, values: Mapping[str, float], hold_wheelsets: bool = False) -> list[dict]:
    """The bodies for the kernel; ``hold_wheelsets``: every wheelset's z and roll held (the static loads)."""
    index = {b.name: i for i, b in enumerate(d.bodies)}
    out = []
    wheelset = 0
    for b in d.bodies:
        v = {k: values.get(f"{b.name}.{k}", 0.0) for k in ("Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz")}
        inertia = [v["Ixx"], v["Ixy"], v["Ixz"], v["Ixy"], v["Iyy"], v["Iyz"], v["Ixz"], v["Iyz"], v["Izz"]]
        out.append({"name": b.name, "mass": values[f"{b.name}.mass"], "inertia": inertia, "cg": list(b.cg),
                    "free": [dof in b.free and not (hold_wheelsets and b.wheelset and dof in ("z", "roll"))
                             for dof in DOFS], "wheelset": wheelset if b.wheelset else -1})
        if b.parent:  # a link: its rotation about the axis of its one coordinate, through the pivot
            out[-1].update(parent=index[b.parent], pivot=_point(d, values, b.parent, b.pivot),
                           axis=DOFS.index(b.free[0]) - 3)
        wheelset += b.wheelset
    return out


def _kernel_elements(d: Description, values: Mapping[str, float]) -> list[dict]:
    index = {b.name: i for i, b in enumerate(d.bodies)}
    out = []
    for e in d.elements:
        ends = []
        for ref in (e.a, e.b):
            body, _, point = ref.partition(".")
            if body == TRACK:
                ends.append((-1, [0.0, 0.0, 0.0]))
            else:
                b = d.body(body)
                p = _point(d, values, body, point or "cg")
                ends.append((index[body], [p[i] - b.cg[i] for i in range(3)]))
        g = {k: values.get(f"{e.group}.{k}", 0.0) for k in ("kx", "ky", "kz", "cx", "cy", "cz", "k", "c")}
        code = _KINDS[e.kind][0]
        k = [g["kx"], g["ky"], g["kz"]] if e.kind == "spring-damper" else [g["k"], 0.0, 0.0]
        c = [g["cx"], g["cy"], g["cz"]] if e.kind == "spring-damper" else [g["c"], 0.0, 0.0]
        if e.law == "unloading":
            F0, v0, c2 = (values[f"{e.group}.{key}"] for key in ("F0", "v0", "c2"))
        else:  # a linear damper: F0 / v0 = c2 = c
            F0, v0, c2 = g["c"], 1.0, g["c"]
        out.append({"name": e.name, "kind": code, "body_a": ends[0][0], "body_b": ends[1][0], "ra": ends[0][1],
                    "rb": ends[1][1], "n": list(e.direction), "k": k, "c": c, "F0": F0, "v0": v0, "c2": c2,
                    "table_x": list(e.table[0]), "table_f": list(e.table[1])})
    return out


class VehiclePlugin(ModelPlugin):
    """A vehicle description as a model: everything it declares follows from the description."""

    def __init__(self, description: Description) -> None:
        d = self.vehicle = description
        self.uses_contact = d.law == "contact"
        self.name, self.description, self.parameters = d.name, d.description or f"vehicle description {d.path}", d.parameters
        self.states, self.default_parameter_set, self.default_contact = d.states(), d.name, d.contact
        self.coordinates = d.coordinates()
        self.bodies = {f"{_PREFIX[dof]}_{b.name}": f"{b.name} {_MOTION[dof]}" for b in d.bodies for dof in b.free}
        ys = tuple(f"y_{w.name}" for w in d.wheelsets if "y" in w.free)
        self.contact_coordinates, self.ramp_coordinate = ys, (ys[0] if ys else None)
        self.outputs = tuple(f"{q}{n}{s}_N" for n in range(1, len(d.wheelsets) + 1) for s in "LR" for q in ("Y", "Q", "Tg"))
        self.outputs += tuple(a["name"] for a in acceleration_outputs(d))
        self.outputs += tuple(f"d{n}{s}_m" for n, w in enumerate(d.wheelsets, 1) if w in d.loaded for s in "LR")

    @property
    def degrees_of_freedom(self) -> int:
        return len(self.coordinates or ())

    def parameter_dir(self) -> Path:
        return Path(self.vehicle.path).parent / self.name

    def parameter_sets(self) -> list[str]:
        return sorted({self.name, *super().parameter_sets()})

    def own_parameters(self) -> tuple[dict[str, float], dict[str, str], str]:
        """The description's values, their sources and its description: its default parameter set."""
        return dict(self.vehicle.values), dict(self.vehicle.sources), self.vehicle.description

    def build(self, values: Mapping[str, float], contact: Any = None) -> Any:
        """The kernel's ``Vehicle``: ``contact`` (a spec, table or source) for every wheelset, or, when it is the
        description's own (or None), each wheelset's own contact source."""
        from railhopf import _core
        from railhopf.contact.spec import contact_source

        d = self.vehicle
        if d.law == "linear":
            return self._linear(values)
        specs: list[Any] = []
        wheelsets = []
        for i, b in enumerate(d.bodies):
            if not b.wheelset:
                continue
            spec = (b.contact or d.contact) if contact is None or contact == d.contact else contact
            if not any(s is spec or s == spec for s in specs):
                specs.append(spec)
            wheelsets.append({"body": i, "source": next(j for j, s in enumerate(specs) if s is spec or s == spec)})
        sources = [contact_source(s, d.contact) for s in specs]
        wheel_rail: dict[str, Any] = {k: float(values[k]) for k in ("G", "mu", "creep", "spin")}
        wheel_rail["gyroscopic"] = d.gyroscopic
        elements = _kernel_elements(d, values)
        try:
            if d.loaded:  # the static wheel loads of the vehicle on its held wheelsets, then on its wheels
                held = _core.Vehicle(_kernel_bodies(d, values, True), wheelsets, elements, wheel_rail, sources)
                loads = static_equilibrium(held, d, values).wheel_loads_n
                for k, (w, b) in enumerate(zip(wheelsets, d.wheelsets)):
                    if b in d.loaded:
                        w.update(static_load=list(loads[k]), **{key: values[key] for key, *_ in _NORMAL})
                if d.track_model == "moving":
                    wheel_rail["track"] = {key: values[f"track.{key}"] for key, *_ in _TRACK}
            return _core.Vehicle(_kernel_bodies(d, values), wheelsets, elements, wheel_rail, sources,
                                 acceleration_outputs(d), bogie_mass(d, values))
        except _core.ModelDomainError as exc:
            raise InputError(f"{d.name}: {exc}") from None


    def _linear(self, values: Mapping[str, float]) -> Any:
        """The kernel's ``Vehicle`` on the linear wheelset law (radius and half gauge of each wheelset)."""
        from railhopf import _core

        d = self.vehicle
        law = {k: float(values[k]) for k in ("lam", "WA", "f11", "f12", "f22", "f33")}
        wheelsets = [{"body": i, "source": 0, "linear": True, "a": b.half_gauge, "r0": b.radius, **law}
                     for i, b in enumerate(d.bodies) if b.wheelset]
        wheel_rail = {"G": 1.0, "mu": 1.0, "creep": 0.0, "spin": 0.0, "gyroscopic": False}
        try:
            return _core.Vehicle(_kernel_bodies(d, values), wheelsets, _kernel_elements(d, values), wheel_rail, [],
                                 acceleration_outputs(d), bogie_mass(d, values))
        except _core.ModelDomainError as exc:
            raise InputError(f"{d.name}: {exc}") from None


@dataclass(frozen=True)
class StaticEquilibrium:
    """The vehicle at rest on the ideal track under gravity with its wheelsets held: the elements' linear
    stiffness ``K`` [N/m, N m/rad] on the suspended bodies' coordinates ``columns`` (6 per body, a link's
    rotation alone: :func:`suspended_coordinates`), their
    displacements ``u`` [m, rad] and element forces ``Q`` (6 per body), the weights ``gravity`` [N] (of the
    bodies some element holds), ``held`` which columns an element holds, and ``wheel_loads_n`` per wheelset
    (left, right) [N]: what the rails carry of its weight and of the elements' load."""

    K: np.ndarray
    columns: list[int]
    u: np.ndarray
    Q: np.ndarray
    gravity: np.ndarray
    held: np.ndarray
    wheel_loads_n: np.ndarray


def suspended_coordinates(b: Body) -> list[int]:
    """The kernel's coordinates (0-5: x y z roll pitch yaw) of a suspended body in the static equilibrium
    and the rest modes: all six, a link's rotation alone."""
    return [DOFS.index(b.free[0])] if b.parent else list(range(6))


def static_equilibrium(core: Any, d: Description, values: Mapping[str, float], step: float = 1e-6) -> StaticEquilibrium:
    """The static equilibrium of :class:`StaticEquilibrium` from the kernel's element forces (their
    stiffness by central differences of ``step`` [m, rad], refined on the forces themselves)."""
    n = len(d.bodies)
    columns = [6 * i + k for i, b in enumerate(d.bodies) if not b.wheelset for k in suspended_coordinates(b)]
    zero = np.zeros(6 * n)
    K_all = np.zeros((6 * n, len(columns)))
    for j, c in enumerate(columns):
        e = zero.copy()
        e[c] = step
        K_all[:, j] = -(core.element_forces(e, zero) - core.element_forces(-e, zero)) / (2 * step)
    K = K_all[columns]
    masses = [values[f"{b.name}.mass"] for b in d.bodies]
    gravity = np.asarray(core.gravity_forces(d.gravity))  # a link's weight on its rotation and its parent
    # Coordinates no element holds (a zero row of the stiffness) carry no static load: their weight is left out.
    held = np.abs(K).max(axis=1) > 0 if len(columns) else np.zeros(0, bool)
    for j in np.flatnonzero(~held):
        gravity[columns[j]] = 0.0
    u = np.zeros(6 * n)
    for _ in range(3):
        residual = core.element_forces(u, zero)[columns] + gravity[columns]
        u[columns] += np.linalg.lstsq(K, residual, rcond=1e-12)[0]
    Q = core.element_forces(u, zero)
    loads = []
    for i, b in enumerate(d.bodies):
        if b.wheelset:  # the rails hold the wheelset's weight and the elements' load; the roll moment splits it
            Rz = masses[i] * d.gravity - Q[6 * i + 2]
            Mx = Q[6 * i + 3]
            loads.append((0.5 * (Rz - Mx / b.half_gauge), 0.5 * (Rz + Mx / b.half_gauge)))
    return StaticEquilibrium(K, columns, u, Q, gravity, held, np.array(loads))


@functools.cache
def _plugin_at(path: str, mtime: float) -> VehiclePlugin:
    return VehiclePlugin(load_description(path))


def description_plugin(path: str | Path) -> VehiclePlugin:
    """The model of the vehicle description at ``path`` (read once per file version)."""
    p = Path(path).resolve()
    if not p.is_file():
        raise InputError(f"vehicle description '{path}' does not exist")
    return _plugin_at(str(p), p.stat().st_mtime)


def shipped_descriptions() -> list[Path]:
    """The vehicle descriptions shipped in ``data/vehicles``."""
    from railhopf._paths import data_dir

    return sorted((data_dir() / "vehicles").glob("*.toml"))
