"""Appendix C figure: transition-point determination. Hip signal (left axis) and the
instantaneous frequency (right axis) with an arrow at its highest peak (paper fig. TransPoint)."""


from ..analysis.phase import PhaseAnalysis
from . import Figure


def transition_point_figure(analysis: PhaseAnalysis, what: str = "") -> Figure:
    """Detrended hip height and instantaneous frequency, the transition marked; ``what`` names
    the signal in the title (e.g. the strategy of a simulated transition)."""
    fig = Figure(figsize=(9, 3.8), layout="constrained")
    ax = fig.subplots()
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
