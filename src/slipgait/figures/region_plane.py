"""Robust-region figure, panels (e)–(g): robust and transition regions in the (r, v_y) plane.

Robust running (blue) and robust walking (magenta) filled; viable transitions to robust running
(by walking) and to robust walking (by running) hatched; the boundary of S; the apex star; the
symmetric gaits on v_y = 0 when given, as the caption says "a solid line": thick black where
robust, thin grey where not (paper fig. VxVblStbl e–g).
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np
import pandas as pd
import xarray as xr
from matplotlib.axes import Axes
from matplotlib.colors import ListedColormap
from matplotlib.figure import FigureBase
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from ..codes import Gait
from ..params import SLIPParams
from ..section import apex, feasible_boundary
from . import canvas
from .style import GAIT_COLOURS, axis_label

SYMMETRIC_STYLES = {True: {"color": "k", "lw": 2.6}, False: {"color": "0.55", "lw": 1.0}}
"""Line of the symmetric gaits on v_y = 0: robust, not robust."""


def symmetric_segments(table: pd.DataFrame) -> list[tuple[np.ndarray, bool]]:
    """Runs of a symmetric-gait table (``gaits.symmetric_gaits``: columns ``r``, ``robust``)
    along r: consecutive scanned leg lengths [m] with the same robustness, as (r, robust)."""
    flags = table.groupby("r").robust.max().fillna(False).astype(bool)
    r, robust = flags.index.to_numpy(), flags.to_numpy()
    if r.size == 0:
        return []
    gaps = np.diff(r)
    spacing = gaps.min() if gaps.size else 0.0
    breaks = np.flatnonzero((gaps > 1.5 * spacing) | (robust[1:] != robust[:-1])) + 1
    return [(part, bool(flag[0])) for part, flag in zip(np.split(r, breaks),
                                                        np.split(robust, breaks))]


def fill_mask(ax: Axes, r: np.ndarray, vy: np.ndarray, mask: np.ndarray, colour: str,
              hatch: str | None = None) -> None:
    """Shade grid points of ``mask`` (n_r, n_vy) as cells."""
    values = np.where(mask, 1.0, np.nan).T
    if hatch is None:
        ax.pcolormesh(r, vy, values, cmap=ListedColormap([colour]), alpha=0.55,
                      shading="nearest", rasterized=True)
    else:
        ax.contourf(r, vy, np.nan_to_num(values), levels=[0.5, 1.5], colors="none",
                    hatches=[hatch], edgecolor=colour)


def region_plane_figure(regions: xr.Dataset, energies: Iterable[float], delta_alpha: float,
                        boundaries: dict | None = None, apexes: dict | None = None,
                        symmetric: dict | None = None, letters: str = "",
                        *, figure: FigureBase | None = None) -> FigureBase:
    """Robust and transition regions in the (r, v_y) plane, one panel per energy.

    Parameters
    ----------
    regions : xarray.Dataset
        Output of ``compute_regions``.
    energies : sequence of float
        Energies [J] to show (each must be in ``regions``).
    delta_alpha : float
        The Δα [deg] to show.
    boundaries : dict, optional
        Energy → (r, vy_max) arrays of the boundary of S (``section.feasible_boundary``);
        by default computed with the model the regions were computed with (their
        ``param_*`` attributes).
    apexes : dict, optional
        Energy → (r, vy) of the apex (``section.apex``); by default as ``boundaries``.
    symmetric : dict, optional
        Energy → symmetric-gait table (``gaits.symmetric_gaits``), drawn on v_y = 0.
    letters : str, optional
        Panel letters, one per energy (``"efg"`` in the paper).
    figure : matplotlib.figure.Figure or SubFigure, optional
        An empty figure to draw into, to compose with one's own panels (one of
        ``fig.subfigures(1, 2)``, say); by default a new one.
    """
    energies = list(energies)
    if boundaries is None or apexes is None:
        params = SLIPParams.from_attrs(regions.attrs)
        if boundaries is None:
            boundaries = {E: feasible_boundary(E, params) for E in energies}
        if apexes is None:
            apexes = {E: apex(E, params)[:2] for E in energies}
    fig = canvas(figure, (4.2 * len(energies), 4.0))
    axes = np.atleast_1d(fig.subplots(1, len(energies), squeeze=False)[0])
    for index, (ax, E) in enumerate(zip(axes, energies)):
        one = regions.sel(energy=E).sel(delta_alpha=delta_alpha)
        r, vy = one["r"].values, one["vy"].values
        fill_mask(ax, r, vy, one["robust_run"].values, GAIT_COLOURS[Gait.RUN])
        fill_mask(ax, r, vy, one["robust_walk"].values, GAIT_COLOURS[Gait.WALK])
        fill_mask(ax, r, vy, one["transition_to_run"].values & one["viable_walk"].values,
              GAIT_COLOURS[Gait.RUN], hatch="////")
        fill_mask(ax, r, vy, one["transition_to_walk"].values & one["viable_run"].values,
              GAIT_COLOURS[Gait.WALK], hatch="\\\\\\\\")
        if boundaries and E in boundaries:
            rb, vb = boundaries[E]
            ax.plot(rb, vb, color="0.3", lw=0.8)
            ax.plot(rb, -vb, color="0.3", lw=0.8)
        if apexes and E in apexes:
            ax.plot(*apexes[E], marker="*", color="k", ms=12, ls="none")
        if symmetric and E in symmetric:
            for part, robust in symmetric_segments(symmetric[E]):
                ax.plot(part, np.zeros_like(part), solid_capstyle="butt",
                        **SYMMETRIC_STYLES[robust])
        letter = f"({letters[index]}) " if letters else ""
        ax.set(title=f"{letter}E = {E:g} J, Δα = {delta_alpha:g}°",
               xlabel=axis_label(regions["r"]))
    axes[0].set_ylabel(axis_label(regions["vy"]))
    handles = [Patch(color=GAIT_COLOURS[Gait.RUN], alpha=0.55, label="robust running"),
               Patch(color=GAIT_COLOURS[Gait.WALK], alpha=0.55, label="robust walking"),
               Patch(facecolor="none", edgecolor=GAIT_COLOURS[Gait.RUN], hatch="////",
                     label="transition to robust running"),
               Patch(facecolor="none", edgecolor=GAIT_COLOURS[Gait.WALK], hatch="\\\\\\\\",
                     label="transition to robust walking")]
    if any(E in boundaries for E in energies):
        handles.append(Line2D([], [], color="0.3", lw=0.8, label="boundary of S"))
    if any(E in apexes for E in energies):
        handles.append(Line2D([], [], marker="*", color="k", ms=10, ls="none",
                              label="apex of S (fastest state)"))
    if symmetric:
        handles += [Line2D([], [], label=f"symmetric gaits, {kind}", **SYMMETRIC_STYLES[robust])
                    for robust, kind in ((True, "robust"), (False, "not robust"))]
    fig.legend(handles=handles, loc="outside lower center", ncols=min(3, len(energies)),
               fontsize="small")
    return fig
