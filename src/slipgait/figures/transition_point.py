"""Appendix C figure: transition-point determination. Hip signal (left axis) and the
instantaneous frequency (right axis) with an arrow at its highest peak (paper fig. TransPoint)."""

from matplotlib.axes import Axes
from matplotlib.figure import FigureBase

from ..analysis.phase import PhaseAnalysis
from . import canvas_axes


def transition_point_figure(analysis: PhaseAnalysis, what: str = "", *, ax: Axes | None = None,
                            figure: FigureBase | None = None) -> FigureBase:
    """Detrended hip height and instantaneous frequency, the transition marked; ``what`` names
    the signal in the title (e.g. the strategy of a simulated transition).

    Parameters
    ----------
    analysis : analysis.PhaseAnalysis
        ``analyze_phase`` of a recorded or simulated transition.
    what : str
        The signal's name, for the title.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into, beside one's own panels; by default new axes on ``figure``.
    figure : matplotlib.figure.Figure or SubFigure, optional
        An empty figure to draw into, to compose with one's own panels (one of
        ``fig.subfigures(1, 2)``, say); by default a new one.
    """
    fig, ax = canvas_axes(ax, figure, (9, 3.8))
    ax.plot(analysis.t, 100 * analysis.signal, color="0.3", lw=1.0)
    ax.set(xlabel="time t [s]", ylabel="hip height, detrended [cm]",
           title="Transition point: peak of the instantaneous frequency"
           + (f" ({what})" if what else ""))
    freq_ax = ax.twinx()
    freq_ax.plot(analysis.t, analysis.frequency, color="#c0392b", lw=1.0)
    freq_ax.set_ylabel("instantaneous frequency [Hz]", color="#c0392b")
    inner = (analysis.t >= analysis.t[0] + analysis.edge_s) & \
        (analysis.t <= analysis.t[-1] - analysis.edge_s)
    low, high = analysis.frequency[inner].min(), analysis.frequency[inner].max()
    freq_ax.set_ylim(low - 0.1 * (high - low), high + 0.45 * (high - low))
    label = "transition" if analysis.finding == "transition" else "frequency peak"
    freq_ax.annotate(f"{label}, t = {analysis.transition_time:.2f} s",
                     xy=(analysis.transition_time, high),
                     xytext=(analysis.transition_time, high + 0.35 * (high - low)),
                     ha="center", arrowprops={"arrowstyle": "->"})
    return fig
