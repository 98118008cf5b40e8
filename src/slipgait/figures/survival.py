"""Monte Carlo robustness check (``montecarlo.monte_carlo``): survival against steps, per start
class, and a map of survival over S at one energy."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import xarray as xr
from matplotlib.axes import Axes
from matplotlib.figure import FigureBase

from . import canvas, canvas_axes
from .style import axis_label

CLASS_STYLES = {"robust": ("#1a7f37", "-", "inside ρ"),
                "viable": ("#d4a017", "--", "in V ∖ ρ"),
                "outside": ("#b03a2e", ":", "outside V")}


def _title(result: xr.Dataset) -> str:
    a = result.attrs
    return (f"{a['gait'].replace('_', ' ')}, E = {a['energy']:g} J, Δα = {a['delta_alpha']:g}°, "
            f"{a['policy']} policy")


def survival_figure(results: xr.Dataset | Sequence[xr.Dataset],
                    *, figure: FigureBase | None = None) -> FigureBase:
    """Fraction of walkers still in their gait against steps, one curve per start class.

    Parameters
    ----------
    results : xarray.Dataset or sequence of xarray.Dataset
        One ``monte_carlo`` result or several, one panel each (e.g. one per energy or per
        policy).
    figure : matplotlib.figure.Figure or SubFigure, optional
        An empty figure to draw into, to compose with one's own panels (one of
        ``fig.subfigures(1, 2)``, say); by default a new one.
    """
    results = [results] if isinstance(results, xr.Dataset) else list(results)
    fig = canvas(figure, (4.6 * len(results), 3.8))
    axes = fig.subplots(1, len(results), squeeze=False)[0]
    for ax, result in zip(axes, results):
        for name, (colour, style, label) in CLASS_STYLES.items():
            n = int(result["walkers"].sel(start_class=name))
            if n == 0:
                continue
            curve = result["survival"].sel(start_class=name).values
            ax.step(result["step"].values, curve, style, where="post", color=colour,
                    label=f"{label} (n = {n}): {100 * curve[-1]:.1f} %")
        ax.set(xlabel="steps", ylabel="fraction still in the gait", ylim=(-0.02, 1.02),
               title=_title(result))
        ax.grid(alpha=0.3)
        ax.legend(fontsize="small", loc="center right")
    return fig


def survival_map_figure(result: xr.Dataset,
                        *, ax: Axes | None = None, figure: FigureBase | None = None) -> FigureBase:
    """Start states on S coloured by the steps each walker took, over the outlines of ρ and V
    (the result's ``robust_region`` and ``viable_region``).

    Parameters
    ----------
    result : xarray.Dataset
        One ``monte_carlo`` result.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into, beside one's own panels; by default new axes on ``figure``.
    figure : matplotlib.figure.Figure or SubFigure, optional
        An empty figure to draw into, to compose with one's own panels (one of
        ``fig.subfigures(1, 2)``, say); by default a new one.
    """
    fig, ax = canvas_axes(ax, figure, (6.4, 4.6))
    gait = result.attrs["gait"]
    r, vy = result["r"].values, result["vy"].values
    for kind, colour in (("viable", "#d4a017"), ("robust", "#1a7f37")):
        mask = result[f"{kind}_region"].values.astype(float).T
        if mask.any():
            ax.contour(r, vy, mask, levels=[0.5], colors=colour, linewidths=1.4)
        ax.plot([], [], color=colour, label=f"{'ρ' if kind == 'robust' else 'V'} "
                                             f"({kind} {gait.replace('_', ' ')})")
    points = ax.scatter(result["r_start"].values, result["vy_start"].values,
                        c=result["steps"].values, s=6, cmap="viridis",
                        vmin=0, vmax=result.attrs["n_steps"], rasterized=True)
    fig.colorbar(points, ax=ax, label="steps kept in the gait")
    ax.set(xlabel=axis_label(result["r"]), ylabel=axis_label(result["vy"]),
           title=_title(result))
    ax.legend(fontsize="small", loc="upper left")
    if np.isfinite(r).all():
        ax.set_xlim(r[0], r[-1])
    return fig
