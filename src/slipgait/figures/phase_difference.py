"""Appendix C figure: phase difference. The unwrapped phase before and after the transition
(solid) with the straight-line fits (dashed), time from the transition (paper fig. PhaseDiff)."""

import numpy as np
from matplotlib.figure import Figure

from ..analysis.phase import PhaseAnalysis


def phase_difference_figure(analysis: PhaseAnalysis, what: str = "") -> Figure:
    """Phase of each gait and its linear fit, with the phase change in the title; ``what``
    names the signal there."""
    fig = Figure(figsize=(6.5, 4.2), layout="constrained")
    ax = fig.subplots()
    tau = analysis.t - analysis.transition_time
    for mask, fit, colour, label in zip(analysis.fit_masks(),
                                        (analysis.fit_before, analysis.fit_after),
                                        ("#c2378f", "#3b7dd8"), ("before", "after")):
        ax.plot(tau[mask], analysis.phase[mask], color=colour, lw=4, alpha=0.35,
                label=f"phase {label}")
        span = np.array([tau[mask].min() if label == "before" else 0.0,
                         0.0 if label == "before" else tau[mask].max()])
        ax.plot(span, fit[1] + fit[0] * span, "--", color=colour, lw=1.2,
                label=f"linear fit {label}")
    ax.axvline(0.0, color="0.5", lw=0.8)
    ax.set(xlabel="time from the transition [s]", ylabel="unwrapped phase [rad]",
           title=(f"Phase change Δφ = {analysis.phase_change_deg:.1f}°"
                  if analysis.finding == "transition" else f"No transition: {analysis.finding}")
           + (f" ({what})" if what else ""))
    ax.legend(fontsize="small")
    return fig
