"""The paper's claims beside our computed values, each with a verdict and one line of why.

Reads a ``study.StudyResults`` (what the ``report`` pipeline's stages computed) by attribute;
computes only comparisons.

Adding a claim: write a function ``_..._claims(<the StudyResults fields it reads>, values)``
returning rows built by ``_row`` — the claim in words, the paper's value, ours, the tolerance
with its reason, the verdict, and ``why`` quoting the paper's whole sentence first (the
report test checks the quote against ``tests/data/paper_sentences.txt``, where a sentence not
yet listed is added) — and call it in ``evaluate_claims``. A claim with a number the
calibration may fit also gets a ``QUANTITIES`` entry, measured in ``measure_quantities``.
Every claim is evaluated on the run's grid and on a finer one (``with_finer_grid``): the claim
text is the key that pairs the two rows, so it holds no number.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd
import xarray as xr

from .analysis.phase import wrap_degrees
from .codes import Gait, Phase
from .comparison import (EXPERIMENT_PHASE_DEG, FEWEST, PHASE_BAND_LIMIT_DEG, PaperStrategy,
                         grf_progression)
from .gaits import robust_froude_range, transition_energy
from .params import SLIPParams
from .regions import steps_into
from .section import apex, r_range
from .study import PAPER, StudyResults, TransitionStudy

UNMEASURED = ("not measured in this run: the paper does not state m, k and r0; `slipgait "
              "reproduce --preset paper-calibrated` shows how far the leg stiffness alone moves "
              "this value (guide, 'Sweeps and calibration')")
FROUDE_TOLERANCE = 0.01
"""The paper gives Froude numbers to two decimals: ±0.01 (one unit of its last digit)."""
HIP_TOLERANCE = 0.10
"""Relative tolerance of hip excursions: ±10 %, a fifth of the 60 % change the claims
describe, wide enough for reading the paper's values to a tenth of a centimetre."""
DUTY_TOLERANCE = 0.05
"""The paper says "near 0.7" and "near 0.4": ±0.05, half a unit of its one decimal."""
ENERGY_TOLERANCE = 10.0
"""Transition energy: ±10 J, one step of the paper's energy grid (780–900 J every 10 J)."""
INTERVAL_TOLERANCE = 1.0
"""Largest interval: ±1°, the paper's value is a whole degree read off its figure."""


@dataclass(frozen=True)
class Quantity:
    """A number the paper states and the tolerance that judges ours.

    Attributes
    ----------
    paper : float
        The paper's value [unit].
    tolerance : float
        Largest |ours − paper| that agrees [unit] (the reasons are the constants above).
    unit : str
        Unit of both.
    description : str
        What is measured.
    """

    paper: float
    tolerance: float
    unit: str
    description: str


QUANTITIES = {
    "largest_interval": Quantity(23.0, INTERVAL_TOLERANCE, "deg",
                                 "largest admissible angle interval (refined)"),
    "transition_energy": Quantity(840.0, ENERGY_TOLERANCE, "J",
                                  "first energy where robust running covers walking's Froude "
                                  "range"),
    "froude_fit_start": Quantity(0.16, FROUDE_TOLERANCE, "1",
                                 "Froude number of the start gait, fitting the experiment"),
    "froude_fit_target": Quantity(0.08, FROUDE_TOLERANCE, "1",
                                  "Froude number of the target gait, fitting the experiment"),
    "froude_constant": Quantity(0.17, FROUDE_TOLERANCE, "1",
                                "Froude number at constant Froude"),
    "hip_fit_start": Quantity(5.2, HIP_TOLERANCE * 5.2, "cm",
                              "hip excursion (amplitude) of the start gait, fitting"),
    "hip_fit_target": Quantity(8.3, HIP_TOLERANCE * 8.3, "cm",
                               "hip excursion (amplitude) of the target gait, fitting"),
    "hip_constant_start": Quantity(5.7, HIP_TOLERANCE * 5.7, "cm",
                                   "hip excursion (amplitude) of the start gait, const. Froude"),
    "hip_constant_target": Quantity(3.7, HIP_TOLERANCE * 3.7, "cm",
                                    "hip excursion (amplitude) of the target gait, const. "
                                    "Froude"),
    "duty_walk": Quantity(0.7, DUTY_TOLERANCE, "1", "mean duty factor of steady walking steps"),
    "duty_run": Quantity(0.4, DUTY_TOLERANCE, "1", "mean duty factor of steady running steps"),
}
"""The claims that carry a number, by name: the claims table judges them, the calibration fits
them (``calibration``)."""


def claim_values(values: dict[str, float]) -> pd.DataFrame:
    """The claims that carry a number as numbers (``VALUE_COLUMNS``): each ``QUANTITIES``
    entry with the paper's value, the tolerance, ours (``values``, as ``measure_quantities``
    gives them) and whether it agrees."""
    return pd.DataFrame([{"name": name, "claim": quantity.description, "unit": quantity.unit,
                          "paper": quantity.paper, "tolerance": quantity.tolerance,
                          "ours": values[name], "agrees": _agrees(values, name)}
                         for name, quantity in QUANTITIES.items()], columns=list(VALUE_COLUMNS))


VALUE_COLUMNS = {
    "name": ("text", "the claim's key in slipgait.claims.QUANTITIES"),
    "claim": ("text", "what is measured"),
    "unit": ("text", "unit of paper, tolerance and ours on this row"),
    "paper": ("unit column", "the paper's value"),
    "tolerance": ("unit column", "largest |ours − paper| that agrees"),
    "ours": ("unit column", "our value"),
    "agrees": ("1", "true when ours lies within the tolerance of the paper's value"),
}
"""Units and meaning of the columns of ``claim_values``."""
CLAIM_COLUMNS = {
    "claim": ("text", "the paper's claim, in short"),
    "paper": ("text", "the paper's value, as it states it"),
    "ours": ("text", "our value in the paper's terms (the numbers: claim_values)"),
    "tolerance": ("text", "how far ours may lie from the paper's and still agree, and why"),
    "verdict": ("text", "agrees, differs, not comparable, or resolution-sensitive (another "
                        "verdict on the finer grid)"),
    "why": ("text", "the paper's sentence, quoted, and how we measure it"),
    "cause": ("text", "the measured cause of a difference, or why it is not comparable"),
    "finer grid": ("text", "whether the verdict holds on a grid finer in every axis, and our "
                           "value there (`claims.with_finer_grid`)"),
}
"""Units and meaning of the columns of ``evaluate_claims``."""


def measure_quantities(results: StudyResults) -> dict[str, float]:
    """Our value of every ``QUANTITIES`` entry from a study's results (nan where the stage it
    needs gave nothing): the refinement, the symmetric gaits and the transitions."""
    values = dict.fromkeys(QUANTITIES, float("nan"))
    if results.refinement is not None:
        values["largest_interval"] = float(results.refinement.interval.iloc[-1])
    if results.gaits:
        values["transition_energy"] = transition_energy(results.gaits, "froude")
    if results.transitions is not None:
        pairs = results.transitions.pairs
        fit = pairs[PaperStrategy.FITTING_EXPERIMENT][0]
        froude = pairs[PaperStrategy.CONSTANT_FROUDE][0]
        values |= {"froude_fit_start": float(fit.start.froude),
                   "froude_fit_target": float(fit.target.froude),
                   "froude_constant": float(froude.start.froude),
                   "hip_fit_start": 100 * float(fit.start.hip_amplitude),
                   "hip_fit_target": 100 * float(fit.target.hip_amplitude),
                   "hip_constant_start": 100 * float(froude.start.hip_amplitude),
                   "hip_constant_target": 100 * float(froude.target.hip_amplitude)}
        steady = steady_steps(pairs)
        for gait in (Gait.WALK, Gait.RUN):
            values[f"duty_{gait}"] = float(steady[steady.gait == gait].duty_factor.mean())
    return values


