"""The railhopf command line: each command parses, calls the Python API, prints and plots."""

from __future__ import annotations

import click

from railhopf import __version__
from railhopf.cli.compare import compare_command
from railhopf.cli.contact import conicity, contact
from railhopf.cli.continuation import continue_command
from railhopf.cli.continuous_ramp import continuous_ramp_command
from railhopf.cli.creep import creep
from railhopf.cli.critical import critical
from railhopf.cli.joint import joint
from railhopf.cli.models import models
from railhopf.cli.montecarlo import montecarlo
from railhopf.cli.normal_form import normal_form
from railhopf.cli.profile import profile
from railhopf.cli.ramp import ramp_command
from railhopf.cli.report import report_command
from railhopf.cli.response import response_command
from railhopf.cli.sensitivity import sensitivity_command
from railhopf.cli.simulate import simulate
from railhopf.cli.track import track
from railhopf.cli.vehicle import vehicle
from railhopf.cli.wheelset_forces import wheelset_forces_command

__all__ = ["main"]


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="railhopf")
def main() -> None:
    """railhopf: railway vehicle hunting stability."""


for _command in (models, critical, normal_form, simulate, montecarlo, ramp_command, continuous_ramp_command, contact,
                 conicity, compare_command, track, profile, continue_command, sensitivity_command, response_command, creep,
                 vehicle, joint, report_command, wheelset_forces_command):
    main.add_command(_command)
