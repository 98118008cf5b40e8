"""Model parameters and solver options: frozen dataclasses, validated at construction.

Owns every number that defines the model or the numerics; no other module keeps constants of
its own. Knows nothing of kernels (only the codes, ``codes.py``), grids or files.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from .codes import TouchdownRule, same_spelling

TOUCHDOWN_RULES = tuple(rule.spelling for rule in TouchdownRule)
"""Names of the swing-leg touchdown rules (docs/model.md): ``TouchdownRule`` spelled out
("loading", "first-crossing", "falling"), in the order of their codes."""


def check_number(name: str, value: float, unit: str, low: float, high: float,
                 low_allowed: bool = False) -> float:
    """``value`` as a float, after checking that it is a finite real number (numpy's included:
    a stiffness from ``np.arange``) with ``low < value <= high`` (``low <= value`` with
    ``low_allowed``).

    Raises
    ------
    TypeError
        For text, booleans and other objects.
    ValueError
        For a non-finite value or one out of range.
    """
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise TypeError(f"`{name}` must be a real number [{unit}], got {value!r}.")
    above_low = low <= value if low_allowed else low < value
    if not math.isfinite(value) or not (above_low and value <= high):
        interval = f"{'[' if low_allowed else '('}{low:g}, {high:g}]"
        raise ValueError(f"`{name}` must be a finite number in {interval} {unit}, got {value!r}.")
    return float(value)


def as_real_array(name: str, value: object, unit: str) -> np.ndarray:
    """``value`` as a float array; ``TypeError`` naming it unless it holds real numbers.

    Text (``E="820"``), booleans and other objects are refused rather than converted.
    """
    raw = np.asarray(value)
    if raw.dtype.kind not in "iuf":
        raise TypeError(f"`{name}` must be a real number or an array of them [{unit}], got "
                        f"{value!r}.")
    return raw.astype(float)


MAX_RETRACTION_RATE = 2000.0
"""Fastest swing-leg retraction a model may have [deg/s]: a leg that turns by more than a
right angle in under 0.05 s (a short double stance) is no longer a swing leg."""
PRESETS = {"paper": {}, "paper-calibrated": {"k": 18_000.0}}
"""Named parameter sets: field → value, the rest from the defaults. ``paper-calibrated`` is the
best leg stiffness of the calibration (``slipgait calibrate``; screening 10–40 kN/m and
16–22 kN/m on the quick grid, confirmed on the paper grid: see the README)."""
MAX_LIST_ITEMS = 10_000
"""Most numbers a list or range given as text may expand to (``parse_numbers``): a typo such as
``780:900:1e-3`` is an error, not 120 001 maps."""


def parse_numbers(text: str, name: str, unit: str) -> np.ndarray:
    """Numbers from ``"780:900:10"`` (start:stop:step, inclusive) or ``"780, 800"``.

    Parameters
    ----------
    text : str
        The text given by the user.
    name : str
        The argument's name, for messages.
    unit : str
        Its unit, for messages.

    Raises
    ------
    ValueError
        If an item is not a finite number, an item is empty (``"69,,70"``), the range is empty or
        its step not positive, or the text expands to more than ``MAX_LIST_ITEMS`` numbers.
    """
    if not isinstance(text, str):
        raise TypeError(f"`{name}` must be a string of numbers [{unit}], got {text!r}.")
    form = f"`{name}` must be 'start:stop:step' or comma-separated numbers [{unit}]"
    try:
        if ":" in text:
            start, stop, step = (float(part) for part in text.split(":"))
        else:
            values = [float(part) for part in text.split(",")]
    except ValueError as err:  # a non-number or an empty item
        raise ValueError(f"{form}, got {text!r}.") from err
    if ":" in text:
        if not all(map(math.isfinite, (start, stop, step))):  # inf: no count to take
            raise ValueError(f"{form} (finite), got {text!r}.")
        span = (stop - start) / step if step > 0 else -1.0
        count = math.floor(span + 1e-9) + 1 if span < 1e15 else math.inf  # 1:1e308:1e-308
    else:
        count = len(values)
    if not 1 <= count <= MAX_LIST_ITEMS:
        raise ValueError(f"{form} giving 1 to {MAX_LIST_ITEMS} values, got {text!r}"
                         + ("." if count <= 0 else " (more than 1e15 values)." if count == math.inf
                            else f" ({count} values)."))
    numbers = start + step * np.arange(count) if ":" in text else np.array(values)
    if not np.all(np.isfinite(numbers)):
        raise ValueError(f"{form} (finite), got {text!r}.")
    return numbers


def parse_distinct(values: ArrayLike | str, name: str, unit: str) -> np.ndarray:
    """Distinct numbers from a sequence, or from text as ``parse_numbers`` reads it.

    Parameters
    ----------
    values : array_like or str
        What the user gave.
    name : str
        What the argument is called in messages, as in ``parse_numbers``.
    unit : str
        Its unit there.

    Raises
    ------
    ValueError
        If the text is malformed (``parse_numbers``), nothing is given, a number is not
        finite, or a number is given twice (each is one row of what is computed).
    """
    if isinstance(values, str):
        numbers = parse_numbers(values, name, unit)
    else:
        numbers = np.atleast_1d(as_real_array(name, values, unit))
    if numbers.size == 0:
        raise ValueError(f"`{name}` needs at least one value [{unit}].")
    unique, counts = np.unique(numbers, return_counts=True)
    if np.any(counts > 1):
        raise ValueError(f"`{name}` lists {unique[counts > 1][0]:g} {unit} more than once; give "
                         "each value once.")
    return numbers


def check_instance(value: object, kind: type, name: str, default: object = None) -> Any:
    """``value`` if it is a ``kind``; ``default()`` (or ``kind()``) for None; else ``TypeError``.

    The one check of the parameter objects (``SLIPParams``, ``SolverOptions``, ``Grid``) that
    public functions take, so that ``params="paper"`` is a clear error, not an AttributeError.
    """
    if value is None:
        return (default or kind)()
    if not isinstance(value, kind):
        raise TypeError(f"`{name}` must be a {kind.__name__} (or None for the default), got "
                        f"{value!r}.")
    return value


@dataclass(frozen=True)
class SLIPParams:
    """Physical parameters of the bipedal SLIP model.

    The defaults are the paper's preset (``SLIPParams.paper()``). Variants come from
    ``dataclasses.replace(p, k=25_000.0)``, never from mutation.

    Parameters
    ----------
    m : float
        Point mass of the body [kg], in (0, 10 000].
    k : float
        Stiffness of each leg spring [N/m], in (0, 1e7].
    r0 : float
        Rest length of each leg [m], in (0, 10].
    g : float
        Gravitational acceleration [m/s^2], in (0, 100].
    touchdown_rule : str
        When the swing leg touches down during single stance (docs/model.md):
        ``"loading"`` (default) at any crossing of the touchdown height at which the new leg
        would be compressed; ``"first-crossing"`` at any crossing, a non-loading one failing as
        ``NO_LOAD_TOUCHDOWN``; ``"falling"`` only while the body descends (no grounded running).
    retraction_rate : float
        Swing-leg retraction rate ω [deg/s], in [0, 2000]: the swing leg's angle from the
        horizontal grows as α + ω·t from the start of the step on S until it touches down
        (docs/model.md, 'Swing-leg retraction'). 0 (default) is the paper's leg, held at α.

    Raises
    ------
    ValueError
        If a number is non-finite or out of its range, or the rule is unknown.

    Examples
    --------
    >>> p = SLIPParams()
    >>> p.m, p.k, p.r0, p.g
    (80.0, 20000.0, 1.0, 9.81)
    >>> round(p.minimum_energy, 2)
    769.4
    """

    m: float = 80.0
    k: float = 20_000.0
    r0: float = 1.0
    g: float = 9.81
    touchdown_rule: str = "loading"
    retraction_rate: float = 0.0

    def __post_init__(self) -> None:
        for name, unit, high in (("m", "kg", 1e4), ("k", "N/m", 1e7), ("r0", "m", 10.0),
                                 ("g", "m/s^2", 100.0)):  # stored as floats: one cache key
            object.__setattr__(self, name, check_number(name, getattr(self, name), unit, 0.0,
                                                        high))
        rule = same_spelling(self.touchdown_rule, TOUCHDOWN_RULES)
        if rule is None:
            raise ValueError(
                f"`touchdown_rule` must be one of {TOUCHDOWN_RULES}, got {self.touchdown_rule!r}."
            )
        object.__setattr__(self, "touchdown_rule", rule)  # one spelling: '-' and '_' alike
        object.__setattr__(self, "retraction_rate", check_number(
            "retraction_rate", self.retraction_rate, "deg/s", 0.0, MAX_RETRACTION_RATE,
            low_allowed=True))
        if self.m * self.g / self.k >= self.r0:
            raise ValueError(
                f"The legs cannot carry the body: static compression m*g/k = "
                f"{self.m * self.g / self.k:g} m is not below `r0` = {self.r0!r} m; "
                "raise `k` or `r0`."
            )

    @classmethod
    def paper(cls) -> SLIPParams:
        """The preset of the paper: 80 kg, 20 000 N/m, 1 m, 9.81 m/s^2."""
        return cls()

    @classmethod
    def preset(cls, name: str) -> SLIPParams:
        """A named parameter set of ``PRESETS``: ``"paper"`` (the default, never tuned) or
        ``"paper-calibrated"`` (the leg stiffness that best reproduces the paper's claims,
        from the calibration study in the README).

        Raises
        ------
        ValueError
            For an unknown name.
        """
        known = same_spelling(name, PRESETS)
        if known is None:
            raise ValueError(f"`preset` must be one of {', '.join(PRESETS)}, got {name!r}.")
        return cls(**PRESETS[known])

    @property
    def minimum_energy(self) -> float:
        """Lowest total energy with a non-empty section S [J].

        The body at rest on a vertical, statically compressed leg:
        ``m*g*r0 - (m*g)**2 / (2*k)``.
        """
        weight = self.m * self.g
        return weight * self.r0 - weight**2 / (2.0 * self.k)

    def as_dict(self) -> dict:
        """Fields as a plain dict (for metadata and cache keys)."""
        return asdict(self)

    def as_attrs(self) -> dict:
        """Fields as the global attributes of a written dataset: ``param_<field>``."""
        return {f"{ATTRS_PREFIX}{name}": value for name, value in self.as_dict().items()}

    @classmethod
    def from_attrs(cls, attrs: dict) -> SLIPParams:
        """The parameters a dataset was computed with, from its ``param_<field>`` attributes
        (``as_attrs``); fields it does not carry take their defaults.

        Raises
        ------
        ValueError
            If it carries none (it is not a slipgait dataset), or a field is out of range.
        """
        fields = {name: attrs[f"{ATTRS_PREFIX}{name}"] for name in cls.__dataclass_fields__
                  if f"{ATTRS_PREFIX}{name}" in attrs}
        if not fields:
            raise ValueError("The dataset carries no model parameters (param_m, param_k, ...): "
                             "pass them explicitly.")
        return cls(**fields)


ATTRS_PREFIX = "param_"
"""Prefix of the model parameters among a dataset's attributes (``SLIPParams.as_attrs``)."""


