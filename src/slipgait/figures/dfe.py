"""Hip excursion and duty factor over the steps of transitions (paper fig. DFE)."""

from __future__ import annotations

from matplotlib.figure import Figure

from .region_plane import RUN_COLOUR


def dfe_figure(results: dict) -> Figure:
    """One panel per transition: hip excursion [cm] (left) and duty factor (right) per step.

    Parameters
    ----------
    results : dict
        ``{title: TransitionResult}``, e.g. constant hip excursion and constant Froude number.
    """
    fig = Figure(figsize=(5.5 * len(results), 3.8), layout="constrained")
    axes = fig.subplots(1, len(results), squeeze=False)[0]
    for ax, (title, result) in zip(axes, results.items()):
        steps = result.steps
        ax.plot(steps["index"], 100 * steps["hip_amplitude"], "o-", color=RUN_COLOUR)
        ax.set(xlabel="step number", ylabel="hip excursion (amplitude) [cm]", title=title)
        ax.tick_params(axis="y", colors=RUN_COLOUR)
        duty = ax.twinx()
        duty.plot(steps["index"], steps["duty_factor"], "s-", color="k")
        duty.set(ylabel="duty factor", ylim=(0.0, 1.0))
    return fig
