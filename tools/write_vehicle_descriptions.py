"""Write the vehicle descriptions of the hand-written models (data/vehicles/cooperrider-description.toml,
srt6-description.toml, car17-vehicle1.toml, car17-vehicle2.toml, car50-vehicle1.toml, car50-vehicle2.toml) from their
parameter sets, each value citing the set's
source. Run from the repository root: ``python tools/write_vehicle_descriptions.py``. The
descriptions are data: this script only spares transcribing the same numbers twice by hand.
"""

from __future__ import annotations

import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _entry(value, unit: str, source: str = "") -> str:
    text = _num(value)
    src = f', source = "{source}"' if source else ""
    return f'{{ value = {text}, unit = "{unit}"{src} }}'


def _num(v) -> str:
    if isinstance(v, str):  # a choice by its name (creep = "she")
        return f'"{v}"'
    return repr(float(v)) if not isinstance(v, list) else "[" + ", ".join(_num(x) for x in v) + "]"


def _load(model: str, pset: str) -> tuple[dict, dict, dict]:
    doc = tomllib.loads((ROOT / "data" / "models" / model / f"{pset}.toml").read_text())
    p = doc["parameters"]
    return {k: e["value"] for k, e in p.items()}, {k: e.get("source", "") for k, e in p.items()}, doc


class Writer:
    def __init__(self) -> None:
        self.lines: list[str] = []

    def add(self, *lines: str) -> None:
        self.lines.extend(lines)

    def body(self, kind: str, name: str, mass, inertia, cg, free, points, src, extra=()) -> None:
        role = {"car": ['role = "car body"']}.get(name, ['role = "frame"'] if name.startswith("frame") else [])
        self.add("", f"[[{kind}]]", f'name = "{name}"', *role, f"mass = {_entry(mass[0], 'kg', mass[1])}",
                 f"inertia = {_entry(inertia[0], 'kg m^2', inertia[1])}", f"cg = {_entry(cg, 'm', src)}",
                 f"free = [{', '.join(repr(d).replace(chr(39), chr(34)) for d in free)}]", *extra)
        if points:
            self.add(f"[{kind}.points]")
            for key, p in points.items():
                self.add(f"{key} = {_entry(p, 'm')}")

    def element(self, name: str, group: str, a: str, b: str, direction: str | None = None) -> None:
        self.add("", "[[element]]", f'name = "{name}"', f'group = "{group}"', f'a = "{a}"', f'b = "{b}"')
        if direction:
            self.add(f'direction = "{direction}"')

    def group(self, name: str, kind: str, values: dict[str, tuple]) -> None:
        self.add("", f"[groups.{name}]", f'kind = "{kind}"')
        for key, (value, unit, source) in values.items():
            self.add(f"{key} = {_entry(value, unit, source)}")

    def wheel_rail(self, v: dict, s: dict, gyroscopic: bool) -> None:
        self.add("", "[wheel_rail]")
        for key, unit in (("G", "Pa"), ("mu", "1"), ("creep", "1"), ("spin", "1")):
            self.add(f"{key} = {_entry(v[key], unit, s[key])}")
        self.add(f"gyroscopic = {'true' if gyroscopic else 'false'}")


