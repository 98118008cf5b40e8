"""The paper's strategy comparison (table StrategiesComp) and phase-change table (table
SummPhaseDiff), filled from simulated transitions; each mark is backed by a number.

The experiment's values are the paper's (Ivanenko et al. 2011, quoted, not re-derived).
"""

from __future__ import annotations

from enum import Enum

import numpy as np
import pandas as pd

from .analysis import PhaseAnalysis, analyze_phase
from .analysis.phase import wrap_degrees
from .analysis.recording import Recording
from .codes import Gait
from .observables import grf_peaks
from .transitions import TransitionResult

EXPERIMENT_FROUDE = 0.5
"""Froude number of human walk-run transitions (paper §3.3)."""
EXPERIMENT_HIP_RATIO = 8.3 / 5.2
"""Running / walking hip excursion matched to the experiment (paper §4: 5.2 → 8.3 cm)."""
EXPERIMENT_PHASE_DEG = {Gait.WALK: -35.0, Gait.RUN: 86.8}
"""Measured phase changes, walk→run and run→walk (paper table SummPhaseDiff, experiment row)."""
STEP_RANGE = (3, 8)
"""Transition lengths the paper reports as reproducing the experiment [steps]."""
SAMPLE_RATE_HZ = 200.0
"""Uniform resampling of simulated hip height for the phase analysis."""


PHASE_LEAD_STEPS = (2, 3, 4)
"""Steady start steps kept before the transition in the phase analysis (the paper does not
say how many it used); the central choice is all of them (``transitions.LEAD_STEPS``)."""
PHASE_GUARD_PERIODS = (0.5, 1.0, 1.5)
"""Half-width of the window left out of the phase fits around the transition, in mean step
durations (the paper does not say); central 1. The origin of time is not a choice: appendix C
takes "the highest peak in the frequency signal" as the transition point and "this point as
the origin of time"."""
PHASE_BAND_LIMIT_DEG = 90.0
"""A phase change whose band over the choices above is wider than this is not comparable: it
is fixed by choices the paper does not state rather than by the transition."""


def transition_hip_signal(result: TransitionResult, lead_steps: int | None = None
                          ) -> Recording:
    """Hip height of the transition with the last ``lead_steps`` of its steady lead steps (all
    by default), resampled uniformly (t = 0 where the trajectory starts)."""
    traj = result.trajectory
    leads = int((result.steps.phase == "lead").sum())
    dropped = 0 if lead_steps is None else max(leads - lead_steps, 0)
    t0 = float(traj.steps["duration"].iloc[:dropped].sum())
    t = np.arange(t0, traj.t[-1], 1.0 / SAMPLE_RATE_HZ)
    return Recording(t=t, hip_height=np.interp(t, traj.t, traj.y))


def _gait_change_time(result: TransitionResult) -> float:
    """Start [s] of the first step of the other gait."""
    other = result.steps[result.steps.gait != result.steps.gait.iloc[0]]
    first_other = int(other["index"].iloc[0])
    return float(result.trajectory.steps["duration"].iloc[:first_other].sum())


def phase_analysis(result: TransitionResult, lead_steps: int | None = None,
                   guard_periods: float = 1.0) -> PhaseAnalysis:
    """Appendix C's analysis (origin at the highest peak of the instantaneous frequency) of the
    hip oscillation across a simulated transition, for one choice of what the paper leaves
    open (``PHASE_LEAD_STEPS``, ``PHASE_GUARD_PERIODS``; the central choice by default)."""
    recording = transition_hip_signal(result, lead_steps)
    period = float(result.trajectory.steps["duration"].mean())
    return analyze_phase(recording, guard_s=guard_periods * period, edge_s=0.5 * period)


def phase_change(result: TransitionResult, lead_steps: int | None = None,
                 guard_periods: float = 1.0) -> float:
    """Phase change [deg] in (−180, 180] of ``phase_analysis``; nan when it finds no
    transition."""
    return phase_analysis(result, lead_steps, guard_periods).phase_change_deg


