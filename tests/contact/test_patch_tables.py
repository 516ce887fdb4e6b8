"""Contact tables that keep each wheel's patches apart (format v2): written and read back, v1 tables still
one patch per wheel, the slots' loads summing to the wheel's, and the models' forces the sums of each patch's."""

from __future__ import annotations

import numpy as np
import pytest

from railhopf import _core
from railhopf.contact.geometry import WheelRailPair, displacements
from railhopf.contact.sources import table_source
from railhopf.contact.table import (FORMAT_LINE, FORMAT_LINE_PATCHES, PATCH_SLOT_COLUMNS, build_table, read_table,
                                    write_table)
from railhopf.errors import InputError


@pytest.fixture(scope="module")
def tables():
    pair = WheelRailPair.from_specs("MBench_S1002_v3.prw", "MBench_UIC60_v3.prr", r0=0.46, cant="none")
    y = displacements(0.006, 3e-4)
    return (build_table(pair, y, axle_load=20e3, patches="apart"), build_table(pair, y, axle_load=20e3))


def test_v2_round_trip_and_v1_unchanged(tables, tmp_path):
    apart, one = tables
    write_table(apart, tmp_path / "apart.csv")
    write_table(one, tmp_path / "one.csv")
    assert (tmp_path / "apart.csv").read_text().splitlines()[0] == FORMAT_LINE_PATCHES
    assert (tmp_path / "one.csv").read_text().splitlines()[0] == FORMAT_LINE
    back = read_table(tmp_path / "apart.csv")
    assert back.patches_apart and not read_table(tmp_path / "one.csv").patches_apart
    for name in PATCH_SLOT_COLUMNS:
        np.testing.assert_allclose(back.columns[name], apart.columns[name], rtol=1e-11, atol=1e-300)
    for name in one.columns:     # the equivalent contact is the v1 table's
        np.testing.assert_array_equal(apart.columns[name], one.columns[name])


def test_slot_loads_sum_to_the_wheel_and_two_patches_at_the_flange_root(tables):
    apart, _ = tables
    c = apart.columns
    vertical = sum(c[f"normal_left_p{k}_N"] * np.cos(c[f"delta_left_p{k}_rad"]) for k in (1, 2, 3))
    np.testing.assert_allclose(vertical, 10e3, rtol=1e-8)     # half the axle load, as the equivalent's
    loaded = sum((c[f"normal_left_p{k}_N"] > 0).astype(int) for k in (1, 2, 3))
    two = apart.y[loaded == 2]
    assert two.size and np.all((two > 4.5e-3) & (two < 5.1e-3)), two


NAMES = ("r", "delta", "contact", "normal", "a", "b", "c11", "c22", "c23", "c33")
UNITS = {"r": "_m", "delta": "_rad", "contact": "_m", "normal": "_N", "a": "_m", "b": "_m"}


def _rows(table, side: str, row: int, slots: bool) -> np.ndarray:
    c = table.columns
    if not slots:
        return np.array([[c[f"{q}_{side}{UNITS.get(q, '')}"][row] for q in NAMES]])
    return np.array([[c[f"{q}_{side}_p{k}{UNITS.get(q, '')}"][row] for q in NAMES] for k in (1, 2, 3)])


def test_a_model_on_a_v2_table_sums_each_patch(tables, tmp_path):
    """The wheelset model's lateral acceleration on the v2 table differs from the v1 table's by the
    difference of the slots' summed lateral force and the equivalent contact's (wheelset_patch_forces at
    the same knot), and not at all where each wheel has one patch."""
    from railhopf.problem import Problem

    apart, one = tables
    write_table(apart, tmp_path / "apart.csv")
    write_table(one, tmp_path / "one.csv")
    G, mu, V, psi = 8.2677e10, 0.15, 30.0, 1e-3
    models = {name: Problem.of("wheelset", "gao", overrides={"creep": 0.0, "spin": 0.0, "mu": mu},
                               contact=str(tmp_path / f"{name}.csv")).core() for name in ("apart", "one")}
    c = one.columns
    centre = int(np.argmin(np.abs(one.y)))
    r0 = 0.5 * (c["r_left_m"][centre] + c["r_right_m"][centre])
    for y, differs in ((0.001, False), (0.0048, True)):
        row = int(np.argmin(np.abs(one.y - y)))
        x = [one.y[row], 0.0, psi, 0.0, 0.0]
        accel = {name: m.rhs(0.0, x, V)[1] for name, m in models.items()}
        force = {name: _core.wheelset_patch_forces(_rows(apart, "left", row, name == "apart"),
                                                   _rows(apart, "right", row, name == "apart"),
                                                   roll=c["roll_rad"][row], r0=r0, speed=V, yaw=psi, G=G, mu=mu,
                                                   law="linear")["Fy_N"] for name in ("apart", "one")}
        assert (accel["apart"] - accel["one"]) * 1400.0 == pytest.approx(force["apart"] - force["one"], rel=1e-6,
                                                                         abs=1e-6)
        assert (abs(force["apart"] - force["one"]) > 100.0) == differs


def test_each_slot_is_computed_on_its_own(tables):
    """At the flange root the wheel's forces are the sums of each slot's patch computed alone."""
    apart, _ = tables
    row = int(np.argmin(np.abs(apart.y - 0.0048)))
    left, right = _rows(apart, "left", row, True), _rows(apart, "right", row, True)
    kw = dict(roll=apart.columns["roll_rad"][row], r0=0.46, speed=30.0, yaw=1e-3, G=8.2677e10, mu=0.3, law="linear")
    total = _core.wheelset_patch_forces(left, right, **kw)
    alone = [_core.wheelset_patch_forces(left[k:k + 1], right[:1], **kw) for k in range(3) if left[k, 3] > 0]
    assert len(alone) == 2
    for q in ("Fx_N", "Fy_N", "Ny_N", "Nz_N"):
        assert total["left"][q] == pytest.approx(sum(a["left"][q] for a in alone), rel=1e-12)


def test_patches_apart_need_the_elastic_model():
    pair = WheelRailPair.from_specs("S1002", "60E1")
    with pytest.raises(InputError, match="patches apart need the elastic contact model"):
        build_table(pair, displacements(0.004, 1e-3), contact_model="rigid", patches="apart")
    with pytest.raises(InputError, match="patches 'two' must be one or apart"):
        build_table(pair, displacements(0.004, 1e-3), patches="two")


def test_contact_command_refuses_rigid_patches_in_one_line(tmp_path):
    from click.testing import CliRunner

    from railhopf.cli import main

    out = tmp_path / "t.csv"
    result = CliRunner().invoke(main, ["contact", "--contact-model", "rigid", "--patches", "apart", "--ymax", "0.004",
                                       "--dy", "1e-3", "--out", str(out)])
    assert result.exit_code != 0 and not out.exists()
    assert result.output.strip().splitlines() == ["Error: patches apart need the elastic contact model (the rigid one "
                                                  "has one point per wheel)"]
