"""The figures of Seyfarth, Geyer & Herr (2003) from the apex map (``slipgait.seyfarth``'s
tables), their monopod's stance: runs to steady state (their Fig. 2), return maps with stable
fixed points and tracings (Figs 3 and 4), the leg stiffness range and the landing angle's
adaptation (Fig. 5) and the return-map surface (Fig. 6). Retraction speeds on the copper scale
(dark = slow), as the paper's ω figures."""

from __future__ import annotations

import numpy as np
import pandas as pd
import xarray as xr
from matplotlib.figure import FigureBase

from ..codes import EventKind
from . import canvas
from .style import copper_colours

MAP_STYLES = {"min": ":", "mean": "-", "max": "--"}
"""Line style of each characteristic return map (the least, middle and greatest stable α_R)."""
SLICE_ANGLES = (64.0, 66.0, 68.0, 70.0, 72.0)
"""The angles of attack [deg] of the return maps drawn beside the surface of Fig. 6."""
MARKED_ANGLE = 68.0
"""Their Fig. 6's red return map [deg]."""
CONTROL_HEIGHTS = (1.0, 1.5, 2.0)
"""Their Fig. 6's isolines y_{i+1} = y_CONTROL [m]."""


def _monopod(frame: pd.DataFrame) -> pd.DataFrame:
    return frame[frame.legs == "monopod"]


PATH_WINDOW_M = 6.0
"""The stretch of their Fig. 2B and C, expanded from A [m]."""


def apex_runs_figure(runs: pd.DataFrame, paths: dict,
                     *, figure: FigureBase | None = None) -> FigureBase:
    """Their Fig. 2: the centre of mass's paths to steady state, retracting and held, with the
    legs at touchdown, and the apex heights step by step.

    Parameters
    ----------
    runs : pandas.DataFrame
        ``seyfarth.steady_state_runs`` (their monopod's rows are drawn).
    paths : dict of float to apex.ApexPath
        ``seyfarth.steady_state_paths``, by retraction rate [deg/s].
    figure : matplotlib.figure.Figure or SubFigure, optional
        An empty figure to draw into, to compose with one's own panels (one of
        ``fig.subfigures(1, 2)``, say); by default a new one.

    Returns
    -------
    matplotlib.figure.Figure or SubFigure
        (a) both paths y(x), a bar at each stance from the touchdown height to the take-off
        height (their bars); (b) held and (c) retracting, the first ``PATH_WINDOW_M`` m
        expanded, with the leg at each touchdown and, dotted red from each foot, the steady
        landing angle α0*; (d) the apex height before each step, the stable fixed point dotted
        and the first step in steady state ringed.
    """
    fig = canvas(figure, (12.0, 7.5))
    axes = fig.subplot_mosaic([["a", "a", "a"], ["b", "c", "d"]], height_ratios=[1.0, 1.1])
    monopod = _monopod(runs)
    colours = dict(zip(sorted(paths, reverse=True), copper_colours(2)))
    for rate, run in monopod.groupby("rate"):
        run = run.sort_values("step")
        label = _run_label(run)
        path = paths[rate]
        axes["a"].plot(path.samples.x, path.samples.y, color=colours[rate], label=label)
        _stance_bars(axes["a"], path, colours[rate])
        panel = axes["b" if rate == 0.0 else "c"]
        steady_angle = float(run.landing_angle.dropna().iloc[-1])
        _legs_at_touchdown(panel, path, colours[rate], steady_angle)
        panel.set_title(f"({'b' if rate == 0.0 else 'c'}) {label.split(':')[0]}, 0–"
                        f"{PATH_WINDOW_M:g} m")
        _apex_steps(axes["d"], run, colours[rate])
    axes["a"].set(xlabel="x [m]", ylabel="height y [m]",
                  title="(a) centre of mass from y0 = 1.25 m at 5 m/s; bars: touchdown to "
                        "take-off height")
    axes["a"].legend(loc="upper right", fontsize=8)
    for name in "bc":
        axes[name].set(xlabel="x [m]", ylabel="height y [m]", xlim=(0.0, PATH_WINDOW_M),
                       ylim=(0.0, 1.35))
    axes["d"].set(xlabel="step i", ylabel="apex height y_i [m]",
                  title="(d) apex heights (dotted: fixed point)")
    return fig


