"""Shared look of the figures: phase colours and the shading of contact phases."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..codes import Gait, Phase

if TYPE_CHECKING:
    import pandas as pd
    from matplotlib.axes import Axes

PHASE_COLOURS = {Phase.FLIGHT: "#f4c2c2", Phase.DOUBLE_STANCE: "#c9d9ee"}
"""Background colour of the phases that are shaded (single stance is left white)."""
LEG_COLOURS = ("#1f4e9c", "#c0392b")
GAIT_COLOURS = {Gait.WALK: "#c2378f", Gait.GROUNDED_RUN: "0.5", Gait.RUN: "#3b7dd8"}
"""One colour per gait in every figure (robust walking magenta, running blue, as in the
region plane figure)."""
LABEL_BOX = {"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none", "alpha": 0.85}
"""Background of a text label placed among markers and hatching, so that it stays legible."""


COPPER = "copper"
"""The paper's colour scale for an ordered parameter (Δα, the retraction rate)."""


def copper_colours(count: int) -> list:
    """``count`` colours evenly spaced by rank along the copper scale (dark = first), so that
    neighbouring values such as 0.25° and 0.5° can be told apart."""
    from matplotlib import colormaps

    cmap = colormaps[COPPER]
    return [cmap(x) for x in np.linspace(0.1, 1.0, count)]


def shade_phases(ax: Axes, time: np.ndarray, phase: np.ndarray) -> None:
    """Shade the flight and double-stance intervals of ``phase`` over ``time`` on ``ax``."""
    phase = np.asarray(phase)
    change = np.nonzero(np.diff(phase))[0] + 1
    bounds = np.concatenate([[0], change, [len(phase)]])
    labelled = set()
    for start, stop in zip(bounds[:-1], bounds[1:]):
        kind = Phase(int(phase[start]))
        if kind not in PHASE_COLOURS:
            continue
        label = None if kind in labelled else kind.name.lower().replace("_", " ")
        labelled.add(kind)
        ax.axvspan(time[start], time[min(stop, len(time) - 1)], color=PHASE_COLOURS[kind],
                   lw=0, zorder=0, label=label)


def axis_label(variable) -> str:
    """An axis label from a variable's CF attributes, ``"long_name [units]"`` (as xarray's
    plots label their axes), falling back to its name; one line, never wrapped."""
    name = variable.attrs.get("long_name", variable.name)
    units = variable.attrs.get("units")
    return f"{name} [{units}]" if units else str(name)


TRANSITION_COLOUR = "0.88"
"""Background of the steps of a transition proper in per-step figures."""


def mark_transition(ax: Axes, steps: pd.DataFrame) -> None:
    """Shade the steps of the transition proper (neither ``lead`` nor ``hold``) on a per-step
    axis whose x is the step index, so the steady steps before and after stand apart."""
    inside = steps[~steps.phase.isin(("lead", "hold"))]["index"]
    if len(inside):
        ax.axvspan(inside.min() - 0.5, inside.max() + 0.5, color=TRANSITION_COLOUR, lw=0,
                   zorder=0, label="transition")
