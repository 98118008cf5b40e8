"""Model parameters and solver options: frozen dataclasses, validated at construction.

Owns every number that defines the model or the numerics; no other module keeps constants of
its own. Knows nothing of kernels (only the codes, ``codes.py``), grids or files.
"""

from __future__ import annotations

import functools
import math
import numbers
from dataclasses import InitVar, asdict, dataclass, field, fields, replace
from typing import Any

import numpy as np

from .codes import SwingLaw, TouchdownRule, same_spelling

TOUCHDOWN_RULES = tuple(rule.spelling for rule in TouchdownRule)
"""Names of the swing-leg touchdown rules (docs/model.md): ``TouchdownRule`` spelled out
("loading", "first-crossing", "falling"), in the order of their codes."""
SWING_LAWS = tuple(law.spelling for law in SwingLaw)
"""Names of the swing-leg laws (docs/model.md, 'Swing-leg laws'): ``SwingLaw`` spelled out
("held", "retract", "retract-from-apex", "feedback"), in the order of their codes."""


def swing_coefficient_fields() -> dict[str, tuple[str, ...]]:
    """The ``SLIPParams`` fields that are swing-leg laws' coefficients, each with the laws it
    serves (its ``swing_laws``): ``{"retraction_rate": ("retract", "retract-from-apex"),
    ...}``. The first law is the one the coefficient alone implies."""
    return {spec.name: spec.metadata["swing_laws"] for spec in fields(SLIPParams)
            if spec.metadata["swing_laws"]}


def coefficient_field(law: str) -> str | None:
    """The ``SLIPParams`` field holding the coefficient of the swing-leg law spelled ``law``
    (``"retract"`` → ``"retraction_rate"``), None for the held leg."""
    return next((name for name, laws in swing_coefficient_fields().items() if law in laws),
                None)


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
MAX_SWING_GAIN = 90.0
"""Largest gain of the feedback swing-leg law [deg per m/s], either sign: at 90 deg per m/s a
vertical speed of 1 m/s turns the leg by a right angle."""
MAX_LEG_DAMPING = 1e5
"""Largest leg damping [N·s/m]: at 80 kg and 20 kN/m the critical damping of a leg is
2·sqrt(k·m) = 2.5 kN·s/m, so this bounds only typing errors."""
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
    """``value`` if it is a ``kind``; ``default()`` (or the default ``kind()``,
    ``default_instance``) for None; else ``TypeError``.

    The one check of the parameter objects (``SLIPParams``, ``SolverOptions``, ``Grid``) that
    public functions take, so that ``params="paper"`` is a clear error, not an AttributeError.
    """
    if value is None:
        return default() if default else default_instance(kind)
    if not isinstance(value, kind):
        raise TypeError(f"`{name}` must be a {kind.__name__} (or None for the default), got "
                        f"{value!r}.")
    return value


@functools.cache
def default_instance(kind: type) -> Any:
    """``kind()``, built once per type: the parameter objects are frozen dataclasses, so one
    default serves every call. Building ``SLIPParams()`` checks each field (about 45 µs), a
    fifth of a ``step`` that did it on every call with the default model."""
    return kind()


def parameter(default: Any, words: str, unit: str, help: str, *, high: float = math.inf,
              low: float = 0.0, low_allowed: bool = False, kernel: str | None = None,
              choices: tuple[str, ...] | None = None, sweep: bool = False,
              swing_laws: tuple[str, ...] = ()) -> Any:
    """A field of ``SLIPParams`` with what every user of the parameter list reads from it
    (``dataclasses.field(metadata=...)``).

    Parameters
    ----------
    default : object
        The preset's value (the paper's).
    words : str
        The parameter in words with its symbol, for tables and messages ("leg stiffness k").
    unit : str
        Its unit ("N/m"; "" for words).
    help : str
        One sentence for ``--help`` and the docs.
    high : float
        The largest value allowed.
    low : float
        The bound below, which values must exceed (``low < value``), or may equal with
        ``low_allowed``.
    low_allowed : bool
        Whether ``low`` itself is allowed.
    kernel : str, optional
        The field of ``kernels.model.Model`` it fills, converted to SI units and radians
        (``step.kernel_model``); None for a parameter the kernels take otherwise (the rule, the
        swing-leg law and its coefficient).
    choices : tuple of str, optional
        The spellings a word-valued parameter may take.
    sweep : bool
        Whether ``sweeps.sweep`` may vary it.
    swing_laws : tuple of str
        The swing-leg laws (``SwingLaw`` spellings) whose coefficient it is, the one it implies
        alone first (``"retract"`` for a retraction rate); the kernels take it as
        ``Model.swing_coefficient``, in radians.
    """
    return field(default=default, metadata={
        "words": words, "unit": unit, "help": help, "high": high, "low": low,
        "low_allowed": low_allowed, "kernel": kernel, "choices": choices, "sweep": sweep,
        "swing_laws": swing_laws})


