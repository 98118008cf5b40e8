"""Transition-region figure, panel (b): Froude number against hip excursion of the symmetric
robust gaits at one energy, with arrows for the transitions of the strategies (paper fig.
TrnstionRegion b: (1) constant hip excursion, (2) constant Froude number, (3) fitted to the
experiment)."""

import pandas as pd
from matplotlib.axes import Axes
from matplotlib.figure import FigureBase

from . import canvas_axes
from .style import GAIT_COLOURS, LABEL_BOX


def _point(gait: pd.Series) -> tuple[float, float]:
    """(hip excursion [cm], Froude number) of a gait row, as plotted."""
    return 100 * float(gait["hip_amplitude"]), float(gait["froude"])


def froude_hip_figure(gaits: pd.DataFrame, energy: float, robust_only: bool = True,
                      arrows: dict | None = None,
                      *, ax: Axes | None = None, figure: FigureBase | None = None) -> FigureBase:
    """Froude number vs hip excursion [cm] of symmetric gaits (``gaits.symmetric_gaits``), the
    hip excursion as the paper defines it: the amplitude of the hip's vertical oscillation.

    Parameters
    ----------
    gaits : pandas.DataFrame
        Table of ``symmetric_gaits``.
    energy : float
        Its energy [J], for the title.
    robust_only : bool
        Show only the gaits flagged robust.
    arrows : dict, optional
        ``{label: (start, target)}`` gait rows (``TransitionResult.start``/``.target``): an
        arrow from start to target, numbered in order.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into, beside one's own panels; by default new axes on ``figure``.
    figure : matplotlib.figure.Figure or SubFigure, optional
        An empty figure to draw into, to compose with one's own panels (one of
        ``fig.subfigures(1, 2)``, say); by default a new one.
    """
    fig, ax = canvas_axes(ax, figure, (6.0, 4.6))
    table = gaits[gaits["robust"] == True] if robust_only else gaits  # noqa: E712
    for gait, rows in table.groupby("gait"):
        ax.plot(100 * rows["hip_amplitude"], rows["froude"], "o", ms=4,
                color=GAIT_COLOURS.get(gait, "k"), label=f"symmetric {gait.replace('-', ' ')}")
    for number, (label, (start, target)) in enumerate((arrows or {}).items(), start=1):
        ax.annotate("", _point(target), _point(start),
                    arrowprops={"arrowstyle": "->", "color": "k", "lw": 1.3})
        middle = [(a + b) / 2 for a, b in zip(_point(start), _point(target))]
        ax.annotate(f"({number})", middle, fontsize=9, xytext=(4, 4),
                    textcoords="offset points", zorder=5, bbox=LABEL_BOX)
        ax.plot([], [], " ", label=f"({number}) {label}")
    ax.set(xlabel="hip excursion (amplitude) [cm]", ylabel="Froude number ω² r0 / g",
           title=f"Symmetric {'robust ' if robust_only else ''}gaits at E = {energy:g} J")
    if len(table):
        ax.legend(fontsize="small", loc="upper left", bbox_to_anchor=(1.01, 1.0))
    else:
        ax.text(0.5, 0.5, "no symmetric gaits to show", transform=ax.transAxes, ha="center")
    ax.grid(alpha=0.3)
    return fig
