"""Integer codes shared by the kernels and the Python API: step outcomes, touchdown rules,
phases, events, swing-leg laws (whose angles are ``model.swing_leg_angle``'s branches). Here,
not beside the laws, because this module needs no numba: the command line imports the codes
and starts without it (``slipgait --help`` in 0.24 s, 0.44 s with numba).

Plain ``IntEnum`` classes, usable as constants inside numba code. The integer values are stable:
they are stored in return maps on disk, so never renumber a member, only add new ones.
"""

import re
from enum import IntEnum


class Outcome(IntEnum):
    """Result of one step of the map P_alpha on the section S (docs/model.md).

    Gaits are positive and below 10; failures are 10 and above.
    """

    WALK = 1
    """Double stance entered with the body descending (v_y < 0 at touchdown)."""
    GROUNDED_RUN = 2
    """Double stance entered with the body rising (v_y > 0 at touchdown)."""
    RUN = 3
    """The stance leg lifted off before the swing leg touched down: a flight phase."""
    FALL = 10
    """The body reached the ground (y <= 0), or never came down to the touchdown height."""
    BACKWARDS = 11
    """The forward speed reached zero (or was zero on S: the leg vertical for ever)."""
    NO_LOAD_TOUCHDOWN = 12
    """The swing leg reached the ground while it could not load (the ``first-crossing``
    rule)."""
    FRONT_LIFTOFF = 13
    """In double stance the front leg reached its rest length first."""
    DOUBLE_TO_FLIGHT = 14
    """In double stance both legs reached their rest length at once."""
    LIFTOFF_BEFORE_MIDSTANCE = 15
    """The new stance leg reached its rest length before the body was above its foot."""
    TIMEOUT = 16
    """The step did not finish within ``SolverOptions.max_time_s``."""
    INFEASIBLE = 17
    """The start state is outside the feasible region of S at this energy (not computed)."""
    LANDING_PAST_VERTICAL = 18
    """The swing leg reached the ground turned past the vertical (a landing angle above 90°
    from the horizontal, the foot behind the body): a leg never lands there, whatever the
    touchdown rule (docs/model.md, 'Swing-leg laws')."""
    NO_APEX = 19
    """The stance leg lifted off with the body not rising (v_y ≤ 0): no flight apex follows
    (the apex map of running only, ``apexmap.apex_map``)."""

    @property
    def is_gait(self) -> bool:
        """True for WALK, GROUNDED_RUN and RUN."""
        return self < 10

    @property
    def label(self) -> str:
        """Lower-case name with spaces, for tables and legends (e.g. ``"grounded run"``)."""
        return self.name.lower().replace("_", " ")

    def __str__(self) -> str:
        """The label: ``print(res.outcome)`` shows ``walk``, not ``1`` (``int()`` gives the
        code)."""
        return self.label


class Spelled(IntEnum):
    """Codes that users write as words: ``FIRST_CROSSING`` is ``"first-crossing"``."""

    @property
    def spelling(self) -> str:
        """The code as users write it (e.g. ``"first-crossing"``)."""
        return self.name.lower().replace("_", "-")

    @classmethod
    def from_spelling(cls, spelling: str) -> "Spelled":
        """The member written as ``spelling`` (``ValueError`` for an unknown one)."""
        for member in cls:
            if member.spelling == spelling:
                return member
        words = re.sub(r"(?<!^)(?=[A-Z])", " ", cls.__name__).lower()  # "touchdown rule"
        raise ValueError(f"unknown {words} {spelling!r}; one of "
                         f"{[member.spelling for member in cls]}.")


class TouchdownRule(Spelled):
    """When the swing leg touches down (docs/model.md; ``SLIPParams.touchdown_rule``)."""

    LOADING = 0
    """At the first crossing of the touchdown height at which the leg would load; crossings at
    which it could not are passed over."""
    FIRST_CROSSING = 1
    """At the first crossing of the touchdown height; a leg that cannot load there fails the
    step (``Outcome.NO_LOAD_TOUCHDOWN``)."""
    FALLING = 2
    """At the first crossing of the touchdown height while the body descends."""


class Phase(IntEnum):
    """Contact phase of the body at a trajectory sample."""

    FLIGHT = 0
    SINGLE_STANCE = 1
    DOUBLE_STANCE = 2


class EventKind(IntEnum):
    """Kinds of event recorded in a trajectory's events table."""

    MIDSTANCE = 0
    """The body is above the stance foot: a state on S (also the start of each step)."""
    TOUCHDOWN = 1
    """The swing leg touches down from single stance: double stance begins."""
    LIFTOFF = 2
    """The stance leg lifts off from single stance: flight begins."""
    FLIGHT_TOUCHDOWN = 3
    """A leg touches down from flight: single stance begins."""
    REAR_LIFTOFF = 4
    """The rear leg lifts off from double stance: single stance on the front leg begins."""
    FAILURE = 5
    """The step failed; the outcome says how."""


class SwingLaw(Spelled):
    """How the swing leg moves until it lands (docs/model.md, 'Swing-leg laws';
    ``SLIPParams.swing_law``): each law's angle is a branch of ``model.swing_leg_angle``; its
    coefficient is the ``SLIPParams`` field that names it in ``swing_laws``. The codes are
    stored with maps on disk: never renumber a member, only add new ones."""

    HELD = 0
    """Held at the angle of attack α chosen on S (the paper's leg)."""
    RETRACT = 1
    """Turning at the retraction rate ω from S: α + ω·t."""
    RETRACT_FROM_APEX = 2
    """Held until the apex of a flight, then turning at ω: α + ω·τ with τ the time since the
    apex of the ballistic arc (Seyfarth, Geyer & Herr 2003); held in a step without flight."""
    FEEDBACK = 3
    """Set by the body's vertical speed: α + c·v_y, with the gain c."""