@dataclass(frozen=True, eq=False)
class SLIPParams:
    """Physical parameters of the bipedal SLIP model.

    The defaults are the paper's preset (``SLIPParams.paper()``). Variants come from
    ``dataclasses.replace(p, k=25_000.0)``, never from mutation. Each field carries its unit,
    range, help and kernel slot (``parameter``), from which the CLI's options, the cache
    listing, the report banner and the kernels' model record are made: a new parameter is one
    field here (docs/development.md, 'A new swing-leg law').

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
    swing_law : str, optional
        How the swing leg moves until it lands (docs/model.md, 'Swing-leg laws'): ``"held"``
        at α (the paper's), ``"retract"`` as α + ω·t from S, ``"retract-from-apex"`` as
        α + ω·t from the apex of a flight (Seyfarth, Geyer & Herr 2003), ``"feedback"`` as
        α + c·v_y. None (default): ``"retract"`` if ``retraction_rate`` > 0, ``"feedback"``
        if ``swing_gain`` ≠ 0, else ``"held"``. A law whose coefficient is 0 is the held leg
        (``swing_law_name``). ``with_swing_law`` sets a law and its coefficient at once.
    retraction_rate : float
        Swing-leg retraction rate ω [deg/s], in [0, 2000], of the laws ``"retract"`` and
        ``"retract-from-apex"``.
    swing_gain : float
        Gain c of the ``"feedback"`` law [deg per m/s], in [-90, 90].
    leg_damping : float
        Damping c of each leg [N·s/m], in [0, 1e5]: the leg's force is k(r0 − L) − c·L',
        pushing only. 0 (default) is the paper's lossless leg; a damped leg loses energy in
        every step, so return maps refuse it (docs/model.md, 'Leg damping').
    retraction_from : {"S", "apex"}, optional
        Where the retraction clock starts, another spelling of ``swing_law`` (Seyfarth, Geyer
        & Herr's "retraction from the apex"): ``"apex"`` is ``"retract-from-apex"``, ``"S"``
        ``"retract"``. Not stored: the model keeps ``swing_law``.

    Raises
    ------
    ValueError
        If a number is non-finite or out of its range, a rule or law is unknown, or a
        coefficient is given to a law that has another one.

    Examples
    --------
    >>> p = SLIPParams()
    >>> p.m, p.k, p.r0, p.g
    (80.0, 20000.0, 1.0, 9.81)
    >>> round(p.minimum_energy, 2)
    769.4
    >>> SLIPParams(retraction_rate=50.0).swing_law_name
    'retract'
    """

    m: float = parameter(80.0, "body mass m", "kg", "Body mass m [kg].", high=1e4, kernel="m",
                         sweep=True)
    k: float = parameter(20_000.0, "leg stiffness k", "N/m", "Leg stiffness k [N/m].",
                         high=1e7, kernel="k", sweep=True)
    r0: float = parameter(1.0, "leg rest length r0", "m", "Leg rest length r0 [m].",
                          high=10.0, kernel="r0", sweep=True)
    g: float = parameter(9.81, "gravity g", "m/s^2", "Gravity g [m/s^2].", high=100.0,
                         kernel="g")
    touchdown_rule: str = parameter(
        "loading", "touchdown rule", "", "Swing-leg touchdown rule, one of "
        f"{', '.join(TOUCHDOWN_RULES)}.", choices=TOUCHDOWN_RULES)
    swing_law: str | None = parameter(
        None, "swing-leg law", "", "Swing-leg law, one of " + ", ".join(SWING_LAWS) + " "
        "(docs/model.md); by default 'retract' with a retraction rate, 'feedback' with a "
        "swing gain, else 'held' (the paper's).", choices=SWING_LAWS)
    retraction_rate: float = parameter(
        0.0, "swing-leg retraction rate ω", "deg/s", "Swing-leg retraction rate ω [deg/s], "
        "0 to 2000, of the laws 'retract' (α + ω·t from S) and 'retract-from-apex' (from the "
        "apex of a flight); 0: held at α, the paper's.", high=MAX_RETRACTION_RATE,
        low_allowed=True, sweep=True, swing_laws=("retract", "retract-from-apex"))
    swing_gain: float = parameter(
        0.0, "swing gain c", "deg/(m/s)", "Gain c of the 'feedback' swing-leg law, α + c·v_y "
        "[deg per m/s], -90 to 90.", high=MAX_SWING_GAIN, low=-MAX_SWING_GAIN,
        low_allowed=True, swing_laws=("feedback",))
    leg_damping: float = parameter(
        0.0, "leg damping c", "N s/m", "Leg damping c [N s/m], 0 to 1e5: force k(r0 - L) - "
        "c·L', pushing only; a damped leg loses energy, so maps refuse it.",
        high=MAX_LEG_DAMPING, low_allowed=True, kernel="leg_damping")
    retraction_from: InitVar[str | None] = None

    def __post_init__(self, retraction_from: str | None) -> None:
        if retraction_from is not None:
            object.__setattr__(self, "swing_law",
                               self._law_retracting_from(retraction_from))
        for spec in fields(self):
            if spec.metadata["choices"] is None:  # stored as floats: one cache key
                meta = spec.metadata
                object.__setattr__(self, spec.name, check_number(
                    spec.name, getattr(self, spec.name), meta["unit"], meta["low"],
                    meta["high"], meta["low_allowed"]))
        for name, choices in (("touchdown_rule", TOUCHDOWN_RULES), ("swing_law", SWING_LAWS)):
            value = getattr(self, name)
            spelled = same_spelling(value, choices)
            if spelled is None and not (name == "swing_law" and value is None):
                raise ValueError(f"`{name}` must be one of {choices}, got {value!r}.")
            object.__setattr__(self, name, spelled)  # one spelling: '-' and '_' alike
        self._check_swing_coefficients()
        if self.m * self.g / self.k >= self.r0:
            raise ValueError(
                f"The legs cannot carry the body: static compression m*g/k = "
                f"{self.m * self.g / self.k:g} m is not below `r0` = {self.r0!r} m; "
                "raise `k` or `r0`."
            )
        # what equality and the hash compare, made once (as_dict resolves the law)
        object.__setattr__(self, "_identity", tuple(self.as_dict().items()))

    def _law_retracting_from(self, start: str) -> str:
        """The retracting law whose clock starts at ``start`` (``retraction_from``), after
        checking that ``swing_law`` does not name another."""
        laws = {"S": SwingLaw.RETRACT.spelling, "apex": SwingLaw.RETRACT_FROM_APEX.spelling}
        if start not in laws:
            raise ValueError(f"`retraction_from` must be 'S' or 'apex', got {start!r}.")
        law = laws[start]
        if self.swing_law is not None and same_spelling(self.swing_law, (law,)) is None:
            raise ValueError(f"`retraction_from`={start!r} is the swing-leg law {law!r}, but "
                             f"`swing_law` is {self.swing_law!r}; give one of them.")
        return law

    def with_swing_law(self, law: str, coefficient: float = 0.0) -> SLIPParams:
        """This model with the swing-leg law ``law`` at ``coefficient``, in the unit of its
        field (deg/s for a retraction rate, deg per m/s for a gain), every other law's
        coefficient 0.

        Examples
        --------
        >>> SLIPParams().with_swing_law("retract-from-apex", 50.0).describe_swing_law()
        'retract-from-apex, retraction_rate 50 deg/s'
        >>> SLIPParams(retraction_rate=50.0).with_swing_law("held").swing_law_name
        'held'
        """
        spelled = same_spelling(law, SWING_LAWS)
        if spelled is None:
            raise ValueError(f"`swing_law` must be one of {SWING_LAWS}, got {law!r}.")
        name = coefficient_field(spelled)
        if name is None and coefficient != 0.0:
            raise ValueError(f"The swing-leg law {spelled!r} has no coefficient, got "
                             f"{coefficient!r}.")
        changes = dict.fromkeys(swing_coefficient_fields(), 0.0)
        return replace(self, swing_law=spelled,
                       **changes | ({} if name is None else {name: coefficient}))

    def _check_swing_coefficients(self) -> None:
        """Refuse a swing-leg coefficient given to a law that does not take it (a retraction
        rate with the feedback law, a gain with a held leg...)."""
        chosen = self.swing_law or self._law_from_coefficients()
        own = coefficient_field(chosen)
        for name, laws in swing_coefficient_fields().items():
            if name != own and getattr(self, name) != 0.0:
                raise ValueError(f"`{name}` is the coefficient of the swing-leg law "
                                 f"{' or '.join(map(repr, laws))}, not of {chosen!r}; set "
                                 f"`swing_law` to one of them, or `{name}` to 0.")

    def _law_from_coefficients(self) -> str:
        """The swing-leg law a model without ``swing_law`` has: the one whose coefficient is
        set (the first of its ``swing_laws``: ``retract`` for a retraction rate), else
        ``held``."""
        coefficients = swing_coefficient_fields()
        given = [name for name in coefficients if getattr(self, name) != 0.0]
        if len(given) > 1:
            raise ValueError(f"`{given[0]}` and `{given[1]}` belong to different swing-leg "
                             "laws; give one of them, with `swing_law`.")
        return coefficients[given[0]][0] if given else SwingLaw.HELD.spelling

    @property
    def swing_law_name(self) -> str:
        """The swing-leg law this model has: ``swing_law``, or the one its coefficients imply,
        and ``"held"`` for a law whose coefficient is 0 (it never moves the leg)."""
        law = self.swing_law or self._law_from_coefficients()
        coefficient = coefficient_field(law)
        return SwingLaw.HELD.spelling if coefficient is None or getattr(
            self, coefficient) == 0.0 else law

    @property
    def swing_coefficient(self) -> float:
        """The coefficient of the swing-leg law (``swing_law_name``) in its unit (deg/s, deg
        per m/s), 0 for the held leg."""
        name = coefficient_field(self.swing_law_name)
        return 0.0 if name is None else getattr(self, name)

    @property
    def conserves_energy(self) -> bool:
        """Whether a step keeps the model's energy (no leg damping): what return maps, which
        file each image under the energy it started at, assume."""
        return self.leg_damping == 0.0

    def __eq__(self, other: object) -> bool:
        return isinstance(other, SLIPParams) and self._identity == other._identity

    def __hash__(self) -> int:
        return hash(self._identity)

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
        """Fields as a plain dict (for metadata and cache keys), with the swing-leg law as it
        is (``swing_law_name``), so that one model has one key however it was spelled."""
        return asdict(self) | {"swing_law": self.swing_law_name}

    def describe_swing_law(self) -> str:
        """The swing-leg law in words with its coefficient (``"retract-from-apex,
        retraction_rate 50 deg/s"``), or ``"held at α, as in the paper"``."""
        law = self.swing_law_name
        name = coefficient_field(law)
        if name is None:
            return "held at α, as in the paper"
        unit = self.__dataclass_fields__[name].metadata["unit"]
        return f"{law}, {name} {getattr(self, name):g} {unit}"

    def describe(self) -> str:
        """The model in one line for banners and listings: every field, in its unit."""
        return describe_model(self.as_dict())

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


