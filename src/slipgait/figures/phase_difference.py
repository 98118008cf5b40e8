"""Appendix C figure: phase difference (paper fig. PhaseDiff). (a) The unwrapped phase before
and after the transition (solid) with the straight-line fits (dashed), time from the
transition; (b) the same relative to the line fitted before the transition, in degrees, where
the jump at the transition — the phase change — is seen at its own scale (over several
strides the phase grows by tens of radians, and a jump of a fraction of a turn is lost in
panel (a))."""

import math

import numpy as np
from matplotlib.figure import FigureBase

from ..analysis.phase import PhaseAnalysis
from . import canvas
from .style import LABEL_BOX

COLOURS = ("#c2378f", "#3b7dd8")
"""Before and after the transition (the colours of walking and running)."""
ZOOM_PERIODS = 3
"""Panel (b) shows this many periods of the gait before the transition on each side of it:
after it the relative phase also ramps with the change of frequency, which over the whole
recording would hide the jump again."""


def phase_difference_figure(analysis: PhaseAnalysis, what: str = "",
                            *, figure: FigureBase | None = None) -> FigureBase:
    """Phase of each gait and its linear fit (a), and both relative to the fit before the
    transition (b), with the phase change in the title; ``what`` names the signal there.

    Parameters
    ----------
    analysis : analysis.PhaseAnalysis
        ``analyze_phase`` of a recorded or simulated transition.
    what : str
        The signal's name, for the title.
    figure : matplotlib.figure.Figure or SubFigure, optional
        An empty figure to draw into, to compose with one's own panels (one of
        ``fig.subfigures(1, 2)``, say); by default a new one.
    """
    fig = canvas(figure, (11.0, 4.2))
    absolute, relative = fig.subplots(1, 2)
    tau = analysis.t - analysis.transition_time
    slope_before, at_before = analysis.fit_before
    for mask, fit, colour, label in zip(analysis.fit_masks(),
                                        (analysis.fit_before, analysis.fit_after),
                                        COLOURS, ("before", "after")):
        span = np.array([tau[mask].min() if label == "before" else 0.0,
                         0.0 if label == "before" else tau[mask].max()])
        line = fit[1] + fit[0] * span
        reference = at_before + slope_before * span
        absolute.plot(tau[mask], analysis.phase[mask], color=colour, lw=4, alpha=0.35,
                      label=f"phase {label}")
        absolute.plot(span, line, "--", color=colour, lw=1.2, label=f"linear fit {label}")
        relative.plot(tau[mask], np.degrees(analysis.phase[mask]
                                            - (at_before + slope_before * tau[mask])),
                      color=colour, lw=4, alpha=0.35)
        relative.plot(span, np.degrees(line - reference), "--", color=colour, lw=1.2)
    jump = math.degrees(analysis.fit_after[1] - at_before)
    if analysis.finding == "transition":
        relative.annotate("", (0.0, jump), (0.0, 0.0),
                          arrowprops={"arrowstyle": "<->", "color": "k", "lw": 1.2})
        relative.annotate(f"Δφ = {analysis.phase_change_deg:.1f}°"
                          + (f"\n({jump:.0f}° unwrapped)" if abs(jump - analysis.phase_change_deg)
                             > 0.5 else ""),
                          (0.0, jump / 2), xytext=(8, 0), textcoords="offset points",
                          va="center", fontsize="small", bbox=LABEL_BOX)
    _zoom(relative, ZOOM_PERIODS * 2 * math.pi / abs(slope_before))
    for ax in (absolute, relative):
        ax.axvline(0.0, color="0.5", lw=0.8)
        ax.set_xlabel("time from the transition [s]")
        ax.grid(alpha=0.3)
    absolute.set(ylabel="unwrapped phase [rad]", title="(a) phase and its linear fits")
    relative.set(ylabel="phase − fit before the transition [deg]",
                 title=f"(b) relative to the fit before: the jump (±{ZOOM_PERIODS} periods)")
    absolute.legend(fontsize="small")
    fig.suptitle((f"Phase change Δφ = {analysis.phase_change_deg:.1f}°"
                  if analysis.finding == "transition" else f"No transition: {analysis.finding}")
                 + (f" ({what})" if what else ""))
    return fig


def _zoom(ax, half_width: float) -> None:
    """Show ``[−half_width, half_width]`` [s] of ``ax`` with its y range fitted to what is
    drawn there."""
    ax.set_xlim(-half_width, half_width)
    shown = [line.get_ydata()[np.abs(line.get_xdata()) <= half_width] for line in ax.lines]
    values = np.concatenate([v for v in shown if v.size] + [[0.0]])
    margin = 0.1 * (values.max() - values.min()) or 10.0
    ax.set_ylim(values.min() - margin, values.max() + margin)
