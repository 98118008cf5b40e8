"""Seyfarth, Geyer & Herr (2003), "Swing-leg retraction: a simple control model for stable
running" (J Exp Biol 206:2547–2555), computed on the apex map (``apex``) as they captioned it.

Their model: m = 80 kg, l0 = 1 m, k = 20 kN/m (the paper preset's); the system energy of
v_x = 5 m/s, resp. 3 m/s, at an apex height of 1 m; the leg held at its angle of attack
(ω_R = 0) or retracted at ω_R from the apex of the flight, from α_R (``retract-from-apex``).
Each result is computed in their monopod's stance and in the bipedal model's (``apex.LEGS``).
What they leave open and we chose is in ``SeyfarthSettings`` (docs/guide/seyfarth.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
import pandas as pd
import xarray as xr

from .apex import (LEGS, ApexFixedPoint, ApexPath, apex_basin, apex_energy, apex_fixed_points,
                   apex_heights, apex_path, apex_step, iterate_apex)
from .claims import CLAIM_COLUMNS, claim_row
from .params import SLIPParams


@dataclass(frozen=True)
class SeyfarthSettings:
    """Their figures' settings, and what they leave open with our choice.

    Attributes
    ----------
    speeds : tuple of float
        The forward speeds at an apex of 1 m whose energies their Figs 3 and 4 use [m/s].
    rates : tuple of float
        The retraction speeds ω_R of their figures [deg/s].
    alpha_range : tuple of float
        The retraction angles α_R scanned for stable fixed points [deg]: (first, last, step).
        Ours: 50°–80° every 0.1° (their figures show 60°–70°); quick runs every 0.5°.
    heights : int
        Apex heights of each scan (``apex.apex_heights``).
    start_height : float
        Fig. 2's initial apex height y0 [m].
    start_alpha : float
        Fig. 2's retraction angle α_R [deg] (with ω_R = 50 deg/s).
    held_alpha : float
        Fig. 2's angle of the held leg [deg]: not stated; ours 68°, the angle their Fig. 6
        marks and Seyfarth et al. (2002) found stable at 5 m/s.
    steady_tolerance : float
        A run is in steady state from the first step after which every apex lies within this
        of the fixed point [m]: not stated; ours 1 cm, half the width of their Fig. 2's bars.
    stiffness_range : tuple of float
        The leg stiffnesses of Fig. 5 [N/m]: (first, last, step).
    periodic_steps : int
        Steps a Fig. 5 run from y0 = 1 m is iterated to decide whether it is periodic.
    """

    speeds: tuple[float, ...] = (5.0, 3.0)
    rates: tuple[float, ...] = (0.0, 25.0, 50.0)
    alpha_range: tuple[float, float, float] = (50.0, 80.0, 0.1)
    heights: int = 600
    start_height: float = 1.25
    start_alpha: float = 60.0
    held_alpha: float = 68.0
    steady_tolerance: float = 0.01
    stiffness_range: tuple[float, float, float] = (5_000.0, 100_000.0, 500.0)
    periodic_steps: int = 200

    @property
    def alphas(self) -> np.ndarray:
        """The scanned retraction angles [deg]."""
        first, last, step = self.alpha_range
        return np.round(first + step * np.arange(int(round((last - first) / step)) + 1), 6)

    def finer(self, factor: float) -> "SeyfarthSettings":
        """The same study on scans ``factor`` times finer in α_R, apex height and leg
        stiffness: where every claim is checked again (an answer holds only as far as the
        scans support it)."""
        first, last, step = self.alpha_range
        low, high, k_step = self.stiffness_range
        return replace(self, alpha_range=(first, last, step / factor),
                       heights=int(round(self.heights * factor)),
                       stiffness_range=(low, high, k_step / factor))

    def quick(self) -> "SeyfarthSettings":
        """The same study on coarser scans (angles every 0.5°, 200 heights, stiffness every
        2 kN/m): a preview in about a minute."""
        first, last, _ = self.alpha_range
        low, high, _ = self.stiffness_range
        return replace(self, alpha_range=(first, last, 0.5), heights=200,
                       stiffness_range=(low, high, 2_000.0))


SEYFARTH = SeyfarthSettings()
"""Their study's settings."""


def retraction_params(rate: float, base: SLIPParams | None = None) -> SLIPParams:
    """The model with the leg retracted from the apex at ``rate`` [deg/s] (held at 0)."""
    return (base if base is not None else SLIPParams()).with_swing_law("retract-from-apex",
                                                                         float(rate))


