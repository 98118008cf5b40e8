"""Hopping figure (paper fig. GRFHopping): (a) the transition regions in S at the cycle's
energy with arrows between the two states the cycle alternates, (b) the vertical ground
reaction force of each leg over two cycles, phases shaded."""

from __future__ import annotations

from typing import TYPE_CHECKING

import xarray as xr
from matplotlib.figure import FigureBase
from matplotlib.patches import Patch

from ..codes import Gait
from ..trajectory import LEGS
from . import canvas
from .region_plane import fill_mask
from .style import GAIT_COLOURS, LABEL_BOX, LEG_COLOURS, axis_label, shade_phases

if TYPE_CHECKING:
    from ..transitions import HopCycle


def hopping_figure(regions_one: xr.Dataset, cycle: HopCycle,
                   *, figure: FigureBase | None = None) -> FigureBase:
    """Regions with the cycle's states (a) and its vertical GRF per leg (b).

    Parameters
    ----------
    regions_one : xarray.Dataset
        ``compute_regions`` at the cycle's energy and Δα (one energy, one Δα).
    cycle : transitions.HopCycle
        The hopping cycle.
    figure : matplotlib.figure.Figure or SubFigure, optional
        An empty figure to draw into, to compose with one's own panels (one of
        ``fig.subfigures(1, 2)``, say); by default a new one.
    """
    fig = canvas(figure, (11, 5.0))
    plane, force = fig.subplots(1, 2, width_ratios=(1, 1.5))
    r, vy = regions_one["r"].values, regions_one["vy"].values
    fill_mask(plane, r, vy, regions_one["robust_run"].values, GAIT_COLOURS[Gait.RUN])
    fill_mask(plane, r, vy, regions_one["robust_walk"].values, GAIT_COLOURS[Gait.WALK])
    fill_mask(plane, r, vy, regions_one["mechanism2_walk_to_run"].values, "k", hatch="////")
    fill_mask(plane, r, vy, regions_one["mechanism2_run_to_walk"].values, "k", hatch="\\\\\\\\")
    start, middle = (cycle.r, cycle.vy), cycle.middle
    for tail, head, label in ((start, middle, f"walk, α = {cycle.alpha:.1f}°"),
                              (middle, start, f"run, β = {cycle.beta:.1f}°")):
        plane.annotate("", head, tail, arrowprops={"arrowstyle": "->", "lw": 1.5,
                                                   "color": "k",
                                                   "connectionstyle": "arc3,rad=0.3"})
        # left of its state: the cycle's states lie at the right edge of the plane, where
        # labels to their right ran off the data and over the arrows
        plane.annotate(label, tail, fontsize=8, xytext=(-8, -4), textcoords="offset points",
                       ha="right", va="top", zorder=5, bbox=LABEL_BOX)
    plane.plot(*zip(start, middle), "ko", ms=4)
    plane.set(title=f"(a) transition regions in S, E = {cycle.trajectory.E:g} J",
              xlabel=axis_label(regions_one["r"]), ylabel=axis_label(regions_one["vy"]))
    plane.legend(handles=[Patch(color=GAIT_COLOURS[Gait.RUN], alpha=0.55, label="robust running"),
                          Patch(color=GAIT_COLOURS[Gait.WALK], alpha=0.55, label="robust walking"),
                          Patch(facecolor="none", edgecolor="k", hatch="////",
                                label="one step to robust running"),
                          Patch(facecolor="none", edgecolor="k", hatch="\\\\\\\\",
                                label="one step to robust walking")],
                 fontsize="x-small", loc="upper center", bbox_to_anchor=(0.5, -0.14), ncols=2)
    traj = cycle.trajectory
    shade_phases(force, traj.t, traj.phase)
    for leg in LEGS:
        force.plot(traj.t, traj.grf_y[:, leg], color=LEG_COLOURS[leg], label=f"leg {leg}")
    force.set(title="(b) vertical ground reaction force per leg, two cycles",
              xlabel="time t [s]", ylabel="vertical GRF / (m g)")
    force.legend(fontsize="small", loc="upper left", bbox_to_anchor=(1.01, 1.0))
    return fig
