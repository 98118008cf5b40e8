"""Figure of one simulated trajectory: body path and vertical ground reaction force per leg."""

from matplotlib.figure import FigureBase
from matplotlib.patches import Patch

from ..codes import Phase
from ..trajectory import LEGS, Trajectory
from . import canvas
from .style import LEG_COLOURS, PHASE_COLOURS, shade_phases


def trajectory_figure(traj: Trajectory, *, figure: FigureBase | None = None) -> FigureBase:
    """Body height along the path, and vertical GRF of each leg over time, phases shaded.

    Parameters
    ----------
    traj : Trajectory
        A simulation from ``slipgait.simulate``.
    figure : matplotlib.figure.Figure or SubFigure, optional
        An empty figure to draw into, to compose with one's own panels (one of
        ``fig.subfigures(1, 2)``, say); by default a new one.

    Returns
    -------
    matplotlib.figure.Figure or SubFigure
    """
    fig = canvas(figure, (9, 6))
    path, force = fig.subplots(2, 1)
    shade_phases(path, traj.x, traj.phase)
    path.plot(traj.x, traj.y, color="k", lw=1.5, label="centre of mass")
    path.set(xlabel="horizontal position x [m]", ylabel="height y [m]",
             title=f"Body path at E = {traj.E:g} J")
    shade_phases(force, traj.t, traj.phase)
    for leg in LEGS:
        force.plot(traj.t, traj.grf_y[:, leg], color=LEG_COLOURS[leg], label=f"leg {leg}")
    force.set(xlabel="time t [s]", ylabel="vertical GRF / (m g)",
              title="Vertical ground reaction force per leg")
    handles = [*path.lines, *force.lines,
               *(Patch(color=PHASE_COLOURS[phase], label=phase.name.lower().replace("_", " "))
                 for phase in (Phase.DOUBLE_STANCE, Phase.FLIGHT))]
    fig.legend(handles=handles, loc="outside lower center", ncols=len(handles),
               fontsize="small")  # below the panels: a legend inside one hid its data
    return fig