def cooperrider() -> str:
    v, s, doc = _load("cooperrider", "gao")
    r0, l, dw, ds = 0.4575, v["l"], v["dw"], v["ds"]
    zf = r0 + v["htw"]  # frame centre htw above the primary suspension, at axle height
    zs = zf - v["hts"]  # secondary suspension hts below the frame centre (hts < 0: above)
    geo = f"Gao, Li & True App. A: l, dw, ds, htw, hts; axle at r0 = {r0} m (the contact table's)"
    w = Writer()
    w.add("# The cooperrider bogie (Gao, Li & True, Appendix A) as a vehicle description: the same degrees of",
          "# freedom as the hand-written model (docs/models/cooperrider.md); written by",
          "# tools/write_vehicle_descriptions.py from data/models/cooperrider/gao.toml.",
          'name = "cooperrider-description"',
          'description = "Gao, Li & True two-axle bogie (cooperrider) as a vehicle description: frame y, roll, yaw; '
          'wheelsets y, yaw; car body moving along the track"',
          f'contact = "{doc["contact"]}"')
    w.wheel_rail(v, s, True)
    points = {"p1l": [l, dw, r0], "p1r": [l, -dw, r0], "p2l": [-l, dw, r0], "p2r": [-l, -dw, r0],
              "sl": [0.0, ds, zs], "sr": [0.0, -ds, zs]}
    w.body("body", "frame", (v["Mt"], s["Mt"]), ([v["Itx"], v["Itz"], v["Itz"]],
           "Gao, Li & True App. A: Itx, Itz; pitch inertia taken equal to Itz (pitch held, it does not enter)"),
           [0.0, 0.0, zf], ["y", "roll", "yaw"], points, geo)
    for n, x in ((1, l), (2, -l)):
        w.body("wheelset", f"w{n}", (v["Mw"], s["Mw"]), ([v["Iwz"], v["Iwy"], v["Iwz"]],
               "Gao, Li & True App. A: Iwy, Iwz; roll inertia taken equal to Iwz (roll held, it does not enter)"),
               [x, 0.0, r0], ["y", "yaw"], {"left": [x, dw, r0], "right": [x, -dw, r0]}, geo,
               (f"radius = {_entry(r0, 'm', 'the contact table S1002/60E1 at r0 = 0.4575 m')}",
                f"half_gauge = {_entry(0.75, 'm', 'nominal half distance of the contact points')}"))
    src = {k: s[k] for k in s}
    w.group("primary", "spring-damper", {"kx": (v["Kpx"], "N/m", src["Kpx"]), "ky": (v["Kpy"], "N/m", src["Kpy"]),
            "kz": (v["Kpz"], "N/m", src["Kpz"]), "cx": (v["Cpx"], "N s/m", src["Cpx"]),
            "cy": (v["Cpy"], "N s/m", src["Cpy"]), "cz": (v["Cpz"], "N s/m", src["Cpz"])})
    w.group("secondary", "spring-damper", {"kx": (v["Ksx"], "N/m", src["Ksx"]), "ky": (v["Ksy"], "N/m", src["Ksy"]),
            "kz": (v["Ksz"], "N/m", src["Ksz"]), "cx": (v["Csx"], "N s/m", src["Csx"]),
            "cy": (v["Csy"], "N s/m", src["Csy"]), "cz": (v["Csz"], "N s/m", src["Csz"])})
    for n in (1, 2):
        for side, lr in (("left", "l"), ("right", "r")):
            w.element(f"primary_{n}{lr}", "primary", f"w{n}.{side}", f"frame.p{n}{lr}")
    for lr in "lr":
        w.element(f"secondary_{lr}", "secondary", f"frame.s{lr}", "track")
    return "\n".join(w.lines) + "\n"


#: The car17 variant that no hand-written model expresses: anti-roll bars [N m/rad per bogie] and
#: the yaw dampers moved outwards [m].
ARB_STIFFNESS, YAW_DAMPER_SHIFT = 1.5e6, 0.3