def steady_steps(pairs: dict) -> pd.DataFrame:
    """The steady steps (lead and hold) of every transition of ``{strategy: (walk→run,
    run→walk)}``, with a column ``transition`` naming it: the paper speaks of the duty factor
    of the gaits ("Walking has a duty factor around 0.7 and running has a duty factor around
    0.4"), not of the transition steps between them."""
    frames = [pair[k].steps.assign(transition=f"{name} {('W→R', 'R→W')[k]}")
              for name, pair in pairs.items() for k in (0, 1)]
    steps = pd.concat(frames, ignore_index=True)
    return steps[steps.phase.isin(("lead", "hold"))]


def _agrees(values: dict, *names: str) -> bool:
    """Whether each named quantity lies within its tolerance of the paper's value."""
    return all(_within(values[name], QUANTITIES[name].paper, QUANTITIES[name].tolerance)
               for name in names)


PAPER_PHASES = {PaperStrategy.CONSTANT_FROUDE: (36.3, 35.3),
                PaperStrategy.CONSTANT_HIP: (55.3, 51.5),
                PaperStrategy.FITTING_EXPERIMENT: (109.0, 110.9)}
"""Paper table SummPhaseDiff: simulated phase changes W→R, R→W [deg]."""


def claim_row(claim, paper, ours, tolerance, agrees, why, cause=UNMEASURED):
    """One claim: the paper's value, ours, the tolerance with its reason, a verdict and why;
    ``agrees`` None means not comparable (``cause`` then says why)."""
    verdict = "not comparable" if agrees is None else ("agrees" if agrees else "differs")
    return {"claim": claim, "paper": paper, "ours": ours, "tolerance": tolerance,
            "verdict": verdict, "why": why, "cause": "" if verdict == "agrees" else cause}


def _within(ours: float, paper: float, tolerance: float) -> bool:
    return abs(ours - paper) <= tolerance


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


def _region_claims(regions, refinement, values):
    if regions is None:
        return []
    big = regions.delta_alpha > 0.5
    grounded = 100 * float(regions.fraction_robust_grounded_run.where(big).max())
    rows = [claim_row("grounded running covers less than 15 % of S for Δα > 0.5°", "< 15 %",
                 f"≤ {grounded:.1f} %", "bound: ours below 15 %", grounded < 15,
                 "'For a Δα bigger than 0.5°, the grounded running gait covers less than 15% of "
                 "the initial conditions in the section S': largest robust grounded running "
                 "area over all energies and Δα > 0.5°")]
    if "fraction_coverage_all" in regions:
        rows += _grounded_coverage_claims(regions)
    if refinement is not None:
        grid, finest = refinement.iloc[0], refinement.iloc[-1]
        largest = values["largest_interval"]
        rows.append(claim_row(
            "largest admissible angle interval", "23°", f"{largest:.1f}°",
            f"±{INTERVAL_TOLERANCE:g}° (a whole degree read off the figure)",
            _agrees(values, "largest_interval"),
            "'The viability regions are the initial conditions that can perform an step "
            "selecting an angle of attack from a continuous interval of length Δα the biggest "
            f"interval size found with the system is 23°': longest run of one "
            f"gait's angles ({finest.gait}, {finest.energy:g} J): "
            f"{grid.interval:.1f}° on the grid, {largest:.1f}° with angles and states "
            f"{finest.factor:g}× finer around it",
            f"not resolution (refining {finest.factor:g}× changes it by "
            f"{largest - grid.interval:+.1f}°); {UNMEASURED}"))
    return rows


COVERAGE_TOLERANCE = 1.0
"""Points of S by which two coverage curves of Fig. VxVblStbl c may differ and still be read
as the same curve ("does not cover different initial conditions")."""
GROUNDED_TRANSITION_BOUND = 10.0
"""The paper's bound on the viable transition to robust grounded running [% of S]."""


def _grounded_coverage_claims(regions) -> list[dict]:
    """Two statements of §3.1 about grounded running, measured on the regions."""
    over_half = regions.delta_alpha > 0.5
    extra = 100 * (regions.fraction_coverage_all - regions.fraction_coverage_walk_run)
    extra = extra.where(over_half)
    where = extra.where(extra == extra.max(), drop=True)
    E, delta = float(where.energy[0]), float(where.delta_alpha[0])
    largest = float(extra.max())
    rows = [claim_row("for Δα > 0.5° grounded running covers no states beyond walking and running",
                 "no other states", f"{largest:.1f} points of S more ({E:g} J, Δα = {delta:g}°)",
                 f"≤ {COVERAGE_TOLERANCE:g} point of S (one curve in Fig. VxVblStbl c)",
                 largest <= COVERAGE_TOLERANCE,
                 "'Results show that for a Δα bigger than 0.5° grounded running does not cover "
                 "different initial conditions from walking and running': coverage of S by robust gaits and "
                 "viable transitions with all gaits minus without grounded running, largest over "
                 "the energies and Δα > 0.5°",
                 f"measured: at {E:g} J and Δα = {delta:g}° grounded running and the transitions "
                 f"to it cover {largest:.1f} % of S that walking and running do not; the paper's "
                 "reason to leave grounded running out of the transition study does not hold "
                 "here")]
    above = 100 * regions.fraction_transition_to_grounded_run.where(regions.delta_alpha > 0.75)
    bound = float(above.max())
    rows.append(claim_row("for Δα > 0.75° the viable transition to robust grounded running covers "
                     "less than 10 % of S", f"< {GROUNDED_TRANSITION_BOUND:g} %",
                     f"≤ {bound:.1f} %", "bound: ours below 10 %",
                     bound < GROUNDED_TRANSITION_BOUND,
                     "'For a Δα bigger than 0.75°, the viable transition to robust grounded "
                     "running gait covers less than 10% of the initial conditions in the section "
                     "S': largest area of that transition over the energies and Δα > 0.75°",
                     f"measured: the largest area is {bound:.1f} % of S"))
    return rows


def _gait_claims(gaits, values):
    if not gaits:
        return []
    energy_tolerance = f"±{ENERGY_TOLERANCE:g} J (one step of the energy grid)"
    froude, vx = values["transition_energy"], transition_energy(gaits, "vx")
    said = ("'At 840 J, symmetric robust running and walking share all the possible "
            "velocities, facilitating gait transitions'")
    rows = [claim_row("robust running shares all speeds of robust walking (transition energy, "
                 "Froude number as in Fig. VxVblStbl d)", "≈ 840 J", f"{froude:g} J",
                 energy_tolerance, _agrees(values, "transition_energy"),
                 f"{said}, read where the paper reads it, in Fig. VxVblStbl d (Froude number): "
                 "first energy where the Froude range of symmetric robust walking lies inside "
                 "that of running"),
            claim_row("the same sentence read in forward speed v_x", "≈ 840 J", f"{vx:g} J",
                 energy_tolerance, _within(vx, 840.0, ENERGY_TOLERANCE),
                 f"{said}, 'velocities' read as v_x on S: first energy where the fastest "
                 "symmetric robust running is as fast in v_x as the fastest walking (the "
                 "figure the paper reads it from plots the Froude number, the row above)",
                 f"measured: v_x and Froude rank the gaits differently (running has the "
                 f"smaller leg length on S), so in v_x running catches up at {vx:g} J")]
    if 830.0 in gaits:
        n = _segments(gaits[830.0], Gait.WALK)
        rows.append(claim_row("symmetric robust walking splits into two segments near 830 J",
                         "2 segments", f"{n} segment(s) at 830 J", "exact count", n == 2,
                         "'At 830 J symmetric robust walking is constrained to the rightmost "
                         "side of the viability region reducing the speed of this gait "
                         "considerably. Furthermore, at this energy the region of symmetric "
                         "walking breaks down into two unconnected segments': connected runs of robust symmetric walking "
                         "along r at Δα = 1°"))
    return rows


