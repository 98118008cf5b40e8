"""Calibration: which value of an unstated model parameter (the leg stiffness k) reproduces the
paper's quantitative claims, fitted on declared training claims and validated on held-out ones.

Owns the split of the claims, the misfit and the choice of the best value with its interval;
the claims and their tolerances are those of ``claims.QUANTITIES`` (the claims table's own).
Computes the claims through the public API (maps, regions, gaits, transitions), never by
itself.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import numpy as np
import xarray as xr
from numpy.typing import ArrayLike

from .claims import QUANTITIES, measure_quantities
from .codes import CALIBRATION_PARAMETERS
from .comparison import paper_transitions
from .gaits import symmetric_gaits_by_energy
from .maps import Grid, compute_maps
from .params import SLIPParams, SolverOptions, check_instance, parse_numbers
from .progress import map_progress
from .regions import compute_regions, refine_max_interval
from .study import PAPER, Resources, StudyResults, TransitionStudy
from .transitions import NoTransition

TRAINING = ("froude_fit_start", "froude_fit_target", "froude_constant", "hip_fit_start",
            "hip_fit_target", "hip_constant_start", "hip_constant_target")
"""Claims the fit uses, declared before any result: the Froude numbers and hip excursions of
the symmetric gaits the transitions start from and go to. They are direct observables of single
gaits, and the paper's own comparison with the experiment (§3.3) rests on them."""
HELD_OUT = ("transition_energy", "largest_interval", "duty_walk", "duty_run")
"""Claims used only to validate the fit: properties of the regions (transition energy, largest
interval) and of whole transitions (duty factors) that the fit does not see."""
PARAMETERS = CALIBRATION_PARAMETERS
"""Parameters that can be calibrated (``codes.CALIBRATION_PARAMETERS``, where the command line
reads them without loading this module)."""
INTERVAL_MARGIN = 0.5
"""The best interval holds every value whose objective is within this many tolerances (RMS) of
the best: half a tolerance, finer than any claim can tell apart."""
MAX_VALUES = 50
"""Most parameter values of one calibration (each costs a set of return maps)."""


def _check_claims(training, held_out) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """Validated claim names: known, not empty, and no claim in both subsets."""
    training, held_out = tuple(training), tuple(held_out)
    unknown = sorted(set(training + held_out) - set(QUANTITIES))
    if unknown:
        raise ValueError(f"Unknown claim(s) {unknown}; the claims are {sorted(QUANTITIES)}.")
    if not training:
        raise ValueError("`training` needs at least one claim.")
    if set(training) & set(held_out):
        raise ValueError(f"Claims {sorted(set(training) & set(held_out))} are in both "
                         "`training` and `held_out`.")
    return training, held_out


def _check_values(parameter: str, values) -> np.ndarray:
    """Parameter values, each giving a valid ``SLIPParams``."""
    if parameter not in PARAMETERS:
        raise ValueError(f"`parameter` must be one of {sorted(PARAMETERS)}, got {parameter!r}.")
    values = (parse_numbers(values, "values", PARAMETERS[parameter][1])
              if isinstance(values, str) else np.atleast_1d(np.asarray(values, dtype=float)))
    if not 2 <= values.size <= MAX_VALUES or np.unique(values).size != values.size:
        raise ValueError(f"`values` needs 2 to {MAX_VALUES} distinct values, got "
                         f"{values.size} ({np.unique(values).size} distinct).")
    for value in values:
        dataclasses.replace(SLIPParams(), **{parameter: float(value)})  # raises for a bad one
    return np.sort(values)


def misfits(values: dict[str, float]) -> dict[str, float]:
    """(ours − paper) / tolerance for each claim of ``QUANTITIES`` in ``values``."""
    return {name: (values[name] - QUANTITIES[name].paper) / QUANTITIES[name].tolerance
            for name in values if name in QUANTITIES}


def objective(misfit: np.ndarray) -> float:
    """Root-mean-square of the misfits [tolerances]; infinite when a claim could not be
    measured (the value cannot produce it)."""
    misfit = np.asarray(misfit, dtype=float)
    return float(np.sqrt(np.mean(misfit**2))) if np.all(np.isfinite(misfit)) else float("inf")


