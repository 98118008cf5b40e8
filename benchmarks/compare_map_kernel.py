"""Speed and bits of the map kernel, to compare two checkouts side by side.

Run both checkouts at once, each pinned to its own core, then swap the cores and repeat (this
machine varies by ±20 % from minute to minute; runs at the same time see the same machine):

    taskset -c 0 python benchmarks/compare_map_kernel.py new /tmp/new.npz &
    PYTHONPATH=/path/to/old/src taskset -c 1 python benchmarks/compare_map_kernel.py old /tmp/o.npz
    wait

Times ``step_angles`` on one thread, best of three, on 150 random states of ``Grid.paper()``
(the feasible ones) at each of 780, 840 and 900 J with every angle of the grid (162 360
(state, angle) steps), and saves the outcomes and next states to the ``.npz`` file given, so
that two checkouts can be compared bit for bit (``numpy.array_equal`` with ``equal_nan``).
With ``--full [E]``, times instead the whole map of one energy (840 J by default) of
``Grid.paper()`` with ``compute_maps`` on one thread, once, and saves it likewise (about 2
minutes here; works with checkouts back to release 0.1.0): the map as each checkout computes
it by default (from the angle scan by bands on, ``Grid.angle_stride`` 4), which is what the
speed goals of issue #28 compare. ``--full E W`` computes that map with a swing leg retracting
at W deg/s (``SLIPParams.retraction_rate``; checkouts from issue #29 on), to measure what
retraction costs against W = 0 run beside it; ``--full E W LAW`` with the swing-leg law LAW
(``retract`` or ``retract-from-apex``; checkouts from issue #38 on), as docs/numerics.md's
table of what a retracting map costs was measured.
"""

from __future__ import annotations

import sys
import time

import numpy as np

import slipgait as sg
from slipgait.section import is_feasible

ENERGIES = (780.0, 840.0, 900.0)


def sample(grid, params, n_states: int = 150, seed: int = 5) -> dict:
    """Feasible states ``{E: (r, vy)}`` drawn from the grid's axes at each energy."""
    rng = np.random.default_rng(seed)
    states = {}
    for E in ENERGIES:
        r_axis, vy_axis = grid.axes(E, params)
        r = r_axis[rng.integers(0, r_axis.size, n_states)]
        vy = vy_axis[rng.integers(0, vy_axis.size, n_states)]
        keep = is_feasible(E, r, vy, params)
        states[E] = (r[keep], vy[keep])
    return states


def full_map(label: str, out: str, E: float = 840.0, retraction_rate: float = 0.0,
             swing_law: str | None = None) -> None:
    """Time and save the whole paper-grid map at E, computed on one thread (with a swing leg
    retracting at ``retraction_rate`` [deg/s] if it is not 0, by ``swing_law`` if given)."""
    from slipgait.maps import compute_maps

    law = {} if swing_law is None else {"swing_law": swing_law}
    params = sg.SLIPParams(retraction_rate=retraction_rate, **law) if retraction_rate else None
    compute_maps([E], sg.Grid(n_r=3, n_vy=3, alpha_step=5.0), params, use_cache=False,
                 threads=1)
    start = time.perf_counter()
    ds = compute_maps([E], sg.Grid.paper(), params, use_cache=False, threads=1)
    seconds = time.perf_counter() - start
    np.savez(out, **{name: ds[name].values for name in ("outcome", "r_next", "vy_next")})
    retracting = (f", retraction {retraction_rate:g} deg/s {swing_law or ''}".rstrip()
                  if retraction_rate else "")
    print(f"{label} ({sg.__file__}): map of Grid.paper() at {E:g} J{retracting}, one thread: "
          f"{seconds:.1f} s")


def main() -> None:
    label, out = sys.argv[1], sys.argv[2]
    if sys.argv[3:4] == ["--full"]:
        return full_map(label, out, *map(float, sys.argv[4:6]), *sys.argv[6:7])
    grid, params = sg.Grid.paper(), sg.SLIPParams()
    states = sample(grid, params)
    sg.step_angles(840.0, states[840.0][0][:2], states[840.0][1][:2], grid.alpha[:3], threads=1)
    best, arrays, n = np.inf, {}, 0
    for _ in range(3):
        start, n = time.perf_counter(), 0
        for E, (r, vy) in states.items():
            codes, r_next, vy_next = sg.step_angles(E, r, vy, grid.alpha, threads=1)
            arrays[f"{E:g}_codes"], arrays[f"{E:g}_r_next"] = codes, r_next
            arrays[f"{E:g}_vy_next"] = vy_next
            n += codes.size
        best = min(best, time.perf_counter() - start)
    np.savez(out, **arrays)
    print(f"{label} ({sg.__file__}): step_angles {n} steps, best {best:.2f} s = "
          f"{best / n * 1e6:.2f} µs per step")


if __name__ == "__main__":
    main()