def _scan_step(gaits: dict) -> float:
    """The spacing [m] of the symmetric-gait scan along r: the smallest gap between the scanned
    leg lengths of any energy's table."""
    scans = [np.diff(np.sort(table.r.unique())) for table in gaits.values()]
    return float(min(np.min(d) for d in scans if d.size))


def robust_walking(gaits: dict) -> dict[float, pd.DataFrame]:
    """Energy [J] → the rows of robust symmetric walking of each ``symmetric_gaits`` table."""
    return {float(E): table[(table.gait == Gait.WALK) & (table.robust == True)]  # noqa: E712
            for E, table in sorted(gaits.items())}


def _milestone_claims(gaits, regions) -> list[dict]:
    """§3.1 on symmetric robust walking as energy grows: where it meets the apex of the
    feasible region, when it is pushed to its rightmost side, where its top speed kinks."""
    if not gaits or regions is None or "param_k" not in regions.attrs:
        return []
    params = SLIPParams.from_attrs(regions.attrs)
    r_apex = apex(min(gaits), params)[0]  # r0 − m·g/k, the same at every energy
    walking = robust_walking(gaits)
    step = _scan_step(gaits)
    tolerance = "exact: an energy of the paper's own grid (780–900 J every 10 J, as ours)"
    at_apex = [E for E, rows in walking.items() if np.any(np.abs(rows.r - r_apex) <= step)]
    last_apex = max(at_apex) if at_apex else np.nan
    right = [E for E, rows in walking.items()
             if len(rows) and rows.r.min() > 0.5 * (r_apex + r_range(E, params)[1])]
    first_right = min(right) if right else np.nan
    top = pd.Series({E: rows.froude.max() for E, rows in walking.items() if len(rows)})
    slope = top.diff() / top.index.to_series().diff()
    # the first energy of the slowdown: its slope (from the energy before) dropped most
    kink = float((slope - slope.shift(1)).idxmin()) if top.size >= 3 else np.nan
    return [
        claim_row("symmetric robust walking reaches the apex up to 810 J", "810 J",
             f"{last_apex:g} J", tolerance, last_apex == 810.0,
             "'However, symmetric robust walking intersects the apex of the hemisphere "
             "producing the fastest forward speed up to energies of 810 J, favoring walking in "
             "terms of energy efficiency': last energy with robust symmetric "
             f"walking within one scan step ({1000 * step:.2f} mm) of the apex r = "
             f"{r_apex:.4f} m",
             f"measured: robust symmetric walking holds the apex up to {last_apex:g} J"),
        claim_row("at 830 J symmetric robust walking is constrained to the rightmost side", "830 J",
             f"{first_right:g} J", tolerance, first_right == 830.0,
             "'At 830 J symmetric robust walking is constrained to the rightmost side of the "
             "viability region reducing the speed of this gait considerably': first energy where all robust symmetric walking lies in the "
             "right half of the r range between the apex and its upper end",
             f"measured: first at {first_right:g} J"),
        claim_row("the top speed of symmetric robust walking changes slope suddenly at 830 J",
             "830 J", f"{kink:g} J", tolerance, kink == 830.0,
             "'At 830 J symmetric robust walking is constrained to the rightmost side of the "
             "viability region reducing the speed of this gait considerably. … This is also "
             "evident in Fig. VxVblStbl d where the maximum speed of symmetric robust walking "
             "shows a strong slowdown with a sudden change of slope': the first energy of the "
             "slowdown, where the slope of the largest Froude number of robust symmetric "
             "walking (over the 10 J before it) has dropped most",
             f"measured: the top speed first slows down at {kink:g} J"),
    ]


def _transition_claims(transitions: TransitionStudy | None, values):
    if transitions is None:
        return []
    results = transitions.pairs
    rows = []
    froude_tolerance = f"±{FROUDE_TOLERANCE:g} (one unit of the paper's last digit)"
    rows.append(claim_row("Froude number fitting the experiment's hip excursion", "0.16 → 0.08",
                     f"{values['froude_fit_start']:.3f} → {values['froude_fit_target']:.3f}",
                     froude_tolerance, _agrees(values, "froude_fit_start", "froude_fit_target"),
                     "'When the transition matches the hip excursion of the experimental data, "
                     "the Froude number varies from 0.16 in walking to 0.08 in running, while in "
                     "the experiment it is almost constant (slowly varying treadmill speed, see "
                     "[Ivanenko2011] for details on the experiment)': "
                     "symmetric robust start and target gaits of the planned transition"))
    froude = values["froude_constant"]
    beyond = abs(froude - QUANTITIES["froude_constant"].paper) - FROUDE_TOLERANCE
    rows.append(claim_row("Froude number at constant Froude", "≈ 0.17", f"{froude:.3f}",
                     froude_tolerance, _agrees(values, "froude_constant"),
                     "'The simulated Froude number for this transition [constant Froude] is "
                     "about 0.17': start gait of the transition",
                     f"measured: the transition starts from the fastest symmetric robust walking "
                     f"at {PAPER.transition_energy:g} J, Froude {froude:.4f}, {beyond:.4f} "
                     f"beyond the tolerance; {UNMEASURED}"))
    hip_tolerance = f"±{100 * HIP_TOLERANCE:g} % of the paper's value"
    said = {"fit": "'The hip excursion has an amplitude of 5.2 cm in walking and 8.3 cm which "
                   "also similar to the one reported in [Ivanenko2011] which is around 7 cm'",
            "constant": "'When the transition keeps the Froude number constant the hip "
                        "excursion decreases from 5.7 cm in walking to 3.7 cm in running'"}
    for name, key in (("fitting the experiment", "fit"), ("at constant Froude", "constant")):
        start, target = f"hip_{key}_start", f"hip_{key}_target"
        rows.append(claim_row(f"hip excursion {name}",
                         f"{QUANTITIES[start].paper} → {QUANTITIES[target].paper} cm",
                         f"{values[start]:.1f} → {values[target]:.1f} cm", hip_tolerance,
                         _agrees(values, start, target),
                         f"{said[key]}: amplitude (half the peak-to-peak body height over a "
                         "stride, the paper's 'amplitude of vertical oscillations of the hip') "
                         "of the symmetric start and target gaits"))
    rows.append(_duty_row(results))
    counts = [len(pair[k].transition) for pair in results.values()
              for k in (0, 1)]
    rows.append(_length_row(transitions.lengths, counts))
    if transitions.table is None:
        return rows
    for strategy, row in zip(results, transitions.table.itertuples()):
        paper = PAPER_PHASES.get(strategy)
        if paper:
            bands = [(row.phase_walk_to_run_low, row.phase_walk_to_run_high),
                     (row.phase_run_to_walk_low, row.phase_run_to_walk_high)]
            rows.append(_phase_row(row, paper, bands, transitions.table.attrs.get(
                "bands", "the analysis choices")))
    return rows


PHASE_DIRECTIONS = ("walk_to_run", "run_to_walk")
"""The suffixes of the phase-change columns of ``comparison.strategy_table``."""


def phase_bands_over_grids(table: pd.DataFrame, finer: pd.DataFrame | None) -> pd.DataFrame:
    """The strategy table ``table`` with each phase-change band widened to hold the same
    strategy's band on the finer grid (``finer``, its ``strategy_table``; None leaves it): a
    band is over every analysis choice the paper leaves open and the grid, so a difference
    inside the grid's variation is not measured. The finer band is turned by whole turns to
    lie nearest the grid's central value; a band without a value on either grid stays
    without."""
    if finer is None:
        return table
    widened = table.copy()
    other = finer.set_index("strategy")
    for index, row in table.iterrows():
        if row.strategy not in other.index:
            continue
        for direction in PHASE_DIRECTIONS:
            central = row[f"phase_{direction}"]
            low, high = (other.loc[row.strategy, f"phase_{direction}_{end}"]
                         for end in ("low", "high"))
            turn = 360.0 * np.round((0.5 * (low + high) - central) / 360.0)
            widened.loc[index, f"phase_{direction}_low"] = np.minimum(
                row[f"phase_{direction}_low"], low - turn)  # nan stays nan
            widened.loc[index, f"phase_{direction}_high"] = np.maximum(
                row[f"phase_{direction}_high"], high - turn)
    widened.attrs["bands"] = "the analysis choices and the grids (this and the finer one)"
    return widened


