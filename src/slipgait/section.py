"""The section S: single stance with the stance leg vertical, state (r, v_y) at energy E.

Owns feasibility, the forward speed from energy, the apex and the boundary of the feasible
region (paper appendix A, eq. energy). Pure numpy; knows nothing of the step map.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from .params import SLIPParams, as_real_array

MAX_ENERGY_FACTOR = 10.0
"""Energies above this multiple of m·g·r0 are refused: far outside where the model is used."""


def total_energy(r: ArrayLike, vy: ArrayLike, vx: ArrayLike, params: SLIPParams) -> np.ndarray:
    """Total mechanical energy of a state on S [J].

    ``E = ½k(r0 − r)² + ½m(vx² + vy²) + m·g·r`` (paper, appendix A).

    Parameters
    ----------
    r : float or ndarray
        Leg length, equal to the body height on S [m].
    vy : float or ndarray
        Vertical speed [m/s].
    vx : float or ndarray
        Forward speed [m/s].
    params : SLIPParams
        Model parameters.
    """
    p = params
    r, vy, vx = np.asarray(r, float), np.asarray(vy, float), np.asarray(vx, float)
    return 0.5 * p.k * (p.r0 - r) ** 2 + 0.5 * p.m * (vx**2 + vy**2) + p.m * p.g * r


def check_energy(E: ArrayLike, params: SLIPParams) -> np.ndarray:
    """Return ``E`` as a float array after checking it lies in the model's range [J].

    Raises
    ------
    ValueError
        If any value is non-finite, at or below ``params.minimum_energy`` (S is empty), or
        above ``MAX_ENERGY_FACTOR·m·g·r0``.
    """
    E = as_real_array("E", E, "J")
    low = params.minimum_energy
    high = MAX_ENERGY_FACTOR * params.m * params.g * params.r0
    bad = ~np.isfinite(E) | (E <= low) | (E > high)
    if np.any(bad):
        value = float(E[bad].flat[0] if E.ndim else E)
        raise ValueError(
            f"`E` must be a finite energy in ({low:.6g}, {high:.6g}] J for these parameters "
            f"(below the lower bound the section S is empty), got {value!r}."
        )
    return E


def vx_squared(E: ArrayLike, r: ArrayLike, vy: ArrayLike, params: SLIPParams) -> np.ndarray:
    """Square of the forward speed on S from energy conservation [m²/s²]; negative outside S."""
    p = params
    E, r, vy = np.asarray(E, float), np.asarray(r, float), np.asarray(vy, float)
    return 2.0 / p.m * (E - 0.5 * p.k * (p.r0 - r) ** 2 - p.m * p.g * r) - vy**2


def is_feasible(E: ArrayLike, r: ArrayLike, vy: ArrayLike, params: SLIPParams) -> np.ndarray:
    """Whether (r, vy) is a state of S at energy E: real forward speed and 0 < r ≤ r0."""
    r = np.asarray(r, float)
    return (vx_squared(E, r, vy, params) >= 0.0) & (r > 0.0) & (r <= params.r0)


def vx_from_energy(E: ArrayLike, r: ArrayLike, vy: ArrayLike,
                   params: SLIPParams) -> np.ndarray:
    """Forward speed v_x ≥ 0 on S [m/s]; nan where (r, vy) is not feasible at E.

    Examples
    --------
    >>> p = SLIPParams()
    >>> round(float(vx_from_energy(820.0, 0.97, 0.0, p)), 4)
    1.1152
    """
    squared = vx_squared(E, r, vy, params)
    feasible = is_feasible(E, r, vy, params)
    return np.where(feasible, np.sqrt(np.where(feasible, squared, 0.0)), np.nan)


def apex(E: float, params: SLIPParams) -> tuple[float, float, float]:
    """The fastest state of S at energy E, the apex of the feasible region.

    Returns
    -------
    r : float
        ``r0 − m·g/k`` [m].
    vy : float
        0 [m/s].
    vx : float
        The largest forward speed on S at E [m/s].
    """
    r = params.r0 - params.m * params.g / params.k
    return r, 0.0, float(vx_from_energy(E, r, 0.0, params))


def r_range(E: float, params: SLIPParams) -> tuple[float, float]:
    """Smallest and largest leg length of S at energy E [m] (where v_x = v_y = 0 is reached).

    Both limits are feasible states with v_y = 0: rounding is undone by stepping inward.
    """
    p = params
    r_apex = apex(E, p)[0]
    half_width = math.sqrt(max(2.0 * (E - p.minimum_energy) / p.k, 0.0))
    low, high = max(r_apex - half_width, 0.0), min(r_apex + half_width, p.r0)
    for _ in range(64):
        if is_feasible(E, low, 0.0, p) and is_feasible(E, high, 0.0, p):
            break
        if not is_feasible(E, low, 0.0, p):
            low = math.nextafter(low, r_apex)
        if not is_feasible(E, high, 0.0, p):
            high = math.nextafter(high, r_apex)
    return low, high


def vy_limit(E: float, params: SLIPParams) -> float:
    """Largest |v_y| on S at energy E [m/s], reached at the apex leg length."""
    return math.sqrt(max(2.0 * (E - params.minimum_energy) / params.m, 0.0))


def feasible_boundary(E: float, params: SLIPParams,
                      n: int = 201) -> tuple[np.ndarray, np.ndarray]:
    """Upper boundary of the feasible region of S: v_y,max(r) on r between its limits.

    The region is symmetric in v_y; its lower boundary is ``−vy``.

    Returns
    -------
    r : ndarray, shape (n,)
        Leg lengths from ``r_range(E)[0]`` to ``r_range(E)[1]`` [m].
    vy : ndarray, shape (n,)
        Largest vertical speed at each r (where v_x = 0) [m/s].
    """
    low, high = r_range(E, params)
    r = np.linspace(low, high, n)
    p = params
    squared = 2.0 / p.m * (E - 0.5 * p.k * (p.r0 - r) ** 2 - p.m * p.g * r)
    return r, np.sqrt(np.clip(squared, 0.0, None))
