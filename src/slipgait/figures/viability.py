"""Appendix viability figures: viable running and walking regions, copper scale by Δα.

One row per energy, columns running and walking; one shade per Δα on the copper scale of the
robust-region figure (small Δα dark, as in its panels (a)–(d)), each Δα's region drawn over
those of the smaller ones, which hold it (paper figs. Viability3 for 780–810 J and Viability4
for 820–880 J: "The (cooper) gray scale color represents the viability regions").
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np
import xarray as xr
from matplotlib.figure import FigureBase

from ..codes import Gait
from . import canvas
from .robust_areas import delta_colours
from .style import axis_label


def viability_figure(regions: xr.Dataset, energies: Iterable[float],
                     *, figure: FigureBase | None = None) -> FigureBase:
    """Viable running and walking regions at each of ``energies`` [J], one shade per Δα.

    Parameters
    ----------
    regions : xarray.Dataset
        ``compute_regions`` output.
    energies : iterable of float
        The energies [J] drawn, one row of panels each.
    figure : matplotlib.figure.Figure or SubFigure, optional
        An empty figure to draw into, to compose with one's own panels (one of
        ``fig.subfigures(1, 2)``, say); by default a new one.
    """
    energies = list(energies)
    fig = canvas(figure, (7.5, 2.6 * len(energies)))
    axes = fig.subplots(len(energies), 2, squeeze=False)
    deltas = np.sort(regions["delta_alpha"].values)
    shades = delta_colours(deltas)
    for row, E in zip(axes, energies):
        one = regions.sel(energy=E)
        r, vy = one["r"].values, one["vy"].values
        for ax, gait in zip(row, (Gait.RUN, Gait.WALK)):
            for colour, delta in zip(shades, deltas):
                mask = one[f"viable_{gait}"].sel(delta_alpha=delta).values
                ax.contourf(r, vy, mask.T.astype(float), levels=[0.5, 1.5], colors=[colour])
            ax.set(title=f"viable {gait.noun}, E = {E:g} J",
                   xlabel=axis_label(one["r"]), ylabel=axis_label(one["vy"]))
    handles = [axes[0, 1].plot([], [], "s", color=colour, label=f"Δα = {delta:g}°")[0]
               for colour, delta in zip(shades, deltas)]
    fig.legend(handles=handles, loc="outside lower center", ncols=min(len(handles), 4),
               fontsize="small")  # eight Δα in one row ran off both sides of the figure
    return fig