def _length_row(lengths: pd.DataFrame | None, counts: list[int]) -> dict:
    """The transition-length claim, read from "the variety of transitions": every length from
    3 to 8 must be the fewest steps of some transition between symmetric robust gaits
    (the ``FEWEST`` rows of ``comparison.paper_transition_lengths``). A plan of a requested
    length reaches any length by idling on the start gait, so those rows are shown, never
    judged. Without that study, the shortest plans' lengths ``counts`` alone."""
    why = ("'Due to the variety of transitions that can be generated with the model, the "
           "number of steps to execute them can be select in a wide range, at least from 3 to "
           "8 steps': the fewest transition steps of every pair of symmetric robust gaits (a "
           "transition padded with steps of the steady start gait is the same transition)")
    wanted = set(range(3, 9))
    claim = "the number of transition steps can be selected from at least 3 to 8"
    if lengths is None:
        return claim_row(claim, "3–8", f"{min(counts)}–{max(counts)}",
                    "span: every length from 3 to 8 the fewest steps of some transition",
                    wanted <= set(counts), why + "; of the shortest plans only",
                    "not measured: only the shortest transitions were planned")
    fewest, planned = lengths[lengths.strategy == FEWEST], lengths[lengths.strategy != FEWEST]
    made = set().union(*fewest.made)
    missing = sorted(wanted - made)
    shown = "; ".join(f"{row.direction} {_span_of(row)} ({row.tried})"
                      for row in fewest.itertuples())
    padded = "; ".join(f"{row.strategy} {row.direction} {_span_of(row)}"
                       for row in planned.itertuples())
    exact = (f"; planned for exactly n = {planned.tried.iloc[0]} steps the strategies make "
             f"{padded}, the longer ones by idling on the start gait" if len(planned) else "")
    return claim_row(claim, "3–8", f"{min(made, default=0)}–{max(made, default=0)} ({shown})",
                "span: every length from 3 to 8 the fewest steps of some transition",
                not missing, why + " (`transitions.fewest_transition_steps`)" + exact,
                f"measured: no transition needs {', '.join(map(str, missing))} steps at the "
                "least (every pair by its fewest, executed); longer ones exist only padded "
                "with steady steps of the start gait" if missing else "")


def _span_of(lengths_row) -> str:
    """``3–5``, or ``none``: the lengths one row of ``paper_transition_lengths`` made."""
    if not lengths_row.made:
        return "none"
    low, high = lengths_row.shortest, lengths_row.longest
    return f"{low:g}" if low == high else f"{low:g}–{high:g}"


def _duty_row(pairs: dict) -> dict:
    """The duty-factor claim: each transition's steady steps of each gait, judged one by one
    (a mean over all of them could hide a gait that misses)."""
    every = pd.concat([pair[k].steps for pair in pairs.values() for k in (0, 1)])
    means = steady_steps(pairs).groupby(["gait", "transition"]).duty_factor.mean()
    spans = {gait: (float(means[gait].min()), float(means[gait].max()))
             for gait in (Gait.WALK, Gait.RUN)}
    inside = all(_within(value, QUANTITIES[f"duty_{gait}"].paper, DUTY_TOLERANCE)
                 for gait in spans for value in spans[gait])
    mixed = {gait: float(every[every.gait == gait].duty_factor.mean()) for gait in spans}
    return claim_row("duty factor near 0.7 walking and 0.4 running", "0.7 / 0.4",
                " / ".join(f"{low:.2f}–{high:.2f}" for low, high in spans.values()),
                f"±{DUTY_TOLERANCE:g} (half a unit of the paper's one decimal), for every "
                "transition", inside,
                "'Walking has a duty factor around 0.7 and running has a duty factor around "
                "0.4, in accordance with the experiment': mean over each transition's steady steps of the gait (lead and hold), "
                "lowest–highest of the six transitions",
                f"measured: the steady gaits have these duty factors; averaging in the "
                f"transition steps, which are no steady gait, would give "
                f"{mixed[Gait.WALK]:.2f} / {mixed[Gait.RUN]:.2f}")


def _phase_row(row, paper: tuple[float, float], bands: list[tuple[float, float]],
               over: str = "the analysis choices") -> dict:
    """A phase-change claim judged by the band of our value over the analysis choices the paper
    leaves open (appendix C fixes the origin at the highest frequency peak), angles compared
    modulo 360°: differs when a paper value lies outside its band, whatever the band's width
    (every choice then disagrees: a width rule hid that); agrees when each lies inside a band
    at most ``PHASE_BAND_LIMIT_DEG`` wide; not comparable when one lies inside only because a
    band is wider (the choices, not the transition, decide) or a choice found no transition."""
    widths = [high - low for low, high in bands]
    gaps = [min(_angular_gap(value, low, high, turn) for turn in (-360.0, 0.0, 360.0))
            for value, (low, high) in zip(paper, bands)]
    found = bool(np.all(np.isfinite(widths)))
    outside = found and any(gap > 0 for gap in gaps)
    comparable = found and (outside or max(widths) <= PHASE_BAND_LIMIT_DEG)
    shown = [f"{central:+.1f}° {_band_text(low, high)}"
             for central, (low, high) in zip((row.phase_walk_to_run, row.phase_run_to_walk),
                                             bands)]
    if not comparable:
        cause = (f"the band is {max(widths):.0f}° wide: the paper's values lie inside it only "
                 "because the value is fixed by analysis choices the paper does not state"
                 if found else "for some analysis choice the phase analysis finds no transition")
    else:
        cause = ("measured: the paper's values lie " + ", ".join(
            f"{gap:.0f}° outside our band" if gap > 0 else "inside" for gap in gaps)
            + f" (W→R, R→W); the band holds the values over {over}"
            + (f", {max(widths):.0f}° wide at most" if outside else ""))
    return claim_row(f"phase change, {row.strategy} (W→R, R→W)",
                f"{paper[0]:.1f}°, {paper[1]:.1f}°", ", ".join(shown),
                f"band over {over} (inside one at most {PHASE_BAND_LIMIT_DEG:g}° wide agrees; "
                "outside any band differs)",
                not outside if comparable else None,
                "appendix C: 'Taking this point [the highest peak in the frequency signal] as "
                "the origin of time, we calculate the initial phase of walking and the initial "
                "phase of running, by means of fitting a first order polynomial to the phase "
                "signal of each gait. … The change of phase is calculated as the difference of "
                "these initial phases normalized to the interval (−π, π]'; central choice [band "
                "over 2–4 "
                "steady steps kept and a fit guard of 0.5–1.5 steps, which the paper does not "
                "state]", cause)


def _band_text(low: float, high: float) -> str:
    """``[+38, +81]`` (each end in (−180°, 180°]), or what stands for a band a choice of the
    analysis left without a value."""
    if not (np.isfinite(low) and np.isfinite(high)):
        return "[no band: for some analysis choice no transition is found]"
    return f"[{wrap_degrees(low):+.0f}, {wrap_degrees(high):+.0f}]"


def _angular_gap(value: float, low: float, high: float, turn: float) -> float:
    """How far [deg] ``value + turn`` lies outside [low, high] (0 inside)."""
    shifted = value + turn
    return max(low - shifted, shifted - high, 0.0)


LOW_ENERGY_DELTA = 0.75
"""The Δα [deg] whose energies with robust walking are the paper's "low energy levels": the
largest of the paper's Δα below 1° ("considering an interval length lower than 1°, robust walking
exists only at low locomotion energies")."""


def _energies(mask: xr.DataArray) -> list[float]:
    """The energies [J] at which a region (``fraction_…`` on energy) is not empty."""
    return [float(E) for E in mask.energy.values[mask.values > 0]]