def fixed_point_scan(speed: float, rate: float, legs: str, settings: SeyfarthSettings = SEYFARTH,
                     params: SLIPParams | None = None) -> pd.DataFrame:
    """Every fixed point of the apex map at each scanned α_R: one row per fixed point with
    ``alpha`` [deg], ``height`` [m], ``slope``, ``stable`` and ``landing_angle`` [deg]."""
    params = retraction_params(rate, params)
    E = apex_energy(speed, 1.0, params)
    rows = []
    for alpha in settings.alphas:
        heights = apex_heights(E, alpha, params, settings.heights)
        for point in apex_fixed_points(E, alpha, params, legs=legs, heights=heights):
            rows.append({"alpha": float(alpha), "height": point.height, "slope": point.slope,
                         "stable": point.stable, "landing_angle": point.landing_angle})
    return pd.DataFrame(rows, columns=["alpha", "height", "slope", "stable", "landing_angle"])


def stable_angles(scan: pd.DataFrame) -> np.ndarray:
    """The scanned α_R with a stable fixed point [deg], ascending, each once."""
    return np.unique(scan.alpha[scan.stable])


def stable_range(scan: pd.DataFrame) -> tuple[float, float, int]:
    """The least and greatest α_R with a stable fixed point [deg] and how many scanned angles
    have one (nan, nan, 0 if none)."""
    stable = stable_angles(scan)
    if stable.size == 0:
        return math.nan, math.nan, 0
    return float(stable[0]), float(stable[-1]), int(stable.size)


def characteristic_angles(scan: pd.DataFrame) -> tuple[float, ...]:
    """Their three characteristic return maps: the minimum, mean and maximum α_R with a stable
    fixed point, the mean the scanned angle nearest the middle of the range [deg]."""
    stable = stable_angles(scan)
    if stable.size == 0:
        return ()
    low, high = float(stable[0]), float(stable[-1])
    middle = float(stable[np.argmin(np.abs(stable - 0.5 * (low + high)))])
    return tuple(dict.fromkeys((low, middle, high)))


def stable_point(scan: pd.DataFrame, alpha: float) -> ApexFixedPoint:
    """The stable fixed point of the scan at ``alpha`` [deg] (the lowest, if several)."""
    row = scan[(scan.alpha == alpha) & scan.stable].sort_values("height").iloc[0]
    return ApexFixedPoint(float(row.height), float(row.slope), float(row.landing_angle))


def steps_to_steady(path: np.ndarray, height: float, tolerance: float) -> int:
    """The first step after which every apex of ``path`` lies within ``tolerance`` [m] of the
    fixed point ``height`` [m] (-1 if the run never settles or fails)."""
    near = np.abs(path - height) <= tolerance
    if not near[-1]:
        return -1
    outside = np.flatnonzero(~near)
    return int(outside[-1] + 1) if outside.size else 0


def periodic_landing(speed: float, alpha: float, rate: float, k: float, legs: str,
                     settings: SeyfarthSettings = SEYFARTH) -> float:
    """The landing angle α0* [deg] of the periodic run reached from y0 = 1 m at ``speed``
    [m/s] with α_R = ``alpha`` [deg], ω_R = ``rate`` [deg/s] and leg stiffness ``k`` [N/m]
    (their Fig. 5), or nan when the run does not settle on one fixed point within
    ``settings.periodic_steps`` steps (to 1e-6 m between its last two apexes)."""
    params = retraction_params(rate, SLIPParams(k=k))
    E = apex_energy(speed, 1.0, params)
    path = iterate_apex(E, [1.0], alpha, settings.periodic_steps, params, legs=legs)[:, 0]
    if not abs(path[-1] - path[-2]) <= 1e-6:
        return math.nan
    return float(apex_step(E, path[-1], alpha, params, legs=legs).landing_angle)


def fixed_point_table(settings: SeyfarthSettings = SEYFARTH,
                      legs: tuple[str, ...] = LEGS) -> pd.DataFrame:
    """``fixed_point_scan`` at each speed, rate and stance, in one table with the columns
    ``speed`` [m/s], ``rate`` [deg/s] and ``legs`` in front."""
    frames = [fixed_point_scan(speed, rate, stance, settings).assign(
        speed=speed, rate=rate, legs=stance)
        for stance in legs for speed in settings.speeds for rate in settings.rates]
    return pd.concat(frames, ignore_index=True)[list(FIXED_POINT_COLUMNS)]


FIXED_POINT_COLUMNS = {
    "legs": ("text", "the stance: their monopod's or the bipedal model's"),
    "speed": ("m/s", "forward speed at an apex of 1 m that sets the energy"),
    "rate": ("deg/s", "retraction speed ω_R (0: the leg held)"),
    "alpha": ("deg", "retraction angle α_R at the apex (the landing angle when held)"),
    "height": ("m", "apex height of the fixed point"),
    "slope": ("1", "slope dy_{i+1}/dy_i of the apex map there"),
    "stable": ("1", "true when |slope| < 1"),
    "landing_angle": ("deg", "landing angle α0* of the periodic run"),
}
"""Units and meaning of the columns of ``fixed_point_table``."""


