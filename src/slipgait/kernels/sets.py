"""Set computations on the (r, v_y) grid of one energy (numba): admissible angle runs, image
membership and the greatest fixed point of robustness.

Inputs are plain arrays of one energy: ``good`` (n_r, n_vy, n_alpha) marks the angles whose
step is of the wanted gait; ``image_i``/``image_j`` (same shape, int32) locate each step's image
on the grid (see ``regions.image_cells``), −1 where it lies off the grid.
"""

import numpy as np
from numba import njit, prange

CELL = 0
"""Image membership rule: all four corners of the grid cell holding the image are in the set."""
NEAREST = 1
"""Image membership rule: the grid point nearest to the image is in the set."""


@njit(cache=True)
def image_in_set(i, j, membership, members):
    """Whether an image located at cell/point (i, j) is in ``members`` (n_r, n_vy) bool."""
    if i < 0 or j < 0:
        return False
    if membership == NEAREST:
        return members[i, j]
    n_r, n_vy = members.shape
    if i + 1 >= n_r or j + 1 >= n_vy:
        return False
    return members[i, j] and members[i + 1, j] and members[i, j + 1] and members[i + 1, j + 1]


@njit(cache=True)
def has_run_into(good, image_i, image_j, i, j, membership, members, run_points):
    """Whether state (i, j) has ``run_points`` consecutive good angles whose images are in
    ``members``."""
    count = 0
    for a in range(good.shape[2]):
        if good[i, j, a] and image_in_set(image_i[i, j, a], image_j[i, j, a], membership,
                                          members):
            count += 1
            if count >= run_points:
                return True
        else:
            count = 0
    return False


@njit(cache=True, parallel=True)
def lands_in(good, image_i, image_j, membership, members):
    """Which good angles of each state step into ``members``: bool (n_r, n_vy, n_alpha)."""
    n_r, n_vy, n_alpha = good.shape
    out = np.zeros((n_r, n_vy, n_alpha), dtype=np.bool_)
    for i in prange(n_r):
        for j in range(n_vy):
            for a in range(n_alpha):
                out[i, j, a] = good[i, j, a] and image_in_set(
                    image_i[i, j, a], image_j[i, j, a], membership, members)
    return out


@njit(cache=True, parallel=True)
def admissible_into(good, image_i, image_j, membership, members, run_points, candidates):
    """States among ``candidates`` with an admissible run of good angles landing in ``members``.

    Returns a bool array (n_r, n_vy).
    """
    n_r, n_vy = candidates.shape
    out = np.zeros((n_r, n_vy), dtype=np.bool_)
    for i in prange(n_r):
        for j in range(n_vy):
            if candidates[i, j]:
                out[i, j] = has_run_into(good, image_i, image_j, i, j, membership, members,
                                         run_points)
    return out


@njit(cache=True)
def greatest_fixed_point(good, image_i, image_j, membership, start, run_points):
    """Largest subset R of ``start`` whose every state has an admissible run into R.

    Sweeps over the states, removing in place each one that has no admissible run into the
    current set, until a sweep removes nothing. In-place removal reaches the same set as the
    synchronous iteration R ← R ∩ F(R): the operator is monotone and sets only shrink, so a
    state that fails against the current set fails against the fixed point too.
    Returns ``(R, sweeps)``.
    """
    members = start.copy()
    n_r, n_vy = members.shape
    sweeps = 0
    changed = True
    while changed:
        changed = False
        sweeps += 1
        for i in range(n_r):
            for j in range(n_vy):
                if members[i, j] and not has_run_into(good, image_i, image_j, i, j, membership,
                                                      members, run_points):
                    members[i, j] = False
                    changed = True
    return members, sweeps


@njit(cache=True, parallel=True)
def longest_runs(good):
    """Longest run of consecutive good angles per state: ``(length, start)`` in grid points.

    ``length`` is 0 and ``start`` −1 where no angle is good.
    """
    n_r, n_vy, n_alpha = good.shape
    length = np.zeros((n_r, n_vy), dtype=np.int32)
    start = np.full((n_r, n_vy), -1, dtype=np.int32)
    for i in prange(n_r):
        for j in range(n_vy):
            count = 0
            for a in range(n_alpha):
                count = count + 1 if good[i, j, a] else 0
                if count > length[i, j]:
                    length[i, j] = count
                    start[i, j] = a - count + 1
    return length, start


@njit(cache=True, parallel=True)
def points_in_sets(i, j, membership, members):
    """Membership of points located at (i[p], j[p]) in each layer of ``members``.

    ``members`` is bool (n_r, n_vy, n_layers), e.g. one layer per angle; ``i``, ``j`` are flat
    int32 locations (−1 off the grid). Returns bool (n_points, n_layers), by ``image_in_set``.
    """
    n_layers = members.shape[2]
    out = np.zeros((i.shape[0], n_layers), dtype=np.bool_)
    for p in prange(i.shape[0]):
        for layer in range(n_layers):
            out[p, layer] = image_in_set(i[p], j[p], membership, members[:, :, layer])
    return out
