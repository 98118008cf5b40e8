"""Robust-region figure, panels (a)–(c): areas on S against energy, one curve per Δα.

(a) robust areas per gait; (b) viable transitions to each robust gait; (c) the coverage of S by
robust gaits and transitions, with and without grounded running (paper fig. VxVblStbl).
"""

import numpy as np
import xarray as xr
from matplotlib import colormaps
from matplotlib.colors import Normalize
from matplotlib.figure import Figure

GAIT_STYLES = {"walk": "-", "run": "--", "grounded_run": "-."}
DELTA_COLOURS = "copper"


def delta_colours(deltas):
    """Colour of each Δα on the copper scale (dark = small Δα)."""
    norm = Normalize(vmin=float(np.min(deltas)), vmax=float(np.max(deltas)) + 1e-12)
    cmap = colormaps[DELTA_COLOURS]
    return [cmap(0.85 * norm(d)) for d in deltas]


def robust_areas_figure(regions: xr.Dataset) -> Figure:
    """Panels (a)–(c) of the robust-region figure from ``compute_regions`` output.

    Parameters
    ----------
    regions : xarray.Dataset
        Regions over several energies and Δα.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig = Figure(figsize=(13, 4.2), layout="constrained")
    axes = fig.subplots(1, 3, sharey=True)
    energy = regions["energy"].values
    deltas = regions["delta_alpha"].values
    colours = delta_colours(deltas)
    panels = [("robust_{}", "(a) robust regions"),
              ("transition_to_{}", "(b) viable transitions to robust gaits")]
    for ax, (pattern, title) in zip(axes, panels):
        for gait, style in GAIT_STYLES.items():
            for colour, delta in zip(colours, deltas):
                ax.plot(energy, 100 * regions[f"fraction_{pattern.format(gait)}"].sel(
                    delta_alpha=delta), style, color=colour)
        ax.set_title(title)
    for name, style in (("coverage_all", "-."), ("coverage_walk_run", "-")):
        for colour, delta in zip(colours, deltas):
            axes[2].plot(energy, 100 * regions[f"fraction_{name}"].sel(delta_alpha=delta),
                         style, color=colour)
    axes[2].set_title("(c) covered by robust gaits and transitions")
    for ax in axes:
        ax.set_xlabel("energy E [J]")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("area [% of the feasible area of S]")
    _legends(axes, colours, deltas)
    return fig


def _legends(axes, colours, deltas):
    """Line styles name the gaits, colours the Δα."""
    for gait, style in GAIT_STYLES.items():
        axes[0].plot([], [], style, color="k", label=gait.replace("_", " "))
    axes[0].legend(loc="upper left", fontsize="small", title="gait")
    for colour, delta in zip(colours, deltas):
        axes[1].plot([], [], color=colour, label=f"{delta:g}°")
    axes[1].legend(loc="upper left", fontsize="small", title="Δα")
    axes[2].plot([], [], "-.", color="k", label="all gaits")
    axes[2].plot([], [], "-", color="k", label="walking and running")
    axes[2].legend(loc="upper left", fontsize="small")
