"""Example railhopf contact-model plugin: a single wheelset on railhopf's wheel-rail contact, in C.

The model (``_wheelset.c``) declares its states, parameters and outputs once through railhopf's C
ABI version 3 (``railhopf/plugin.h``) and takes its wheel-rail forces from the contact source the
user chooses (``--contact``: a table, a fit or a cone). It is railhopf's built-in ``wheelset``
written as a third-party package; the tests check that both give the same numbers.
"""

from __future__ import annotations

from pathlib import Path

from railhopf.models import CompiledModelPlugin

from railhopf_wheelset._wheelset import model_capsule


class Wheelset(CompiledModelPlugin):
    capsule = staticmethod(model_capsule)
    default_parameter_set = "gao"
    default_contact = "S1002_60E1_1in40_g1435_fb1360_r04575"

    def parameter_dir(self) -> Path:
        return Path(__file__).parent / "data"
