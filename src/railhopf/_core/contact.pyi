"""Type stub of railhopf._core.contact: wheel-rail contact sources (tables of C2 splines, polynomial
fits, linear cone); see src/railhopf/_core.pyi."""
from __future__ import annotations

import typing
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

class SplineSet:
    """
    Cubic C2 splines of several columns over shared knots.
    """
    def __call__(self, x: ArrayLike) -> NDArray[np.float64]:
        """
        Values, shape (len(x), columns); no range check (extrapolates the end cubics).
        """
    def __init__(self, x: ArrayLike, columns: ArrayLike, boundary: str = 'not-a-knot') -> None:
        ...
    def derivative(self, column: int, x: ArrayLike) -> NDArray[np.float64]:
        ...
class ContactSource:
    """
    Contact quantities of both wheels against y [m].
    """
    def at(self, y: float) -> dict[str, object]:
        """
        Quantities at one y as a dict; ModelDomainError (a ValueError) outside the range.
        """
    def benchmark(self, n: int, y0: float, y1: float) -> float:
        """
        Mean time [ns] of one lookup over n lookups in a C++ loop sweeping [y0, y1].
        """
    def lookup(self, y: ArrayLike) -> dict[str, object]:
        """
        Dict of arrays over y (names as in contact tables) and 'status' (0 ok, 1 outside the range: NaN).
        """
    @property
    def y_max(self) -> float:
        ...
    @property
    def y_min(self) -> float:
        ...
class TableContact(ContactSource):
    def __init__(self, y: ArrayLike, roll: ArrayLike, left: ArrayLike, right: ArrayLike | None = None, boundary: str = 'not-a-knot', left_patches: ArrayLike | None = None, right_patches: ArrayLike | None = None) -> None:
        """
        left/right: arrays (10, n) of r, delta, contact, normal, a, b, c11, c22, c23, c33; right=None: symmetric. left_patches/right_patches (a table that keeps the patches apart): arrays (30, n), the same quantities of each of three patch slots in turn (right_patches only with right).
        """
    @property
    def has_roll(self) -> bool:
        ...
    @property
    def patches(self) -> bool:
        ...
    @property
    def symmetric(self) -> bool:
        ...
class ContactMechanics:
    def __init__(self, a: float, b: float, c11: float, c22: float, c23: float, c33: float, axle_load: float) -> None:
        ...
    @property
    def a(self) -> float:
        ...
    @property
    def axle_load(self) -> float:
        ...
    @property
    def b(self) -> float:
        ...
class PolynomialContact(ContactSource):
    def __init__(self, radius_coefficients: Sequence[float], tan_difference_coefficients: Sequence[float], tan_delta0: float, half_distance: float, mechanics: ContactMechanics, y_min: float, y_max: float) -> None:
        ...
def linear_cone(r0: float, conicity: float, delta0: float, tan_slope: float, half_distance: float, mechanics: ContactMechanics, y_min: float, y_max: float) -> PolynomialContact:
    ...