def car17(pset: str, variant: bool = False) -> str:
    v, s, doc = _load("car17", pset)
    r0 = 0.43 if pset == "vehicle1" else 0.46
    lc, lb, dp, ds, dd = v["lc"], v["lb"], v["dp"], v["ds"], v["dd"] + (YAW_DAMPER_SHIFT if variant else 0.0)
    zb = r0 + v["hbp"]  # frame centre of gravity hbp above the axle
    zs = zb + v["hbs"]  # secondary suspension hbs above the frame's centre of gravity
    zc = zs + v["hcs"]  # car body's centre of gravity hcs above the secondary suspension
    geo = f"car17 parameter set {pset}: lc, lb, dp, ds, dd, hcs, hbs, hbp; axle at r0 = {r0} m (the contact table's)"
    w = Writer()
    if variant:
        w.add(f"# car17 {pset} with an anti-roll bar per bogie ({ARB_STIFFNESS:g} N m/rad, assumed) and its yaw dampers",
              f"# moved {YAW_DAMPER_SHIFT} m outwards (half span {dd:g} m): a vehicle no hand-written model expresses",
              "# (docs/vehicles.md); written by tools/write_vehicle_descriptions.py.",
              f'name = "car17-{pset}-arb"',
              f'description = "car17 {pset} with anti-roll bars and the yaw dampers {YAW_DAMPER_SHIFT} m further '
              'out (a vehicle description)"')
    else:
        w.add(f"# car17 {pset} as a vehicle description: the same 17 degrees of freedom as the hand-written car17",
              "# (docs/models/car17.md); written by tools/write_vehicle_descriptions.py from",
              f"# data/models/car17/{pset}.toml.",
              f'name = "car17-{pset}"',
              f'description = "car17 {pset} as a vehicle description: car body and two frames in y, roll, yaw, four '
              f'wheelsets in y, yaw, unloading yaw dampers in series with a stiffness"')
    w.add(f'contact = "{doc["contact"]}"')
    w.wheel_rail(v, s, False)
    car_points = {}
    for m, x in ((1, lc), (2, -lc)):
        car_points |= {f"s{m}l": [x, ds, zs], f"s{m}r": [x, -ds, zs], f"d{m}l": [x, dd, zs], f"d{m}r": [x, -dd, zs]}
    w.body("body", "car", (v["Mc"], s["Mc"]), ([v["Icx"], v["Icy"], v["Icz"]], s["Icx"]), [0.0, 0.0, zc],
           ["y", "roll", "yaw"], car_points, geo)
    for m, x in ((1, lc), (2, -lc)):
        pts = {f"s{lr}": [x, sy, zs] for lr, sy in (("l", ds), ("r", -ds))}
        pts |= {f"d{lr}": [x, sy, zs] for lr, sy in (("l", dd), ("r", -dd))}
        for k, t in ((2 * m - 1, 1.0), (2 * m, -1.0)):
            pts |= {f"p{k}l": [x + t * lb, dp, r0], f"p{k}r": [x + t * lb, -dp, r0]}
        w.body("body", f"frame{m}", (v["Mb"], s["Mb"]), ([v["Ibx"], v["Iby"], v["Ibz"]], s["Ibx"]), [x, 0.0, zb],
               ["y", "roll", "yaw"], pts, geo)
    for n, x in ((1, lc + lb), (2, lc - lb), (3, -lc + lb), (4, -lc - lb)):
        w.body("wheelset", f"w{n}", (v["Mw"], s["Mw"]), ([v["Iwz"], v["Iwy"], v["Iwz"]],
               s["Iwz"] + "; roll inertia taken equal to Iwz (roll held, it does not enter)"),
               [x, 0.0, r0], ["y", "yaw"], {"left": [x, dp, r0], "right": [x, -dp, r0]}, geo,
               (f"radius = {_entry(r0, 'm', 'the contact table ' + doc['contact'])}",
                f"half_gauge = {_entry(0.75, 'm', 'nominal half distance of the contact points')}"))
    w.group("primary", "spring-damper", {"kx": (v["Kpx"], "N/m", s["Kpx"]), "ky": (v["Kpy"], "N/m", s["Kpy"]),
            "kz": (v["Kpz"], "N/m", s["Kpz"]), "cx": (v["Cpx"], "N s/m", s["Cpx"]),
            "cy": (v["Cpy"], "N s/m", s["Cpy"]), "cz": (v["Cpz"], "N s/m", s["Cpz"])})
    w.group("secondary", "spring-damper", {"kx": (v["Ksx"], "N/m", s["Ksx"]), "ky": (v["Ksy"], "N/m", s["Ksy"]),
            "kz": (v["Ksz"], "N/m", s["Ksz"]), "cy": (v["Csy"], "N s/m", s["Csy"]),
            "cz": (v["Csz"], "N s/m", s["Csz"])})
    w.group("yaw_damper", "series", {"k": (v["kd"], "N/m", s["kd"]), "F0": (v["F0"], "N", s["F0"]),
            "v0": (v["c0"], "m/s", s["c0"]), "c2": (v["c2"], "N s/m", s["c2"])})
    if variant:
        w.group("anti_roll_bar", "anti-roll-bar", {"k": (ARB_STIFFNESS, "N m/rad", "assumed: an anti-roll bar of a "
                                                         "high-speed car, torsion stiffness per bogie")})
    for n in (1, 2, 3, 4):
        m = (n + 1) // 2
        for side, lr in (("left", "l"), ("right", "r")):
            w.element(f"primary_{n}{lr}", "primary", f"w{n}.{side}", f"frame{m}.p{n}{lr}")
    for m in (1, 2):
        for lr in "lr":
            w.element(f"secondary_{m}{lr}", "secondary", f"car.s{m}{lr}", f"frame{m}.s{lr}")
        for lr in "rl":
            w.element(f"yaw_damper_{m}{lr}", "yaw_damper", f"car.d{m}{lr}", f"frame{m}.d{lr}", "x")
        if variant:
            w.element(f"anti_roll_bar_{m}", "anti_roll_bar", "car", f"frame{m}")
    return "\n".join(w.lines) + "\n"

#: car50's rotary arms (seed 004 gives their mass and inertia, not their geometry): the arm's length from its
#: pivot on the frame to the axle box [m], and the radial stiffness of the axle-box node joining the arm to the
#: axle [N/m]; both assumed, labelled so in the descriptions.
ARM_LENGTH, NODE_STIFFNESS = 0.5, 5.0e7
ARM = {"vehicle1": (48.2, [0.7, 2.8, 2.6]), "vehicle2": (66.7, [0.3, 2.0, 2.0])}  # M_zb [kg], I_zb [kg m^2]