def screening_transition_grid() -> Grid:
    """The grid of the transitions at 840 J during a screening: 61 × 61 states, α every 0.25°.
    ``Grid.quick()`` holds too few robust gaits there (measured: at k = 25 kN/m it has two
    robust symmetric walks and no walk → run transition), and one energy on this grid costs
    about 5 s."""
    return Grid(n_r=61, n_vy=61, alpha_step=0.25)


def evaluate_claims_at(params: SLIPParams, grid: Grid | None = None,
                       options: SolverOptions | None = None,
                       resources: Resources | None = None,
                       refinement_factors: tuple[int, ...] = (1,),
                       transition_grid: Grid | None = None) -> dict[str, float]:
    """Our value of every numeric claim for one parameter set (nan where a stage finds none).

    Runs what ``reproduce`` runs for these claims (``study.PAPER``): the return maps at the
    paper's energies on ``grid``, the regions at the transition Δα, the largest interval
    refined by ``refinement_factors``, the symmetric gaits at every energy; and the paper's
    transitions at the transition energy on ``transition_grid`` (``grid`` by default). The
    maps are computed with ``resources`` (cache, threads, executor; ``study.Resources``).
    """
    grid = check_instance(grid, Grid, "grid", Grid.quick)
    resources = check_instance(resources, Resources, "resources")
    threads = resources.threads
    maps = compute_maps(PAPER.energies, grid, params, options, **resources.maps)
    regions = compute_regions(maps, [PAPER.transition_delta])
    refinement = refine_max_interval(maps, regions, params, options, factors=refinement_factors,
                                     threads=threads)
    gaits = symmetric_gaits_by_energy(regions, params, options, grid, PAPER.transition_delta,
                                      threads=threads)
    transition_grid = check_instance(transition_grid, Grid, "transition_grid", lambda: grid)
    at_transition = maps.sel(energy=[PAPER.transition_energy]) if transition_grid == grid else \
        compute_maps([PAPER.transition_energy], transition_grid, params, options,
                     **resources.maps)
    try:
        transitions = TransitionStudy(paper_transitions(
            PAPER.transition_energy, PAPER.transition_delta, params=params, options=options,
            grid=transition_grid, maps=at_transition))
    except NoTransition:
        transitions = None  # the transition claims stay nan: these parameters cannot make them
    return measure_quantities(StudyResults(refinement=refinement, gaits=gaits,
                                           transitions=transitions))


def calibrate(values: ArrayLike | str, parameter: str = "k", grid: Grid | None = None,
              params: SLIPParams | None = None, training: tuple[str, ...] = TRAINING,
              held_out: tuple[str, ...] = HELD_OUT, evaluate: Callable | None = None,
              progress: bool | None = None, **evaluate_options) -> xr.Dataset:
    """Fit one model parameter to the paper's training claims; validate on the held-out ones.

    Parameters
    ----------
    values : array_like or str
        Parameter values to evaluate, e.g. ``"10000:40000:5000"`` [N/m for k].
    parameter : {"k"}
        The parameter (``PARAMETERS``).
    grid : Grid, optional
        Grid of the maps (``Grid.quick()`` by default: a screening, with the transitions at
        840 J on ``screening_transition_grid()``; confirm near the optimum on
        ``Grid.paper()``).
    params : SLIPParams, optional
        The other parameters (the paper preset by default).
    training : sequence of str
        Claim names of ``claims.QUANTITIES`` the fit uses.
    held_out : sequence of str
        Claim names of ``claims.QUANTITIES`` evaluated for validation only.
    evaluate : callable, optional
        ``evaluate(params) -> {claim: value}``; ``evaluate_claims_at`` on ``grid`` by default
        (tests pass a synthetic one).
    progress : bool, optional
        Show a progress bar over the values; default: where a person watches
        (``progress.watched``).
    **evaluate_options
        Passed to ``evaluate_claims_at`` (``options``, ``resources``, ``refinement_factors``,
        ``transition_grid``).

    Returns
    -------
    xarray.Dataset
        On dims (value, claim): ``ours``, ``misfit`` ((ours − paper) / tolerance); on claim:
        ``paper``, ``tolerance``, ``subset`` ("training" or "held-out"); on value:
        ``objective`` (RMS training misfit); scalars ``best`` (the value with the smallest
        objective) and ``interval_low``, ``interval_high`` (every value within
        ``INTERVAL_MARGIN`` of it). Attrs: the parameter, the default value, and for each
        held-out claim whether it improves at ``best`` against the default.

    Notes
    -----
    Values are evaluated one by one and their maps cached (``compute_maps``), so an
    interrupted calibration resumes from the values it finished. Each value on
    ``Grid.quick()`` costs about half a minute on 2 cores when its maps are not yet cached.
    """
    training, held_out = _check_claims(training, held_out)
    values = _check_values(parameter, values)
    base = check_instance(params, SLIPParams, "params")
    if evaluate is None:
        grid = check_instance(grid, Grid, "grid", Grid.quick)
        if grid == Grid.quick():
            evaluate_options.setdefault("transition_grid", screening_transition_grid())
        evaluate = lambda p: evaluate_claims_at(p, grid, **evaluate_options)  # noqa: E731
    claims = list(training + held_out)
    ours = np.empty((values.size, len(claims)))
    with map_progress(values.size, progress, "calibration values") as advance:
        for i, value in enumerate(values):
            measured = evaluate(dataclasses.replace(base, **{parameter: float(value)}))
            ours[i] = [measured.get(name, np.nan) for name in claims]
            advance(1)
    return _result(parameter, values, base, claims, training, ours)