def _select(frame: pd.DataFrame, **values) -> pd.DataFrame:
    """The rows of ``frame`` whose columns equal ``values``."""
    mask = np.ones(len(frame), dtype=bool)
    for column, value in values.items():
        mask &= (frame[column] == value).to_numpy()
    return frame[mask]


def range_table(fixed_points: pd.DataFrame) -> pd.DataFrame:
    """Per stance, speed and rate: the least and greatest α_R with a stable fixed point, the
    width between them and how many scanned angles have one (their Figs 3 and 4)."""
    rows = []
    for (legs, speed, rate), scan in fixed_points.groupby(["legs", "speed", "rate"],
                                                          sort=False):
        low, high, count = stable_range(scan)
        rows.append({"legs": legs, "speed": speed, "rate": rate, "alpha_min": low,
                     "alpha_max": high, "width": high - low if count else 0.0,
                     "angles": count})
    return pd.DataFrame(rows, columns=list(RANGE_COLUMNS))


RANGE_COLUMNS = {
    "legs": FIXED_POINT_COLUMNS["legs"], "speed": FIXED_POINT_COLUMNS["speed"],
    "rate": FIXED_POINT_COLUMNS["rate"],
    "alpha_min": ("deg", "least α_R with a stable fixed point (nan: none)"),
    "alpha_max": ("deg", "greatest α_R with a stable fixed point (nan: none)"),
    "width": ("deg", "alpha_max − alpha_min (0: none)"),
    "angles": ("1", "scanned angles with a stable fixed point"),
}
"""Units and meaning of the columns of ``range_table``."""


def attraction_table(fixed_points: pd.DataFrame,
                     settings: SeyfarthSettings = SEYFARTH) -> pd.DataFrame:
    """Their characteristic return maps (``characteristic_angles``) with the stable fixed
    point of each and its basin (``apex.apex_basin``): the lowest and highest attracted apex
    heights [m]."""
    rows = []
    for (legs, speed, rate), scan in fixed_points.groupby(["legs", "speed", "rate"],
                                                          sort=False):
        params = retraction_params(rate)
        E = apex_energy(speed, 1.0, params)
        for which, alpha in zip(("min", "mean", "max"), characteristic_angles(scan)):
            point = stable_point(scan, alpha)
            low, high = apex_basin(E, alpha, point, params, legs=legs,
                                   heights=apex_heights(E, alpha, params, settings.heights))
            rows.append({"legs": legs, "speed": speed, "rate": rate, "characteristic": which,
                         "alpha": alpha, "height": point.height, "slope": point.slope,
                         "basin_low": low, "basin_high": high})
    return pd.DataFrame(rows, columns=list(ATTRACTION_COLUMNS))


ATTRACTION_COLUMNS = {
    "legs": FIXED_POINT_COLUMNS["legs"], "speed": FIXED_POINT_COLUMNS["speed"],
    "rate": FIXED_POINT_COLUMNS["rate"],
    "characteristic": ("text", "which characteristic map: the least, middle or greatest "
                               "stable α_R"),
    "alpha": FIXED_POINT_COLUMNS["alpha"], "height": FIXED_POINT_COLUMNS["height"],
    "slope": FIXED_POINT_COLUMNS["slope"],
    "basin_low": ("m", "lowest scanned apex height whose iterates reach the fixed point"),
    "basin_high": ("m", "highest scanned apex height whose iterates reach the fixed point"),
}
"""Units and meaning of the columns of ``attraction_table``."""


def return_map_curves(attraction: pd.DataFrame,
                      settings: SeyfarthSettings = SEYFARTH) -> pd.DataFrame:
    """The characteristic return maps as curves: ``y`` and ``y_next`` [m] (nan where the
    runner reaches no apex) on the scan's heights, and a tracing (``tracing`` true) of
    ``TRACING_STEPS`` steps from the highest attracted height, as their stepped lines."""
    frames = []
    for row in attraction.itertuples(index=False):
        params = retraction_params(row.rate)
        E = apex_energy(row.speed, 1.0, params)
        y = apex_heights(E, row.alpha, params, settings.heights)
        key = {"legs": row.legs, "speed": row.speed, "rate": row.rate,
               "characteristic": row.characteristic,
               "alpha": row.alpha}
        frames.append(pd.DataFrame({**key, "tracing": False, "y": y, "y_next": apex_step(
            E, y, row.alpha, params, legs=row.legs).y_next}))
        if np.isfinite(row.basin_high):
            path = iterate_apex(E, [row.basin_high], row.alpha, TRACING_STEPS, params,
                                legs=row.legs)[:, 0]
            frames.append(pd.DataFrame({**key, "tracing": True, "y": path[:-1],
                                        "y_next": path[1:]}))
    return pd.concat(frames, ignore_index=True)


TRACING_STEPS = 12
"""Steps of each tracing of ``return_map_curves``."""


