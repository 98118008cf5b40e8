"""Recorded time series: loading from CSV or arrays, checks, and resampling to uniform time."""

from __future__ import annotations

import csv
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike

MIN_SAMPLES = 32
"""Shortest record accepted [samples]: the Hilbert transform and the fits need a few periods."""
UNIFORM_TOLERANCE = 1e-3
"""Relative spread of the sampling intervals above which a record is resampled."""
MAX_GAP_INTERVALS = 10.0
"""Longest sampling interval accepted, in median intervals: a longer gap cannot be bridged by
interpolation (and a huge one would be resampled into billions of samples)."""
MAX_RECORDING_BYTES = 2**30
"""Largest CSV file read [bytes] (1 GiB; hours of motion capture at 1 kHz are far smaller)."""


@dataclass(frozen=True)
class Recording:
    """Uniformly sampled signals of one recording.

    Attributes
    ----------
    t : ndarray
        Time [s], uniform.
    hip_height : ndarray or None
        Hip (CoM) height [m].
    limb_angle : ndarray or None
        Angle of one limb from the vertical [deg], positive forward.
    """

    t: np.ndarray
    hip_height: np.ndarray | None = None
    limb_angle: np.ndarray | None = None

    @property
    def dt(self) -> float:
        """Sampling interval [s]."""
        return float(self.t[1] - self.t[0])

    def __repr__(self) -> str:
        """One line: the samples, their span and rate, and which signals are there."""
        signals = [name for name in ("hip_height", "limb_angle") if getattr(self, name) is not None]
        return (f"Recording({self.t.size} samples over {self.t[-1] - self.t[0]:.2f} s at "
                f"{1.0 / self.dt:.4g} Hz: {', '.join(signals) or 'no signal'})")

    def _repr_html_(self) -> str:
        """In a notebook: the summary above the first samples."""
        from ..outputs import notebook_html

        columns = {"time [s]": self.t[:5]}
        for name, unit in (("hip_height", "m"), ("limb_angle", "deg")):
            if getattr(self, name) is not None:
                columns[f"{name} [{unit}]"] = getattr(self, name)[:5]
        return notebook_html(repr(self), pd.DataFrame(columns))


def _check_signal(name: str, values, n: int) -> np.ndarray:
    values = np.asarray(values, dtype=float)
    if values.shape != (n,):
        raise ValueError(f"`{name}` must have one value per time sample ({n}), got shape "
                         f"{values.shape}.")
    if np.isnan(values).any():
        first = int(np.flatnonzero(np.isnan(values))[0])
        raise ValueError(f"`{name}` has missing values (NaN), the first at sample {first}; "
                         "fill or cut the gap before the analysis.")
    if not np.isfinite(values).all():
        raise ValueError(f"`{name}` has infinite values.")
    return values


def recording_with(signal: str, recording: Recording | None, t: ArrayLike | None,
                   values: ArrayLike | None) -> Recording:
    """The recording an analysis works on: ``recording``, or one made from the arrays ``t``
    and ``values`` of ``signal`` (``"hip_height"`` or ``"limb_angle"``), holding ``signal``.

    Raises
    ------
    TypeError
        If ``recording`` is not a ``Recording`` (a path: read it with ``load_recording``).
    ValueError
        If the recording has no ``signal``, or as ``make_recording``.
    """
    if recording is None:
        recording = make_recording(t, **{signal: values})
    if not isinstance(recording, Recording):
        raise TypeError(f"`recording` must be a Recording (`load_recording(path)` reads one from "
                        f"a file), got {recording!r}.")
    if getattr(recording, signal) is None:
        raise ValueError(f"This analysis needs a `{signal}` signal.")
    return recording


def make_recording(t: ArrayLike, hip_height: ArrayLike | None = None,
                   limb_angle: ArrayLike | None = None) -> Recording:
    """Check signals and resample them to uniform time if needed (with a warning).

    Raises
    ------
    ValueError
        For fewer than MIN_SAMPLES samples, non-increasing time, a sampling gap longer than
        MAX_GAP_INTERVALS median intervals, NaN gaps or no signal.
    """
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or t.size < MIN_SAMPLES:
        raise ValueError(f"A recording needs at least {MIN_SAMPLES} samples, got {t.size}.")
    if not np.isfinite(t).all() or np.any(np.diff(t) <= 0):
        raise ValueError("`t` must be finite and strictly increasing [s].")
    if hip_height is None and limb_angle is None:
        raise ValueError("Give at least one signal: `hip_height` or `limb_angle`.")
    signals = {name: _check_signal(name, values, t.size)
               for name, values in (("hip_height", hip_height), ("limb_angle", limb_angle))
               if values is not None}
    steps = np.diff(t)
    if steps.max() > MAX_GAP_INTERVALS * np.median(steps):
        where = int(np.argmax(steps))
        raise ValueError(f"The recording has a gap of {steps[where]:.4g} s at t = {t[where]:.4g} "
                         f"s, more than {MAX_GAP_INTERVALS:g} times its median sampling interval "
                         f"({np.median(steps):.4g} s); analyse the parts on each side apart.")
    if np.ptp(steps) > UNIFORM_TOLERANCE * np.median(steps):
        uniform = np.arange(t[0], t[-1], np.median(steps))
        warnings.warn(f"Non-uniform sampling (intervals {steps.min():.4g}–{steps.max():.4g} s); "
                      f"resampled linearly to {uniform.size} samples every "
                      f"{np.median(steps):.4g} s.", UserWarning, stacklevel=3)
        signals = {name: np.interp(uniform, t, values) for name, values in signals.items()}
        t = uniform
    return Recording(t=t, **signals)


