"""Change of the angle of attack over the steps of transitions (paper appendix B figures
angleR2W and angleW2R), relative to the angle of steady walking, as appendix B measures it
("we evaluate the change of the angle of attack against the angle of attack of walking"): the
start gait of a walk → run transition, the target gait of a run → walk one."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import FigureBase

from ..codes import Gait
from . import canvas
from .style import mark_transition


def walking_angle(result) -> float:
    """The angle of attack [deg] of the transition's symmetric walking gait (its start or its
    target)."""
    walk = result.start if result.start.gait == Gait.WALK else result.target
    return float(walk.alpha)


def angle_sequence_figure(results: dict, measured: dict | None = None,
                          *, figure: FigureBase | None = None) -> FigureBase:
    """α − α(walking) per step for each transition (steady start steps, the transition
    shaded, steady target steps), measured changes dotted if given.

    Parameters
    ----------
    results : dict
        ``{title: TransitionResult}``.
    measured : dict, optional
        ``{title: array of angle changes [deg]}`` from ``analysis.detect_touchdowns``.
    figure : matplotlib.figure.Figure or SubFigure, optional
        An empty figure to draw into, to compose with one's own panels (one of
        ``fig.subfigures(1, 2)``, say); by default a new one.
    """
    fig = canvas(figure, (5.5 * len(results), 3.8))
    axes = fig.subplots(1, len(results), squeeze=False)[0]
    for ax, (title, result) in zip(axes, results.items()):
        mark_transition(ax, result.steps)
        alpha = result.steps["alpha"].to_numpy()
        ax.plot(result.steps["index"], alpha - walking_angle(result), "o-", color="k",
                label="model")
        if measured and title in measured:
            values = np.asarray(measured[title])
            ax.plot(np.arange(values.size), values, "o:", color="0.5", label="measured")
        ax.set(xlabel="step number", ylabel="α − α of steady walking [deg]", title=title)
        ax.axhline(0.0, color="0.7", lw=0.8)
        ax.legend(fontsize="small")
    return fig