def car50(pset: str) -> str:
    """The car17 paper's 50-DOF vehicle: car17's bodies, geometry and suspension, the car body and frames in six
    coordinates, the wheelsets in y, z, roll and yaw on Hertz normal contact, eight rotary arms pivoting on the frames."""
    v, s, doc = _load("car17", pset)
    r0 = 0.43 if pset == "vehicle1" else 0.46
    vehicle = "VEHICLE 1" if pset == "vehicle1" else "VEHICLE 2"
    lc, lb, dp, ds, dd = v["lc"], v["lb"], v["dp"], v["ds"], v["dd"]
    zb = r0 + v["hbp"]
    zs = zb + v["hbs"]
    zc = zs + v["hcs"]
    geo = f"car17 parameter set {pset}: lc, lb, dp, ds, dd, hcs, hbs, hbp; axle at r0 = {r0} m (the contact table's)"
    table2 = f"car17 paper, Table 2 ({vehicle})"
    arm_geo = (f"assumed: the arm {ARM_LENGTH} m long from its pivot on the frame (inboard, at axle height) to its "
               "axle box, its centre of gravity at the axle box; the car17 paper gives no arm geometry")
    w = Writer()
    w.add(f"# car50 {pset}: the car17 paper's 50-DOF SIMPACK vehicle ({vehicle}) as a vehicle description: car body,",
          "# two frames, four wheelsets, eight rotary arms (docs/models/car50.md); car17's masses, geometry and",
          "# suspension; written by tools/write_vehicle_descriptions.py.",
          f'name = "car50-{pset}"',
          f'description = "car50 {pset}: the car17 paper\'s 50-DOF vehicle ({vehicle}), car body and frames in six '
          'coordinates, eight axle-box rotary arms in pitch, four wheelsets in y, z, roll and yaw on Hertz normal contact"')
    w.add(f'contact = "{doc["contact"]}"')
    w.wheel_rail(v, s, False)
    w.add(f"E = {_entry(2.1e11, 'Pa', 'steel (as the wheelset-vertical set jenkins1974)')}",
          f"nu = {_entry(0.27, '1', 'steel, consistent with G = 82.677 GPa of the contact tables')}",
          f"load_limit = {_entry(10.0, '1', 'assumed: far above the largest dynamic wheel load (EN 14363, 170 kN: 2.8 static loads)')}")
    six = ["x", "y", "z", "roll", "pitch", "yaw"]
    car_points = {}
    for m, x in ((1, lc), (2, -lc)):
        car_points |= {f"s{m}l": [x, ds, zs], f"s{m}r": [x, -ds, zs], f"d{m}l": [x, dd, zs], f"d{m}r": [x, -dd, zs]}
    w.body("body", "car", (v["Mc"], s["Mc"]), ([v["Icx"], v["Icy"], v["Icz"]], s["Icx"]), [0.0, 0.0, zc],
           six, car_points, geo)
    axles = ((1, lc + lb, 1.0), (2, lc - lb, -1.0), (3, -lc + lb, 1.0), (4, -lc - lb, -1.0))
    for m, x in ((1, lc), (2, -lc)):
        pts = {f"s{lr}": [x, sy, zs] for lr, sy in (("l", ds), ("r", -ds))}
        pts |= {f"d{lr}": [x, sy, zs] for lr, sy in (("l", dd), ("r", -dd))}
        for n, xa, t in axles[2 * m - 2:2 * m]:
            for lr, y in (("l", dp), ("r", -dp)):
                pts |= {f"p{n}{lr}": [xa, y, r0], f"a{n}{lr}": [xa - t * ARM_LENGTH, y, r0]}
        w.body("body", f"frame{m}", (v["Mb"], s["Mb"]), ([v["Ibx"], v["Iby"], v["Ibz"]], s["Ibx"]), [x, 0.0, zb],
               six, pts, geo)
    mass, inertia = ARM[pset]
    for n, xa, _ in axles:
        m = (n + 1) // 2
        for lr, y in (("l", dp), ("r", -dp)):
            w.add("", "[[link]]", f'name = "arm{n}{lr}"', f'parent = "frame{m}"', f'pivot = "a{n}{lr}"', 'axis = "y"',
                  f"mass = {_entry(mass, 'kg', table2 + ': M_zb, rotary arm with its axle box')}",
                  f"inertia = {_entry(inertia, 'kg m^2', table2 + ': I_zbx, I_zby, I_zbz')}",
                  f"cg = {_entry([xa, y, r0], 'm', arm_geo)}", "[link.points]", f"box = {_entry([xa, y, r0], 'm')}")
    for n, xa, _ in axles:
        w.body("wheelset", f"w{n}", (v["Mw"], s["Mw"]), ([v["Iwz"], v["Iwy"], v["Iwz"]],
               s["Iwz"] + "; roll inertia I_wx = I_wz, as Table 2 gives them"),
               [xa, 0.0, r0], ["y", "z", "roll", "yaw"], {"left": [xa, dp, r0], "right": [xa, -dp, r0]}, geo,
               (f"radius = {_entry(r0, 'm', 'the contact table ' + doc['contact'])}",
                f"half_gauge = {_entry(0.75, 'm', 'nominal half distance of the contact points')}"))
    w.group("axle_box", "spring-damper", {"kx": (v["Kpx"], "N/m", s["Kpx"] + " (car17's primary kx, at the node)"),
            "ky": (v["Kpy"], "N/m", s["Kpy"] + " (car17's primary ky, at the node)"),
            "kz": (NODE_STIFFNESS, "N/m", "assumed: radial stiffness of a rotary arm's axle-box node")})
    w.group("primary", "spring-damper", {"kz": (v["Kpz"], "N/m", s["Kpz"]), "cz": (v["Cpz"], "N s/m", s["Cpz"])})
    w.group("secondary", "spring-damper", {"kx": (v["Ksx"], "N/m", s["Ksx"]), "ky": (v["Ksy"], "N/m", s["Ksy"]),
            "kz": (v["Ksz"], "N/m", s["Ksz"]), "cy": (v["Csy"], "N s/m", s["Csy"]),
            "cz": (v["Csz"], "N s/m", s["Csz"])})
    w.group("yaw_damper", "series", {"k": (v["kd"], "N/m", s["kd"]), "F0": (v["F0"], "N", s["F0"]),
            "v0": (v["c0"], "m/s", s["c0"]), "c2": (v["c2"], "N s/m", s["c2"])})
    for n in (1, 2, 3, 4):
        m = (n + 1) // 2
        for side, lr in (("left", "l"), ("right", "r")):
            w.element(f"axle_box_{n}{lr}", "axle_box", f"w{n}.{side}", f"arm{n}{lr}.box")
            w.element(f"primary_{n}{lr}", "primary", f"arm{n}{lr}.box", f"frame{m}.p{n}{lr}")
    for m in (1, 2):
        for lr in "lr":
            w.element(f"secondary_{m}{lr}", "secondary", f"car.s{m}{lr}", f"frame{m}.s{lr}")
        for lr in "rl":
            w.element(f"yaw_damper_{m}{lr}", "yaw_damper", f"car.d{m}{lr}", f"frame{m}.d{lr}", "x")
    return "\n".join(w.lines) + "\n"


