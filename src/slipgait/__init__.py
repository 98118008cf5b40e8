"""slipgait: the bipedal spring-loaded inverted pendulum, its step map, robust gaits and
walk-run transitions (Martinez Salazar, Carbajal & Ivanenko)."""

from ._version import __version__
from .kernels.codes import EventKind, Outcome, Phase
from .maps import Grid, compute_maps
from .params import SLIPParams, SolverOptions
from .regions import compute_regions
from .step import StepResult, simulate, step, step_angles, step_batch
from .trajectory import Trajectory

__all__ = [
    "EventKind",
    "Grid",
    "Outcome",
    "Phase",
    "SLIPParams",
    "SolverOptions",
    "StepResult",
    "Trajectory",
    "__version__",
    "compute_maps",
    "compute_regions",
    "simulate",
    "step",
    "step_angles",
    "step_batch",
]