def phase_change_band(result: TransitionResult) -> dict:
    """The phase change [deg] at the central choice and its band over every open choice.

    Returns ``{"central", "low", "high"}``: ``central`` in (−180, 180], the band unwrapped
    around it (an interval of at most 360° holding it), nan where a choice found no
    transition.
    """
    central = phase_change(result)
    values = [central + wrap_degrees(phase_change(result, lead, guard) - central)
              for lead in PHASE_LEAD_STEPS for guard in PHASE_GUARD_PERIODS]
    return {"central": central, "low": float(np.min(values)), "high": float(np.max(values))}


def start_gait_contacts(result: TransitionResult) -> pd.DataFrame:
    """GRF peaks (``observables.grf_peaks``) of the contacts made in the last steady step of
    the start gait or in a later step of that gait, in time order: each contact belongs to the
    step whose touchdown made it (``Trajectory.landings``; the first stance leg to step 0)."""
    peaks = grf_peaks(result.trajectory)
    starts = np.cumsum([0.0, *result.trajectory.steps["duration"]])
    step = np.searchsorted(starts, peaks.t_start.to_numpy() + 1e-9) - 1
    # a contact belongs to the step whose new leg made it: a leg landing at α = 90° touches
    # down on the step's end boundary, which the search gives to the next step
    landed = result.trajectory.landings().t.to_numpy()
    for index, t_start in enumerate(peaks.t_start.to_numpy()):
        match = np.flatnonzero(np.abs(landed - t_start) <= 1e-9)
        step[index] = match[0] if match.size else step[index]
    steps = result.steps.set_index("index")
    gait = steps.gait.reindex(step).to_numpy()
    last_lead = int(steps.index[steps.phase == "lead"].max())
    start = steps.gait.iloc[0]
    return peaks[(step >= last_lead) & (gait == start)]


def grf_progression(result: TransitionResult,
                    reduction_steps: int = 1) -> tuple[bool, list[float]]:
    """Whether the vertical GRF of a transition shows what the caption of Fig. GRFTransition
    describes, and the values it is read from (the contacts of the start gait from its last
    steady one on, ``start_gait_contacts``).

    Walk→run, panels (a), (c), (e): "the earlier peak becomes bigger than the later one,
    exactly before the transition": the first/second peak ratio of the last walking contact is
    above 1 (values: the ratios). Run→walk, panels (b), (d), (f): "vertical ground reaction
    forces that decrease considerably in the last running step due to the support of the
    second foot": the last running contact's peak is below the one before (values: the peaks;
    the paper puts no size on "considerably", so any decrease counts and the values show it).
    With ``reduction_steps = 2``, for the fitting strategy alone ("a progressive reduction of
    the force peak in more than one step (f)"), the peak falls at each of the last two
    running contacts.
    """
    contacts = start_gait_contacts(result)
    if result.steps.gait.iloc[0] == Gait.WALK:
        values = contacts.peak_ratio.dropna().to_numpy()
        return bool(values.size >= 1 and values[-1] > 1.0), values.tolist()
    values = contacts.first_peak.to_numpy()
    falls = np.diff(values)[-reduction_steps:]
    return bool(values.size > reduction_steps and np.all(falls < 0)), values.tolist()


HIP_RATIO_TOLERANCE = 0.2
"""Relative tolerance of the run/walk hip-excursion ratio against the experiment's."""


def angle_steps(result: TransitionResult) -> np.ndarray:
    """Changes of the angle of attack [deg] from the symmetric start gait's angle through each
    transition step to the symmetric target gait's angle."""
    sequence = [float(result.start.alpha), *result.transition["alpha"],
                float(result.target.alpha)]
    return np.diff(sequence)


def is_progressive(result: TransitionResult) -> bool:
    """Whether the angle of attack moves progressively from one gait's angle to the other's,
    changing at each step (paper §3.3: "the system moves progressively from one gait to the
    other changing the angle of attack at each step"): every change has the same sign."""
    steps = angle_steps(result)
    return bool(np.all(steps > 0) or np.all(steps < 0))


def steps_at_axis_end(result: TransitionResult, alpha_max: float) -> list[int]:
    """Transition steps (1 = the first) whose angle of attack is the end ``alpha_max`` [deg] of
    the map's angle axis: their admissible interval may reach past it, unseen."""
    alphas = result.transition["alpha"].to_numpy()
    return [k + 1 for k in range(alphas.size) if alphas[k] >= alpha_max - 1e-9]


