"""slipgait: the bipedal spring-loaded inverted pendulum, its step map, robust gaits and
walk-run transitions (Martinez Salazar, Carbajal & Ivanenko)."""

from importlib.metadata import PackageNotFoundError, version

from .kernels.codes import EventKind, Outcome, Phase
from .params import SLIPParams, SolverOptions
from .step import StepResult, simulate, step, step_batch
from .trajectory import Trajectory

try:
    __version__ = version("slipgait")
except PackageNotFoundError:  # running from a source tree without installation
    __version__ = "0.0.0+unknown"

__all__ = [
    "EventKind",
    "Outcome",
    "Phase",
    "SLIPParams",
    "SolverOptions",
    "StepResult",
    "Trajectory",
    "__version__",
    "simulate",
    "step",
    "step_batch",
]
