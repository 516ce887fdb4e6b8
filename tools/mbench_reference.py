"""Write tests/contact/data/mbench_a22_contact.csv: CONTACT's published results of the Manchester
contact benchmark, case A-2.2 (Shackleton & Iwnicki, VSD 46, 2008: S1002 on UIC60 canted 1:40, 10 kN
per wheel, lateral shifts 0-10 mm with yaw 2.4 mrad per mm), read from CONTACT's reference outputs.

Usage: python tools/mbench_reference.py LEFT.ref_out RIGHT.ref_out COMMIT
(CONTACT's examples/mbench_a22_left.ref_out and examples/mbench_a22_right.ref_out at COMMIT of
github.com/eve70a/CONTACT, Apache-2.0). Only numbers are taken, in CONTACT's units and conventions;
the header says what each column is.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

OUT = Path(__file__).resolve().parents[1] / "tests" / "contact" / "data" / "mbench_a22_contact.csv"


def parse(path: str) -> list[dict]:
    """Per case: the wheelset pose and each contact patch's location, creepages and forces."""
    lines = Path(path).read_text().splitlines()
    cases: list[dict] = []
    patch: dict = {}
    for i, line in enumerate(lines):
        if re.match(r"\s*Case\s+\d+", line):
            cases.append({"patches": []})
        elif "S_WS        Y_WS" in line:
            v = lines[i + 1].split()
            cases[-1].update(y_mm=v[1], roll_rad=v[3], yaw_rad=v[4])
        elif "VX_WS       VY_WS" in line:
            v = lines[i + 1].split()
            cases[-1].update(vx_mm_s=v[0], vpitch_rad_s=v[5])
        elif "DATA FOR CONTACT PATCH" in line:
            patch = {}
            cases[-1]["patches"].append(patch)
        elif "XCP(TR)     YCP(TR)" in line:
            v = lines[i + 1].split()
            patch.update(ycp_tr_mm=v[1], zcp_tr_mm=v[2], deltcp_rad=v[3])
        elif "XCP(W)      YCP(W)" in line:
            patch.update(ycp_w_mm=lines[i + 1].split()[1])
        elif "CHI         DQ" in line:
            v = lines[i + 1].split()
            patch.update(cksi=v[3], ceta=v[4], cphi_1_mm=v[5])
        elif "FN          FX          FS" in line:
            v = lines[i + 1].split()
            patch.update(fn_N=v[0], fx_N=v[1], fs_N=v[2], mn_Nmm=v[3])
    return cases


COLUMNS = ("wheel", "case", "patch", "y_mm", "roll_rad", "yaw_rad", "vx_mm_s", "vpitch_rad_s", "ycp_tr_mm",
           "zcp_tr_mm", "deltcp_rad", "ycp_w_mm", "cksi", "ceta", "cphi_1_mm", "fn_N", "fx_N", "fs_N", "mn_Nmm")


def main(left: str, right: str, commit: str) -> None:
    rows = []
    for wheel, path in (("left", left), ("right", right)):
        for k, case in enumerate(parse(path), start=1):
            for j, patch in enumerate(case["patches"], start=1):
                rows.append({"wheel": wheel, "case": k, "patch": j, **case, **patch})
    header = [
        "# CONTACT's results of the Manchester contact benchmark, case A-2.2 (Shackleton & Iwnicki, Vehicle System",
        "# Dynamics 46, 2008): S1002 wheel on UIC60 rail canted 1:40 (MBench_S1002_v3.prw, MBench_UIC60_v3.prr),",
        "# gauge 1435 mm at 14 mm, flange backs 1360 mm, nominal radius 460 mm, 10 kN vertical per wheel, G = 82 GPa,",
        "# nu = 0.28, mu = 0.3, speed 2 m/s; lateral shift 0-10 mm with yaw 2.4 mrad per mm.",
        f"# Source: github.com/eve70a/CONTACT (E. A. H. Vollebregt, Apache-2.0), commit {commit},",
        "# examples/mbench_a22_left.ref_out and examples/mbench_a22_right.ref_out, read by tools/mbench_reference.py.",
        "# CONTACT's conventions and units: track y to the right (its 'right' wheel runs towards its flange at y > 0),",
        "# z down; ycp_w_mm the contact point on the wheel profile; cksi, ceta, cphi_1_mm the creepages (sign opposite",
        "# railhopf's); fn_N, fx_N, fs_N the normal, longitudinal and lateral (contact plane) forces of the patch.",
        ",".join(COLUMNS),
    ]
    OUT.write_text("\n".join(header + [",".join(str(r[c]) for c in COLUMNS) for r in rows]) + "\n")
    print(f"{len(rows)} patches -> {OUT}")


if __name__ == "__main__":
    main(*sys.argv[1:4])