def axis_end_note(pair, alpha_max: float) -> str:
    """``"; R→W step 2 at α = 90°, the end of the angle axis"``, or "" when no step is."""
    parts = [f"{direction} step {', '.join(map(str, steps))}" for direction, steps in
             zip(("W→R", "R→W"), (steps_at_axis_end(r, alpha_max) for r in pair)) if steps]
    return (f"; {' and '.join(parts)} at α = {alpha_max:g}°, the end of the angle axis"
            if parts else "")


def hip_ratio(result: TransitionResult) -> float:
    """Hip excursion (amplitude) of the target gait over that of the start gait."""
    return float(result.target.hip_amplitude / result.start.hip_amplitude)


def strategy_row(name: str, walk_to_run: TransitionResult, run_to_walk: TransitionResult,
                 alpha_max: float = 90.0) -> dict:
    """One row of the strategy comparison: a mark and its number per column; the Δr and Δα
    marks judge both directions, and the Δα column says which steps use the end
    ``alpha_max`` [deg] of the angle axis."""
    n_steps = [len(r.transition) for r in (walk_to_run, run_to_walk)]
    froude = float(walk_to_run.start.froude)
    ratios = [hip_ratio(walk_to_run), hip_ratio(run_to_walk)]
    expected = [EXPERIMENT_HIP_RATIO, 1 / EXPERIMENT_HIP_RATIO]
    hips_match = all(abs(ratio / want - 1) < HIP_RATIO_TOLERANCE
                     for ratio, want in zip(ratios, expected))
    fitting = name == str(PaperStrategy.FITTING_EXPERIMENT)  # its panel (f): in two steps
    forces = [grf_progression(walk_to_run), grf_progression(run_to_walk, 2 if fitting else 1)]
    progressive = [is_progressive(r) for r in (walk_to_run, run_to_walk)]
    alpha_steps = [np.round(angle_steps(r), 1).tolist() for r in (walk_to_run, run_to_walk)]
    bands = {Gait.WALK: phase_change_band(walk_to_run),
             Gait.RUN: phase_change_band(run_to_walk)}
    phases = {gait: band["central"] for gait, band in bands.items()}
    same_direction = all(np.sign(phases[g]) == np.sign(EXPERIMENT_PHASE_DEG[g]) for g in phases)
    return {
        "strategy": name,
        "steps": f"{'✓' if all(STEP_RANGE[0] <= n <= STEP_RANGE[1] for n in n_steps) else '✗'}"
                 f" ({n_steps[0]} W→R, {n_steps[1]} R→W)",
        "v_x": f"{'✓' if abs(froude - EXPERIMENT_FROUDE) < 0.1 else '✗'} "
               f"(Froude {froude:.2f} vs {EXPERIMENT_FROUDE})",
        "Δr": f"{'✓' if hips_match else '✗'} (target/start hip W→R {ratios[0]:.2f} vs "
              f"{expected[0]:.2f}, R→W {ratios[1]:.2f} vs {expected[1]:.2f})",
        "F_y": f"{'✓' if all(ok for ok, _ in forces) else '✗'} (W→R walking 1st/2nd peak "
               f"{_arrow(forces[0][1])}, R→W running peak {_arrow(forces[1][1])} m g"
               f"{'; asked to fall at each of the last two (panel f)' if fitting else ''})",
        "Δα": f"{'✓' if all(progressive) else '✗'} (α steps from gait to gait: W→R "
              f"{alpha_steps[0]}, R→W {alpha_steps[1]}"
              f"{axis_end_note((walk_to_run, run_to_walk), alpha_max)})",
        "Δφ": f"{'✓' if same_direction else '✗'} (W→R {phases[Gait.WALK]:+.1f}°, "
              f"R→W {phases[Gait.RUN]:+.1f}°)",
        **{f"phase_{direction}{suffix}": bands[gait][key]
           for gait, direction in ((Gait.WALK, "walk_to_run"), (Gait.RUN, "run_to_walk"))
           for suffix, key in (("", "central"), ("_low", "low"), ("_high", "high"))},
    }