def _run_label(run: pd.DataFrame) -> str:
    """A Fig. 2 run in words: its law and angle, and from which step it is steady."""
    rate, alpha = float(run.rate.iloc[0]), float(run.alpha.iloc[0])
    steady = int(run.steady_from.iloc[0])
    return (f"ω_R = {rate:g} deg/s, α_R = {alpha:g}°" if rate else f"held at {alpha:g}°") + (
        f": steady from step {steady}" if steady >= 0 else ": no steady state")


def _stance_bars(ax, path, colour) -> None:
    """A vertical bar at each stance of ``path``, midway between touchdown and take-off, from
    the touchdown height to the take-off height."""
    events = path.events
    touchdowns = events[events.kind == EventKind.FLIGHT_TOUCHDOWN].set_index("step")
    liftoffs = events[events.kind == EventKind.LIFTOFF].set_index("step")
    for step in touchdowns.index.intersection(liftoffs.index):
        down, up = touchdowns.loc[step], liftoffs.loc[step]
        ax.plot([0.5 * (down.x + up.x)] * 2, [down.y, up.y], color=colour, lw=3.0,
                solid_capstyle="butt")


def _legs_at_touchdown(ax, path, colour, steady_angle) -> None:
    """``path`` within ``PATH_WINDOW_M``, the leg (body to foot) at each touchdown, and from
    each foot the leg at the steady landing angle ``steady_angle`` [deg], dotted red."""
    samples = path.samples[path.samples.x <= PATH_WINDOW_M]
    ax.plot(samples.x, samples.y, color=colour)
    events = path.events
    for down in events[(events.kind == EventKind.FLIGHT_TOUCHDOWN)
                       & (events.x <= PATH_WINDOW_M)].itertuples():
        angle = np.radians(down.landing_angle)
        length = down.y / np.sin(angle)
        foot = down.x + length * np.cos(angle)
        ax.plot([down.x, foot], [down.y, 0.0], color=colour, lw=1.5)
        steady = np.radians(steady_angle)
        ax.plot([foot, foot - length * np.cos(steady)], [0.0, length * np.sin(steady)],
                color="red", ls=":", lw=1.2)


def _apex_steps(ax, run: pd.DataFrame, colour) -> None:
    """The apex heights of a Fig. 2 run step by step, its fixed point and its steady step."""
    steady = int(run.steady_from.iloc[0])
    ax.step(run.step, run.y, where="post", color=colour)
    ax.plot(run.step, run.y, "o", color=colour, ms=3)
    ax.axhline(float(run.fixed_height.iloc[0]), color=colour, ls=":", lw=1)
    if steady >= 0:
        ax.plot([steady], [run.y.iloc[steady]], "o", mfc="none", mec=colour, ms=10)