def _energy_list(energies: list[float]) -> str:
    """``830, 840 J`` or ``none``."""
    return ", ".join(f"{E:g}" for E in energies) + " J" if energies else "none"


def _robustness_statements(regions, params) -> list[dict]:
    """§3 on the robust areas and speeds of Fig. VxVblStbl a and d, each measured as worded."""
    if regions is None or any(f"fraction_robust_{gait}" not in regions for gait in Gait):
        return []
    return [_grounded_robustness_row(regions), _walking_at_low_energies_row(regions),
            *([_walking_froude_by_delta_row(regions, params)] if params else [])]


def _grounded_robustness_row(regions) -> dict:
    """'the grounded running gait is less robust than walking and running': at every energy and
    Δα its robust area is below both others' (or it has none)."""
    area = {gait: 100 * regions[f"fraction_robust_{gait}"] for gait in Gait}
    others = np.minimum(area[Gait.WALK], area[Gait.RUN])
    grounded = area[Gait.GROUNDED_RUN]
    less = (grounded < others) | (grounded == 0)
    excess = (grounded - others).where(grounded > 0)
    if not np.isfinite(excess.max()):
        return claim_row("grounded running is less robust than walking and running",
                    "less robust than both", "no robust grounded running",
                    "every energy and Δα of Fig. VxVblStbl a", True,
                    "'Results show that the grounded running gait is less robust that walking "
                    "and running': robust area of grounded running below those of walking and "
                    "of running (or none), at each energy and Δα")
    worst = excess.where(excess == excess.max(), drop=True)
    E, delta = float(worst.energy[0]), float(worst.delta_alpha[0])
    at = {gait: float(area[gait].sel(energy=E, delta_alpha=delta)) for gait in Gait}
    case = (f"{E:g} J, Δα = {delta:g}°: grounded running {at[Gait.GROUNDED_RUN]:.1f} %, walking "
            f"{at[Gait.WALK]:.1f} %, running {at[Gait.RUN]:.1f} % of S")
    return claim_row("grounded running is less robust than walking and running",
                "less robust than both", f"less at {int(less.sum())} of {less.size} (E, Δα); "
                f"most robust against the others at {case}",
                "every energy and Δα of Fig. VxVblStbl a", bool(less.all()),
                "'Results show that the grounded running gait is less robust that walking and "
                "running': robust area of grounded running below those of walking and of "
                "running (or none), at each energy and Δα",
                f"measured: at {case}")


def _walking_at_low_energies_row(regions) -> dict:
    """'For an interval length bigger than 1° walking is not possible in all the low energy
    levels': each Δα > 1° lacks robust walking at one of the energies with robust walking at
    Δα < 1° at least."""
    low = _energies(regions.fraction_robust_walk.sel(delta_alpha=LOW_ENERGY_DELTA))
    bigger = [float(d) for d in regions.delta_alpha.values if d > 1.0]
    missing = {d: sorted(set(low) - set(_energies(regions.fraction_robust_walk.sel(
        delta_alpha=d)))) for d in bigger}
    shown = "; ".join(f"Δα = {d:g}°: " + (f"none at {_energy_list(gone)}" if gone else
                                         "at every one") for d, gone in missing.items())
    full = [d for d, gone in missing.items() if not gone]
    return claim_row("for Δα > 1° robust walking is missing at some low energy",
                "not at all low energies", shown or "no Δα > 1°",
                f"every Δα > 1°, against the energies with robust walking at Δα = "
                f"{LOW_ENERGY_DELTA:g}° ({_energy_list(low)})",
                bool(bigger) and not full,
                "'For an interval length bigger than 1° walking walking is not possible in all "
                "the low energy levels': for each Δα > 1° of Fig. VxVblStbl a, the low energy "
                "levels where robust walking exists at Δα < 1° (the sentence before: 'In "
                "addition considering an interval length lower than 1°, robust walking exists "
                "only at low locomotion energies, while running increases robustness for higher "
                "energies') without robust walking",
                "measured: robust walking exists at every low energy for Δα = "
                + ", ".join(f"{d:g}°" for d in full))


def _walking_froude_by_delta_row(regions, params) -> dict:
    """'The bigger the Δα, the lower the walking Froude number' (Fig. VxVblStbl d): the top
    Froude number of robust walking strictly lower at each next Δα, or walking gone. Never
    higher, by construction (a larger Δα's robust set lies inside the smaller's): only a
    strict drop can fail."""
    top = robust_froude_range(regions, params).froude_max_walk
    pairs = same = 0
    ties = []
    for E in top.energy.values:
        values = top.sel(energy=E).values
        for k in range(values.size - 1):
            if np.isfinite(values[k]):
                pairs += 1
                if np.isfinite(values[k + 1]) and values[k + 1] >= values[k]:
                    same += 1
                    ties.append(f"{E:g} J, Δα {top.delta_alpha.values[k]:g}° → "
                                f"{top.delta_alpha.values[k + 1]:g}°")
    return claim_row("the bigger Δα, the lower the top Froude number of robust walking",
                "lower at each larger Δα",
                f"lower (or walking gone) at {pairs - same} of {pairs} steps of Δα",
                "strict: a top speed that stays is not lower", same == 0,
                "'Results show that the length of the interval affects the maximum Froude "
                "number in the walking gait. The bigger the Δα, the lower the walking Froude "
                "number': the largest Froude number over robust walking (Fig. VxVblStbl d) at "
                "each energy, from each Δα to the next (it cannot rise: the robust set of a "
                "larger Δα lies inside the smaller's)",
                "measured: the top speed stays at " + "; ".join(ties[:4])
                + (f" and {len(ties) - 4} more" if len(ties) > 4 else ""))


def _symmetric_walking_statements(gaits, params) -> list[dict]:
    """§3.1 on symmetric robust walking as energy grows (Fig. VxVblStbl e–g)."""
    if not gaits or params is None:
        return []
    walking = {E: rows for E, rows in robust_walking(gaits).items() if len(rows)}
    r_apex = apex(min(gaits), params)[0]
    distance = pd.Series({E: float(np.min(np.abs(rows.r - r_apex))) for E, rows in
                          walking.items()})
    top = pd.Series({E: float(rows.froude.max()) for E, rows in walking.items()})
    step = _scan_step(gaits)  # distances within one scan step tie
    away = bool(np.all(np.diff(distance) >= -step) and distance.iloc[-1] > distance.iloc[0])
    slower = bool(np.all(np.diff(top) <= 0) and top.iloc[-1] < top.iloc[0])
    shown = (f"nearest the apex {', '.join(f'{1000 * d:.0f}' for d in distance)} mm; top Froude "
             f"{', '.join(f'{f:.3f}' for f in top)} at {_energy_list(list(distance.index))}")
    above = {E: table[(table.robust == True) & (table.gait != Gait.RUN)]  # noqa: E712
             for E, table in sorted(gaits.items()) if E > PAPER.transition_energy}
    left = {E: rows for E, rows in above.items() if len(rows)}
    remaining = "; ".join(f"{E:g} J: " + ", ".join(
        f"{n} robust symmetric {Gait(g).noun}" for g, n in rows.gait.value_counts().items())
        for E, rows in left.items())
    return [
        claim_row("symmetric robust walking moves away from the apex as energy grows, i.e. it "
             "becomes slower", "away and slower", shown,
             "the direction at every energy (the distance never shrinks, the top speed never "
             "grows)", away and slower,
             "'The figure shows that symmetric robust walking moves away from the apex of the "
             "hemisphere as energy increases, i.e. it becomes slower': the least distance in r "
             "of robust symmetric walking from the apex, and its largest Froude number, at each "
             "energy with robust symmetric walking",
             _away_cause(distance, top, away, slower, step)),
        claim_row("above 840 J the only robust gait remaining is symmetric running",
             "symmetric running only", remaining or f"running only above "
             f"{PAPER.transition_energy:g} J", "none other at any energy above 840 J",
             not left and bool(above),
             "'For higher energies the gait transition is imminent, since the only robust gait "
             "remaining is symmetric running': robust symmetric gaits other than running at the "
             f"energies above {PAPER.transition_energy:g} J (Δα = 1°)",
             f"measured: {remaining}"),
    ]