def _result(parameter, values, base, claims, training, ours) -> xr.Dataset:
    """The calibration Dataset of ``calibrate`` from the claims measured at each value."""
    paper = np.array([QUANTITIES[name].paper for name in claims])
    tolerance = np.array([QUANTITIES[name].tolerance for name in claims])
    misfit = (ours - paper) / tolerance
    train = np.isin(claims, training)
    scores = np.array([objective(row[train]) for row in misfit])
    if not np.isfinite(scores).any():
        raise ValueError("No value produced every training claim; widen `values`.")
    best = int(np.argmin(scores))
    inside = values[scores <= scores[best] + INTERVAL_MARGIN]
    description, unit = PARAMETERS[parameter]
    default = float(getattr(base, parameter))
    ds = xr.Dataset(
        {"ours": (("value", "claim"), ours,
                  {"long_name": "our value of the claim", "unit_variable": "unit"}),
         "misfit": (("value", "claim"), misfit,
                    {"units": "1", "long_name": "(ours - paper) / tolerance, in tolerances"}),
         "paper": ("claim", paper, {"long_name": "the paper's value",
                                    "unit_variable": "unit"}),
         "tolerance": ("claim", tolerance, {"long_name": "tolerance of the claim",
                                            "unit_variable": "unit"}),
         "subset": ("claim", np.where(train, "training", "held-out"),
                    {"long_name": "the claim's role in the fit: training or held-out"}),
         "unit": ("claim", [QUANTITIES[name].unit for name in claims],
                  {"long_name": "unit of the claim's values (ours, paper, tolerance): each "
                                "claim has its own, so those carry unit_variable = unit"}),
         "objective": ("value", scores, {"units": "1", "long_name": "RMS misfit of the "
                                                                     "training claims, in "
                                                                     "tolerances"}),
         "best": ((), values[best], {"units": unit, "long_name": f"best {description}"}),
         "interval_low": ((), inside.min(), {"units": unit,
                                             "long_name": f"lowest {description} within "
                                                          "the margin of the best"}),
         "interval_high": ((), inside.max(), {"units": unit,
                                              "long_name": f"highest {description} within "
                                                           "the margin of the best"})},
        coords={"value": ("value", values, {"units": unit, "long_name": description}),
                "claim": ("claim", claims, {"long_name": "name of the claim "
                                                         "(claims.QUANTITIES)"})},
        attrs={"parameter": parameter, "default_value": default,
               "interval_margin": INTERVAL_MARGIN})
    if default in values:
        at_default = misfit[int(np.flatnonzero(values == default)[0])]
        for name, now, then in zip(claims, misfit[best], at_default):
            if name not in training:
                ds.attrs[f"held_out_{name}"] = ("improves" if abs(now) < abs(then) else
                                                "unchanged" if abs(now) == abs(then) else
                                                "worsens")
    return ds
