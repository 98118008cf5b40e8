"""Hip excursion and duty factor over the steps of transitions (paper fig. DFE): steady steps
of the start gait, the transition (shaded), steady steps of the target gait."""

from __future__ import annotations

from matplotlib.figure import FigureBase
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from ..codes import Gait
from . import canvas
from .style import GAIT_COLOURS, TRANSITION_COLOUR, mark_transition

HIP_COLOUR = GAIT_COLOURS[Gait.RUN]
"""Hip excursion in the blue of running; the duty factor in black."""


def dfe_figure(results: dict, *, figure: FigureBase | None = None) -> FigureBase:
    """One panel per transition: hip excursion [cm] (left axis, blue) and duty factor (right
    axis, black) per step, the transition's own steps shaded.

    Parameters
    ----------
    results : dict
        ``{title: TransitionResult}``, e.g. constant hip excursion and constant Froude number.
    figure : matplotlib.figure.Figure or SubFigure, optional
        An empty figure to draw into, to compose with one's own panels (one of
        ``fig.subfigures(1, 2)``, say); by default a new one.
    """
    fig = canvas(figure, (5.5 * len(results), 4.0))
    axes = fig.subplots(1, len(results), squeeze=False)[0]
    for ax, (title, result) in zip(axes, results.items()):
        steps = result.steps
        mark_transition(ax, steps)
        ax.plot(steps["index"], 100 * steps["hip_amplitude"], "o-", color=HIP_COLOUR)
        ax.set(xlabel="step number", ylabel="hip excursion (amplitude) [cm]", title=title)
        ax.tick_params(axis="y", colors=HIP_COLOUR)
        ax.yaxis.label.set_color(HIP_COLOUR)
        duty = ax.twinx()
        duty.plot(steps["index"], steps["duty_factor"], "s-", color="k")
        duty.set(ylabel="duty factor", ylim=(0.0, 1.0))
    fig.legend(handles=[Line2D([], [], color=HIP_COLOUR, marker="o", label="hip excursion"),
                        Line2D([], [], color="k", marker="s", label="duty factor"),
                        Patch(color=TRANSITION_COLOUR, label="transition steps")],
               loc="outside lower center", ncols=3, fontsize="small")
    return fig