def srt6() -> str:
    v, s, doc = _load("srt6", "srt")
    r0, l1, l2 = v["r0"], v["l1"], v["l2"]
    geo = "Talingthaisong et al. 2023 Table 2 (SRT): l1, l2, b1-b4"
    w = Writer()
    w.add("# The srt6 bogie (Talingthaisong et al. 2023, SRT column) as a vehicle description: the same six",
          "# degrees of freedom as the hand-written model (docs/models/srt6.md), the linear wheelset law on a",
          "# cone, flange stops as spring characteristics; written by tools/write_vehicle_descriptions.py from",
          "# data/models/srt6/srt.toml.",
          'name = "srt6-description"',
          'description = "Talingthaisong et al. (2023) SRT bogie (srt6) as a vehicle description: frame and '
          'wheelsets in y, yaw, linear creep on a cone, flange stops, car body fixed"',
          "", "[wheel_rail]", 'law = "linear"')
    for key, unit in (("lam", "1"), ("WA", "N"), ("f11", "N"), ("f12", "N m"), ("f22", "N m^2"), ("f33", "N")):
        w.add(f"{key} = {_entry(v[key], unit, s[key])}")
    pts = {"ts_l": [0.0, v["b3"], r0], "ts_r": [0.0, -v["b3"], r0], "td_l": [0.0, v["b4"], r0],
           "td_r": [0.0, -v["b4"], r0]}
    for n, t in ((1, 1.0), (2, -1.0)):
        pts |= {f"ks{n}l": [t * l1, v["b1"], r0], f"ks{n}r": [t * l1, -v["b1"], r0],
                f"kd{n}l": [t * l2, v["b2"], r0], f"kd{n}r": [t * l2, -v["b2"], r0]}
    w.body("body", "frame", (v["mt"], s["mt"]), ([v["Itz"], v["Itz"], v["Itz"]],
           s["Itz"] + "; roll and pitch inertias taken equal to it (held, they do not enter)"),
           [0.0, 0.0, r0], ["y", "yaw"], pts, geo)
    for n, t in ((1, 1.0), (2, -1.0)):
        x = t * l1
        w.body("wheelset", f"w{n}", (v["mw"], s["mw"]), ([v["Iwz"], v["Iwz"], v["Iwz"]],
               s["Iwz"] + "; roll and pitch inertias taken equal to it (held, they do not enter)"),
               [x, 0.0, r0], ["y", "yaw"],
               {"ks_l": [x, v["b1"], r0], "ks_r": [x, -v["b1"], r0], "kd_l": [x, v["b2"], r0],
                "kd_r": [x, -v["b2"], r0]}, geo,
               (f"radius = {_entry(r0, 'm', s['r0'])}", f"half_gauge = {_entry(v['a'], 'm', s['a'])}"))
    w.group("primary_spring", "spring-damper", {"kx": (v["Kwx"], "N/m", s["Kwx"]), "ky": (v["Kwy"], "N/m", s["Kwy"])})
    w.group("primary_damper", "spring-damper", {"cx": (v["Cwx"], "N s/m", s["Cwx"]),
            "cy": (v["Cwy"], "N s/m", s["Cwy"])})
    w.group("secondary_spring", "spring-damper", {"kx": (v["Ktx"], "N/m", s["Ktx"]), "ky": (v["Kty"], "N/m", s["Kty"])})
    w.group("secondary_damper", "spring-damper", {"cx": (v["Ctx"], "N s/m", s["Ctx"]),
            "cy": (v["Cty"], "N s/m", s["Cty"])})
    d, k, e = v["delta"], v["Kr"], 0.1
    w.add("", "[groups.flange]", 'kind = "spring-table"',
          f"# dead band of the flange clearance delta = {d} m, then the lateral rail stiffness Kr = {k:g} N/m "
          "(Talingthaisong et al. 2023 eq. 12, Table 2)",
          f'table = {{ x = [{_num(-d - e)}, {_num(-d)}, {_num(d)}, {_num(d + e)}], '
          f'force = [{_num(-k * e)}, 0.0, 0.0, {_num(k * e)}], unit = "m, N" }}')
    for n in (1, 2):
        for lr in "lr":
            w.element(f"primary_spring_{n}{lr}", "primary_spring", f"w{n}.ks_{lr}", f"frame.ks{n}{lr}")
            w.element(f"primary_damper_{n}{lr}", "primary_damper", f"w{n}.kd_{lr}", f"frame.kd{n}{lr}")
    for lr in "lr":
        w.element(f"secondary_spring_{lr}", "secondary_spring", f"frame.ts_{lr}", "track")
        w.element(f"secondary_damper_{lr}", "secondary_damper", f"frame.td_{lr}", "track")
    for n in (1, 2):
        w.element(f"flange_{n}", "flange", f"w{n}.cg", "track", "y")
    return "\n".join(w.lines) + "\n"


