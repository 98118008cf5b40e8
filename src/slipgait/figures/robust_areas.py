"""Robust-region figure, panels (a)–(c): areas on S against energy, one curve per Δα.

(a) robust areas per gait; (b) viable transitions to each robust gait; (c) the coverage of S by
robust gaits and transitions, with and without grounded running (paper fig. VxVblStbl).
"""

from __future__ import annotations

from collections.abc import Sequence

import xarray as xr
from matplotlib.figure import FigureBase
from matplotlib.lines import Line2D

from ..codes import Gait
from . import canvas
from .style import axis_label, copper_colours

GAIT_STYLES = {Gait.WALK: "-", Gait.RUN: "--", Gait.GROUNDED_RUN: "-."}
"""Line style per gait, as the paper's caption: running dashed, walking solid, grounded running
dash-dotted."""


def delta_colours(deltas: Sequence[float]) -> list:
    """Colour of each Δα, in the order given: the paper's copper scale by rank (dark = small
    Δα for increasing ``deltas``)."""
    return copper_colours(len(deltas))


def robust_areas_figure(regions: xr.Dataset, *, figure: FigureBase | None = None) -> FigureBase:
    """Panels (a)–(c) of the robust-region figure from ``compute_regions`` output.

    Parameters
    ----------
    regions : xarray.Dataset
        Regions over several energies and Δα.
    figure : matplotlib.figure.Figure or SubFigure, optional
        An empty figure to draw into, to compose with one's own panels (one of
        ``fig.subfigures(1, 2)``, say); by default a new one.

    Returns
    -------
    matplotlib.figure.Figure or SubFigure
    """
    fig = canvas(figure, (13, 5.0))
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
        ax.set_xlabel(axis_label(regions["energy"]))
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("area [% of the feasible area of S]")
    _legends(axes, colours, deltas)
    return fig


def _legends(axes, colours, deltas):
    """One legend below the panels: line styles name the gaits and the coverage, colours the
    Δα (never over the data)."""
    fig = axes[0].figure
    handles = [Line2D([], [], ls=style, color="k", label=gait.label)
               for gait, style in GAIT_STYLES.items()]
    handles += [Line2D([], [], color=colour, lw=2.5, label=f"Δα = {delta:g}°")
                for colour, delta in zip(colours, deltas)]
    handles += [Line2D([], [], ls="-.", color="0.4", label="(c) all gaits"),
                Line2D([], [], ls="-", color="0.4", label="(c) walking and running")]
    fig.legend(handles=handles, loc="outside lower center", ncols=7, fontsize="small")
