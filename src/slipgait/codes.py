"""Names and integer codes of the API: step outcomes, touchdown rules, swing-leg laws, gaits,
contact phases, event kinds.

``Outcome``, ``TouchdownRule``, ``Phase``, ``EventKind`` and ``SwingLaw`` are defined in
``kernels.codes`` (the kernels compile them in as constants; that module needs no numba, so
the command line starts without it); everything above the step/maps/gridsets layer imports
them from here, so that no other module reaches into ``kernels``. Their values are stable:
they are stored in return maps on disk. ``Gait`` is the
one spelling of the gait names used in region variables (``robust_grounded_run``), tables,
figures and arguments.
"""

from __future__ import annotations

from collections.abc import Iterable
from enum import StrEnum

from .kernels.codes import EventKind, Outcome, Phase, SwingLaw, TouchdownRule

__all__ = ["EventKind", "Gait", "Outcome", "Phase", "SwingLaw", "TouchdownRule", "PAPERS",
           "POLICIES", "STRATEGIES", "same_spelling"]

STRATEGIES = ("froude", "hip", "hip-ratio")
"""How a planned transition pairs its start and target gaits (``transitions.plan_transition``):
the same Froude number, the same hip excursion, or a hip excursion ratio."""
PAPERS = ("martinez-salazar", "seyfarth2003")
"""The papers ``reproduce`` reproduces: this package's (Martinez Salazar, Carbajal &
Ivanenko) and Seyfarth, Geyer & Herr (2003), on the apex map (``seyfarth_report``)."""
POLICIES = ("interval", "symmetric")
"""How a Monte Carlo walker picks its angles (``montecarlo.monte_carlo``)."""
CALIBRATION_PARAMETERS = {"k": ("leg stiffness", "N/m")}
"""Parameters that can be calibrated (``calibration.calibrate``): name → (description, unit).
m·g·r0 is pinned near 785 J by the paper's lowest energy (S must be non-empty at 780 J), so k
is the free one."""


def same_spelling(value: object, names: Iterable[str]) -> str | None:
    """The name of ``names`` that ``value`` spells, '-' and '_' read alike
    (``"grounded-run"`` is ``"grounded_run"``, ``"first_crossing"`` ``"first-crossing"``), or
    None."""
    if not isinstance(value, str):
        return None
    key = value.replace("_", "-")
    return next((name for name in names if name.replace("_", "-") == key), None)


class Gait(StrEnum):
    """A gait of the step map: its name is its value (``Gait.GROUNDED_RUN == "grounded_run"``).

    The one spelling of a gait everywhere: region variables (``robust_grounded_run``), table
    columns, figure styles (``figures.style.GAIT_COLOURS``) and arguments. Adding a gait: give
    it an ``Outcome`` code in ``kernels/codes.py`` (the next free one below the failures) and
    the phase of ``kernels/stepmap.py`` that ends in it (the recipe there), a member here of
    the same name with ``noun``, and a colour in ``GAIT_COLOURS``; the regions, symmetric gaits
    and their figures iterate over ``Gait`` and pick it up.
    """

    WALK = "walk"
    GROUNDED_RUN = "grounded_run"
    RUN = "run"

    @property
    def outcome(self) -> Outcome:
        """The step outcome of this gait."""
        return Outcome[self.name]

    @property
    def label(self) -> str:
        """Words for tables and legends (``"grounded run"``)."""
        return self.outcome.label

    @property
    def noun(self) -> str:
        """The gait as a noun for titles (``"grounded running"``)."""
        return {"WALK": "walking", "GROUNDED_RUN": "grounded running", "RUN": "running"}[
            self.name]

    @classmethod
    def parse(cls, value: object, choices: Iterable[Gait] | None = None,
              name: str = "gait") -> Gait:
        """``value`` as a ``Gait`` among ``choices`` (all gaits by default): the member or its
        name, '-' and '_' alike (``"grounded-run"``); anything else is a ``ValueError`` naming
        the argument and the choices."""
        allowed = tuple(cls) if choices is None else tuple(choices)
        spelled = same_spelling(value, [gait.value for gait in allowed])
        if spelled is not None:
            return cls(spelled)
        raise ValueError(f"`{name}` must be one of {[gait.value for gait in allowed]}, "
                         f"got {value!r}.")
