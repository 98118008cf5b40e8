"""slipgait: the bipedal spring-loaded inverted pendulum, its step map, robust gaits and
walk-run transitions (Martinez Salazar, Carbajal & Ivanenko).

The public names are re-exported lazily (PEP 562), so that ``import slipgait.cli`` (and
``slipgait --help``) does not load numba, xarray and pandas before they are needed.
"""

import sys
import types
from importlib import import_module

from ._version import __version__

_EXPORTS = {
    "EventKind": ".codes", "Gait": ".codes", "Outcome": ".codes", "Phase": ".codes",
    "Grid": ".maps", "compute_maps": ".maps",
    "SLIPParams": ".params", "SolverOptions": ".params",
    "compute_regions": ".regions", "MembershipRule": ".gridsets",
    "StepResult": ".step", "simulate": ".step", "step": ".step", "step_angles": ".step",
    "step_batch": ".step",
    "apex_step": ".apex", "apex_energy": ".apex", "apex_fixed_points": ".apex",
    "apex_basin": ".apex", "iterate_apex": ".apex", "apex_path": ".apex",
    "Trajectory": ".trajectory",
    "symmetric_gaits": ".gaits", "symmetric_gaits_by_energy": ".gaits",
    "plan_transition": ".transitions", "transition_lengths": ".transitions",
    "find_hopping": ".transitions", "monte_carlo": ".montecarlo", "sweep": ".sweeps",
    "calibrate": ".calibration", "reproduce": ".report",
    "load_recording": ".analysis", "analyze_phase": ".analysis",
    "detect_touchdowns": ".analysis", "sample_recording": ".samples",
}
"""Public name → the module that defines it: the model, the step map and maps, and every
analysis of the guide, so that ``import slipgait as sg`` is all a notebook needs."""
SUBMODULES = ("plot", "tables")
"""Submodules reachable as attributes without an import: ``sg.plot.region_plane_figure``."""

__all__ = sorted([*_EXPORTS, *SUBMODULES, "__version__"])


def __getattr__(name: str):
    if name in SUBMODULES:
        return import_module(f".{name}", __name__)
    if name not in _EXPORTS:
        raise AttributeError(f"module 'slipgait' has no attribute {name!r}")
    value = getattr(import_module(_EXPORTS[name], __name__), name)
    globals()[name] = value  # later look-ups skip this function
    return value


def __dir__() -> list[str]:
    return sorted([*globals(), *_EXPORTS, *SUBMODULES])


class _Package(types.ModuleType):
    """The package module. Importing a submodule binds it to its name here (``slipgait.step``
    the module), which would hide the function ``step`` of the same name; such a binding is
    ignored, so the public name stays the function, as with eager imports."""

    def __setattr__(self, name: str, value) -> None:
        if name in _EXPORTS and isinstance(value, types.ModuleType):
            return
        super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Package
