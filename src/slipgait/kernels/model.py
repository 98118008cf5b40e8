"""The model as the kernels take it: its record and the two laws the kernels call (numba, SI
units, radians).

- The **swing-leg law** (``swing_leg_angle``): the angle of the leg in swing and its rate at
  time t of the step, by the law's code (``codes.SwingLaw``) and its coefficient.
- The **leg law** (``leg_force``): the force of a leg in stance from the body's full state,
  positions and velocities: a massless linear spring, with a parallel damper when
  ``leg_damping`` > 0.

Nothing here knows of guards, phases or recording (``dynamics.py``, ``stepmap.py``). Adding a
swing-leg law or a leg law: the recipe in docs/development.md, 'A new swing-leg law'.
"""

import math
from typing import NamedTuple

from numba import njit
from numba.extending import overload

from .codes import SwingLaw


HELD = int(SwingLaw.HELD)
RETRACT = int(SwingLaw.RETRACT)
RETRACT_FROM_APEX = int(SwingLaw.RETRACT_FROM_APEX)
FEEDBACK = int(SwingLaw.FEEDBACK)
IN_FLIGHT = 0
"""``n_legs`` of a phase without a leg in stance."""


class Model(NamedTuple):
    """The model as the kernels take it (numba types it as a tuple of four floats, an integer
    and two floats).

    Build it with floats where floats are due (``step.kernel_model`` does): integers would
    compile another specialisation of every kernel, with integer arithmetic where it matters.
    """

    m: float
    """Body mass [kg]."""
    k: float
    """Leg stiffness [N/m]."""
    r0: float
    """Leg rest length [m]."""
    g: float
    """Gravity [m/s²]."""
    swing_law: int = HELD
    """``SwingLaw`` code of the swing leg."""
    swing_coefficient: float = 0.0
    """The swing-leg law's coefficient: the retraction rate ω [rad/s] of ``RETRACT`` and
    ``RETRACT_FROM_APEX``, the gain c [rad per m/s] of ``FEEDBACK``; 0 holds the leg."""
    leg_damping: float = 0.0
    """Damping coefficient c of each leg [N·s/m], in parallel with its spring; 0 is the paper's
    undamped leg."""


class HeldModel(Model):
    """A ``Model`` whose swing leg is held (``HELD``, or a coefficient of 0), built by
    ``step.kernel_model``: numba types it apart, so every kernel compiled for it knows that
    ``swing_leg_moves`` is false and leaves the moving laws' code out (with it compiled in,
    unused, the held leg's paper-grid map took 1.11–1.17× as long; docs/numerics.md)."""

    __slots__ = ()


def swing_leg_moves(model):
    """Whether the swing leg's angle changes during a step (a law other than ``HELD`` with a
    coefficient other than 0): a held leg lands where the flight parabola meets r0·sin α, in
    closed form, and its touchdown guard needs no trigonometry. In the kernels, false at
    compile time for a ``HeldModel``."""
    return model.swing_law != HELD and model.swing_coefficient != 0.0


@overload(swing_leg_moves)
def _swing_leg_moves_compiled(model):
    """``swing_leg_moves`` in numba: a constant for a ``HeldModel``, else read from the
    record."""
    if model.instance_class is HeldModel:
        return lambda model: False
    return lambda model: model.swing_law != HELD and model.swing_coefficient != 0.0


@njit(cache=True, inline="always")
def swing_leg_angle(alpha, t, x, y, vx, vy, feet, n_legs, model):
    """Angle of the swing leg from the horizontal [rad] and its rate [rad/s] at time ``t`` [s]
    of the step, with the body at ``(x, y)`` moving at ``(vx, vy)`` in stance on
    ``feet[:n_legs]`` (``IN_FLIGHT``: none).

    ``alpha`` [rad] is the angle chosen on S; ``model.swing_coefficient`` is the law's
    coefficient (``Model``). The laws (docs/model.md, 'Swing-leg laws'):

    - ``HELD``: α;
    - ``RETRACT``: α + ω·t, turning from S;
    - ``RETRACT_FROM_APEX``: in flight α + ω·τ, τ = max(0, −v_y/g) the time since the apex of
      the ballistic arc (the leg is held while the body rises); α in stance (a step without
      flight has no apex);
    - ``FEEDBACK``: α + c·v_y, whose rate c·a_y takes the body's vertical acceleration.
    """
    law, coefficient = model.swing_law, model.swing_coefficient
    if law == RETRACT:
        return alpha + coefficient * t, coefficient
    if law == RETRACT_FROM_APEX:
        if n_legs == IN_FLIGHT and vy < 0.0:
            return alpha + coefficient * (-vy / model.g), coefficient
        return alpha, 0.0
    if law == FEEDBACK:
        ay = -model.g if n_legs == IN_FLIGHT else acceleration(x, y, vx, vy, feet, n_legs,
                                                               model)[1]
        return alpha + coefficient * vy, coefficient * ay
    return alpha, 0.0


@njit(cache=True, inline="always")
def leg_length(x, y, foot):
    """Distance from the foot at ``(foot, 0)`` to the body at ``(x, y)`` [m]."""
    return math.sqrt((x - foot) ** 2 + y * y)


@njit(cache=True, inline="always")
def leg_force(x, y, vx, vy, foot, model):
    """Force of a stance leg on the body at ``(x, y)`` moving at ``(vx, vy)`` [N], as
    ``(fx, fy)``.

    Along the leg, magnitude ``k·(r0 − L) − c·L'`` with L' the leg's rate of lengthening and
    c = ``model.leg_damping`` (a massless spring, with a damper in parallel when c > 0). That
    it only pushes is enforced by the lift-off guard, which ends the contact where it reaches
    zero (``L = r0`` without damping); the force is not clipped to zero because a kink would
    make the error estimate of every step that straddles the lift-off reject it down to tiny
    steps. Trial stages past the lift-off see the smooth continuation, and the located event
    lies where both agree.
    """
    length = leg_length(x, y, foot)
    if model.leg_damping == 0.0:
        scale = model.k * (model.r0 - length) / length
    else:
        rate = ((x - foot) * vx + y * vy) / length
        scale = (model.k * (model.r0 - length) - model.leg_damping * rate) / length
    return scale * (x - foot), scale * y


@njit(cache=True, inline="always")
def acceleration(x, y, vx, vy, feet, n_legs, model):
    """Acceleration ``(ax, ay)`` [m/s²] of the body at ``(x, y)`` moving at ``(vx, vy)`` in
    stance on ``feet[:n_legs]``."""
    fx_total = 0.0
    fy_total = 0.0
    for i in range(n_legs):
        fx, fy = leg_force(x, y, vx, vy, feet[i], model)
        fx_total += fx
        fy_total += fy
    return fx_total / model.m, fy_total / model.m - model.g