def _fig2_runs(settings: SeyfarthSettings) -> tuple[tuple[float, float], ...]:
    """Their Fig. 2's two runs as (retraction rate [deg/s], α_R [deg]): retracted from 60°
    at 50 deg/s, and held at ``held_alpha``."""
    return (50.0, settings.start_alpha), (0.0, settings.held_alpha)


def steady_state_runs(settings: SeyfarthSettings = SEYFARTH,
                      legs: tuple[str, ...] = LEGS) -> pd.DataFrame:
    """Their Fig. 2: the apex heights and landing angles of 12 steps from y0 = 1.25 m at
    5 m/s, with the leg retracted (α_R = 60°, ω_R = 50 deg/s) and held (``held_alpha``), and
    the step from which each is in steady state (``steps_to_steady``; -1: never)."""
    rows = []
    for stance in legs:
        for rate, alpha in _fig2_runs(settings):
            params = retraction_params(rate)
            E = apex_energy(5.0, 1.0, params)
            path, height = _settling_run(E, alpha, params, stance, settings.start_height,
                                         RUN_STEPS)
            steady = steps_to_steady(path, height, settings.steady_tolerance)
            reached = path[:-1][np.isfinite(path[:-1])]  # a failed step ends the run
            landing = apex_step(E, reached, alpha, params, legs=stance).landing_angle
            for i, y in enumerate(path[:-1]):
                rows.append({"legs": stance, "rate": rate, "alpha": alpha, "step": i,
                             "y": y, "landing_angle": landing[i] if i < reached.size else
                             math.nan, "fixed_height": height, "steady_from": steady})
    return pd.DataFrame(rows, columns=list(RUN_COLUMNS))


def _settling_run(E: float, alpha: float, params: SLIPParams, legs: str, start: float,
                  steps: int) -> tuple[np.ndarray, float]:
    """The apex heights of ``steps`` steps from ``start`` [m] and the height of the lowest
    stable fixed point they may settle on [m] (nan: none)."""
    path = iterate_apex(E, [start], alpha, steps, params, legs=legs)[:, 0]
    stable = [point for point in apex_fixed_points(E, alpha, params, legs=legs)
              if point.stable]
    return path, (stable[0].height if stable else math.nan)


def steady_state_sensitivity(settings: SeyfarthSettings = SEYFARTH) -> pd.DataFrame:
    """How Fig. 2's step counts depend on the two choices their caption leaves open, their
    monopod: the steady band (``STEADY_BANDS_M``) and the angle of each run, α_R within
    ±``SENSITIVITY_SPREAD_DEG`` of Fig. 2's (the held leg's is not stated), every
    ``SENSITIVITY_STEP_DEG``; ``SENSITIVITY_STEPS`` steps from y0 = 1.25 m, so that a slow
    settling is not cut short."""
    offsets = np.arange(-SENSITIVITY_SPREAD_DEG, SENSITIVITY_SPREAD_DEG + 1e-9,
                        SENSITIVITY_STEP_DEG)
    rows = []
    for rate, centre in _fig2_runs(settings):
        params = retraction_params(rate)
        E = apex_energy(5.0, 1.0, params)
        for alpha in np.round(centre + offsets, 6):
            path, height = _settling_run(E, float(alpha), params, "monopod",
                                         settings.start_height, SENSITIVITY_STEPS)
            for band in STEADY_BANDS_M:
                rows.append({"rate": rate, "alpha": float(alpha), "band": band,
                             "fixed_height": height,
                             "steady_from": steps_to_steady(path, height, band)})
    return pd.DataFrame(rows, columns=list(SENSITIVITY_COLUMNS))


STEADY_BANDS_M = (0.005, 0.01, 0.02)
"""The steady bands of ``steady_state_sensitivity`` [m]: half, once and twice ours."""
SENSITIVITY_SPREAD_DEG = 1.0
"""How far from Fig. 2's angles ``steady_state_sensitivity`` reaches [deg]."""
SENSITIVITY_STEP_DEG = 0.2
"""The angle spacing of ``steady_state_sensitivity`` [deg]."""
SENSITIVITY_STEPS = 40
"""Steps of each run of ``steady_state_sensitivity``."""
SENSITIVITY_COLUMNS = {
    "rate": FIXED_POINT_COLUMNS["rate"], "alpha": FIXED_POINT_COLUMNS["alpha"],
    "band": ("m", "the steady band: every later apex within it of the fixed point"),
    "fixed_height": ("m", "apex height of the stable fixed point (nan: none)"),
    "steady_from": ("1", "the step from which the run stays in the band (-1: never, or no "
                         "stable fixed point, or the run fails)"),
}
"""Units and meaning of the columns of ``steady_state_sensitivity``."""


