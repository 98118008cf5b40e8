"""Sets on the (r, v_y) grid of one energy: where an image lies, whether it lies in a set, and
runs of admissible angles (docs/model.md, 'Sets on S').

The one home of these rules, between the maps and the regions: ``regions``, ``transitions``,
``montecarlo`` and ``gaits`` call it and nothing else of ``kernels.sets``. The membership rule
is a ``MembershipRule``, checked once by ``membership_rule``; the compiled loops (the greatest
fixed point, admissible runs into a set) are in ``kernels.sets``.
"""

from __future__ import annotations

import math
from enum import StrEnum

import numpy as np
from numpy.typing import ArrayLike

from .kernels import sets

SPAN_TOLERANCE = 1e-9
"""Slack [deg] when comparing a run's span with Δα, so that 0.3 = 3 × 0.1 counts as 0.3."""


class MembershipRule(StrEnum):
    """Whether the image of a step lies in a set of grid states."""

    CELL = "cell"
    """All four corners of the grid cell holding the image are in the set (conservative)."""
    NEAREST = "nearest"
    """The grid point nearest to the image is in the set."""

    @property
    def code(self) -> int:
        """The rule's code in ``kernels.sets``."""
        return sets.CELL if self is MembershipRule.CELL else sets.NEAREST


def membership_rule(rule: str | MembershipRule) -> MembershipRule:
    """``rule`` as a ``MembershipRule``: the member itself or its exact name ("cell",
    "nearest"); anything else is a ``ValueError`` that lists the choices."""
    if isinstance(rule, MembershipRule):
        return rule
    names = [member.value for member in MembershipRule]
    if isinstance(rule, str) and rule in names:
        return MembershipRule(rule)
    raise ValueError(f"`rule` must be one of {names}, got {rule!r}.")


def run_points(delta_alpha: float, angle_step: float) -> int:
    """Consecutive grid angles needed for a run spanning at least ``delta_alpha`` [deg].

    A run of n grid angles spans ``(n − 1)·angle_step``: the interval from its first to its
    last angle.
    """
    return int(math.ceil(delta_alpha / angle_step - SPAN_TOLERANCE)) + 1


def image_cells(r_next: ArrayLike, vy_next: ArrayLike, r_axis: np.ndarray, vy_axis: np.ndarray,
                rule: str | MembershipRule) -> tuple[np.ndarray, np.ndarray]:
    """Grid location of each image (r_next [m], vy_next [m/s]): ``(i, j)`` int32 arrays, −1
    off the grid.

    For the cell rule, the lower-left corner of the grid cell holding the image; for nearest,
    the nearest grid point. Failed steps (nan) are off the grid.
    """
    rule = membership_rule(rule)
    cell = rule is MembershipRule.CELL
    locations = []
    for value, axis in ((r_next, r_axis), (vy_next, vy_axis)):
        position = (np.asarray(value) - axis[0]) / (axis[1] - axis[0])
        finite = np.isfinite(position)
        index = np.floor(position) if cell else np.rint(position)
        limit = axis.size - (2 if cell else 1)
        inside = finite & (index >= 0) & (index <= limit)
        locations.append(np.where(inside, np.nan_to_num(index), -1).astype(np.int32))
    return locations[0], locations[1]


def members_at(members: ArrayLike, i: ArrayLike, j: ArrayLike,
               rule: str | MembershipRule) -> np.ndarray:
    """Whether the points located at ``(i, j)`` (from ``image_cells`` with the same rule) are
    in ``members``.

    ``members`` is bool (n_r, n_vy), or (n_r, n_vy, n) for n sets at once (one per angle, say).
    Returns bool of shape ``i.shape``, or ``i.shape + (n,)``.
    """
    rule = membership_rule(rule)
    members = np.asarray(members, dtype=bool)
    layers = members[:, :, None] if members.ndim == 2 else members
    i, j = np.broadcast_arrays(np.asarray(i, dtype=np.int32), np.asarray(j, dtype=np.int32))
    out = sets.points_in_sets(np.ascontiguousarray(i).ravel(), np.ascontiguousarray(j).ravel(),
                              rule.code, layers)
    if members.ndim == 2:
        return out[:, 0].reshape(i.shape)
    return out.reshape(i.shape + (layers.shape[2],))


def contains(mask: ArrayLike, r: ArrayLike, vy: ArrayLike, r_axis: np.ndarray, vy_axis: np.ndarray,
             rule: str | MembershipRule = MembershipRule.CELL) -> np.ndarray:
    """Whether states (r [m], vy [m/s]) lie in the grid set ``mask`` (n_r, n_vy) by ``rule``:
    for the cell rule all four corners of the grid cell holding the state are in the set, for
    nearest its nearest grid point is."""
    i, j = image_cells(np.atleast_1d(r), np.atleast_1d(vy), r_axis, vy_axis, rule)
    return members_at(mask, i, j, rule)


def in_runs(good: np.ndarray, points: int) -> np.ndarray:
    """Angles (last axis) that lie in a run of at least ``points`` consecutive good angles."""
    if points <= 1:
        return good.copy()
    windows = np.lib.stride_tricks.sliding_window_view(good, points, axis=-1).all(axis=-1)
    covered = np.zeros(good.shape, dtype=bool)
    for offset in range(points):
        covered[..., offset:offset + windows.shape[-1]] |= windows
    return covered


def run_bounds(good: np.ndarray, a: int, alphas: np.ndarray) -> tuple[float, float]:
    """First and last angle [deg] of the run of good angles (1-D) holding index ``a``."""
    low = a
    while low > 0 and good[low - 1]:
        low -= 1
    high = a
    while high < good.size - 1 and good[high + 1]:
        high += 1
    return float(alphas[low]), float(alphas[high])


def longest_runs(good: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Longest run of consecutive good angles (last axis) per state of a (n_r, n_vy, n_alpha)
    bool array: ``(length, start)`` in grid points, 0 and −1 where no angle is good."""
    return sets.longest_runs(np.ascontiguousarray(good, dtype=bool))


def robust_set(good: np.ndarray, image_i: np.ndarray, image_j: np.ndarray,
               rule: str | MembershipRule, start: np.ndarray, points: int) -> np.ndarray:
    """Largest subset of ``start`` whose every state has a run of ``points`` good angles with
    images in it (the greatest fixed point of paper §2.1)."""
    return sets.greatest_fixed_point(good, image_i, image_j, membership_rule(rule).code, start,
                                     points)[0]


def admissible_into(good: np.ndarray, image_i: np.ndarray, image_j: np.ndarray,
                    rule: str | MembershipRule, members: np.ndarray, points: int,
                    candidates: np.ndarray) -> np.ndarray:
    """States among ``candidates`` with a run of ``points`` good angles landing in
    ``members``."""
    return sets.admissible_into(good, image_i, image_j, membership_rule(rule).code, members,
                                points, candidates)


def lands_in(good: np.ndarray, image_i: np.ndarray, image_j: np.ndarray,
             rule: str | MembershipRule, members: np.ndarray) -> np.ndarray:
    """Which good angles of each state (n_r, n_vy, n_alpha) step into ``members``."""
    return sets.lands_in(good, image_i, image_j, membership_rule(rule).code, members)
