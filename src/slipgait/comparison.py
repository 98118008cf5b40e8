"""The paper's strategy comparison (table StrategiesComp) and phase-change table (table
SummPhaseDiff), filled from simulated transitions; each mark is backed by a number.

The experiment's values are the paper's (Ivanenko et al. 2011, quoted, not re-derived).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from .analysis import analyze_phase
from .analysis.recording import Recording
from .observables import grf_peaks
from .step import simulate
from .transitions import TransitionResult

EXPERIMENT_FROUDE = 0.5
"""Froude number of human walk-run transitions (paper §3.3)."""
EXPERIMENT_HIP_RATIO = 8.3 / 5.2
"""Running / walking hip excursion matched to the experiment (paper §4: 5.2 → 8.3 cm)."""
EXPERIMENT_PHASE_DEG = {"walk": -35.0, "run": 86.8}
"""Measured phase changes, walk→run and run→walk (paper table SummPhaseDiff, experiment row)."""
STEP_RANGE = (3, 8)
"""Transition lengths the paper reports as reproducing the experiment [steps]."""
LEAD_STEPS = 6
"""Steps on the start gait simulated before a transition for the phase analysis."""
SAMPLE_RATE_HZ = 200.0
"""Uniform resampling of simulated hip height for the phase analysis."""


def transition_hip_signal(result: TransitionResult, lead_steps: int = LEAD_STEPS) -> Recording:
    """Hip height of the transition with ``lead_steps`` steps of the start gait before it,
    resampled uniformly; the transition instant (first step of the other gait) is returned in
    the recording's ``t`` origin: t = 0 at the start of the lead steps."""
    start = result.start
    alphas = [float(start.alpha)] * lead_steps + list(result.steps["alpha"])
    traj = simulate(result.trajectory.E, float(start.r), 0.0, alphas, result.trajectory.params)
    t = np.arange(traj.t[0], traj.t[-1], 1.0 / SAMPLE_RATE_HZ)
    return Recording(t=t, hip_height=np.interp(t, traj.t, traj.y))


def phase_change(result: TransitionResult) -> float:
    """Phase change [deg] of the hip oscillation across a simulated transition."""
    recording = transition_hip_signal(result)
    period = float(result.steps.shape[0] and result.trajectory.steps["duration"].mean())
    return analyze_phase(recording, guard_s=period, edge_s=0.5 * period).phase_change_deg


def _last_contact_peaks(result: TransitionResult):
    """GRF peaks of the last whole contact before the gait changes (it ends in the last step
    of the start gait)."""
    peaks = grf_peaks(result.trajectory)
    switch = result.steps[result.steps.gait != result.steps.gait.iloc[0]]
    first_other = int(switch["index"].iloc[0])
    t_switch = float(result.trajectory.steps["duration"].iloc[:first_other].sum())
    before = peaks[peaks.t_end <= t_switch]
    return before.iloc[-1] if len(before) else None


def strategy_row(name: str, walk_to_run: TransitionResult, run_to_walk: TransitionResult
                 ) -> dict:
    """One row of the strategy comparison: a mark and its number per column."""
    n_steps = [int((r.steps.phase != "hold").sum()) for r in (walk_to_run, run_to_walk)]
    froude = float(walk_to_run.start.froude)
    hip_ratio = float(walk_to_run.target.hip_excursion_pp / walk_to_run.start.hip_excursion_pp)
    last = _last_contact_peaks(walk_to_run)
    peak_ratio = float(last.peak_ratio) if last is not None else np.nan
    alpha_change = np.diff(walk_to_run.steps["alpha"].to_numpy())
    phases = {"walk": phase_change(walk_to_run), "run": phase_change(run_to_walk)}
    same_direction = all(np.sign(phases[g]) == np.sign(EXPERIMENT_PHASE_DEG[g]) for g in phases)
    return {
        "strategy": name,
        "steps": f"{'✓' if all(STEP_RANGE[0] <= n <= STEP_RANGE[1] for n in n_steps) else '✗'}"
                 f" ({n_steps[0]} W→R, {n_steps[1]} R→W)",
        "v_x": f"{'✓' if abs(froude - EXPERIMENT_FROUDE) < 0.1 else '✗'} "
               f"(Froude {froude:.2f} vs {EXPERIMENT_FROUDE})",
        "Δr": f"{'✓' if abs(hip_ratio / EXPERIMENT_HIP_RATIO - 1) < 0.2 else '✗'} "
              f"(run/walk hip {hip_ratio:.2f} vs {EXPERIMENT_HIP_RATIO:.2f})",
        "F_y": f"{'✓' if peak_ratio > 1 else '✗'} (" + (
            f"last walking contact peaks 1st/2nd {peak_ratio:.2f}" if np.isfinite(peak_ratio)
            else "last walking contact has a single peak") + ")",
        "Δα": f"{'✓' if np.ptp(walk_to_run.steps['alpha']) > 0 else '✗'} "
              f"(α steps {np.round(alpha_change, 1).tolist()})",
        "Δφ": f"{'✓' if same_direction else '✗'} (W→R {phases['walk']:+.1f}°, "
              f"R→W {phases['run']:+.1f}°)",
        "phase_walk_to_run": phases["walk"], "phase_run_to_walk": phases["run"],
    }


PAPER_STRATEGIES = {"const. Froude number": ("froude", None),
                    "const. hip excursion": ("hip", None),
                    "fitting experiment": ("hip-ratio", EXPERIMENT_HIP_RATIO)}
"""The paper's three strategies: name → (strategy, walk→run hip ratio)."""


def paper_transitions(E: float = 840.0, delta_alpha: float = 1.0, **kwargs) -> dict:
    """Both directions of the paper's three strategies: ``{name: (walk→run, run→walk)}``.

    The run→walk direction of the ratio strategy uses the inverse ratio. ``kwargs`` go to
    ``transitions.plan_transition`` (params, grid, maps, ...).
    """
    from .transitions import plan_transition

    results = {}
    for name, (strategy, ratio) in PAPER_STRATEGIES.items():
        results[name] = tuple(
            plan_transition(E, delta_alpha, start, strategy,
                            None if ratio is None else (ratio if start == "walk" else 1 / ratio),
                            **kwargs)
            for start in ("walk", "run"))
    return results


def strategy_table(results: dict) -> pd.DataFrame:
    """The strategy comparison from ``{name: (walk_to_run, run_to_walk)}`` transitions."""
    return pd.DataFrame([strategy_row(name, *pair) for name, pair in results.items()])


def phase_table(strategies: pd.DataFrame) -> pd.DataFrame:
    """Phase changes per strategy beside the experiment (paper table SummPhaseDiff)."""
    rows = [{"strategy": row.strategy, "W→R [deg]": row.phase_walk_to_run,
             "R→W [deg]": row.phase_run_to_walk} for row in strategies.itertuples()]
    rows.append({"strategy": "experiment (paper, quoted)", "W→R [deg]": EXPERIMENT_PHASE_DEG["walk"],
                 "R→W [deg]": EXPERIMENT_PHASE_DEG["run"]})
    return pd.DataFrame(rows)