DEFAULT_COLUMNS = {"time": "time", "hip_height": "hip_height", "limb_angle": "limb_angle"}
MAX_LISTED_COLUMNS = 20
"""Columns named in the message about a missing column; the rest are counted."""


MAX_HEADER_BYTES = 2**16
"""Longest header line of a recording [bytes] (a few hundred column names)."""


def _header(path: Path) -> list[str]:
    """The column names of the CSV file ``path``, read from its first line alone.

    Raises
    ------
    ValueError
        If that line is longer than ``MAX_HEADER_BYTES`` or not text.
    """
    with open(path, "rb") as file:
        line = file.readline(MAX_HEADER_BYTES + 1)
    if len(line) > MAX_HEADER_BYTES:
        raise ValueError(f"The recording {path.name!r} has a header line longer than "
                         f"{MAX_HEADER_BYTES // 1024} KiB: not a recording of a few signals.")
    try:
        return next(csv.reader([line.decode("utf-8-sig")]), [])
    except UnicodeDecodeError as err:
        raise ValueError(f"The recording {path.name!r} is not a readable CSV table "
                         f"({type(err).__name__}: {str(err)[:200]}).") from None


def _read_table(path: Path, **options) -> pd.DataFrame:
    """``pandas.read_csv`` of a recording as plain text whatever its suffix (pandas would pick
    a decompressor from ``.zip``, ``.xz``, ``.zst``, …), with anything unreadable as one
    ``ValueError``. ``options`` go to ``read_csv`` (``usecols``, so that only the columns
    used are held in memory)."""
    try:
        return pd.read_csv(path, compression=None, **options)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError,
            ValueError) as err:
        raise ValueError(f"The recording {path.name!r} is not a readable CSV table "
                         f"({type(err).__name__}: {str(err)[:200]}).") from None


def load_recording(path: str | Path, time: str = "time", hip_height: str | None = None,
                   limb_angle: str | None = None) -> Recording:
    """Read a CSV recording: time [s], hip height [m], limb angle from the vertical [deg].

    Signals are read from the columns named ``hip_height`` and ``limb_angle`` when present, or
    from the columns given. A named column that is missing raises a ``ValueError`` listing the
    columns present; so does a path that is not a readable regular CSV file of at most
    ``MAX_RECORDING_BYTES``.
    """
    path = Path(path)
    if not str(path).strip() or not path.exists():
        raise ValueError(f"No such recording: {str(path)!r}.")
    if not path.is_file():
        raise ValueError(f"The recording {str(path)!r} is not a regular file.")
    if path.stat().st_size > MAX_RECORDING_BYTES:
        raise ValueError(f"The recording {str(path)!r} is larger than "
                         f"{MAX_RECORDING_BYTES / 2**30:g} GiB.")
    columns = _header(path)
    chosen = {"time": time, "hip_height": hip_height, "limb_angle": limb_angle}
    missing = [column for column in chosen.values()
               if column is not None and column not in columns]
    if missing:
        shown = [str(name)[:40] for name in columns[:MAX_LISTED_COLUMNS]]
        more = f" and {len(columns) - len(shown)} more" if len(columns) > len(shown) else ""
        raise ValueError(f"{path.name} lacks the columns {missing}; it has {shown}{more}. Name "
                         "the right ones with the column options.")
    for signal in ("hip_height", "limb_angle"):
        if chosen[signal] is None and DEFAULT_COLUMNS[signal] in columns:
            chosen[signal] = DEFAULT_COLUMNS[signal]
    table = _read_table(path, usecols=[name for name in chosen.values() if name is not None])
    return make_recording(table[chosen["time"]].to_numpy(),
                          *(None if chosen[name] is None else table[chosen[name]].to_numpy()
                            for name in ("hip_height", "limb_angle")))