def steady_state_paths(settings: SeyfarthSettings = SEYFARTH) -> dict[float, ApexPath]:
    """The centre of mass's paths of their Fig. 2, their monopod: ``RUN_STEPS`` steps from
    y0 = 1.25 m at 5 m/s, by retraction rate [deg/s] (50: retracted from α_R = 60°; 0: held
    at ``held_alpha``), the runs of ``steady_state_runs``."""
    paths = {}
    for rate, alpha in _fig2_runs(settings):
        params = retraction_params(rate)
        paths[rate] = apex_path(apex_energy(5.0, 1.0, params), settings.start_height, alpha,
                                RUN_STEPS, params, legs="monopod")
    return paths


RUN_STEPS = 12
"""Steps of each run of ``steady_state_runs``."""
RUN_COLUMNS = {
    "legs": FIXED_POINT_COLUMNS["legs"], "rate": FIXED_POINT_COLUMNS["rate"],
    "alpha": FIXED_POINT_COLUMNS["alpha"],
    "step": ("1", "step index i (0: the initial apex)"),
    "y": ("m", "apex height before step i (nan after a failure)"),
    "landing_angle": ("deg", "landing angle of step i"),
    "fixed_height": ("m", "apex height of the stable fixed point (nan: none)"),
    "steady_from": ("1", "the step from which every apex lies within the steady tolerance of "
                         "it (-1: never)"),
}
"""Units and meaning of the columns of ``steady_state_runs``."""


def stiffness_table(ranges: pd.DataFrame, settings: SeyfarthSettings = SEYFARTH,
                    legs: tuple[str, ...] = LEGS) -> pd.DataFrame:
    """Their Fig. 5: per stance and rate, with α_R the middle of the stable range at 5 m/s
    and 20 kN/m, the landing angle of the periodic run from y0 = 1 m at each scanned leg
    stiffness (nan: no periodic run)."""
    first, last, step = settings.stiffness_range
    stiffnesses = np.arange(first, last + step / 2, step)
    rows = []
    for row in ranges[(ranges.speed == 5.0) & ranges.legs.isin(legs)].itertuples(index=False):
        if row.angles == 0:
            continue
        alpha = round(0.5 * (row.alpha_min + row.alpha_max), 1)
        for k in stiffnesses:
            rows.append({"legs": row.legs, "rate": row.rate, "alpha": alpha, "k": float(k),
                         "landing_angle": periodic_landing(5.0, alpha, row.rate, float(k),
                                                           row.legs, settings)})
    return pd.DataFrame(rows, columns=list(STIFFNESS_COLUMNS))


STIFFNESS_COLUMNS = {
    "legs": FIXED_POINT_COLUMNS["legs"], "rate": FIXED_POINT_COLUMNS["rate"],
    "alpha": ("deg", "retraction angle α_R: the middle of the stable range at 20 kN/m"),
    "k": ("N/m", "leg stiffness"),
    "landing_angle": ("deg", "landing angle α0* of the periodic run (nan: none)"),
}
"""Units and meaning of the columns of ``stiffness_table``."""


def return_map_surface(settings: SeyfarthSettings = SEYFARTH, legs: str = "monopod",
                       alphas: np.ndarray | None = None) -> xr.DataArray:
    """Their Fig. 6: the next apex height y_{i+1} [m] of the held leg at 5 m/s over the apex
    height y_i [m] and the angle of attack α0 [deg] (nan where no apex follows or the leg
    would start in the ground)."""
    params = SLIPParams()
    E = apex_energy(5.0, 1.0, params)
    alphas = np.arange(60.0, 80.01, 0.25) if alphas is None else alphas
    heights = np.linspace(0.85, E / (params.m * params.g), settings.heights + 1)[:-1]
    above = heights[None, :] > params.r0 * np.sin(np.radians(alphas))[:, None]
    grid_alpha, grid_y = np.meshgrid(alphas, heights, indexing="ij")
    next_y = np.full(grid_y.shape, np.nan)
    next_y[above] = apex_step(E, grid_y[above], grid_alpha[above], params, legs=legs).y_next
    return xr.DataArray(next_y, coords={"alpha0": alphas, "y": heights},
                        dims=("alpha0", "y"), name="y_next",
                        attrs={"units": "m", "long_name": "next apex height"})


@dataclass(frozen=True)
class SeyfarthResults:
    """What the Seyfarth reproduction computed, each table as its function gives it."""

    fixed_points: pd.DataFrame | None = None
    ranges: pd.DataFrame | None = None
    attraction: pd.DataFrame | None = None
    runs: pd.DataFrame | None = None
    stiffness: pd.DataFrame | None = None
    sensitivity: pd.DataFrame | None = None
    """``steady_state_sensitivity``, quoted beside Fig. 2's claim when present."""