def _away_cause(distance: pd.Series, top: pd.Series, away: bool, slower: bool,
                step: float) -> str:
    """What of 'moves away from the apex … i.e. it becomes slower' fails, measured; distances
    within one scan step ``step`` [m] are the same."""
    parts = []
    if not away:
        nearer = [E for E, change in zip(distance.index[1:], np.diff(distance))
                  if change < -step]
        parts.append(f"it comes nearer the apex at {_energy_list(nearer)}" if nearer else
                     "it stays at the apex")
    if not slower:
        rises = [E for E, change in zip(top.index[1:], np.diff(top)) if change > 0]
        parts.append(f"its top Froude number grows at {_energy_list(rises)} "
                     f"({top.iloc[0]:.3f} at {top.index[0]:g} J, {top.iloc[-1]:.3f} at "
                     f"{top.index[-1]:g} J)")
    return "measured: " + "; ".join(parts) if parts else ""


def _mechanism_statements(maps, regions) -> list[dict]:
    """§3.2: the energies of each transition mechanism, and §4: mechanism 1 not reversible."""
    if regions is None or "fraction_mechanism1_entry" not in regions:
        return []
    at = regions.sel(delta_alpha=PAPER.transition_delta)
    found = {name: _energies(at[f"fraction_{name}"]) for name in
             ("mechanism1_entry", "mechanism2_run_to_walk", "mechanism2_walk_to_run")}
    between = [E for E in at.energy.values if 830.0 <= E <= 840.0]
    exact = "exact: the energies of the paper's grid (every 10 J) between 830 and 840 J"
    said = ("'This mechanism can be used in robust walking between 830 J and 840 J (see Figure "
            "TrnstionRegion a)'", "'This mechanism is applicable for robust running between 830 "
            "J and 840 J while in robust walking is only applicable around 840 J'")
    around = found["mechanism2_walk_to_run"]
    rows = [claim_row("mechanism 1 (robust walking → non-robust walking → robust running) at 830–840 J",
                 "830–840 J", _energy_list(found["mechanism1_entry"]), exact,
                 found["mechanism1_entry"] == between,
                 f"{said[0]}: energies with robust walking that steps admissibly into the "
                 "non-robust walking states that step admissibly into robust running (Δα = 1°)",
                 f"measured: mechanism 1 exists at {_energy_list(found['mechanism1_entry'])}"),
            claim_row("mechanism 2 from robust running at 830–840 J", "830–840 J",
                 _energy_list(found["mechanism2_run_to_walk"]), exact,
                 found["mechanism2_run_to_walk"] == between,
                 f"{said[1]}: energies with robust running that steps admissibly into robust "
                 "walking (Δα = 1°)",
                 f"measured: at {_energy_list(found['mechanism2_run_to_walk'])}"),
            claim_row("mechanism 2 from robust walking only around 840 J", "around 840 J",
                 _energy_list(around), f"±{ENERGY_TOLERANCE:g} J (one step of the energy grid)",
                 bool(around) and all(_within(E, 840.0, ENERGY_TOLERANCE) for E in around),
                 f"{said[1]}: energies with robust walking that steps admissibly into robust "
                 "running (Δα = 1°)", f"measured: at {_energy_list(around)}")]
    if maps is not None:
        rows.append(_irreversible_row(maps, regions, found["mechanism1_entry"]))
    return rows


def _irreversible_row(maps, regions, energies: list[float]) -> dict:
    """§4 'The latter mechanism is not reversible, meaning that the system cannot go from
    running back to this region in a single step': no running step of robust running lands in
    mechanism 1's non-robust walking region, at the energies where mechanism 1 exists."""
    counts = {}
    for E in energies:
        steps = steps_into(maps, regions, E, PAPER.transition_delta, Gait.RUN, "robust_run",
                           "mechanism1_bridge")
        counts[E] = {name: int(mask.sum()) for name, mask in steps.items()}
    shown = "; ".join(f"{E:g} J: {c['any_angle']} of {c['source']} robust running states "
                      f"({c['admissible']} with an admissible interval)"
                      for E, c in counts.items()) or "mechanism 1 not found"
    back = [E for E, c in counts.items() if c["admissible"]]
    return claim_row("mechanism 1 is not reversible: robust running cannot step back into its "
                "non-robust walking region", "cannot, in a single step", shown,
                "none with an admissible interval (a viable step, as the paper's transitions "
                "are; single angles shown)", bool(counts) and not back,
                "'The latter mechanism is not reversible, meaning that the system cannot go from "
                "running back to this region in a single step': robust running states with an "
                "admissible interval of running steps into the non-robust walking states of "
                "mechanism 1, at the energies where it exists (Δα = 1°)",
                (f"measured: robust running steps back at {_energy_list(back)}"
                 + (f" (none at {_energy_list(sorted(set(counts) - set(back)))})"
                    if set(counts) - set(back) else "")) if counts else
                "not measured: no energy has mechanism 1")


HUMAN_FROUDE = 0.5
"""The Froude number of human gait transitions the paper compares with (Ivanenko 2011)."""
SIXTY_PERCENT_TOLERANCE = 5.0
"""'about 60 %' [percentage points]: half a unit of its one significant digit."""
THIRD_RANGE = (7 / 24, 5 / 12)
"""'around one third': nearer to 1/3 than to the neighbouring simple fractions 1/4 and 1/2."""
IVANENKO_HIP_CM = 7.0
"""The running hip excursion (amplitude) of Ivanenko 2011 [cm], as the paper quotes it."""


def _transition_statements(transitions: TransitionStudy | None) -> list[dict]:
    """§3.3, §4 and appendices B and C on the planned transitions, each measured as worded."""
    if transitions is None:
        return []
    pairs = transitions.pairs
    rows = [*_human_froude_rows(pairs), *_hip_statement_rows(pairs), _grf_statement_row(pairs),
            _example_paths_row(pairs[PaperStrategy.CONSTANT_HIP]), *_angle_statement_rows(pairs)]
    if transitions.table is not None:
        rows += _phase_statement_rows(transitions.table)
    return rows


def _human_froude_rows(pairs) -> list[dict]:
    """§3.3 'about 60 % smaller than … 0.5' and §4 'around one third of … (0.5)'."""
    shares = {strategy: 100 * (1 - float(pairs[strategy][0].start.froude) / HUMAN_FROUDE)
              for strategy in (PaperStrategy.CONSTANT_HIP, PaperStrategy.CONSTANT_FROUDE)}
    highest = max(float(gait.froude) for pair in pairs.values() for result in pair
                  for gait in (result.start, result.target))
    third = highest / HUMAN_FROUDE
    return [
        claim_row("transitions at constant hip and constant Froude: Froude number about 60 % below "
             "the human 0.5", "≈ 60 % smaller", ", ".join(
                 f"{share:.0f} % ({strategy})" for strategy, share in shares.items()),
             f"±{SIXTY_PERCENT_TOLERANCE:g} points (half a unit of its one digit)",
             all(_within(share, 60.0, SIXTY_PERCENT_TOLERANCE) for share in shares.values()),
             "'In both situations we obtain a Froude number that is about 60% smaller than the "
             "one found in human gait transitions, which is around of 0.5': 1 − F/0.5 of the "
             "walk → run transitions' start gaits (the Froude number they keep or start from)",
             "measured: the start gaits' Froude numbers are "
             + ", ".join(f"{float(pairs[s][0].start.froude):.3f}" for s in shares)),
        claim_row("the highest Froude number of the strategies is about one third of the human 0.5",
             "≈ 1/3", f"{third:.2f} (Froude {highest:.3f})",
             f"nearer 1/3 than 1/4 or 1/2: {THIRD_RANGE[0]:.2f}–{THIRD_RANGE[1]:.2f}",
             THIRD_RANGE[0] < third < THIRD_RANGE[1],
             "'The highest Froude number achieved using the previous strategies is around one "
             "third of the one observed in humans (0.5)': the largest Froude number of the "
             "start and target gaits of all six transitions over 0.5",
             f"measured: {third:.2f}"),
    ]


