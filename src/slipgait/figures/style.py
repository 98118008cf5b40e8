"""Shared look of the figures: phase colours and the shading of contact phases."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ..codes import Phase

if TYPE_CHECKING:
    import pandas as pd
    from matplotlib.axes import Axes

PHASE_COLOURS = {Phase.FLIGHT: "#f4c2c2", Phase.DOUBLE_STANCE: "#c9d9ee"}
"""Background colour of the phases that are shaded (single stance is left white)."""
LEG_COLOURS = ("#1f4e9c", "#c0392b")
LABEL_BOX = {"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none", "alpha": 0.85}
"""Background of a text label placed among markers and hatching, so that it stays legible."""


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


TRANSITION_COLOUR = "0.88"
"""Background of the steps of a transition proper in per-step figures."""


def mark_transition(ax: Axes, steps: pd.DataFrame) -> None:
    """Shade the steps of the transition proper (neither ``lead`` nor ``hold``) on a per-step
    axis whose x is the step index, so the steady steps before and after stand apart."""
    inside = steps[~steps.phase.isin(("lead", "hold"))]["index"]
    if len(inside):
        ax.axvspan(inside.min() - 0.5, inside.max() + 0.5, color=TRANSITION_COLOUR, lw=0,
                   zorder=0, label="transition")