#: DYTSI's Cooperrider car: (value, "XML:line") of input/InputFiles/inputBifurcation-Cooperrider-straight.xml
#: @d66cf61a3a6a7669d82542f96c8d3e2a3889e3cb, the <CooperriderOrthogonalModel> block.
DYTSI_XML = {"r0": (0.425, 22), "h1": (0.0762, 23), "h2": (1.5584, 24), "a": (0.75, 25), "l1": (0.30, 26),
             "l2": (0.30, 27), "l3": (0.30, 28), "v1": (0.6488, 29), "v2": (0.30, 30), "v4": (0.3096, 32),
             "u1": (7.5, 33), "u2": (1.074, 34), "x1": (0.349, 35), "s1": (0.62, 36), "s2": (0.6584, 37),
             "s3": (0.68, 38), "s4": (0.759, 39), "k1": (1823000.0, 40), "k2": (3646000.0, 41),
             "k3": (3646000.0, 42), "k4": (182300.0, 43), "k5": (333300.0, 44), "k6": (903350.0, 45),
             "D1": (20000.0, 46), "D2": (29200.0, 47), "D3": (0.0, 48), "D4": (0.0, 49), "D5": (0.0, 50),
             "D6": (166669.0, 51)}


def dytsi(vertical: bool = False) -> str:
    """DYTSI's Cooperrider car with DYTSI's own degrees of freedom (bodies in y, z, roll, pitch, yaw;
    wheelsets in y and yaw, their z and roll held, or with ``vertical`` free on DYTSI's normal contact
    N0 (1 + dq / q0)^(3/2); free spin), its yaw spring in parallel with its damper, gravity; every value
    and point cites DYTSI's file and line."""
    x = {k: v for k, (v, _) in DYTSI_XML.items()}

    def xml(*keys: str) -> str:
        return "DYTSI XML:" + ",".join(str(DYTSI_XML[k][1]) for k in keys) + f" @d66cf61 ({', '.join(keys)})"

    r0, u1, u2, a = x["r0"], x["u1"], x["u2"], x["a"]
    zb, zc = r0 + x["h1"], r0 + x["h1"] + x["h2"]  # frame and car body centres (CPP:338-339, CPP:323)
    free = ["y", "z", "roll", "pitch", "yaw"]
    w = Writer()
    held = ("# rotation (spin = 2). DYTSI's wheelsets also move in z and roll on an elastic normal contact:",
            "# they are held here (dytsi-cooperrider-vertical.toml frees them). The yaw spring k6 acts in parallel",
            "# with the yaw damper")
    loaded = ("# rotation (spin = 2), and in z and roll on DYTSI's elastic normal contact N = N0 (1 + dq / q0)^(3/2)",
              "# (src/GeneralModel/WheelSetComponent.cpp:1077 @8c3d600), q0 the static penetration of DYTSI's RSGEO",
              "# table at y = 0. The yaw spring k6 acts in parallel with the yaw damper")
    w.add("# The Cooperrider full car of DYTSI (D. Bigoni, DTU; github.com/daniele-bigoni/dytsi) with DYTSI's own",
          "# degrees of freedom: car body and frames in y, z, roll, pitch, yaw; wheelsets in y and yaw and their",
          *(loaded if vertical else held)[:-1], (loaded if vertical else held)[-1] +
          " D6 (CPP:449-462: two links between the same points). Every value cites DYTSI's file and line:",
          "#   XML = input/InputFiles/inputBifurcation-Cooperrider-straight.xml @d66cf61a3a6a7669d82542f96c8d3e2a3889e3cb",
          "#   CPP = src/Models/CooperriderOrthogonalModel.cpp @303a11153a456b41fee68b4b58246c3b14685af6",
          "# Points: DYTSI gives each connection point relative to the centre of its body; here they are",
          f"# absolute, the axles at r0 = {r0} m, the frames' centres r0 + h1, the car body's r0 + h1 + h2 (CPP:323, 338-339).",
          "# Written by tools/write_vehicle_descriptions.py.",
          f'name = "dytsi-cooperrider{"-vertical" if vertical else ""}"',
          'description = "DYTSI\'s Cooperrider car (Bigoni, DTU) with its own degrees of freedom: bodies in y, z, roll, '
          'pitch, yaw; wheelsets in y, ' + ('z, roll, yaw and spin on its normal contact N0 (1 + dq/q0)^(3/2)"' if vertical
                                           else 'yaw and spin (z and roll held)"'),
          'contact = "S1002_UIC60_1in40_rsgeo_dytsi_r0425.dat"',
          'gravity = { value = 9.81, unit = "m/s^2", source = "DYTSI CPP:45 @303a111 (g)" }',
          "", "[wheel_rail]",
          f'G = {_entry(2.1e11 / (2 * (1 - 0.27)), "Pa", "DYTSI CPP:631 @303a111: G = 2.1e11 / (2 (1 - 0.27))")}',
          f'mu = {_entry(0.15, "1", "DYTSI CPP:630 @303a111")}',
          f'creep = {_entry("she", "1", "DYTSI src/GeneralModel/WheelSetComponent.cpp @303a111 (SHE: Shen-Hedrick-Elkins)")}',
          f'spin = {_entry(2, "1", "DYTSI: the wheelsets rotate freely (their pitch degree of freedom)")}',
          "gyroscopic = true")
    if vertical:
        w.add(f'E = {_entry(2.1e11, "Pa", "DYTSI CPP:631 @303a111 (E of G = E / (2 (1 - nu)))")}',
              f'nu = {_entry(0.27, "1", "DYTSI CPP:631 @303a111")}',
              f'load_limit = {_entry(10.0, "1", "assumed: DYTSI has no limit; beyond 10 static loads the contact yields")}',
              "static_approach = " + _entry(7.01077e-05, "m", "DYTSI input/RSGEO/1o40/RSGEO.dat @d66cf61, column "
                                            "Penetration (RSG_qN of WheelSetComponent.cpp:1076) at y = 0 (railhopf "
                                            "data/contact/S1002_UIC60_1in40_rsgeo_dytsi_r0425.dat)"))
    lat, lat_f = a + x["l1"] + x["l2"] + x["l3"], a + x["l1"] + x["l2"]
    yaw_y = a + x["l1"] + x["l2"] + x["l3"] / 2
    car, frames = {}, {1: {}, 2: {}}
    for m, sg in ((1, 1.0), (2, -1.0)):
        X = sg * u1
        for lr, sy in (("l", 1.0), ("r", -1.0)):
            car |= {f"lat{m}{lr}": [X, sy * lat, zc - (x["h2"] - x["s2"])],  # CPP:367-369, 499-501
                    f"vert{m}{lr}": [X, sy * x["s3"], zc - x["v4"]],  # CPP:407-409, 539-541
                    f"yaw{m}{lr}": [sg * (u1 + x["s4"]), sy * yaw_y, zc - x["h2"]]}  # CPP:449-451, 581-583
            frames[m] |= {f"lat{lr}": [X, sy * lat_f, zb + x["s2"]],  # CPP:371-373
                          f"vert{lr}": [X, sy * x["s3"], zb + x["v1"] + x["v2"]],  # CPP:411-413
                          f"yaw{lr}": [X, sy * yaw_y, zb]}  # CPP:453-455
            for k, t in ((2 * m - 1, 1.0), (2 * m, -1.0)):
                frames[m] |= {f"plat{k}{lr}": [X + t * u2, sy * (a + x["l1"]), zb - x["h1"]],  # CPP:710-712
                              f"pvert{k}{lr}": [X + t * u2, sy * x["s1"], zb + x["v1"]],  # CPP:746-748
                              f"plong{k}{lr}": [X + t * x["x1"], sy * x["s1"], zb - x["h1"]]}  # CPP:786-788
    geo = xml("r0", "h1", "h2", "a", "l1", "l2", "l3", "v1", "v2", "v4", "u1", "u2", "x1", "s1", "s2", "s3", "s4")
    w.body("body", "car", (44388.0, "DYTSI CPP:318 @303a111"),
           ([2.80e5, 5.0e5, 5.0e5], "DYTSI CPP:319-321 @303a111 (Ix, Iy, Iz)"), [0.0, 0.0, zc], free, car,
           geo + "; CPP:323 (centre at r0 + h1 + h2)")
    for m, sg in ((1, 1.0), (2, -1.0)):
        w.body("body", f"frame{m}", (2918.9, "DYTSI CPP:333 @303a111"),
               ([6780.0, 6780.0, 6780.0], "DYTSI CPP:334-336 @303a111 (Ix, Iy, Iz)"), [sg * u1, 0.0, zb], free,
               frames[m], geo + "; CPP:338-339 (centres at +-u1, r0 + h1)")
    for n, xw in ((1, u1 + u2), (2, u1 - u2), (3, -u1 + u2), (4, -u1 - u2)):
        pts = {f"lat{lr}": [xw, sy * a, r0] for lr, sy in (("l", 1.0), ("r", -1.0))}  # CPP:714
        pts |= {f"s1{lr}": [xw, sy * x["s1"], r0] for lr, sy in (("l", 1.0), ("r", -1.0))}  # CPP:750, 789
        w.body("wheelset", f"w{n}", (1022.0, "DYTSI CPP:625 @303a111"),
               ([678.0, 80.0, 678.0], "DYTSI CPP:626-628 @303a111 (Ix, Iy, Iz)"), [xw, 0.0, r0],
               ["y", "z", "roll", "yaw"] if vertical else ["y", "yaw"], pts,
               xml("u1", "u2", "r0") + "; CPP:647 (wheelsets at +-u2 from the frame centre)",
               (f"radius = {_entry(r0, 'm', xml('r0'))}", f"half_gauge = {_entry(a, 'm', xml('a'))}"))
    w.group("primary_lateral", "spring-damper", {"ky": (x["k1"], "N/m", xml("k1") + ", CPP:715"),
                                                 "cy": (x["D5"], "N s/m", xml("D5") + ", CPP:719")})
    w.group("primary_vertical", "spring-damper", {"kz": (x["k3"], "N/m", xml("k3") + ", CPP:751"),
                                                  "cz": (x["D4"], "N s/m", xml("D4") + ", CPP:757")})
    w.group("primary_longitudinal", "spring-damper", {"kx": (x["k2"], "N/m", xml("k2") + ", CPP:791"),
                                                      "cx": (x["D3"], "N s/m", xml("D3") + ", CPP:795")})
    w.group("secondary_lateral", "spring-damper", {"ky": (x["k4"], "N/m", xml("k4") + ", CPP:374"),
                                                   "cy": (x["D2"], "N s/m", xml("D2") + ", CPP:375")})
    w.group("secondary_vertical", "spring-damper", {"kz": (x["k5"], "N/m", xml("k5") + ", CPP:414"),
                                                    "cz": (x["D1"], "N s/m", xml("D1") + ", CPP:415")})
    w.group("yaw_damper", "spring-damper", {"kx": (x["k6"], "N/m", xml("k6") + ", CPP:460: the yaw spring"),
                                            "cx": (x["D6"], "N s/m", xml("D6") + ", CPP:456: in parallel with k6")})
    for n in (1, 2, 3, 4):
        m = (n + 1) // 2
        for lr in "lr":
            w.element(f"primary_lateral_{n}{lr}", "primary_lateral", f"w{n}.lat{lr}", f"frame{m}.plat{n}{lr}")
            w.element(f"primary_vertical_{n}{lr}", "primary_vertical", f"w{n}.s1{lr}", f"frame{m}.pvert{n}{lr}")
            w.element(f"primary_longitudinal_{n}{lr}", "primary_longitudinal", f"w{n}.s1{lr}",
                      f"frame{m}.plong{n}{lr}")
    for m in (1, 2):
        for lr in "lr":
            w.element(f"secondary_lateral_{m}{lr}", "secondary_lateral", f"car.lat{m}{lr}", f"frame{m}.lat{lr}")
            w.element(f"secondary_vertical_{m}{lr}", "secondary_vertical", f"car.vert{m}{lr}", f"frame{m}.vert{lr}")
            w.element(f"yaw_damper_{m}{lr}", "yaw_damper", f"car.yaw{m}{lr}", f"frame{m}.yaw{lr}")
    return "\n".join(w.lines) + "\n"


def main() -> int:
    out = ROOT / "data" / "vehicles"
    out.mkdir(exist_ok=True)
    (out / "cooperrider-description.toml").write_text(cooperrider())
    (out / "srt6-description.toml").write_text(srt6())
    for pset in ("vehicle1", "vehicle2"):
        (out / f"car17-{pset}.toml").write_text(car17(pset))
    (out / "car17-vehicle1-arb.toml").write_text(car17("vehicle1", variant=True))
    (out / "dytsi-cooperrider.toml").write_text(dytsi())
    (out / "dytsi-cooperrider-vertical.toml").write_text(dytsi(vertical=True))
    for pset in ("vehicle1", "vehicle2"):
        (out / f"car50-{pset}.toml").write_text(car50(pset))
    return 0


if __name__ == "__main__":
    sys.exit(main())
