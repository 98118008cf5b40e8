"""Transition-region figure, panel (a) (paper fig. TrnstionRegion a): robust running and walking
filled, one-step robust → robust transitions hatched diagonally, robust walking that can step
into the non-robust transition region hatched horizontally (that region, the bridge of
mechanism 1, outlined), at two energies; a right panel with two example transitions numbered
as in the paper's text, a star on each state inside a transition region.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np
import xarray as xr
from matplotlib.figure import FigureBase
from matplotlib.patches import Patch

from ..codes import Gait
from . import canvas
from .region_plane import fill_mask
from .style import GAIT_COLOURS, LABEL_BOX, axis_label

TRANSITION_SETS = ("mechanism1_bridge", "mechanism1_entry", "mechanism2_walk_to_run",
                   "mechanism2_run_to_walk")
"""Sets whose states get a star in the numbered paths."""
PATH_STYLES = (("-o", "k", (5, 4)), ("--s", "0.3", (5, -11)))
"""Line style, colour and label offset [points] of the two example paths."""


def _draw_sets(ax, one: xr.Dataset) -> None:
    """Robust regions filled, the transition sets hatched, the bridge outlined."""
    r, vy = one["r"].values, one["vy"].values
    fill_mask(ax, r, vy, one["robust_run"].values, GAIT_COLOURS[Gait.RUN])
    fill_mask(ax, r, vy, one["robust_walk"].values, GAIT_COLOURS[Gait.WALK])
    fill_mask(ax, r, vy, one["mechanism2_walk_to_run"].values, "k", hatch="////")
    fill_mask(ax, r, vy, one["mechanism2_run_to_walk"].values, "k", hatch="\\\\\\\\")
    fill_mask(ax, r, vy, one["mechanism1_entry"].values, "k", hatch="----")
    if one["mechanism1_bridge"].values.any():
        ax.contour(r, vy, one["mechanism1_bridge"].values.T.astype(float), levels=[0.5],
                   colors=GAIT_COLOURS[Gait.WALK], linewidths=1.2, linestyles="--")


def _labels(states: np.ndarray, first: int, cell: np.ndarray) -> list[tuple[str, int]]:
    """Number consecutive states from ``first``; states within 1.5 grid cells of the previous
    one share a label "a–b" (no labels piled on each other). Returns (label, index of the
    state it is drawn at)."""
    groups = [[0]]
    for k in range(1, len(states)):
        close = np.all(np.abs(states[k] - states[groups[-1][-1]]) <= 1.5 * cell)
        groups[-1].append(k) if close else groups.append([k])
    labels = []
    for group in groups:
        a, b = first + group[0], first + group[-1]
        labels.append((str(a) if a == b else f"{a}–{b}", group[-1]))
    return labels


def _in_sets(one: xr.Dataset, r: float, vy: float) -> bool:
    """Whether the grid point nearest (r, vy) lies in a transition set."""
    i = int(np.argmin(np.abs(one["r"].values - r)))
    j = int(np.argmin(np.abs(one["vy"].values - vy)))
    return any(bool(one[name].values[i, j]) for name in TRANSITION_SETS)


def transition_regions_figure(regions: xr.Dataset, energies: Iterable[float], delta_alpha: float,
                              examples: dict | None = None, example_energy: float | None = None
                              , *, figure: FigureBase | None = None) -> FigureBase:
    """Transition regions at ``energies`` and, right, numbered example transitions.

    Parameters
    ----------
    regions : xarray.Dataset
        Output of ``compute_regions`` holding ``energies`` and ``delta_alpha``.
    energies : sequence of float
        Energies [J] of the left panels (the paper shows two).
    delta_alpha : float
        Δα [deg].
    examples : dict, optional
        ``{title: table of states with columns r, vy}``, at most two, drawn in order in the
        right panel and numbered on: the states of each transition from its symmetric start to
        its arrival at the symmetric target (``TransitionResult.path()``).
    example_energy : float, optional
        Energy [J] of the examples (default: the last of ``energies``).
    figure : matplotlib.figure.Figure or SubFigure, optional
        An empty figure to draw into, to compose with one's own panels (one of
        ``fig.subfigures(1, 2)``, say); by default a new one.
    """
    energies = list(energies)
    panels = len(energies) + bool(examples)
    fig = canvas(figure, (4.3 * panels, 4.4))
    axes = fig.subplots(1, panels, squeeze=False, sharey=True)[0]
    for ax, E in zip(axes, energies):
        _draw_sets(ax, regions.sel(energy=E, delta_alpha=delta_alpha))
        ax.set(title=f"E = {E:g} J", xlabel=axis_label(regions["r"]))
    if examples:
        E = energies[-1] if example_energy is None else example_energy
        one = regions.sel(energy=E, delta_alpha=delta_alpha)
        ax = axes[-1]
        _draw_sets(ax, one)
        cell = np.array([np.diff(one["r"].values[:2])[0], np.diff(one["vy"].values[:2])[0]])
        number, previous_end = 1, None
        for (title, path), (style, colour, offset) in zip(examples.items(), PATH_STYLES):
            states = path[["r", "vy"]].to_numpy()
            if previous_end is not None and np.all(np.abs(states[0] - previous_end) <= 1.5 * cell):
                number -= 1  # starts where the previous example ended: the same number
            ax.plot(states[:, 0], states[:, 1], style, color=colour, ms=3.5, lw=1.2,
                    label=title)
            for label, k in _labels(states, number, cell):
                star = "*" if _in_sets(one, *states[k]) else ""
                ax.annotate(label + star, states[k], fontsize=8, xytext=offset,
                            textcoords="offset points", color=colour, weight="bold", zorder=5,
                            bbox=LABEL_BOX)
            number, previous_end = number + len(states), states[-1]
        ax.set(title=f"examples at E = {E:g} J", xlabel=axis_label(regions["r"]))
    axes[0].set_ylabel(axis_label(regions["vy"]))
    fig.suptitle(f"Viable transitions, Δα = {delta_alpha:g}°")
    handles = [Patch(color=GAIT_COLOURS[Gait.RUN], alpha=0.55, label="robust running"),
               Patch(color=GAIT_COLOURS[Gait.WALK], alpha=0.55, label="robust walking"),
               Patch(facecolor="none", edgecolor="k", hatch="////",
                     label="one step to robust running"),
               Patch(facecolor="none", edgecolor="k", hatch="\\\\\\\\",
                     label="one step to robust walking"),
               Patch(facecolor="none", edgecolor="k", hatch="----",
                     label="one step to the non-robust transition region"),
               Patch(facecolor="none", edgecolor=GAIT_COLOURS[Gait.WALK], ls="--",
                     label="non-robust transition region (mechanism 1)")]
    # the example paths join the figure's legend, below the panels: inside one it covered sets
    handles += axes[-1].get_legend_handles_labels()[0] if examples else []
    fig.legend(handles=handles, loc="outside lower center", ncols=4 if examples else 3,
               fontsize="small")
    return fig
