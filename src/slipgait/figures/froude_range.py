"""Robust-region figure, panel (d): smallest and largest Froude number of robust walking and
running against energy, one curve per Δα (paper fig. VxVblStbl d)."""

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from .robust_areas import delta_colours

STYLES = {"walk": "--", "run": "-"}


def froude_range_figure(froude: xr.Dataset) -> Figure:
    """Plot ``gaits.robust_froude_range`` output: min and max Froude number per gait."""
    fig = Figure(figsize=(7.5, 4.2), layout="constrained")
    ax = fig.subplots()
    energy = froude["energy"].values
    deltas = froude["delta_alpha"].values
    for colour, delta in zip(delta_colours(deltas), deltas):
        for gait, style in STYLES.items():
            for bound in ("min", "max"):
                values = froude[f"froude_{bound}_{gait}"].sel(delta_alpha=delta).values
                ax.plot(energy, values, style, color=colour, marker="." if bound == "max" else "")
    for gait, style in STYLES.items():
        name = "walking" if gait == "walk" else "running"
        ax.plot([], [], style, color="k", label=f"robust {name}")
    for colour, delta in zip(delta_colours(deltas), deltas):
        ax.plot([], [], color=colour, label=f"Δα = {delta:g}°")
    ax.set(xlabel="energy E [J]", ylabel="Froude number ω² r0 / g",
           title="(d) Froude range of robust gaits on S (dots: maximum)")
    ax.legend(fontsize="small", loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.grid(alpha=0.3)
    shown = np.concatenate([froude[v].values.ravel() for v in froude.data_vars
                            if "grounded" not in v])
    shown = shown[np.isfinite(shown)]
    ax.set_ylim(bottom=0.0, top=1.05 * shown.max() if shown.size else 1.0)
    return fig
