"""`railhopf vehicle check`: what a vehicle description makes (docs/vehicles.md)."""

from __future__ import annotations

import click
from rich.console import Console
from rich.table import Table

from railhopf.cli._common import checks_outputs, emit_json, quantity_table, reports_errors
from railhopf.problem import Problem


@click.group()
def vehicle() -> None:
    """Vehicle descriptions: what a description file makes (its schema: docs/vehicles.md)."""


@vehicle.command("check")
@click.argument("description")
@click.option("--set", "overrides", multiple=True, metavar="KEY=VALUE", help="Override a value, e.g. primary.kx=1e7.")
@click.option("--plot", type=click.Path(dir_okay=False), help="Draw the vehicle, side and plan view (.png/.pdf/.svg).")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON document.")
@reports_errors
@checks_outputs(plots=("plot",))
def check(description: str, overrides: tuple[str, ...], plot: str | None, as_json: bool) -> None:
    """Degrees of freedom, masses, static wheel loads and rest modes (V = 0, wheelsets held) of DESCRIPTION
    (a vehicle description file or the name of a shipped one)."""
    from railhopf.analysis.vehicle_check import vehicle_check
    from railhopf.models.parameters import parse_assignments

    problem = Problem.of(description, overrides=parse_assignments(overrides))
    result = vehicle_check(problem)
    if plot:
        from railhopf.io import save_figure
        from railhopf.plotting import vehicle_figure

        save_figure(vehicle_figure(problem.plugin.vehicle, problem.values), plot)
    if as_json:
        emit_json({"name": result.name, "degrees_of_freedom": result.degrees_of_freedom,
                   "coordinates": list(result.coordinates), "masses_kg": result.masses_kg,
                   "total_mass_kg": result.total_mass_kg,
                   "wheel_loads_n": {w: {"left": float(q[0]), "right": float(q[1])}
                                     for w, q in zip(result.wheelsets, result.wheel_loads_n)},
                   "penetrations_m": {w: {"left": float(d[0]), "right": float(d[1])}
                                      for w, d in zip(result.wheelsets, result.penetrations_m) if d[0] > 0},
                   "status": result.status, "weight_share_n": result.weight_share_n, "reference_load_n": result.reference_load_n,
                   "rest_modes": [{"frequency_hz": m.frequency_hz, "shape": m.shape} for m in result.modes],
                   "body_modes": {b: [{"frequency_hz": m.frequency_hz, "shape": m.shape} for m in modes]
                                  for b, modes in result.body_modes.items()},
                   "plot": plot})
        return
    out = Console()
    summary = quantity_table(f"vehicle {result.name}")
    summary.add_row("degrees of freedom", f"{result.degrees_of_freedom}: {', '.join(result.coordinates)}")
    summary.add_row("total mass", f"{result.total_mass_kg:.6g} kg")
    for name, m in result.masses_kg.items():
        summary.add_row(f"mass of {name}", f"{m:.6g} kg")
    summary.add_row("static equilibrium", result.status)
    summary.add_row("weight share per wheel", f"{result.weight_share_n:.6g} N")
    summary.add_row("held by the track frame", f"{result.reference_load_n:.6g} N")
    for w, q in zip(result.wheelsets, result.wheel_loads_n):
        summary.add_row(f"static wheel loads {w}", f"left {q[0]:.6g} N, right {q[1]:.6g} N")
    for w, d in zip(result.wheelsets, result.penetrations_m):
        if d[0] > 0:
            summary.add_row(f"static penetrations {w}", f"left {d[0] * 1e6:.4g} um, right {d[1] * 1e6:.4g} um")
    out.print(summary)
    modes = Table(title="rest modes, V = 0, wheelsets held")
    for col in ("f [Hz]", "shape"):
        modes.add_column(col)
    for m in result.modes:
        modes.add_row(f"{m.frequency_hz:.4g}", m.text())
    out.print(modes)
    alone = Table(title="each body alone on its elements (neighbours held)")
    for col in ("body", "modes f [Hz] (motion)"):
        alone.add_column(col)
    for b, ms in result.body_modes.items():
        alone.add_row(b, "; ".join(f"{m.frequency_hz:.4g} ({next(iter(m.shape)).split(' ', 1)[1]})" for m in ms))
    out.print(alone)
    if plot:
        out.print(f"drawing: {plot}")