def apex_return_maps_figure(curves: pd.DataFrame, attraction: pd.DataFrame,
                            speed: float, *, figure: FigureBase | None = None) -> FigureBase:
    """Their Fig. 3 (5 m/s) or 4 (3 m/s): one panel per retraction speed with the three
    characteristic return maps, the identity, each map's stable fixed point and a tracing from
    its highest attracted apex.

    Parameters
    ----------
    curves : pandas.DataFrame
        ``seyfarth.return_map_curves``.
    attraction : pandas.DataFrame
        ``seyfarth.attraction_table``.
    speed : float
        The speed whose energy the panels are at [m/s].
    figure : matplotlib.figure.Figure or SubFigure, optional
        An empty figure to draw into, to compose with one's own panels (one of
        ``fig.subfigures(1, 2)``, say); by default a new one.
    """
    curves = _monopod(curves)[lambda frame: frame.speed == speed]
    points = _monopod(attraction)[lambda frame: frame.speed == speed]
    rates = sorted(set(_monopod(attraction).rate) | set(curves.rate) | {0.0, 25.0, 50.0})
    fig = canvas(figure, (4.0 * len(rates), 4.2))
    axes = np.atleast_1d(fig.subplots(1, len(rates), sharex=True, sharey=True))
    colours = dict(zip(("min", "mean", "max"), copper_colours(3)))
    top = 0.0
    for ax, rate in zip(axes, rates):
        ax.set_title(f"({'abc'[rates.index(rate)]}) ω_R = {rate:g} deg/s")
        here = curves[curves.rate == rate]
        if here.empty:
            ax.text(0.5, 0.5, "no α_R with a stable\nfixed point", transform=ax.transAxes,
                    ha="center", va="center")
        maps = here[~here.tracing].groupby(["characteristic", "alpha"], sort=False)
        for (which, alpha), curve in maps:
            ax.plot(curve.y, curve.y_next, MAP_STYLES[which], color=colours[which],
                    label=f"α_R = {alpha:g}° ({which})")
            top = max(top, float(curve.y.max()))
        for _, tracing in here[here.tracing].groupby(["characteristic", "alpha"], sort=False):
            ax.plot(*_cobweb(tracing.y.to_numpy(), tracing.y_next.to_numpy()), color="k",
                    lw=0.8)
            ax.annotate("", (tracing.y.iloc[0], tracing.y_next.iloc[0]),
                        (tracing.y.iloc[0], tracing.y.iloc[0]),
                        arrowprops={"arrowstyle": "-|>", "color": "k", "lw": 0.8,
                                    "mutation_scale": 9})
        for point in points[points.rate == rate].itertuples():
            ax.plot([point.height], [point.height], "o", color=colours[point.characteristic],
                    mec="k")
        if not here.empty:
            ax.legend(loc="upper left", fontsize=8)
    for ax in axes:
        ax.plot([0.8, top], [0.8, top], color="0.6", lw=0.8)
        ax.set(xlabel="apex height y_i [m]")
    axes[0].set_ylabel("next apex height y_{i+1} [m]")
    fig.suptitle(f"Return maps of the apex height at the energy of {speed:g} m/s at 1 m "
                 "(dots: stable fixed points; black: tracings from the highest attracted apex)")
    return fig


