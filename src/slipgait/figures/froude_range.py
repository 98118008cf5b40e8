"""Robust-region figure, panel (d): the Froude range of robust walking and running against
energy (paper fig. VxVblStbl d).

The paper's text reads this panel for the symmetric gaits ("the maximum speed of symmetric
robust walking shows a strong slowdown with a sudden change of slope" at 830 J; at 840 J
symmetric robust running and walking "share all the possible velocities"), so their smallest
and largest Froude number is the main layer; the range over the whole robust region, one curve
per Δα as the caption describes, is drawn lighter behind it.
"""

import numpy as np
import pandas as pd
import xarray as xr
from matplotlib.axes import Axes
from matplotlib.figure import FigureBase

from ..codes import Gait
from . import canvas_axes
from .robust_areas import delta_colours
from .style import axis_label

STYLES = {Gait.WALK: "--", Gait.RUN: "-"}
"""Line style per gait, as the paper's caption: walking dashed, running continuous."""
REGION_ALPHA = 0.35
"""Opacity of the whole-region layer."""


def symmetric_froude_range(gaits: dict[float, pd.DataFrame], gait: str) -> pd.DataFrame:
    """Smallest and largest Froude number of the robust symmetric gaits of one kind.

    ``gaits`` maps energy [J] → ``gaits.symmetric_gaits`` table; returns columns ``min`` and
    ``max`` indexed by energy (nan where there is none).
    """
    rows = {}
    for E, table in sorted(gaits.items()):
        robust = table[(table.gait == gait) & (table.robust == True)].froude  # noqa: E712
        rows[float(E)] = (robust.min(), robust.max()) if len(robust) else (np.nan, np.nan)
    return pd.DataFrame.from_dict(rows, orient="index", columns=["min", "max"])


def froude_range_figure(froude: xr.Dataset, symmetric: dict[float, pd.DataFrame] | None = None,
                        symmetric_delta: float | None = None,
                        *, ax: Axes | None = None, figure: FigureBase | None = None) -> FigureBase:
    """Panel (d) from ``gaits.robust_froude_range`` output (the whole robust regions) and,
    when given, the symmetric gait tables per energy found at Δα = ``symmetric_delta`` [deg]
    (drawn as the main layer, the regions lighter).

    Parameters
    ----------
    froude : xarray.Dataset
        ``gaits.robust_froude_range`` of the regions.
    symmetric : dict of float to pandas.DataFrame, optional
        ``symmetric_gaits`` tables by energy [J].
    symmetric_delta : float, optional
        The Δα [deg] they were found at, for the legend.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into, beside one's own panels; by default new axes on ``figure``.
    figure : matplotlib.figure.Figure or SubFigure, optional
        An empty figure to draw into, to compose with one's own panels (one of
        ``fig.subfigures(1, 2)``, say); by default a new one.
    """
    fig, ax = canvas_axes(ax, figure, (7.5, 4.2))
    energy = froude["energy"].values
    deltas = froude["delta_alpha"].values
    region_alpha = 1.0 if symmetric is None else REGION_ALPHA
    for colour, delta in zip(delta_colours(deltas), deltas):
        for gait, style in STYLES.items():
            for bound in ("min", "max"):
                values = froude[f"froude_{bound}_{gait}"].sel(delta_alpha=delta).values
                ax.plot(energy, values, style, color=colour, lw=1.0, alpha=region_alpha)
    if symmetric is not None:
        for gait, style in STYLES.items():
            span = symmetric_froude_range(symmetric, gait)
            for bound, marker in (("min", "v"), ("max", "^")):
                ax.plot(span.index, span[bound], style, color="k", lw=2.0, marker=marker,
                        markersize=5, label=f"symmetric robust {gait.noun}, {bound}imum"
                        + (f" (Δα = {symmetric_delta:g}°)" if symmetric_delta else ""))
    for gait, style in STYLES.items():
        ax.plot([], [], style, color="0.5", alpha=region_alpha,
                label=f"whole robust {gait.noun} region, min and max")
    for colour, delta in zip(delta_colours(deltas), deltas):
        ax.plot([], [], color=colour, alpha=region_alpha, label=f"Δα = {delta:g}° (regions)")
    ax.set(xlabel=axis_label(froude["energy"]), ylabel="Froude number ω² r0 / g",
           title="(d) Froude range of robust gaits on S")
    ax.legend(fontsize="x-small", loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.grid(alpha=0.3)
    shown = np.concatenate([froude[v].values.ravel() for v in froude.data_vars
                            if "grounded" not in v])
    shown = shown[np.isfinite(shown)]
    ax.set_ylim(bottom=0.0, top=1.05 * shown.max() if shown.size else 1.0)
    return fig