@dataclass(frozen=True)
class SolverOptions:
    """Numerical options of the step-map integrator.

    Parameters
    ----------
    rtol : float
        Relative tolerance of the adaptive DOP853 step (Dormand–Prince 8(5,3)), in
        [1e-14, 1e-3]. The
        default 1e-10 keeps the step map within 1e-8 of a DOP853 reference at 1e-12 and the
        energy error of a step below 1e-9 of E (both are tested).
    atol : float
        Absolute tolerance [SI units of each state component], in (0, 1e-3]. 1e-12 stays below
        rtol·|state| for the state sizes here (~1 m, ~1 m/s), so rtol governs.
    max_step_s : float
        Largest integration step [s], in (0, 1]. Bounds the step so that an event function
        cannot cross zero and back inside one step unseen (guards whose rate changes sign in a
        step are also split at the extremum); the default 0.05 s is about the shortest phase
        (double stance).
    max_time_s : float
        Longest simulated time of one step on S [s] before it counts as ``TIMEOUT``, in (0, 1000].
        Steps at the paper's energies last under 1 s.
    """

    rtol: float = 1e-10
    atol: float = 1e-12
    max_step_s: float = 0.05
    max_time_s: float = 10.0

    def __post_init__(self) -> None:
        for name, unit, low, high in (("rtol", "(relative)", 1e-14 * (1 - 1e-12), 1e-3),
                                      ("atol", "(absolute)", 0.0, 1e-3),
                                      ("max_step_s", "s", 0.0, 1.0),
                                      ("max_time_s", "s", 0.0, 1000.0)):
            object.__setattr__(self, name, check_number(name, getattr(self, name), unit, low,
                                                        high))

    def as_dict(self) -> dict:
        """Fields as a plain dict (for metadata and cache keys)."""
        return asdict(self)
