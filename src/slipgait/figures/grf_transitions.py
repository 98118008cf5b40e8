"""Vertical ground reaction forces during transitions, one row per strategy and one column per
direction (paper fig. GRFTransition, six panels)."""

from __future__ import annotations

from matplotlib.figure import FigureBase

from ..codes import Gait
from ..trajectory import LEGS
from . import canvas
from .style import LEG_COLOURS, shade_phases


def grf_transitions_figure(results: dict, alpha_max: float = 90.0,
                           *, figure: FigureBase | None = None) -> FigureBase:
    """Panels of vertical GRF per leg for transitions.

    Parameters
    ----------
    results : dict
        ``{(strategy, start): TransitionResult}``; rows follow the strategies in insertion
        order, columns the start gaits (walk, run).
    alpha_max : float
        End of the maps' angle axis [deg]: a panel whose transition lands a step there says
        so (its admissible interval may reach past the axis, unseen).
    figure : matplotlib.figure.Figure or SubFigure, optional
        An empty figure to draw into, to compose with one's own panels (one of
        ``fig.subfigures(1, 2)``, say); by default a new one.
    """
    from ..comparison import steps_at_axis_end

    strategies = list(dict.fromkeys(key[0] for key in results))
    fig = canvas(figure, (11, 2.8 * len(strategies)))
    axes = fig.subplots(len(strategies), 2, squeeze=False, sharey=True)
    for row, strategy in enumerate(strategies):
        for col, start in enumerate((Gait.WALK, Gait.RUN)):
            ax = axes[row, col]
            result = results.get((strategy, start))
            direction = "walk → run" if start is Gait.WALK else "run → walk"
            ax.set_title(f"({'abcdef'[2 * row + col]}) {strategy}, {direction}")
            if result is None:
                ax.text(0.5, 0.5, "no transition", transform=ax.transAxes, ha="center")
                continue
            traj = result.trajectory
            shade_phases(ax, traj.t, traj.phase)
            for leg in LEGS:
                ax.plot(traj.t, traj.grf_y[:, leg], color=LEG_COLOURS[leg], label=f"leg {leg}")
            switch = result.steps[result.steps.gait != result.steps.gait.iloc[0]]
            if len(switch):
                first = int(switch["index"].iloc[0])
                ax.axvline(traj.events[traj.events.step == first].t.iloc[0], color="k",
                           ls=":", lw=1)
            ax.set(xlabel="time t [s]", ylabel="vertical GRF / (m g)")
            at_end = steps_at_axis_end(result, alpha_max)
            if at_end:
                ax.text(0.99, 0.97, f"transition step {', '.join(map(str, at_end))} at "
                        f"α = {alpha_max:g}°: the end of the angle axis", transform=ax.transAxes,
                        ha="right", va="top", fontsize="x-small", color="#a04000")
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncols=len(labels), fontsize="small")
    return fig
