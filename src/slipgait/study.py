"""The paper's study as typed records: its settings, the operational knobs of a run, and the
results of a reproduction.

This module sits below ``report``, ``claims`` and ``calibration``: the report's pipeline fills
a ``StudyResults``, the claims and the calibration read it by attribute, and none of them
imports another's settings. It computes nothing itself.

Adding a stage to the reproduction: give it a ``Stage`` member (its name in the report and the
``StudyResults`` field it fills, or None for a stage that only writes outputs), a field here if
later stages or claims read its result, and run it in ``report.stages``.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .codes import Gait
from .maps import check_executor
from .step import check_threads

if TYPE_CHECKING:
    import pandas as pd
    import xarray as xr

    from .comparison import PaperStrategy
    from .transitions import HopCycle, TransitionResult


@dataclass(frozen=True)
class PaperSettings:
    """The choices of the paper's study that every stage shares.

    Attributes
    ----------
    energies : str
        The energies of the maps [J], ``start:stop:step`` (the paper: 780 to 900 J every 10 J).
    deltas : tuple of float
        The interval widths Δα [deg] of the regions (Fig. VxVblStbl's curves).
    transition_energy : float
        The energy of the transitions, hopping and symmetric-gait table [J] (§3.2: 840 J).
    transition_delta : float
        The Δα of the transitions, gaits and claims [deg] (the paper: 1°).
    transition_region_energies : tuple of float
        The two energies of Fig. TrnstionRegion (a) [J]: the paper finds transition regions
        from 830 to 840 J.
    monte_carlo : tuple of (Gait, float)
        Beyond the paper: the gaits and energies [J] of the robustness-by-simulation stage.
    monte_carlo_walkers : int
        Walkers per Monte Carlo run.
    retraction_rates : tuple of float
        Beyond the paper: the swing-leg retraction rates [deg/s] of the retraction stage, from
        the paper's held leg (0) to twice the fastest moderate rate; Seyfarth, Geyer & Herr
        (2003) show running with 50 deg/s.
    retraction_step : tuple of float
        The state on S and angle of attack of the retracted step drawn on the model page:
        (E [J], r [m], v_y [m/s], α [deg]): a running step of the held leg.
    finer_factor : float
        How many times finer in every axis (r, v_y, α) the grid is on which every claim is
        evaluated again (``claims.with_finer_grid``).
    """

    energies: str = "780:900:10"
    deltas: tuple[float, ...] = (0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 5.0)
    transition_energy: float = 840.0
    transition_delta: float = 1.0
    transition_region_energies: tuple[float, float] = (830.0, 840.0)
    monte_carlo: tuple[tuple[Gait, float], ...] = ((Gait.WALK, 820.0), (Gait.RUN, 860.0))
    monte_carlo_walkers: int = 600
    retraction_rates: tuple[float, ...] = (0.0, 25.0, 50.0, 100.0, 200.0)
    retraction_step: tuple[float, float, float, float] = (860.0, 0.90, 0.0, 78.0)
    finer_factor: float = 1.5


PAPER = PaperSettings()
"""The paper's study."""


@dataclass(frozen=True)
class Resources:
    """Where and how a run computes its return maps, checked once when built.

    Attributes
    ----------
    cache_dir : Path, optional
        The map cache folder (default: ``$SLIPGAIT_CACHE_DIR`` or the user cache).
    threads : int, optional
        Numba threads of every computation (default: all cores).
    progress : bool
        Show progress bars on long computations.
    executor : {"local", "dask"}, optional
        Where the maps are computed (``maps.compute_maps``).
    scheduler : str, optional
        A Dask scheduler's address, with ``executor="dask"``.

    Raises
    ------
    ValueError
        For a thread count this machine does not allow, an unknown executor, or a scheduler
        without Dask.
    """

    cache_dir: Path | None = None
    threads: int | None = None
    progress: bool = False
    executor: str | None = None
    scheduler: str | None = None

    def __post_init__(self) -> None:
        check_threads(self.threads)
        check_executor(self.executor, self.scheduler)
        if self.cache_dir is not None:
            object.__setattr__(self, "cache_dir", Path(self.cache_dir))
        object.__setattr__(self, "progress", bool(self.progress))

    @property
    def maps(self) -> dict[str, Any]:
        """The keywords of ``maps.compute_maps`` that send maps to these resources."""
        return {"cache_dir": self.cache_dir, "threads": self.threads,
                "progress": self.progress, "executor": self.executor,
                "scheduler": self.scheduler}


@dataclass(frozen=True)
class TransitionStudy:
    """The paper's transitions at the transition energy (§3.3).

    Attributes
    ----------
    pairs : dict
        ``{PaperStrategy: (walk → run, run → walk)}`` ``TransitionResult`` pairs, in the paper's
        order of the strategies.
    table : pandas.DataFrame, optional
        The strategy comparison (``comparison.strategy_table``).
    lengths : pandas.DataFrame, optional
        The transition lengths each strategy makes (``comparison.paper_transition_lengths``).
    """

    pairs: dict[PaperStrategy, tuple[TransitionResult, TransitionResult]]
    table: pd.DataFrame | None = None
    lengths: pd.DataFrame | None = None


@dataclass(frozen=True)
class StudyResults:
    """What the stages of a reproduction computed; None where a stage gave nothing (it failed,
    was skipped or has no result on this grid).

    Attributes
    ----------
    maps : xarray.Dataset, optional
        The return maps at the paper's energies.
    regions : xarray.Dataset, optional
        The regions at every Δα (``regions.compute_regions``).
    refinement : pandas.DataFrame, optional
        The largest admissible interval, refined (``regions.refine_max_interval``).
    gaits : dict, optional
        Energy [J] → the symmetric-gait table at the transition Δα.
    transitions : TransitionStudy, optional
        The paper's transitions.
    hopping : HopCycle, optional
        The hopping cycle at the transition energy.
    sensitivity : pandas.DataFrame, optional
        Robust areas under each touchdown rule.
    monte_carlo : list of xarray.Dataset, optional
        The robustness-by-simulation runs.
    """

    maps: xr.Dataset | None = None
    regions: xr.Dataset | None = None
    refinement: pd.DataFrame | None = None
    gaits: dict[float, pd.DataFrame] | None = None
    transitions: TransitionStudy | None = None
    hopping: HopCycle | None = None
    sensitivity: pd.DataFrame | None = None
    monte_carlo: list | None = None


class Stage(Enum):
    """A stage of a reproduction: its name in the report and logs, and the ``StudyResults``
    field its result fills (None: it only writes figures and tables, or belongs to the
    Seyfarth reproduction, ``seyfarth_report``, whose results are ``SeyfarthResults``)."""

    MAPS = ("maps", "maps")
    REGIONS = ("regions", "regions")
    REGION_FIGURES = ("region figures", None)
    REFINEMENT = ("interval refinement", "refinement")
    GAITS = ("symmetric gaits", "gaits")
    GAIT_FIGURES = ("gait figures", None)
    TRANSITIONS = ("transitions", "transitions")
    HOPPING = ("hopping", "hopping")
    PHASE = ("phase analysis", None)
    SENSITIVITY = ("sensitivity", "sensitivity")
    MONTE_CARLO = ("robustness by simulation", "monte_carlo")
    RETRACTION = ("swing-leg retraction", None)
    FINER_GRID = ("claims on a finer grid", None)
    CLAIMS = ("claims", None)
    CLAIMS_BY_PRESET = ("claims by preset", None)
    APEX_FIXED_POINTS = ("apex fixed points", None)
    APEX_RETURN_MAPS = ("return maps and attraction", None)
    APEX_RUNS = ("runs to steady state", None)
    APEX_STIFFNESS = ("leg stiffness", None)
    APEX_SURFACE = ("return-map surface", None)
    SEYFARTH_FINER = ("their claims on finer scans", None)
    SEYFARTH_CLAIMS = ("their claims", None)

    @property
    def label(self) -> str:
        """The stage's name in the report, the console and ``stages.log``."""
        return self.value[0]

    @property
    def field(self) -> str | None:
        """The ``StudyResults`` field this stage fills, or None."""
        return self.value[1]


def study_results(results: dict[Stage, Any]) -> StudyResults:
    """The ``StudyResults`` of the stages that ran: ``{Stage: result}``."""
    return StudyResults(**{stage.field: result for stage, result in results.items()
                           if stage.field is not None})
