"""Transition-region figure, panel (b): Froude number against hip excursion of the symmetric
robust gaits at one energy (paper fig. TrnstionRegion b)."""

import pandas as pd
from matplotlib.figure import Figure

from .region_plane import RUN_COLOUR, WALK_COLOUR

COLOURS = {"walk": WALK_COLOUR, "run": RUN_COLOUR, "grounded-run": "0.5"}


def froude_hip_figure(gaits: pd.DataFrame, energy: float, robust_only: bool = True) -> Figure:
    """Froude number vs hip excursion [cm] of symmetric gaits (``gaits.symmetric_gaits``), the
    hip excursion as the paper defines it: the amplitude of the hip's vertical oscillation."""
    fig = Figure(figsize=(5.5, 4.2), layout="constrained")
    ax = fig.subplots()
    table = gaits[gaits["robust"] == True] if robust_only else gaits  # noqa: E712
    for gait, rows in table.groupby("gait"):
        ax.plot(100 * rows["hip_amplitude"], rows["froude"], "o", ms=4,
                color=COLOURS.get(gait, "k"), label=f"symmetric {gait.replace('-', ' ')}")
    ax.set(xlabel="hip excursion (amplitude) [cm]", ylabel="Froude number ω² r0 / g",
           title=f"Symmetric {'robust ' if robust_only else ''}gaits at E = {energy:g} J")
    if len(table):
        ax.legend(fontsize="small")
    else:
        ax.text(0.5, 0.5, "no symmetric gaits to show", transform=ax.transAxes, ha="center")
    ax.grid(alpha=0.3)
    return fig