HEIGHT_TOLERANCE = 0.1
"""Their attracted heights are given to one decimal after '≈': ±0.1 m, one unit of it."""
STEP_TOLERANCE = 0.25
"""'after two steps … approximately 8 steps': ±25 % of each count, rounded up to whole steps
(±1 of two, ±2 of eight)."""
ADAPTATION_DEG = 1.0
"""A landing angle 'adapts' when it moves by at least 1° over the periodic runs: ten times
the 0.1° of the α_R scan."""
PAPER_HEIGHTS = {0.0: 1.3, 25.0: 1.9, 50.0: 2.2}
"""Their Fig. 3: the highest attracted apex height at ω_R = 0, 25, 50 deg/s [m]."""
FIG3 = ("'With increasing retraction speed ω_R, the range of retraction angles α_R with stable "
        "fixed points increases, and attraction of higher apex heights is observed (max. y0 ≈ "
        "1.3, 1.9, 2.2 for ω_R = 0, 25, 50 deg s-1, respectively) as shown by representative "
        "tracings (running sequences are indicated by stepped black lines with starting "
        "arrows).' (Fig. 3)")


def seyfarth_claims(results: SeyfarthResults) -> pd.DataFrame:
    """Their claims beside ours, measured on their monopod, each with the verdict the same
    measurement gets in the bipedal stance (column ``bipedal stance``)."""
    rows = []
    for function in (_range_claim, _height_claims, _slow_claims, _steady_claim,
                     _speed_claim, _stiffness_claims):
        monopod = function(results, "monopod")
        bipedal = function(results, "bipedal")
        for ours, theirs in zip(monopod, bipedal):
            rows.append({**ours, "bipedal stance": f"{theirs['ours']} ({theirs['verdict']})"})
    return pd.DataFrame(rows, columns=list(SEYFARTH_CLAIM_COLUMNS)[:-1])


def _ranges(results, legs, speed):
    """The range table's rows of one stance and speed, by rate."""
    return _select(results.ranges, legs=legs, speed=speed).set_index("rate")


def _range_text(ranges) -> str:
    """Each rate's stable range in words: its width and ends, or none."""
    return ", ".join((f"{row.width:.1f}° ({_deg(row.alpha_min)}–{_deg(row.alpha_max)}°)"
                      if row.angles
                      else "none") + f" at {rate:g} deg/s" for rate, row in ranges.iterrows())


def _range_claim(results, legs):
    ranges = _ranges(results, legs, 5.0)
    widths = ranges.width.to_numpy()
    return [claim_row(
        "the range of α_R with stable fixed points grows with ω_R (5 m/s)",
        "grows over 0, 25, 50 deg/s", _range_text(ranges), "direction: strictly growing",
        bool(np.all(np.diff(widths) > 0)),
        f"{FIG3}: the least and greatest scanned α_R (every "
        f"{_alpha_step(results):g}°) with a fixed point of slope |dy_{{i+1}}/dy_i| < 1",
        "the widths do not grow at every step")]


def _deg(angle: float) -> str:
    """An angle of the scans [deg] to a hundredth (the finer scans step by 1/15°)."""
    return f"{round(float(angle), 2):g}"


def _alpha_step(results) -> float:
    alphas = np.unique(results.fixed_points.alpha)
    return float(np.round(np.min(np.diff(alphas)), 6)) if alphas.size > 1 else math.nan


def _highest_attracted(results, legs, speed, rate) -> tuple[float, str]:
    """The highest attracted apex over the characteristic maps of one rate [m], and each
    map's in words."""
    rows = _select(results.attraction, legs=legs, speed=speed, rate=rate)
    if rows.empty:
        return math.nan, "no stable fixed point"
    each = ", ".join(f"{row.characteristic} {_deg(row.alpha)}°: " + (
        f"{row.basin_high:.2f}" if np.isfinite(row.basin_high) else "none settled in 200 steps")
        for row in rows.itertuples())
    return float(rows.basin_high.max()), f"{rows.basin_high.max():.2f} m (α_R {each})"


def _maps_within(results, legs, speed, rate, paper) -> str:
    """The characteristic maps whose highest attracted apex lies within the tolerance of
    ``paper`` [m], in words, for a difference's cause."""
    rows = _select(results.attraction, legs=legs, speed=speed, rate=rate)
    near = rows[np.abs(rows.basin_high - paper) <= HEIGHT_TOLERANCE]
    if near.empty:
        return "no characteristic map attracts up to their height"
    maps = ", ".join(f"the {row.characteristic} α_R's ({_deg(row.alpha)}°: "
                     f"{row.basin_high:.2f} m)"
                     for row in near.itertuples())
    return (f"within the tolerance: {maps}; their 'max. y0' may be read off that map, ours "
            "is the highest over the three maps their panel draws")


