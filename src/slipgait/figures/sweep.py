"""Parameter sweep (``sweeps.sweep``): the transition energy against the swept parameter, and
the robust areas and Froude range of robust gaits against energy, one curve per value."""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib import colormaps
from matplotlib.figure import FigureBase

from ..codes import Gait
from . import canvas
from .style import axis_label

GAIT_STYLES = {Gait.WALK: "--", Gait.RUN: "-"}
"""Line style per gait: walking dashed, running solid (as Fig. VxVblStbl d)."""


def sweep_figure(ds: xr.Dataset, *, figure: FigureBase | None = None) -> FigureBase:
    """Three panels: (a) transition energy vs the parameter (for an energy sweep, the fastest
    robust speeds vs energy), (b) robust areas vs energy, (c) Froude range vs energy.

    Parameters
    ----------
    ds : xarray.Dataset
        ``sweeps.sweep`` result.
    figure : matplotlib.figure.Figure or SubFigure, optional
        An empty figure to draw into, to compose with one's own panels (one of
        ``fig.subfigures(1, 2)``, say); by default a new one.
    """
    fig = canvas(figure, (14.0, 4.2))
    first, areas, froude = fig.subplots(1, 3)
    values = ds["value"].values
    name, unit = ds["value"].attrs["long_name"], ds["value"].attrs["units"]
    if ds.attrs["parameter"] == "energy":
        _speeds(first, ds)
    else:
        first.plot(values, ds["transition_energy"].values, "o-", color="k")
        first.set(xlabel=f"{name} [{unit}]", ylabel="transition energy [J]",
                  title="(a) transition energy (Froude ranges)")
        first.grid(alpha=0.3)
    for label, colour, curve in _curves(ds):
        energy = curve("energy")
        for gait, style in GAIT_STYLES.items():
            areas.plot(energy, 100 * curve(f"fraction_robust_{gait}"), style, color=colour,
                       label=label if gait is Gait.RUN else None)
            froude.plot(energy, curve(f"froude_max_{gait}"), style, color=colour)
            froude.plot(energy, curve(f"froude_min_{gait}"), style, color=colour, alpha=0.5)
    for gait, style in GAIT_STYLES.items():
        areas.plot([], [], style, color="0.3", label=f"robust {gait.noun}")
    areas.set(xlabel=axis_label(ds["energy"]), ylabel="robust area [% of S]",
              title=f"(b) robust areas per {name}")
    froude.set(xlabel=axis_label(ds["energy"]), ylabel="Froude number ω² r0 / g",
               title="(c) Froude range of robust gaits (light: minimum)")
    areas.legend(fontsize="small", ncols=3, loc="upper center", bbox_to_anchor=(0.5, -0.16))
    for ax in (areas, froude):
        ax.grid(alpha=0.3)
    return fig


def _curves(ds: xr.Dataset):
    """(label, colour, variable → values along energy) of each curve against energy: one per
    swept value, or a single one for an energy sweep (one energy per value)."""
    if ds.attrs["parameter"] == "energy":
        return [(None, "k", lambda name: ds[name].values[:, 0])]
    values, unit = ds["value"].values, ds["value"].attrs["units"]
    colours = colormaps["viridis"](np.linspace(0.0, 0.9, values.size))
    return [(f"{value:g} {unit}", colour, lambda name, i=index: ds[name].values[i])
            for index, (value, colour) in enumerate(zip(values, colours))]


def _speeds(ax, ds: xr.Dataset) -> None:
    """Energy sweep, panel (a): fastest symmetric robust walking and running vs energy."""
    energy = ds["energy"].values[:, 0]
    for gait, style in GAIT_STYLES.items():
        ax.plot(energy, ds[f"speed_{gait}"].values[:, 0], style + "o", color="k", ms=3,
                label=f"robust {gait.noun}")
    crossing = float(ds["transition_energy"].values[0])
    if np.isfinite(crossing):
        ax.axvline(crossing, color="0.5", lw=0.8, label=f"transition {crossing:g} J")
    ax.set(xlabel=axis_label(ds["energy"]), ylabel="fastest symmetric robust v_x on S [m/s]",
           title="(a) speeds of robust walking and running")
    ax.legend(fontsize="small")
    ax.grid(alpha=0.3)