class PaperStrategy(Enum):
    """The paper's three transition strategies (§3.3), in its order; ``str()`` is the name the
    tables and figures show."""

    CONSTANT_FROUDE = "const. Froude number"
    CONSTANT_HIP = "const. hip excursion"
    FITTING_EXPERIMENT = "fitting experiment"

    def __str__(self) -> str:
        return self.value

    @property
    def strategy(self) -> str:
        """The planner's strategy (``codes.STRATEGIES``)."""
        return {"CONSTANT_FROUDE": "froude", "CONSTANT_HIP": "hip",
                "FITTING_EXPERIMENT": "hip-ratio"}[self.name]

    @property
    def walk_to_run_ratio(self) -> float | None:
        """Target/start hip ratio of the walk → run direction (the experiment's), or None."""
        return EXPERIMENT_HIP_RATIO if self is PaperStrategy.FITTING_EXPERIMENT else None


def paper_transitions(E: float = 840.0, delta_alpha: float = 1.0,
                      **kwargs) -> dict[PaperStrategy, tuple[TransitionResult, TransitionResult]]:
    """Both directions of the paper's three strategies: ``{PaperStrategy: (walk→run,
    run→walk)}``.

    The run→walk direction of the ratio strategy uses the inverse ratio. ``kwargs`` go to
    ``transitions.plan_transition`` (params, grid, maps, ...).
    """
    from .transitions import plan_transition, shared_preparations

    with shared_preparations():
        return {paper: tuple(plan_transition(E, delta_alpha, start, paper.strategy,
                                             _direction_ratio(paper.walk_to_run_ratio, start),
                                             **kwargs)
                             for start in (Gait.WALK, Gait.RUN))
                for paper in PaperStrategy}


def _direction_ratio(ratio: float | None, start: Gait) -> float | None:
    """A strategy's walk→run hip ratio as used from ``start``: inverted run→walk."""
    return None if ratio is None else (ratio if start is Gait.WALK else 1 / ratio)


TRANSITION_LENGTHS = tuple(range(1, 11))
"""Transition lengths [steps] tried for each strategy and direction (the paper: "at least from
3 to 8 steps")."""


FEWEST = "every pair, fewest steps"
"""The ``strategy`` of the rows of ``paper_transition_lengths`` that count, for every pair of
symmetric robust gaits, its fewest transition steps (``transitions.fewest_transition_steps``)."""


LENGTH_COLUMNS = {
    "strategy": ("text", f"transition strategy, planned for exactly each length tried; "
                         f"'{FEWEST}': every start/target pair by its shortest transition"),
    "direction": ("text", "W→R (walk to run) or R→W"),
    "made": ("text", "lengths (transition steps) the planner made, comma-separated (for "
                     f"'{FEWEST}': each executed in exactly that many steps)"),
    "shortest": ("1", "fewest transition steps made"),
    "longest": ("1", "most transition steps made"),
    "tried": ("text", "lengths asked for, lowest–highest"),
}
"""Units and meaning of the columns of ``paper_transition_lengths`` (``made`` as text)."""