def _hip_statement_rows(pairs) -> list[dict]:
    """§4 the running hip excursion against Ivanenko's 7 cm, and its direction at constant
    Froude."""
    fit = pairs[PaperStrategy.FITTING_EXPERIMENT][0]
    running = 100 * float(fit.target.hip_amplitude)
    similar = abs(8.3 - IVANENKO_HIP_CM)  # what the paper itself calls similar
    froude = pairs[PaperStrategy.CONSTANT_FROUDE][0]
    start, target = (100 * float(g.hip_amplitude) for g in (froude.start, froude.target))
    return [
        claim_row("the running hip excursion fitting the experiment is similar to Ivanenko's 7 cm",
             "8.3 cm, similar to ≈ 7 cm", f"{running:.1f} cm",
             f"±{similar:.1f} cm (the paper calls its 8.3 cm similar to 7 cm)",
             _within(running, IVANENKO_HIP_CM, similar),
             "'The hip excursion has an amplitude of 5.2 cm in walking and 8.3 cm which also "
             "similar to the one reported in [Ivanenko2011] which is around 7 cm': amplitude of "
             "the target running gait of the fitting strategy's walk → run transition",
             f"measured: {running:.1f} cm"),
        claim_row("at constant Froude the hip excursion decreases from walking to running",
             "decreases", f"{start:.1f} → {target:.1f} cm", "the direction", target < start,
             "'When the transition keeps the Froude number constant the hip excursion decreases "
             "from 5.7 cm in walking to 3.7 cm in running': start and target gaits of the "
             "walk → run transition at constant Froude", f"measured: {start:.1f} → {target:.1f} "
             "cm"),
    ]


def _grf_statement_row(pairs) -> dict:
    """§3.3 'A reduction of the peak in more than one step appears only on the case where we
    matched the hip excursion of the experimental data'."""
    falls = {strategy: grf_progression(pair[1], 2) for strategy, pair in pairs.items()}
    fitting = PaperStrategy.FITTING_EXPERIMENT
    only = falls[fitting][0] and not any(ok for s, (ok, _) in falls.items() if s != fitting)
    shown = "; ".join(f"{strategy}: {'falls' if ok else 'does not fall'} at each of the last "
                      f"two ({' → '.join(f'{v:.2f}' for v in peaks)} m g)"
                      for strategy, (ok, peaks) in falls.items())
    return claim_row("the running GRF peak falls over more than one step only when fitting the "
                "experiment", "fitting strategy only", shown,
                "exact: falls at each of the last two running contacts for that strategy alone",
                only,
                "'A reduction of the peak in more than one step appears only on the case where "
                "we matched the hip excursion of the experimental data': the first GRF peak of "
                "the running contacts of each run → walk transition, from its last steady step "
                "on", "measured: the peak falls at each of the last two contacts for "
                + (", ".join(str(s) for s, (ok, _) in falls.items() if ok) or "no strategy"))


def _example_paths_row(pair) -> dict:
    """§3.3 the numbered examples of Fig. TrnstionRegion a: walk → run by mechanism 1 in four
    steps (1 → 2* → 3* → 4–5), run → walk by mechanism 2 in four (5 → 6* → 7* → 8–9), both
    keeping the hip excursion."""
    ours = [(result.mechanism, len(result.transition)) for result in pair]
    paper = [(1, 4), (2, 4)]
    return claim_row("the example transitions at constant hip excursion: walk → run by mechanism 1 "
                "in 4 steps, run → walk by mechanism 2 in 4", "W→R mechanism 1, 4 steps; R→W "
                "mechanism 2, 4 steps",
                "; ".join(f"{d} mechanism {m}, {n} steps" for d, (m, n) in zip(("W→R", "R→W"),
                                                                              ours)),
                "exact: the mechanism and the number of steps", ours == paper,
                "'For the first transition, the system starts at symmetric robust walking (1), "
                "in the first step it moves to the non-robust transition region (2*) and "
                "executes the transition to robust running (3*). With two further steps the "
                "system is able to reach symmetric robust running (4-5). The transition in the "
                "other direction starts at symmetric robust running (5). Then the system moves "
                "to the robust transition region (6*) from which, in a single step, it changes "
                "to robust walking (7*). With two more steps the system reaches symmetric "
                "robust walking (8-9). In both transitions, the hip excursion was kept as "
                "constant as possible.': our constant-hip transitions (planned with the fewest "
                "steps), their mechanism and steps from the symmetric start to the symmetric "
                "target gait",
                "measured: " + "; ".join(
                    f"{d} by mechanism {m} in {n} steps where the paper's example takes "
                    f"mechanism {pm} in {pn}" for d, (m, n), (pm, pn)
                    in zip(("W→R", "R→W"), ours, paper) if (m, n) != (pm, pn)))


def _angle_statement_rows(pairs) -> list[dict]:
    """Appendix B: the ~5° steady-state difference (needs the experiment) and 'selecting only
    the even or the odd steps … the change of the angles of attack is going to look less
    drastic' (measured on the model's run → walk sequences)."""
    largest = {}
    for strategy, pair in pairs.items():
        sequence = np.array([float(pair[1].start.alpha), *pair[1].transition["alpha"],
                             float(pair[1].target.alpha)])
        every = float(np.max(np.abs(np.diff(sequence))))
        halves = max(float(np.max(np.abs(np.diff(sequence[k::2])), initial=0.0))
                     for k in (0, 1))
        largest[strategy] = (every, halves)
    calmer = all(halves < every for every, halves in largest.values())
    return [
        claim_row("the steady angles of attack differ from the experiment's by about 5°, and the "
             "run → walk angles change more drastically than the experiment's",
             "≈ 5°; more drastic", "the experiment's angles are not available", "—", None,
             "'The difference of the angle of attack between the steady state gait (e.g. "
             "walking or running) from the experiment and the model is around five degrees. … "
             "Fig. angleR2W shows a more drastic change of the angles of attack compare with the "
             "experiment result, however the data of the experiment is from one leg which allow "
             "the identification of the angle of attack every two steps.'",
             "the leg angles of Ivanenko 2011 (Fig. 2) are not published as numbers, and the "
             "shipped recording is simulated (`slipgait.samples`)"),
        claim_row("every other step, the model's run → walk angles change less drastically",
             "less drastic", "; ".join(f"{strategy}: largest change {every:.1f}° every step, "
                                       f"{halves:.1f}° every other" for strategy, (every, halves)
                                       in largest.items()),
             "the largest change between the angles kept, for every strategy", calmer,
             "'This can be emulated with the model selecting only the even or the odd steps. In "
             "any of these cases, the change of the angles of attack is going to look less "
             "drastic and qualitatively more similar to the ones from the experiment.': the "
             "largest change of the angle of attack [deg] along each run → walk sequence (start "
             "gait, transition steps, target gait), and along its even or odd steps alone",
             "measured: keeping every other step does not calm every sequence"),
    ]


def _band_sign(low: float, high: float) -> float:
    """+1 or −1 when every angle of [low, high] [deg] has that sign in (−180°, 180°]; 0 when
    the band holds 0° or 180°; nan without a band."""
    if not (np.isfinite(low) and np.isfinite(high)):
        return float("nan")
    if np.ceil(low / 180.0) * 180.0 <= high:
        return 0.0
    return float(np.sign(wrap_degrees(0.5 * (low + high))))