def _height_claims(results, legs):
    rows = []
    for rate, paper in PAPER_HEIGHTS.items():
        ours, text = _highest_attracted(results, legs, 5.0, rate)
        rows.append(claim_row(
            f"the highest attracted apex height at ω_R = {rate:g} deg/s (5 m/s)",
            f"≈ {paper:g} m", text, f"±{HEIGHT_TOLERANCE:g} m: one unit of their "
            "last digit", bool(abs(ours - paper) <= HEIGHT_TOLERANCE),
            f"{FIG3}: the highest scanned apex whose iterates reach the stable fixed point "
            "within 1e-4 m in 200 steps, over the three characteristic maps (min, mean, max "
            "α_R)", _maps_within(results, legs, 5.0, rate, paper)))
    return rows


def _slow_claims(results, legs):
    ranges = _ranges(results, legs, 3.0)
    counts = ranges.angles
    needs = bool(counts.get(0.0, 0) == 0 and all(counts.get(r, 0) > 0 for r in (25.0, 50.0)))
    higher, texts = zip(*(_highest_attracted(results, legs, 3.0, rate) for rate in (25.0, 50.0)))
    attracted = [value if np.isfinite(value) else -math.inf for value in higher]  # none
    return [claim_row(
        "at 3 m/s stable fixed points need ω_R > 0",
        "none at 0 deg/s; some at 25 and 50 deg/s", _range_text(ranges),
        "direction: none held, some retracting", needs,
        "'Stable fixed points require non-zero retraction velocities ω_R > 0 (B,C).' (Fig. 4): "
        f"scanned α_R with a stable fixed point (every {_alpha_step(results):g}°)",
        "stable fixed points with the held leg, or none at a retracting rate"),
        claim_row(
        "at 3 m/s faster retraction attracts higher apexes",
        "enlarged attraction at 50 than at 25 deg/s",
        f"{texts[0]} at 25, {texts[1]} at 50 deg/s",
        "direction: higher at 50 deg/s", bool(attracted[1] > attracted[0]),
        "'As in Fig. 3, an increased retraction speed leads to an enlarged attraction of the "
        "stable fixed points with respect to a given initial (e.g. disturbed) apex height.' "
        "(Fig. 4): the highest attracted apex over the characteristic maps",
        "not higher at 50 deg/s (a rate without a stable fixed point attracts nothing)")]


def _steady_claim(results, legs):
    runs = _select(results.runs, legs=legs, step=0).set_index("rate")
    retracting, held = int(runs.steady_from[50.0]), int(runs.steady_from[0.0])
    near = [abs(ours - paper) <= math.ceil(STEP_TOLERANCE * paper)
            for ours, paper in ((retracting, 2), (held, 8))]
    settings = SEYFARTH
    return [claim_row(
        "from y0 = 1.25 m retraction settles in fewer steps than the held leg",
        "2 steps retracting (α_R = 60°, 50 deg/s), ≈ 8 held",
        f"{_steps_text(retracting)} retracting, {_steps_text(held)} held "
        f"({runs.alpha[0.0]:g}°){_sensitivity_text(results.sensitivity)}",
        "±25 % of each count (±1, ±2 steps)", retracting >= 0 and held >= 0 and all(near),
        "'Here the model with retraction reached a steady state condition after two steps in "
        "contrast to approximately 8 steps for the model without retraction (A,B).' (Fig. 2): "
        f"the first step after which every apex lies within {100 * settings.steady_tolerance:g}"
        f" cm of the stable fixed point, 5 m/s; the held leg at {settings.held_alpha:g}° "
        "(their angle is not stated; the angle their Fig. 6 marks)",
        "outside the tolerance, or a run that fails or has no stable fixed point to settle on")]


def _sensitivity_text(sensitivity: pd.DataFrame | None) -> str:
    """Fig. 2's step counts over the bands and angles of ``steady_state_sensitivity``: their
    range for each run, over the angles at which the run settles at all."""
    if sensitivity is None:
        return ""
    parts, counts = [], {}
    for rate, words in ((50.0, "retracting"), (0.0, "held")):
        here = sensitivity[(sensitivity.rate == rate) & (sensitivity.steady_from >= 0)]
        counts[rate] = here.steady_from
        if here.empty:
            parts.append(f"{words} never settles")
            continue
        parts.append(f"{words} {here.steady_from.min()}–{here.steady_from.max()} (α "
                     f"{here.alpha.min():g}–{here.alpha.max():g}°)")
    fewer = (not counts[50.0].empty and not counts[0.0].empty
             and counts[50.0].max() < counts[0.0].min())
    bands = "–".join(f"{100 * band:g}" for band in (STEADY_BANDS_M[0], STEADY_BANDS_M[-1]))
    return (f"; with steady bands of {bands} cm and α within ±{SENSITIVITY_SPREAD_DEG:g}°: "
            f"{', '.join(parts)}, retracting {'' if fewer else 'not '}fewer in every case")


def _steps_text(steps: int) -> str:
    return "never settles" if steps < 0 else f"{steps}"


