"""Swing-leg retraction, beyond the paper: one retracted step (docs/model.md), and the robustness
machinery against the retraction rate ω (``sweeps.sweep("retraction_rate", ...)``), ω on the
paper's copper scale (dark = slow)."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import xarray as xr
from matplotlib.figure import FigureBase
from matplotlib.lines import Line2D

from ..codes import Gait
from ..trajectory import Trajectory
from . import canvas
from .robust_areas import GAIT_STYLES
from .style import GAIT_COLOURS, axis_label, copper_colours

ENERGY_SPREAD = 0.8
"""Width of the group of one ω's per-energy bars in panel (e), as a fraction of the spacing of
the rates on the axis."""


def retracted_step_figure(steps: Mapping[float, Trajectory],
                          *, figure: FigureBase | None = None) -> FigureBase:
    """One step from the same state on S and angle of attack, one per retraction rate.

    Parameters
    ----------
    steps : mapping of float to Trajectory
        Retraction rate ω [deg/s] → a one-step trajectory (``simulate``) of that model.
    figure : matplotlib.figure.Figure or SubFigure, optional
        An empty figure to draw into, to compose with one's own panels (one of
        ``fig.subfigures(1, 2)``, say); by default a new one.

    Returns
    -------
    matplotlib.figure.Figure or SubFigure
        (a) the body's path from S to the next S and the new leg at its touchdown; (b) the
        swing leg's angle from the horizontal from S until it lands, α + ω·t.
    """
    fig = canvas(figure, (11.0, 4.6))
    path, angle = fig.subplots(1, 2, width_ratios=(1.0, 1.2))
    rates = sorted(steps)
    for rate, colour in zip(rates, copper_colours(len(rates))):
        traj = steps[rate]
        alpha = float(traj.steps.alpha.iloc[0])
        landing = _landing(traj)
        label = f"ω = {rate:g} deg/s" + (f": never lands ({traj.steps.outcome.iloc[0]})"
                                         if landing is None else "")
        path.plot(traj.x, traj.y, color=colour)
        angle.plot([], [], color=colour, label=label)
        if landing is None:  # the angle until the step failed, dashed, a cross where it did
            time = np.linspace(0.0, float(traj.t[-1]), 50)
            angle.plot(time, alpha + rate * time, color=colour, ls="--")
            angle.plot([time[-1]], [alpha + rate * time[-1]], "x", color=colour)
            continue
        t, x, y, landed = landing
        r0 = traj.params.r0
        path.plot([x, x + r0 * np.cos(np.radians(landed))], [y, 0.0], color=colour, lw=2.2)
        time = np.linspace(0.0, t, 50)
        angle.plot(time, alpha + rate * time, color=colour)
        angle.plot([t], [landed], "o", color=colour)
        angle.annotate(f"{landed:.1f}°", (t, landed), textcoords="offset points",
                       xytext=(-6, 4), ha="right", fontsize="small", color=colour)
    path.axhline(0.0, color="0.3", lw=1.0)
    path.plot([0.0, 0.0], [0.0, float(steps[rates[0]].y[0])], color="0.3", lw=2.2)
    path.set(xlabel="horizontal position x [m]", ylabel="height y [m]", aspect="equal",
             title="(a) one step from S; the new leg at touchdown")
    angle.set(xlabel="time since S [s]", ylabel="swing-leg angle α(t) [deg]",
              title="(b) the swing leg turns until it lands (dot)")
    for ax in (path, angle):
        ax.grid(alpha=0.3)
    angle.legend(fontsize="small", loc="upper left")
    return fig


def _landing(traj: Trajectory):
    """(time since S [s], x [m], y [m], landing angle [deg]) of the first step's touchdown, or
    None when it never touched down."""
    first = traj.landings().iloc[0]
    if np.isnan(first.t):
        return None
    return float(first.t), float(first.x), float(first.y), float(traj.steps.landing_alpha.iloc[0])


def retraction_figure(sweep: xr.Dataset, *, figure: FigureBase | None = None) -> FigureBase:
    """The robustness machinery against the retraction rate (a ``sweeps.sweep`` of
    ``"retraction_rate"``).

    Parameters
    ----------
    sweep : xarray.Dataset
        ``sweeps.sweep`` of ``"retraction_rate"``.
    figure : matplotlib.figure.Figure or SubFigure, optional
        An empty figure to draw into, to compose with one's own panels (one of
        ``fig.subfigures(1, 2)``, say); by default a new one.

    Returns
    -------
    matplotlib.figure.Figure or SubFigure
        (a)–(c) the robust areas of walking, grounded running and running against energy, one
        curve per ω; (d) the transition energy against ω; (e) the angles of attack on S of the
        self-stable symmetric running gaits against ω, one bar per energy (light = high
        energy); (f) how many self-stable symmetric gaits of each kind were found over all
        energies, against ω.
    """
    fig = canvas(figure, (14.0, 8.4))
    axes = fig.subplots(2, 3)
    rates = sweep["value"].values
    colours = copper_colours(rates.size)
    for ax, gait in zip(axes[0], (Gait.WALK, Gait.GROUNDED_RUN, Gait.RUN)):
        for index, colour in enumerate(colours):
            ax.plot(sweep["energy"].values[index],
                    100 * sweep[f"fraction_robust_{gait}"].values[index], GAIT_STYLES[gait],
                    color=colour, marker=".")
        ax.set(xlabel=axis_label(sweep["energy"]), ylabel="robust area [% of S]",
               title=f"({'abc'[list(Gait).index(gait)]}) robust {gait.noun}")
    transition, stable, counts = axes[1]
    crossings = sweep["transition_energy"].values
    transition.plot(rates, crossings, "o-", color="k")
    for rate in rates[~np.isfinite(crossings)]:
        _mark_none(transition, rate)
    transition.set_xlim(*_rate_limits(rates))
    transition.set(xlabel=axis_label(sweep["value"]), ylabel="transition energy [J]",
                   title="(d) transition energy (Froude ranges)")
    _stable_angles(stable, sweep)
    for gait in Gait:
        counts.plot(rates, sweep[f"stable_count_{gait}"].sum("energy_index").values, "o",
                    ls=GAIT_STYLES[gait], color=GAIT_COLOURS[gait], label=gait.noun)
    counts.set(xlabel=axis_label(sweep["value"]), ylabel="number of self-stable symmetric gaits",
               title="(f) self-stable symmetric gaits, all energies")
    counts.legend(fontsize="small")
    for ax in axes.ravel():
        ax.grid(alpha=0.3)
    handles = [Line2D([], [], color=colour, lw=2.5, label=f"ω = {rate:g} deg/s")
               for rate, colour in zip(rates, colours)]
    fig.legend(handles=handles, loc="outside lower center", ncols=len(handles),
               fontsize="small")
    return fig


def _stable_angles(ax, sweep: xr.Dataset) -> None:
    """Panel (e): the α range of self-stable symmetric running at each energy (bars side by
    side within each ω, light = high energy, the energies of the first and last written
    below), "none" where there is none."""
    rates = sweep["value"].values
    spacing = _spacing(rates)
    n_energies = sweep.sizes["energy_index"]
    offsets = (np.linspace(-0.5, 0.5, n_energies) * ENERGY_SPREAD * spacing
               if n_energies > 1 else np.zeros(1))
    shades = [str(0.75 * i / max(n_energies - 1, 1)) for i in range(n_energies)]
    energies = sweep["energy"].values[0]
    for index, rate in enumerate(rates):
        low = sweep["stable_alpha_min_run"].values[index]
        high = sweep["stable_alpha_max_run"].values[index]
        found = np.flatnonzero(np.isfinite(low))
        for j in found:
            ax.plot([rate + offsets[j]] * 2, [low[j], high[j]], color=shades[j], lw=2.0,
                    marker="_")
        for j in found[[0, -1]] if found.size else ():  # the energies at the group's ends
            ax.annotate(f"{energies[j]:g} J", (rate + offsets[j], low[j]),
                        textcoords="offset points", xytext=(0, -10), ha="center",
                        fontsize="x-small", color="0.3")
        if not found.size:
            _mark_none(ax, rate)
    ax.set_xlim(*_rate_limits(rates))
    ax.set(xlabel=axis_label(sweep["value"]), ylabel="angle of attack on S α_S [deg]",
           title=f"(e) self-stable symmetric running, {energies.min():g}–{energies.max():g} J")


def _spacing(rates: np.ndarray) -> float:
    """Smallest gap between neighbouring rates [deg/s] (1 for a single rate)."""
    return float(np.min(np.diff(rates))) if rates.size > 1 else 1.0


def _rate_limits(rates: np.ndarray) -> tuple[float, float]:
    """x limits of a panel against ω: every rate, half a gap beyond the ends."""
    margin = 0.5 * _spacing(rates)
    return float(rates.min()) - margin, float(rates.max()) + margin


def _mark_none(ax, rate: float) -> None:
    """Write "none" at the foot of a panel at ``rate``: nothing was found there."""
    ax.annotate("none", (rate, 0.02), xycoords=("data", "axes fraction"), ha="center",
                fontsize="small", color="0.4")