def _phase_statement_rows(table: pd.DataFrame) -> list[dict]:
    """Appendix C on the directions and sizes of the phase changes against the experiment's
    (W→R −35.0°, R→W +86.8°), over the band of analysis choices."""
    experiment = EXPERIMENT_PHASE_DEG
    signs = {row.strategy: _band_sign(row.phase_run_to_walk_low, row.phase_run_to_walk_high)
             for row in table.itertuples()}
    wanted = np.sign(experiment[Gait.RUN])
    opposite = [s for s, sign in signs.items() if sign == -wanted]
    undecided = [s for s, sign in signs.items() if not sign == sign or sign == 0]
    direction = ("all" if not opposite and not undecided else None if not opposite else False)
    shown = "; ".join(f"{row.strategy} {row.phase_run_to_walk:+.1f}° "
                      f"{_band_text(row.phase_run_to_walk_low, row.phase_run_to_walk_high)}"
                      for row in table.itertuples())
    froude = table[table.strategy == str(PaperStrategy.CONSTANT_FROUDE)].iloc[0]
    low, high = froude.phase_walk_to_run_low, froude.phase_walk_to_run_high
    close = 36.3 - abs(experiment[Gait.WALK])  # what the paper itself calls very close
    sizes = [abs(wrap_degrees(x)) for x in np.linspace(low, high, 181)] if np.isfinite(low) \
        else []
    near = bool(sizes) and min(abs(x - abs(experiment[Gait.WALK])) for x in sizes) <= close
    reversed_ = _band_sign(low, high) == -np.sign(experiment[Gait.WALK])
    inside = [row.strategy for row in table.itertuples()
              if _in_band(experiment[Gait.WALK], row.phase_walk_to_run_low,
                          row.phase_walk_to_run_high)
              and _in_band(experiment[Gait.RUN], row.phase_run_to_walk_low,
                           row.phase_run_to_walk_high)]
    band = "over the band of analysis choices (a band holding 0° or 180° decides no direction)"
    return [
        claim_row("every strategy matches the experiment's direction of the run → walk phase change",
             "all match (+86.8°)", shown, band,
             direction == "all" if direction is not None else None,
             "'All the simulated examples are able to match the direction of the change of "
             "phase in the running to walking transition.': sign of each run → walk phase change "
             "against the experiment's",
             f"measured: {', '.join(opposite)} opposite" if opposite else
             f"the analysis choices decide the direction for {', '.join(undecided)}"),
        claim_row("walk → run at constant Froude: size very close to the experiment's, direction "
             "opposite", "|36.3°| ≈ |−35.0°|, opposite",
             f"{froude.phase_walk_to_run:+.1f}° {_band_text(low, high)}",
             f"size within {close:.1f}° of 35.0° (the paper's own distance) somewhere in the "
             f"band; direction {band}", near and reversed_,
             "'The absolute value of the phase change for the transition from walking to "
             "running at constant Froude number is very close to the experimental value, "
             "however the direction of the change is opposite.'",
             f"measured: the size is {min(sizes, default=float('nan')):.0f}–"
             f"{max(sizes, default=float('nan')):.0f}° over the choices; the direction is "
             f"{'opposite' if reversed_ else 'not opposite throughout'}"),
        claim_row("no transition's phase change is in full accordance with the experiment", "none",
             ", ".join(inside) if inside else "none", "both directions inside our band",
             not inside,
             "'However, none of the transitions shows a phase change in full accordance with "
             "the experimental data.': the experiment's W→R and R→W values both inside a "
             "strategy's bands", f"measured: {', '.join(inside)} hold both"),
    ]


def _in_band(value: float, low: float, high: float) -> bool:
    """Whether ``value`` [deg] lies in [low, high] modulo 360°."""
    return any(_angular_gap(value, low, high, turn) == 0 for turn in (-360.0, 0.0, 360.0))


def _hopping_statement(hop) -> list[dict]:
    """§3.4 'from single stance phase to double stance phase then to single stance phase and
    finally to flight phase': the phases of one hopping cycle from S."""
    if hop is None:
        return []
    traj = hop.trajectory
    one = traj.phase[traj.step < 2]
    changes = np.concatenate([[True], one[1:] != one[:-1]])
    order = [Phase(code).name.lower().replace("_", " ") for code in one[changes]]
    paper = ["single stance", "double stance", "single stance", "flight"]
    return [claim_row("the hopping cycle's phases: single → double → single stance → flight",
                 " → ".join(paper), " → ".join(order), "exact order (then back to single "
                 "stance)", order[:4] == paper and order[4:] in ([], ["single stance"]),
                 "'By looking at the vertical ground reaction forces in the figure, we see the "
                 "different phases that compose this gait; from single stance phase to double "
                 "stance phase then to single stance phase and finally to flight phase.': the "
                 "contact phases of one W_α R_β cycle from S", f"measured: {' → '.join(order)}")]


RESOLUTION_SENSITIVE = "resolution-sensitive"
"""The verdict of a claim whose verdict on the finer grid is another."""


def with_finer_grid(table: pd.DataFrame, finer: pd.DataFrame | None, factor: float
                    ) -> pd.DataFrame:
    """The claims table ``table`` with the column "finer grid": each claim evaluated again on
    a grid ``factor`` times finer in every axis (``finer``, ``evaluate_claims`` of that grid's
    study; None when it was not computed). A claim whose verdict there is another becomes
    ``RESOLUTION_SENSITIVE``, its cause giving both verdicts and values: an answer holds only
    as far as the grid supports it."""
    table = table.copy()
    if finer is None:
        table["finer grid"] = "not evaluated"
        return table
    there = finer.drop_duplicates("claim").set_index("claim")
    holds, verdicts, causes = [], [], []
    for row in table.itertuples(index=False):
        if row.claim not in there.index:
            holds.append(f"not evaluated: no value on the {factor:g}× finer grid")
            verdicts.append(row.verdict)
            causes.append(row.cause)
            continue
        other = there.loc[row.claim]
        same = other.verdict == row.verdict
        holds.append(f"{'yes' if same else 'no'}: {other.ours} ({other.verdict})")
        verdicts.append(row.verdict if same else RESOLUTION_SENSITIVE)
        causes.append(row.cause if same else (
            f"{RESOLUTION_SENSITIVE}: {row.verdict} on the grid ({row.ours}), {other.verdict} "
            f"on the {factor:g}× finer grid ({other.ours})"))
    return table.assign(verdict=verdicts, cause=causes, **{"finer grid": holds})


def evaluate_claims(results: StudyResults) -> pd.DataFrame:
    """Claims table from a study's results (the claims of stages that gave nothing are left
    out)."""
    values = measure_quantities(results)
    regions = results.regions
    params = (SLIPParams.from_attrs(regions.attrs)
              if regions is not None and "param_k" in regions.attrs else None)
    rows = (_region_claims(regions, results.refinement, values)
            + _robustness_statements(regions, params)
            + _gait_claims(results.gaits, values)
            + _milestone_claims(results.gaits, regions)
            + _symmetric_walking_statements(results.gaits, params)
            + _mechanism_statements(results.maps, regions)
            + _transition_claims(results.transitions, values)
            + _transition_statements(results.transitions)
            + _hopping_statement(results.hopping))
    hop = results.hopping
    found = "not found" if hop is None else (
        f"found: α = {hop.alpha:.1f}° in [{hop.alpha_interval[0]:.1f}, "
        f"{hop.alpha_interval[1]:.1f}], β = {hop.beta:.1f}° in [{hop.beta_interval[0]:.1f}, "
        f"{hop.beta_interval[1]:.1f}]")
    rows.append(claim_row("a robust hopping gait exists at 840 J", "exists", found, "existence",
                     hop is not None,
                     "'By selecting alternatively the right angles of attack, the system can "
                     "sequentially walk and run, producing the hopping gait' (at 840 J): a "
                     "closed W_α R_β cycle, both angles' admissible intervals inside the angle "
                     "axis, every phase ≥ 20 ms",
                     "resolution or validity: see the hopping stage's line"))
    return pd.DataFrame(rows)