def paper_transition_lengths(E: float = 840.0, delta_alpha: float = 1.0,
                             lengths=TRANSITION_LENGTHS, **kwargs) -> pd.DataFrame:
    """Which lengths of transition the model makes: for each direction, the fewest steps of
    every pair of symmetric robust gaits (``transitions.fewest_transition_steps``, strategy
    ``FEWEST``: the variety of transitions, none padded), then for each of the paper's
    strategies the lengths it can be planned for exactly (``transitions.transition_lengths``,
    which reaches long lengths by idling on the start gait). One row each, with ``made`` (the
    lengths, a list), ``shortest``, ``longest`` and ``tried``. ``kwargs`` as for
    ``paper_transitions``."""
    from .transitions import fewest_transition_steps, shared_preparations, transition_lengths

    with shared_preparations():  # 8 plannings, 2 preparations
        rows = []
        for start, direction in ((Gait.WALK, "W→R"), (Gait.RUN, "R→W")):
            pairs = fewest_transition_steps(E, delta_alpha, start, **kwargs)
            planned = sorted({int(n) for n in pairs.steps.dropna()})
            steps = sorted({int(n) for n in pairs.executed_steps.dropna()})
            rows.append({"strategy": FEWEST, "direction": direction, "made": steps,
                         "shortest": min(steps, default=np.nan),
                         "longest": max(steps, default=np.nan),
                         "tried": f"{len(pairs)} pairs, {int(pairs.steps.notna().sum())} "
                                  f"joined in {', '.join(map(str, planned)) or 'none'} steps "
                                  "on the move graph"})
        for paper in PaperStrategy:
            for start, direction in ((Gait.WALK, "W→R"), (Gait.RUN, "R→W")):
                made = transition_lengths(E, delta_alpha, start, paper.strategy,
                                          _direction_ratio(paper.walk_to_run_ratio, start),
                                          lengths, **kwargs)
                steps = [n for n, result in made.items() if result is not None]
                rows.append({"strategy": str(paper), "direction": direction, "made": steps,
                             "shortest": min(steps, default=np.nan),
                             "longest": max(steps, default=np.nan),
                             "tried": f"{min(lengths)}–{max(lengths)}"})
        return pd.DataFrame(rows)


def _arrow(values: list[float]) -> str:
    """``1.00 → 1.57 → 1.81``, or ``none`` for no values."""
    return " → ".join(f"{value:.2f}" for value in values) or "none"


def strategy_table(results: dict, alpha_max: float = 90.0) -> pd.DataFrame:
    """The strategy comparison from ``{strategy: (walk_to_run, run_to_walk)}`` transitions
    planned on an angle axis ending at ``alpha_max`` [deg]; a row is named ``str(strategy)``
    (a ``PaperStrategy`` or any name)."""
    return pd.DataFrame([strategy_row(str(name), *pair, alpha_max)
                         for name, pair in results.items()])


def phase_table(strategies: pd.DataFrame) -> pd.DataFrame:
    """Phase changes per strategy beside the experiment (paper table SummPhaseDiff): the
    central choice and the band (lowest, highest) over the declared analysis choices, in
    degrees (``PHASE_COLUMNS``); the experiment's row has no band (nan)."""
    names = [f"{direction}{suffix}" for direction in ("walk_to_run", "run_to_walk")
             for suffix in ("", "_low", "_high")]
    rows = [{"strategy": row.strategy, **{name: getattr(row, f"phase_{name}") for name in names}}
            for row in strategies.itertuples()]
    rows.append({"strategy": "experiment (paper, quoted)", **dict.fromkeys(names, np.nan),
                 "walk_to_run": EXPERIMENT_PHASE_DEG[Gait.WALK],
                 "run_to_walk": EXPERIMENT_PHASE_DEG[Gait.RUN]})
    return pd.DataFrame(rows, columns=list(PHASE_COLUMNS))


_PHASE_BAND = {"": "phase change {}, central analysis choice",
               "_low": "phase change {}, lowest over the analysis choices",
               "_high": "phase change {}, highest over the analysis choices"}
PHASE_COLUMNS = {"strategy": ("text", "transition strategy (or the experiment)")} | {
    f"{direction}{suffix}": ("deg", text.format(label))
    for direction, label in (("walk_to_run", "walk → run"), ("run_to_walk", "run → walk"))
    for suffix, text in _PHASE_BAND.items()}
"""Units and meaning of the columns of ``phase_table``."""
STRATEGY_COLUMNS = {
    "strategy": ("text", "transition strategy"),
    "steps": ("text", "mark: 3–8 transition steps each way, with the counts"),
    "v_x": ("text", "mark: Froude number near the experiment's, with ours"),
    "Δr": ("text", "mark: target / start hip excursion as in the experiment, both directions"),
    "F_y": ("text", "mark: the GRF peaks change as in the experiment"),
    "Δα": ("text", "mark: the angle of attack changes progressively"),
    "Δφ": ("text", "mark: the phase change has the experiment's sign"),
} | {f"phase_{name}": units_text for name, units_text in PHASE_COLUMNS.items()
     if name != "strategy"}
"""Units and meaning of the columns of ``strategy_table``."""
