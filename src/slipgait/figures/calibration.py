"""Calibration figure: each claim's misfit against the calibrated parameter, training claims
solid and held-out ones dashed, the band where a claim agrees, the best value and its interval;
and the training objective."""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib import colormaps
from matplotlib.figure import FigureBase
from matplotlib.ticker import MaxNLocator

from . import canvas


def calibration_figure(result: xr.Dataset, *, figure: FigureBase | None = None) -> FigureBase:
    """Plot ``calibration.calibrate`` output.

    Parameters
    ----------
    result : xarray.Dataset
        The calibration (dims value, claim).
    figure : matplotlib.figure.Figure or SubFigure, optional
        An empty figure to draw into, to compose with one's own panels (one of
        ``fig.subfigures(1, 2)``, say); by default a new one.
    """
    fig = canvas(figure, (13.5, 4.8))
    claims_ax, objective_ax = fig.subplots(1, 2, width_ratios=(1.6, 1))
    value = result["value"]
    label = f"{value.attrs['long_name']} {result.attrs['parameter']} [{value.attrs['units']}]"
    colours = colormaps["tab20"](np.linspace(0, 1, result.sizes["claim"], endpoint=False))
    for colour, claim in zip(colours, result["claim"].values):
        held_out = str(result["subset"].sel(claim=claim).values) == "held-out"
        claims_ax.plot(value, result["misfit"].sel(claim=claim), "--" if held_out else "-",
                       marker=".", color=colour,
                       label=f"{claim}{' (held out)' if held_out else ''}")
    claims_ax.axhspan(-1.0, 1.0, color="0.9", zorder=0, label="agrees (±1 tolerance)")
    claims_ax.set(xlabel=label, ylabel="misfit (ours − paper) / tolerance [tolerances]",
                  title="(a) each claim against the parameter")
    finite = result["objective"].where(np.isfinite(result["objective"]))
    objective_ax.plot(value, finite, "ko-")
    objective_ax.set(xlabel=label, ylabel="RMS misfit of the training claims [tolerances]")
    for ax in (claims_ax, objective_ax):
        ax.axvspan(float(result["interval_low"]), float(result["interval_high"]), color="#c9e3c9",
                   alpha=0.7, zorder=0)
        ax.axvline(float(result["best"]), color="#1b6e20", lw=1.5)
        ax.axvline(result.attrs["default_value"], color="0.4", ls=":", lw=1.2)
        ax.grid(alpha=0.3)
    objective_ax.set_title("(b) training objective\n(best: green; interval: shaded; default: "
                           "dotted)", fontsize="medium")
    objective_ax.xaxis.set_major_locator(MaxNLocator(5))
    claims_ax.legend(fontsize="x-small", loc="upper left", bbox_to_anchor=(1.01, 1.0))
    return fig
