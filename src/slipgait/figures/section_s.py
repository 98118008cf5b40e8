"""Illustration of a walking and a running step and of the section S (paper fig. SectionS),
drawn from simulated trajectories: the body path with its phases shaded, the legs drawn at
every event, and S — single stance with the stance leg vertical — marked where the step
starts and ends."""

from __future__ import annotations

import numpy as np

from matplotlib.figure import FigureBase
from matplotlib.patches import Patch

from . import canvas
from .style import LEG_COLOURS, PHASE_COLOURS, shade_phases

EVENT_LABELS = {"touchdown": "touchdown", "rear_liftoff": "lift-off (rear leg)",
                "liftoff": "lift-off", "flight_touchdown": "touchdown"}


def _legs_at(ax, traj, event) -> None:
    """Draw each leg on the ground just before or just after ``event`` as a line from its foot
    to the body (a foot stays put while it is on the ground): from the samples at the event's
    instant and the one after, or, on a uniform time base (``simulate(..., dt=...)``) that
    holds no sample at the event, from the samples either side of it."""
    first = int(np.searchsorted(traj.t, event.t, side="left"))
    after = int(np.searchsorted(traj.t, event.t, side="right"))
    first -= first == after  # no sample at the event: start from the one before it
    around = traj.foot_x[max(first, 0):min(after + 1, traj.t.size)]
    for leg in (0, 1):
        feet = around[:, leg][np.isfinite(around[:, leg])]
        if feet.size:
            ax.plot([feet[0], event.x], [0.0, event.y], color=LEG_COLOURS[leg], lw=1.4,
                    alpha=0.8)


def section_s_figure(trajectories: dict, *, figure: FigureBase | None = None) -> FigureBase:
    """One panel per trajectory: body path, legs at the events, phases and S labelled.

    Parameters
    ----------
    trajectories : dict
        ``{title: Trajectory}``, e.g. one symmetric walking and one running step.
    figure : matplotlib.figure.Figure or SubFigure, optional
        An empty figure to draw into, to compose with one's own panels (one of
        ``fig.subfigures(1, 2)``, say); by default a new one.
    """
    fig = canvas(figure, (4.8 * len(trajectories), 4.4))
    axes = fig.subplots(1, len(trajectories), squeeze=False)[0]
    for ax, (title, traj) in zip(axes, trajectories.items()):
        shade_phases(ax, traj.x, traj.phase)
        ax.plot(traj.x, traj.y, color="k", lw=1.6, label="body (point mass)")
        for event in traj.events.itertuples():
            _legs_at(ax, traj, event)
            if event.kind == "midstance":
                ax.axvline(event.x, color="0.4", ls="--", lw=0.9)
                ax.annotate("S", (event.x, event.y), xytext=(4, 8), textcoords="offset points",
                            fontsize=11, weight="bold")
            elif event.kind in EVENT_LABELS:
                ax.annotate(EVENT_LABELS[event.kind], (event.x, event.y), xytext=(0, 12),
                            textcoords="offset points", fontsize=7, rotation=90,
                            ha="right" if "lift" in event.kind else "left", va="bottom")
        ax.axhline(0.0, color="k", lw=1.0)
        ax.set(title=title, xlabel="horizontal position x [m]", ylabel="height y [m]",
               ylim=(-0.05, 1.4 * float(traj.y.max())))
    handles = [Patch(facecolor="white", edgecolor="0.6", label="single stance")]
    handles += [Patch(color=colour, label=kind.name.lower().replace("_", " "))
                for kind, colour in PHASE_COLOURS.items()]
    handles += [Patch(color=colour, label=f"leg {leg}") for leg, colour in enumerate(LEG_COLOURS)]
    ncols = 5 if len(trajectories) > 1 else 3  # one panel is too narrow for one row
    fig.legend(handles=handles, loc="outside lower center", ncols=ncols, fontsize="small")
    return fig
