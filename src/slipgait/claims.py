"""The paper's claims beside our computed values, each with a verdict and one line of why.

Reads the results of the ``report`` pipeline's stages; computes only comparisons.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from .gaits import transition_energy

PAPER_PHASES = {"const. Froude number": (36.3, 35.3), "const. hip excursion": (55.3, 51.5),
                "fitting experiment": (109.0, 110.9)}
"""Paper table SummPhaseDiff: simulated phase changes W→R, R→W [deg]."""


def _row(claim, paper, ours, agrees, why):
    return {"claim": claim, "paper": paper, "ours": ours,
            "verdict": "agrees" if agrees else "differs", "why": why}


def _segments(table: pd.DataFrame, gait: str) -> int:
    """Connected runs of robust symmetric gaits of one kind along r (scan order)."""
    rows = table[table.gait == gait].sort_values("r")
    if rows.empty:
        return 0
    r = np.sort(rows.r.unique())
    step = np.min(np.diff(r)) if r.size > 1 else 1.0
    robust = rows.groupby("r").robust.max().reindex(r).to_numpy().astype(bool)
    starts = robust & ~np.concatenate([[False], robust[:-1] & (np.diff(r) < 1.5 * step)])
    return int(starts.sum())


def _region_claims(regions):
    if regions is None:
        return []
    big = regions.delta_alpha > 0.5
    grounded = 100 * float(regions.fraction_robust_grounded_run.where(big).max())
    largest = float(max(regions[f"max_interval_{g}"].max() for g in ("walk", "run",
                                                                        "grounded_run")))
    return [
        _row("grounded running covers less than 15 % of S for Δα > 0.5°", "< 15 %",
             f"≤ {grounded:.1f} %", grounded < 15, "robust grounded running area, all energies"),
        _row("largest admissible angle interval", "23°", f"{largest:.1f}°",
             abs(largest - 23) <= 2, "longest run of one gait's angles over all states"),
    ]


def _gait_claims(gaits):
    if not gaits:
        return []
    crossing = transition_energy(gaits)
    rows = [_row("speeds of symmetric robust walking and running meet (transition energy)",
                 "≈ 840 J", f"{crossing:g} J", abs(crossing - 840) <= 10,
                 "first energy where the fastest robust running is as fast as walking")]
    if 830.0 in gaits:
        n = _segments(gaits[830.0], "walk")
        rows.append(_row("symmetric robust walking splits into two segments near 830 J",
                         "2 segments", f"{n} segment(s) at 830 J", n == 2,
                         "connected runs of robust symmetric walking along r at Δα = 1°"))
    return rows


def _transition_claims(transitions):
    if transitions is None:
        return []
    results = transitions["results"]
    rows = []
    fit, froude = results["fitting experiment"][0], results["const. Froude number"][0]
    rows.append(_row("Froude number fitting the experiment's hip excursion", "0.16 → 0.08",
                     f"{fit.start.froude:.2f} → {fit.target.froude:.2f}",
                     abs(fit.start.froude - 0.16) < 0.03 and abs(fit.target.froude - 0.08) < 0.03,
                     "symmetric robust start and target gaits of the planned transition"))
    rows.append(_row("Froude number at constant Froude", "≈ 0.17", f"{froude.start.froude:.2f}",
                     abs(froude.start.froude - 0.17) < 0.03, "start gait of the transition"))
    rows.append(_row("hip excursion fitting the experiment", "5.2 → 8.3 cm",
                     f"{100 * fit.start.hip_excursion:.1f} → {100 * fit.target.hip_excursion:.1f} cm",
                     abs(100 * fit.start.hip_excursion - 5.2) < 1
                     and abs(100 * fit.target.hip_excursion - 8.3) < 1,
                     "peak-to-peak body height over a stride of each symmetric gait"))
    rows.append(_row("hip excursion at constant Froude", "5.7 → 3.7 cm",
                     f"{100 * froude.start.hip_excursion:.1f} → "
                     f"{100 * froude.target.hip_excursion:.1f} cm",
                     abs(100 * froude.start.hip_excursion - 5.7) < 1
                     and abs(100 * froude.target.hip_excursion - 3.7) < 1,
                     "same; the direction (decrease) is what the paper stresses"))
    steps = pd.concat([pair[k].steps for pair in results.values() for k in (0, 1)])
    walk, run = steps[steps.gait == "walk"].duty_factor, steps[steps.gait == "run"].duty_factor
    rows.append(_row("duty factor near 0.7 walking and 0.4 running", "0.7 / 0.4",
                     f"{walk.mean():.2f} / {run.mean():.2f}",
                     abs(walk.mean() - 0.7) < 0.1 and abs(run.mean() - 0.4) < 0.1,
                     "mean over all steps of the six transitions"))
    counts = [int((pair[k].steps.phase != "hold").sum()) for pair in results.values()
              for k in (0, 1)]
    rows.append(_row("transitions take 3 to 8 steps", "3–8", f"{min(counts)}–{max(counts)}",
                     min(counts) >= 3 and max(counts) <= 8, "steps before the target is held"))
    table = transitions["table"]
    for row in table.itertuples():
        paper = PAPER_PHASES.get(row.strategy)
        if paper:
            ours = (row.phase_walk_to_run, row.phase_run_to_walk)
            rows.append(_row(f"phase change, {row.strategy} (W→R, R→W)",
                             f"{paper[0]:.1f}°, {paper[1]:.1f}°",
                             f"{ours[0]:+.1f}°, {ours[1]:+.1f}°",
                             all(abs(a - b) < 15 for a, b in zip(ours, paper)),
                             "Hilbert phase of the simulated hip height, 6 lead steps"))
    return rows


def evaluate_claims(results: dict) -> pd.DataFrame:
    """Claims table from the pipeline's stage results (missing stages are skipped)."""
    rows = (_region_claims(results.get("regions")) + _gait_claims(results.get("symmetric gaits"))
            + _transition_claims(results.get("transitions")))
    hop = results.get("hopping")
    rows.append(_row("a robust hopping gait exists at 840 J", "exists",
                     "found" if hop is not None else "not found", hop is not None,
                     "closed W_α R_β cycle with both angles in admissible intervals"))
    return pd.DataFrame(rows)