def _cobweb(y: np.ndarray, y_next: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The stepped line of a run on a return map: up to the map, across to the identity."""
    xs, ys = [y[0]], [y[0]]
    for a, b in zip(y, y_next):
        if not np.isfinite(b):
            break
        xs += [a, b]
        ys += [b, b]
    return np.array(xs), np.array(ys)


def stiffness_figure(stiffness: pd.DataFrame, *, figure: FigureBase | None = None) -> FigureBase:
    """Their Fig. 5: per retraction speed, the leg stiffnesses with a periodic run from
    y0 = 1 m at 5 m/s, and the landing angle of that run against the stiffness.

    Parameters
    ----------
    stiffness : pandas.DataFrame
        ``seyfarth.stiffness_table``: per retraction speed, the stiffness range and the
        periodic landing angles.
    figure : matplotlib.figure.Figure or SubFigure, optional
        An empty figure to draw into, to compose with one's own panels (one of
        ``fig.subfigures(1, 2)``, say); by default a new one.

    Returns
    -------
    matplotlib.figure.Figure or SubFigure
        (a) the range k_min–k_max of each retraction speed (bars; the scan's ends dashed);
        (b) the periodic run's landing angle α0* against k, one curve per speed.
    """
    fig = canvas(figure, (11.0, 4.2))
    bars, angles = fig.subplots(1, 2, width_ratios=(0.8, 1.2))
    monopod = _monopod(stiffness)
    groups = list(monopod.groupby("rate"))
    for i, ((rate, rows), colour) in enumerate(zip(groups, copper_colours(len(groups)))):
        periodic = rows.dropna(subset=["landing_angle"])
        label = f"ω_R = {rate:g} deg/s (α_R = {rows.alpha.iloc[0]:g}°)"
        if not periodic.empty:
            low, high = periodic.k.min() / 1e3, periodic.k.max() / 1e3
            bars.barh(i, high - low, left=low, color=colour, height=0.5)
            bars.annotate(f"{low:g}–{high:g}", (high, i), xytext=(4, 0),
                          textcoords="offset points", va="center", fontsize=8)
        angles.plot(rows.k / 1e3, rows.landing_angle, color=colour, label=label)
    if groups:
        ends = monopod.k.min() / 1e3, monopod.k.max() / 1e3
        for end in ends:
            bars.axvline(end, color="0.6", ls="--", lw=0.8)
    bars.set_yticks(range(len(groups)), [f"{rate:g} deg/s" for rate, _ in groups])
    bars.axvline(20.0, color="0.3", lw=0.8)
    bars.set(xlabel="leg stiffness k [kN/m]", title="(a) stiffness range of periodic running")
    angles.set(xlabel="leg stiffness k [kN/m]", ylabel="landing angle α0* [deg]",
               title="(b) adaptation of the landing angle")
    angles.legend(fontsize=8)
    return fig


def return_map_surface_figure(surface: xr.DataArray,
                              *, figure: FigureBase | None = None) -> FigureBase:
    """Their Fig. 6: the next apex height over the apex height and the angle of attack of the
    held leg at 5 m/s, with the isolines of y_{i+1} = 1, 1.5, 2 m and the 68° map.

    Parameters
    ----------
    surface : xarray.DataArray
        ``seyfarth.return_map_surface``: the next apex height [m] over apex height and angle.
    figure : matplotlib.figure.Figure or SubFigure, optional
        An empty figure to draw into, to compose with one's own panels (one of
        ``fig.subfigures(1, 2)``, say); by default a new one.

    Returns
    -------
    matplotlib.figure.Figure or SubFigure
        (a) return maps y_{i+1}(y_i) at several angles of attack (68° red) and the identity;
        (b) the surface y_{i+1}(y_i, α0) in colour with the isolines (their 'optimal'
        control, the angle that sends every apex to one height).
    """
    fig = canvas(figure, (11.5, 4.6))
    slices, plane = fig.subplots(1, 2)
    y = surface.y.to_numpy()
    drawn = list(dict.fromkeys(float(surface.alpha0.sel(alpha0=alpha, method="nearest"))
                               for alpha in SLICE_ANGLES))  # each scanned angle once
    for alpha, colour in zip(drawn, copper_colours(len(drawn))):
        row = surface.sel(alpha0=alpha)
        marked = np.isclose(alpha, MARKED_ANGLE)
        slices.plot(y, row, color="red" if marked else colour, lw=2.0 if marked else 1.0,
                    label=f"α0 = {float(row.alpha0):g}°")
    slices.plot([y[0], y[-1]], [y[0], y[-1]], color="0.6", lw=0.8)
    slices.set(xlabel="apex height y_i [m]", ylabel="next apex height y_{i+1} [m]",
               title="(a) return maps of the held leg")
    slices.legend(fontsize=8)
    mesh = plane.pcolormesh(y, surface.alpha0, surface, shading="auto", cmap="viridis")
    lines = plane.contour(y, surface.alpha0, surface, levels=list(CONTROL_HEIGHTS),
                          colors="white", linewidths=1.2)
    plane.clabel(lines, fmt=lambda level: f"{level:g} m", fontsize=8)
    plane.axhline(MARKED_ANGLE, color="red", lw=1.2)
    plane.set(xlabel="apex height y_i [m]", ylabel="angle of attack α0 [deg]",
              title="(b) y_{i+1}(y_i, α0); white: y_{i+1} = 1, 1.5, 2 m")
    fig.colorbar(mesh, ax=plane, label="next apex height y_{i+1} [m]")
    fig.suptitle("Return-map surface at the energy of 5 m/s at 1 m (blank: no next apex)")
    return fig