def _speed_claim(results, legs):
    """The landing angle of the stable runs at 3 and 5 m/s at one α_R, retracting at 50 deg/s:
    the middle of the angles stable at both speeds."""
    stable = _select(results.fixed_points, legs=legs, rate=50.0)
    stable = stable[stable.stable].sort_values("height").drop_duplicates(["speed", "alpha"])
    by_speed = stable.pivot(index="alpha", columns="speed", values="landing_angle").dropna()
    if by_speed.shape[1] < 2 or by_speed.empty:
        ours, moved = "no α_R stable at both 3 and 5 m/s", math.nan
    else:
        alpha = by_speed.index[len(by_speed) // 2]
        slow, fast = by_speed.loc[alpha, 3.0], by_speed.loc[alpha, 5.0]
        ours, moved = (f"α_R {_deg(alpha)}°: α0* {slow:.1f}° at 3 m/s, {fast:.1f}° at 5 m/s",
                       abs(fast - slow))
    return [claim_row(
        "retraction adapts the landing angle to the forward speed",
        "the angle of attack adapts", ours,
        f"direction: α0* moves by ≥ {ADAPTATION_DEG:g}° between the speeds (a held leg lands "
        "at α_R at every speed)", bool(moved >= ADAPTATION_DEG),
        "'The control scheme allows the spring-mass system to automatically adapt the angle "
        "of attack in response to disturbances in forward speed and stance-limb stiffness.' "
        "(Summary): the landing angles of the stable periodic runs at 3 and 5 m/s at the "
        "middle α_R stable at both, ω_R = 50 deg/s",
        "the landing angle does not move, or no α_R is stable at both speeds")]


def _stiffness_claims(results, legs):
    table = _select(results.stiffness, legs=legs)
    spans, widths = {}, {}
    for rate, rows in table.groupby("rate"):
        periodic = rows.dropna(subset=["landing_angle"])
        spans[rate] = float(np.ptp(periodic.landing_angle)) if len(periodic) else math.nan
        widths[rate] = ((periodic.k.min(), periodic.k.max()) if len(periodic) else
                        (math.nan, math.nan))
    spans_text = ", ".join(f"{span:.1f}° at {rate:g} deg/s" for rate, span in spans.items()
                           if np.isfinite(span)) or "no periodic run"
    widths_text = ", ".join(f"{round(low / 1e3, 1):g}–{round(high / 1e3, 1):g} kN/m at "
                            f"{rate:g} deg/s"
                            for rate, (low, high) in widths.items()
                            if np.isfinite(low)) or "no periodic run"
    retracting = [spans.get(rate, math.nan) for rate in (25.0, 50.0)]
    extent = [high - low for low, high in (widths.get(r, (math.nan,) * 2)
                                           for r in (0.0, 25.0, 50.0))]
    first, last, step = SEYFARTH.stiffness_range
    return [claim_row(
        "retraction adapts the landing angle to the leg stiffness",
        "the angle of attack adapts", spans_text,
        f"direction: α0* moves by ≥ {ADAPTATION_DEG:g}° over the periodic runs when "
        "retracting", all(span >= ADAPTATION_DEG for span in retracting),
        "'The control scheme allows the spring-mass system to automatically adapt the angle "
        "of attack in response to disturbances in forward speed and stance-limb stiffness.' "
        "(Summary; Fig. 5): the spread of the periodic runs' landing angles over the leg "
        f"stiffnesses {first / 1e3:g}–{last / 1e3:g} kN/m (every {step / 1e3:g}), from y0 = "
        "1 m at 5 m/s, α_R the middle of the stable range at 20 kN/m",
        "the landing angle does not move, or no periodic run"),
        claim_row(
        "retraction widens the leg stiffnesses of periodic running",
        "stability improved", widths_text, "direction: wider at each faster rate",
        bool(np.all(np.diff(extent) > 0)),
        "'The results of this study indicate that swing-leg retraction significantly improves "
        "the stability of spring-mass running, suggesting that swing-phase limb dynamics may "
        "play an important role in the stabilization of running animals.' (Summary; Fig. 5: "
        "'The influence of retraction speed ω_R on the robustness of running is shown with "
        "respect to a permanent change in leg stiffness k_LEG.'): the least and greatest "
        "scanned k with a periodic run", "not wider at every faster rate (an upper end at the "
        f"scan's {last / 1e3:g} kN/m is the scan's bound)")]


SEYFARTH_CLAIM_COLUMNS = {
    **{name: CLAIM_COLUMNS[name] for name in ("claim", "paper", "ours", "tolerance", "verdict",
                                              "why", "cause")},
    "bipedal stance": ("text", "our value and its verdict with the bipedal model's stance "
                               "(the other leg can touch down before lift-off)"),
    "finer grid": ("text", "whether the verdict holds on scans 1.5 times finer in α_R, apex "
                           "height and leg stiffness, and our value there"),
}
"""Units and meaning of the columns of ``seyfarth_claims``."""
