"""Creep-law benchmark: the cost of one wheelset-force evaluation (railhopf/wheelset.hpp: contact
lookup, creepages, both wheels' creep forces, the track-frame forces) under each creep law, as a
ratio to Shen-Hedrick-Elkins's, measured in the same process; and the FASTSIM table's build time.

Run: python benchmarks/bench_creep.py  (after pip install .). The creep acceptance asks for the
FASTSIM table at most 3 times SHE's cost. The same on a table that keeps the patches apart (v2,
three patch slots per wheel, built here from the same profiles at 0.1 mm spacing), as a ratio to
SHE on the one-patch table.
"""

from __future__ import annotations

import time

from railhopf import _core
from railhopf.contact.geometry import WheelRailPair, displacements
from railhopf.contact.sources import table_source
from railhopf.contact.spec import parse_contact
from railhopf.contact.table import build_table


def main() -> None:
    source = parse_contact("S1002_60E1_1in40_g1435_fb1360_r04575").source()
    patch = _core.CreepPatch(4.431e-3, 9.423e-3, 55e3, 0.15, 8.2677e10, 3.708, 2.986, 0.912, 2.046)
    start = time.perf_counter()
    _core.creep_forces("fastsim", patch, [1e-3], [0.0], [0.0])  # builds the table
    print(f"FASTSIM table: the slices of one patch built in {time.perf_counter() - start:.2f} s "
          "(first use in the process)")
    n = 200_000
    for law in _core.creep_laws:
        _core.wheelset_forces_cost(source, law, 10_000, 0.006, 50.0)  # warm up
    cost = {law: min(_core.wheelset_forces_cost(source, law, n, 0.006, 50.0) for _ in range(5))
            for law in _core.creep_laws}
    for law in _core.creep_laws:
        print(f"{law:8s} {cost[law]:8.1f} ns per wheelset-force evaluation, {cost[law] / cost['she']:.2f} x SHE")
    print(f"FASTSIM table / SHE: {cost['fastsim'] / cost['she']:.2f} (limit 3)")
    start = time.perf_counter()
    pair = WheelRailPair.from_specs("S1002", "60E1", r0=0.4575)
    apart = table_source(build_table(pair, displacements(0.012, 1e-4), patches="apart"))
    print(f"patches-apart table (241 rows) built in {time.perf_counter() - start:.1f} s")
    for law in _core.creep_laws:
        _core.wheelset_forces_cost(apart, law, 10_000, 0.006, 50.0)
        c = min(_core.wheelset_forces_cost(apart, law, n, 0.006, 50.0) for _ in range(5))
        print(f"{law:8s} patches apart {c:8.1f} ns, {c / cost['she']:.2f} x SHE on one patch, "
              f"{c / cost[law]:.2f} x the same law on one patch")


if __name__ == "__main__":
    main()