def describe_model(values: dict, changes_only: bool = False) -> str:
    """Model fields (``SLIPParams.as_dict``, or a stored one with fields missing) in one line,
    each in its unit: ``m 80 kg, k 20000 N/m, ..., swing_law held``; a missing field reads
    '?'. With ``changes_only``, only the fields that differ from the paper's preset, or
    ``"the paper's"`` when none does."""
    paper = SLIPParams().as_dict()
    parts = []
    for spec in fields(SLIPParams):
        value = values.get(spec.name, "?")
        if changes_only and value == paper[spec.name]:
            continue
        unit = spec.metadata["unit"]
        number = isinstance(value, (int, float))
        text = "?" if number and math.isnan(value) else f"{value:g}" if number else str(value)
        parts.append(f"{spec.name} {text}{' ' + unit if unit else ''}")
    return ", ".join(parts) or "the paper's"


MODEL_FIELDS = tuple(spec.name for spec in fields(SLIPParams))
"""The model's parameters, in the order of ``SLIPParams``."""
SWEEP_PARAMETERS = {spec.name: (spec.metadata["words"], spec.metadata["unit"])
                    for spec in fields(SLIPParams) if spec.metadata["sweep"]} | {
    "energy": ("energy E", "J")}
"""Parameters a sweep may vary (``sweeps.sweep``): name → (description, unit)."""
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
