"""The paper's claims beside our computed values, each with a verdict and one line of why.

Reads a ``study.StudyResults`` (what the ``report`` pipeline's stages computed) by attribute;
computes only comparisons.

Adding a claim: write a function ``_..._claims(<the StudyResults fields it reads>, values)``
returning rows built by ``_row`` — the claim in words, the paper's value, ours, the tolerance
with its reason, the verdict, and ``why`` quoting the paper's sentence (the report test checks
every row quotes one) — and call it in ``evaluate_claims``. A claim with a number the
calibration may fit also gets a ``QUANTITIES`` entry, measured in ``measure_quantities``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from .analysis.phase import wrap_degrees
from .codes import Gait
from .comparison import FEWEST, PHASE_BAND_LIMIT_DEG, PaperStrategy
from .gaits import transition_energy
from .params import SLIPParams
from .section import apex, r_range
from .study import StudyResults, TransitionStudy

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
    "verdict": ("text", "agrees, differs or not comparable"),
    "why": ("text", "the paper's sentence, quoted, and how we measure it"),
    "cause": ("text", "the measured cause of a difference, or why it is not comparable"),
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


def _row(claim, paper, ours, tolerance, agrees, why, cause=UNMEASURED):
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
    rows = [_row("grounded running covers less than 15 % of S for Δα > 0.5°", "< 15 %",
                 f"≤ {grounded:.1f} %", "bound: ours below 15 %", grounded < 15,
                 "'For a Δα bigger than 0.5°, the grounded running gait covers less than 15% of "
                 "the initial conditions in the section S': largest robust grounded running "
                 "area over all energies and Δα > 0.5°")]
    if "fraction_coverage_all" in regions:
        rows += _grounded_coverage_claims(regions)
    if refinement is not None:
        grid, finest = refinement.iloc[0], refinement.iloc[-1]
        largest = values["largest_interval"]
        rows.append(_row(
            "largest admissible angle interval", "23°", f"{largest:.1f}°",
            f"±{INTERVAL_TOLERANCE:g}° (a whole degree read off the figure)",
            _agrees(values, "largest_interval"),
            f"'the biggest interval size found with the system is 23°': longest run of one "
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
    rows = [_row("for Δα > 0.5° grounded running covers no states beyond walking and running",
                 "no other states", f"{largest:.1f} points of S more ({E:g} J, Δα = {delta:g}°)",
                 f"≤ {COVERAGE_TOLERANCE:g} point of S (one curve in Fig. VxVblStbl c)",
                 largest <= COVERAGE_TOLERANCE,
                 "'for a Δα bigger than 0.5° grounded running does not cover different initial "
                 "conditions from walking and running': coverage of S by robust gaits and "
                 "viable transitions with all gaits minus without grounded running, largest over "
                 "the energies and Δα > 0.5°",
                 f"measured: at {E:g} J and Δα = {delta:g}° grounded running and the transitions "
                 f"to it cover {largest:.1f} % of S that walking and running do not; the paper's "
                 "reason to leave grounded running out of the transition study does not hold "
                 "here")]
    above = 100 * regions.fraction_transition_to_grounded_run.where(regions.delta_alpha > 0.75)
    bound = float(above.max())
    rows.append(_row("for Δα > 0.75° the viable transition to robust grounded running covers "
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
    rows = [_row("robust running shares all speeds of robust walking (transition energy, "
                 "Froude number as in Fig. VxVblStbl d)", "≈ 840 J", f"{froude:g} J",
                 energy_tolerance, _agrees(values, "transition_energy"),
                 f"{said}, read where the paper reads it, in Fig. VxVblStbl d (Froude number): "
                 "first energy where the Froude range of symmetric robust walking lies inside "
                 "that of running"),
            _row("the same sentence read in forward speed v_x", "≈ 840 J", f"{vx:g} J",
                 energy_tolerance, _within(vx, 840.0, ENERGY_TOLERANCE),
                 f"{said}, 'velocities' read as v_x on S: first energy where the fastest "
                 "symmetric robust running is as fast in v_x as the fastest walking (the "
                 "figure the paper reads it from plots the Froude number, the row above)",
                 f"measured: v_x and Froude rank the gaits differently (running has the "
                 f"smaller leg length on S), so in v_x running catches up at {vx:g} J")]
    if 830.0 in gaits:
        n = _segments(gaits[830.0], Gait.WALK)
        rows.append(_row("symmetric robust walking splits into two segments near 830 J",
                         "2 segments", f"{n} segment(s) at 830 J", "exact count", n == 2,
                         "'at this energy the region of symmetric walking breaks down into two "
                         "unconnected segments': connected runs of robust symmetric walking "
                         "along r at Δα = 1°"))
    return rows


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
    scans = [np.diff(np.sort(table.r.unique())) for table in gaits.values()]
    step = float(min(np.min(d) for d in scans if d.size))  # the scan's spacing in r [m]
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
        _row("symmetric robust walking reaches the apex up to 810 J", "810 J",
             f"{last_apex:g} J", tolerance, last_apex == 810.0,
             "'symmetric robust walking intersects the apex of the hemisphere producing the "
             "fastest forward speed up to energies of 810 J': last energy with robust symmetric "
             f"walking within one scan step ({1000 * step:.2f} mm) of the apex r = "
             f"{r_apex:.4f} m",
             f"measured: robust symmetric walking holds the apex up to {last_apex:g} J"),
        _row("at 830 J symmetric robust walking is constrained to the rightmost side", "830 J",
             f"{first_right:g} J", tolerance, first_right == 830.0,
             "'At 830 J symmetric robust walking is constrained to the rightmost side of the "
             "viability region': first energy where all robust symmetric walking lies in the "
             "right half of the r range between the apex and its upper end",
             f"measured: first at {first_right:g} J"),
        _row("the top speed of symmetric robust walking changes slope suddenly at 830 J",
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
    rows.append(_row("Froude number fitting the experiment's hip excursion", "0.16 → 0.08",
                     f"{values['froude_fit_start']:.3f} → {values['froude_fit_target']:.3f}",
                     froude_tolerance, _agrees(values, "froude_fit_start", "froude_fit_target"),
                     "'When the transition matches the hip excursion of the experimental data, "
                     "the Froude number varies from 0.16 in walking to 0.08 in running': "
                     "symmetric robust start and target gaits of the planned transition"))
    rows.append(_row("Froude number at constant Froude", "≈ 0.17",
                     f"{values['froude_constant']:.3f}", froude_tolerance,
                     _agrees(values, "froude_constant"),
                     "'The simulated Froude number for this transition [constant Froude] is "
                     "about 0.17': start gait of the transition"))
    hip_tolerance = f"±{100 * HIP_TOLERANCE:g} % of the paper's value"
    said = {"fit": "'The hip excursion has an amplitude of 5.2 cm in walking and 8.3 cm'",
            "constant": "'When the transition keeps the Froude number constant the hip "
                        "excursion decreases from 5.7 cm in walking to 3.7 cm in running'"}
    for name, key in (("fitting the experiment", "fit"), ("at constant Froude", "constant")):
        start, target = f"hip_{key}_start", f"hip_{key}_target"
        rows.append(_row(f"hip excursion {name}",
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
            rows.append(_phase_row(row, paper, bands))
    return rows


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
        return _row(claim, "3–8", f"{min(counts)}–{max(counts)}",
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
    return _row(claim, "3–8", f"{min(made, default=0)}–{max(made, default=0)} ({shown})",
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
    return _row("duty factor near 0.7 walking and 0.4 running", "0.7 / 0.4",
                " / ".join(f"{low:.2f}–{high:.2f}" for low, high in spans.values()),
                f"±{DUTY_TOLERANCE:g} (half a unit of the paper's one decimal), for every "
                "transition", inside,
                "'Walking has a duty factor around 0.7 and running has a duty factor around "
                "0.4': mean over each transition's steady steps of the gait (lead and hold), "
                "lowest–highest of the six transitions",
                f"measured: the steady gaits have these duty factors; averaging in the "
                f"transition steps, which are no steady gait, would give "
                f"{mixed[Gait.WALK]:.2f} / {mixed[Gait.RUN]:.2f}")


def _phase_row(row, paper: tuple[float, float], bands: list[tuple[float, float]]) -> dict:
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
    shown = [f"{central:+.1f}° [{wrap_degrees(low):+.0f}, {wrap_degrees(high):+.0f}]"
             for central, (low, high) in zip((row.phase_walk_to_run, row.phase_run_to_walk),
                                             bands)]
    if not comparable:
        cause = (f"the band is {max(widths):.0f}° wide: the paper's values lie inside it only "
                 "because the value is fixed by analysis choices the paper does not state"
                 if found else "for some analysis choice the phase analysis finds no transition")
    else:
        cause = ("measured: the paper's values lie " + ", ".join(
            f"{gap:.0f}° outside our band" if gap > 0 else "inside" for gap in gaps)
            + " (W→R, R→W); every analysis choice the paper leaves open is in the band"
            + (f", {max(widths):.0f}° wide at most" if outside else ""))
    return _row(f"phase change, {row.strategy} (W→R, R→W)",
                f"{paper[0]:.1f}°, {paper[1]:.1f}°", ", ".join(shown),
                f"band over the analysis choices (inside one at most {PHASE_BAND_LIMIT_DEG:g}° "
                "wide agrees; outside any band differs)",
                not outside if comparable else None,
                "appendix C: 'Taking this point [the highest peak in the frequency signal] as "
                "the origin of time … the change of phase is calculated as the difference of "
                "these initial phases normalized to (−π, π]'; central choice [band over 2–4 "
                "steady steps kept and a fit guard of 0.5–1.5 steps, which the paper does not "
                "state]", cause)


def _angular_gap(value: float, low: float, high: float, turn: float) -> float:
    """How far [deg] ``value + turn`` lies outside [low, high] (0 inside)."""
    shifted = value + turn
    return max(low - shifted, shifted - high, 0.0)


def evaluate_claims(results: StudyResults) -> pd.DataFrame:
    """Claims table from a study's results (the claims of stages that gave nothing are left
    out)."""
    values = measure_quantities(results)
    rows = (_region_claims(results.regions, results.refinement, values)
            + _gait_claims(results.gaits, values)
            + _milestone_claims(results.gaits, results.regions)
            + _transition_claims(results.transitions, values))
    hop = results.hopping
    found = "not found" if hop is None else (
        f"found: α = {hop.alpha:.1f}° in [{hop.alpha_interval[0]:.1f}, "
        f"{hop.alpha_interval[1]:.1f}], β = {hop.beta:.1f}° in [{hop.beta_interval[0]:.1f}, "
        f"{hop.beta_interval[1]:.1f}]")
    rows.append(_row("a robust hopping gait exists at 840 J", "exists", found, "existence",
                     hop is not None,
                     "'By selecting alternatively the right angles of attack, the system can "
                     "sequentially walk and run, producing the hopping gait' (at 840 J): a "
                     "closed W_α R_β cycle, both angles' admissible intervals inside the angle "
                     "axis, every phase ≥ 20 ms",
                     "resolution or validity: see the hopping stage's line"))
    return pd.DataFrame(rows)
