"""Trajectories of consecutive steps: time series, per-leg forces, events; CSV and xarray export.

Assembles the kernels' per-step recordings (kernel coordinates, each step starting at x = 0,
t = 0) into one continuous record with two physical legs that alternate as stance leg.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr

from .codes import EventKind, Outcome, Phase
from .outputs import (check_companion_file, enum_flags, frame_writer, notebook_html,
                      write_files_atomically, write_netcdf)
from .params import SLIPParams

LEGS = (0, 1)
"""Leg 0 is the stance leg of the first step; the legs alternate from step to step."""
SAMPLE_FIELDS = ("t", "step", "x", "y", "vx", "vy", "phase",
                 *(f"{name}_{leg}" for leg in LEGS
                   for name in ("foot_x", "force_x", "force_y", "grf_y")))
"""Columns of ``Trajectory.to_dataframe``, in order."""
STEP_FIELDS = ("step", "alpha", "landing_alpha", "outcome", "code", "r", "vy", "vx", "r_next",
               "vy_next", "vx_next", "duration")
"""Columns of ``Trajectory.steps``, in order."""
EVENT_FIELDS = ("step", "t", "kind", "x", "y", "vx", "vy")
"""Columns of ``Trajectory.events``, in order."""
STORED_STEP_FIELDS = tuple(name for name in STEP_FIELDS if name not in ("step", "outcome"))
"""Columns of ``Trajectory.steps`` stored by ``to_xarray`` (as ``step_<name>``): the step is
the index, its outcome follows from its code."""
STORED_SAMPLE_FIELDS = ("x", "y", "vx", "vy", "phase", "step", "foot_x", "force_x", "force_y")
"""Sample variables ``to_xarray`` stores on ``time`` (and ``leg``), beside ``grf_y``."""
TRAJECTORY_VARIABLES = (*STORED_SAMPLE_FIELDS, *(f"step_{name}" for name in STORED_STEP_FIELDS),
                        *(f"event_{name}" for name in EVENT_FIELDS))
"""Variables of ``Trajectory.to_xarray`` that ``from_xarray`` reads."""
DESCRIPTION_FIELDS = ("file", "column", "units", "meaning")
"""Columns of the ``<stem>_columns.csv`` that ``Trajectory.to_csv`` writes."""


@dataclass(frozen=True)
class Trajectory:
    """A simulated sequence of steps of the bipedal SLIP.

    Attributes
    ----------
    E : float
        Total energy [J].
    params : SLIPParams
        Model parameters.
    t : ndarray, shape (n,)
        Time [s].
    x : ndarray, shape (n,)
        Forward position of the body (CoM) [m].
    y : ndarray, shape (n,)
        Height of the body [m].
    vx : ndarray, shape (n,)
        Forward speed of the body [m/s].
    vy : ndarray, shape (n,)
        Vertical speed of the body [m/s].
    phase : ndarray of int8, shape (n,)
        ``Phase`` code of each sample (flight, single or double stance).
    step : ndarray of int, shape (n,)
        Index of the step each sample belongs to.
    foot_x : ndarray, shape (n, 2)
        Foot position of each leg while on the ground [m]; nan while in swing.
    force_x : ndarray, shape (n, 2)
        Forward force of each leg on the body [N].
    force_y : ndarray, shape (n, 2)
        Vertical force of each leg on the body [N].
    events : pandas.DataFrame
        One row per event: ``step``, ``t`` [s], ``kind``, ``x``, ``y`` [m], ``vx``, ``vy``
        [m/s].
    steps : pandas.DataFrame
        One row per step: ``step``, ``alpha`` [deg] (the angle of attack chosen on S),
        ``landing_alpha`` [deg] (the angle the new leg touched down at, by the swing-leg law
        of ``params``: ``alpha`` itself for the held leg; nan for a step that failed before
        touchdown), ``outcome`` (label), ``code`` (``Outcome``
        value), ``r``, ``vy``, ``vx`` (start state on S) and ``r_next``, ``vy_next``,
        ``vx_next`` (end state), ``duration`` [s].
    """

    E: float
    params: SLIPParams
    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    vx: np.ndarray
    vy: np.ndarray
    phase: np.ndarray
    step: np.ndarray
    foot_x: np.ndarray
    force_x: np.ndarray
    force_y: np.ndarray
    events: pd.DataFrame
    steps: pd.DataFrame

    def __repr__(self) -> str:
        """One line, not every sample: energy, steps and how they ended, duration, samples."""
        outcomes = ", ".join(self.steps["outcome"].unique()) or "no step"
        return (f"Trajectory(E={self.E:g} J, {len(self.steps)} steps ({outcomes}), "
                f"{float(self.t[-1] - self.t[0]) if self.t.size else 0.0:.3f} s, "
                f"{self.t.size} samples, {len(self.events)} events)")

    def _repr_html_(self) -> str:
        """In a notebook: the one-line summary above the table of steps."""
        return notebook_html(repr(self), self.steps)

    @property
    def grf_y(self) -> np.ndarray:
        """Vertical ground reaction force of each leg normalised by body weight m·g, (n, 2)."""
        return self.force_y / (self.params.m * self.params.g)

    @property
    def completed(self) -> bool:
        """Whether every step ended on S (no failure)."""
        return bool(all(Outcome(int(code)).is_gait for code in self.steps["code"]))

    def landings(self) -> pd.DataFrame:
        """The touchdown of each step's new leg (after double stance or flight), one row per
        step indexed by ``step``: ``t`` [s], ``x``, ``y`` [m], ``vx``, ``vy`` [m/s] of the
        event; nan for a step that failed before its touchdown."""
        kinds = [kind.name.lower() for kind in LANDINGS]
        landed = self.events[self.events.kind.isin(kinds)].groupby("step").first()
        return landed[["t", "x", "y", "vx", "vy"]].reindex(range(len(self.steps)))

    def energy(self) -> np.ndarray:
        """Total mechanical energy at each sample [J]: kinetic, gravity and both springs."""
        p = self.params
        lengths = np.hypot(self.x[:, None] - self.foot_x, self.y[:, None])
        compression = np.where(np.isnan(self.foot_x), 0.0, np.clip(p.r0 - lengths, 0.0, None))
        springs = 0.5 * p.k * np.nansum(compression**2, axis=1)
        kinetic = 0.5 * p.m * (self.vx**2 + self.vy**2)
        return kinetic + p.m * p.g * self.y + springs

    def to_dataframe(self) -> pd.DataFrame:
        """Samples as a table, one column per quantity and leg (``grf_y_0``, ``foot_x_1``...)."""
        columns = {"t": self.t, "step": self.step, "x": self.x, "y": self.y, "vx": self.vx,
                   "vy": self.vy, "phase": [Phase(int(c)).name.lower() for c in self.phase]}
        for leg in LEGS:
            columns[f"foot_x_{leg}"] = self.foot_x[:, leg]
            columns[f"force_x_{leg}"] = self.force_x[:, leg]
            columns[f"force_y_{leg}"] = self.force_y[:, leg]
            columns[f"grf_y_{leg}"] = self.grf_y[:, leg]
        return pd.DataFrame(columns)

    def to_csv(self, path) -> list[Path]:
        """Write the samples (``to_dataframe``) to ``path`` and, beside it, the steps
        (``<stem>_steps.csv``), the events (``<stem>_events.csv``) and the units and meaning of
        every column of the three (``<stem>_columns.csv``). Returns the four paths.

        Raises
        ------
        ValueError
            If one of the three files beside ``path`` exists and was not written by slipgait
            (``is_trajectory_csv``): nothing is written, and it is never replaced.
        """
        samples, steps, events, columns = csv_paths(path)
        for companion in (steps, events, columns):
            check_companion_file(companion, "path", Path(path), is_trajectory_csv)
        tables = {samples: self.to_dataframe(), steps: self.steps, events: self.events}
        tables[columns] = pd.DataFrame([
            {"file": target.name, "column": name, "units": unit, "meaning": text}
            for target, frame in tables.items() for name in frame.columns
            for unit, text in [_column_description(name)]])
        return write_files_atomically({target: frame_writer(frame)
                                       for target, frame in tables.items()})

    def to_xarray(self) -> xr.Dataset:
        """Samples on a unique, increasing ``time`` (at an event the state after it is kept;
        uniform for ``simulate(..., dt=...)``) and legs, with the steps (dim ``step_index``) and
        events (dim ``event``) as their own variables; units, ``long_name`` and CF flags on
        every variable; parameters as attrs."""
        keep = np.r_[np.diff(self.t) > 0, True]  # the last sample of each time stamp
        data = {name: (("time", "leg") if values.ndim == 2 else "time", values[keep],
                       _attributes(name))
                for name, values in (("x", self.x), ("y", self.y), ("vx", self.vx),
                                     ("vy", self.vy), ("phase", self.phase),
                                     ("step", self.step), ("foot_x", self.foot_x),
                                     ("force_x", self.force_x), ("force_y", self.force_y),
                                     ("grf_y", self.grf_y))}
        for name in STORED_STEP_FIELDS:
            data[f"step_{name}"] = ("step_index", self.steps[name].to_numpy(),
                                    _attributes(f"step_{name}"))
        kinds = [EventKind[kind.upper()].value for kind in self.events["kind"]]
        data["event_kind"] = ("event", np.array(kinds, dtype=np.int8), _attributes("event_kind"))
        for name in (name for name in EVENT_FIELDS if name != "kind"):
            data[f"event_{name}"] = ("event", self.events[name].to_numpy(),
                                     _attributes(f"event_{name}"))
        ds = xr.Dataset(data, coords={"time": ("time", self.t[keep], {"units": "s",
                                                                       "long_name": "time"}),
                                      "leg": ("leg", list(LEGS), {
                                          "long_name": "leg: 0 the stance leg of the first "
                                                       "step, 1 the other", "units": "1"})})
        ds.attrs.update({"energy_J": self.E, **self.params.as_attrs()})
        return ds

    def to_netcdf(self, path) -> Path:
        """Write ``to_xarray()`` to a netCDF file, atomically and with the CF global
        attributes (``outputs.write_netcdf``); returns its path (``from_netcdf`` reads it)."""
        return write_netcdf(self.to_xarray(), path, "slipgait trajectory")

    @classmethod
    def from_xarray(cls, ds: xr.Dataset) -> Trajectory:
        """The trajectory of a dataset written by ``to_xarray``, to plot, animate or analyse
        again: its samples as stored (one per time stamp: at an event, the state after it),
        its steps and events whole, its energy and model from the attributes.

        Raises
        ------
        ValueError
            If ``ds`` is not a slipgait trajectory (a variable or attribute missing), naming
            what is missing.
        """
        missing = [name for name in (*TRAJECTORY_VARIABLES, "energy_J")
                   if name not in ds.variables and name not in ds.attrs]
        if missing:
            raise ValueError(f"not a slipgait trajectory (Trajectory.to_netcdf): it has no "
                             f"{', '.join(missing)}.")
        steps = pd.DataFrame({name: ds[f"step_{name}"].values for name in STORED_STEP_FIELDS})
        steps.insert(0, "step", np.arange(len(steps)))
        steps.insert(3, "outcome", [Outcome(int(code)).label for code in steps["code"]])
        events = pd.DataFrame({name: ds[f"event_{name}"].values for name in EVENT_FIELDS
                               if name != "kind"})
        events.insert(2, "kind", [EventKind(int(code)).name.lower()
                                  for code in ds["event_kind"].values])
        events["step"] = events["step"].astype(int)
        return cls(E=float(ds.attrs["energy_J"]), params=SLIPParams.from_attrs(ds.attrs),
                   t=ds["time"].values, x=ds["x"].values, y=ds["y"].values,
                   vx=ds["vx"].values, vy=ds["vy"].values,
                   phase=ds["phase"].values.astype(np.int8), step=ds["step"].values.astype(int),
                   foot_x=ds["foot_x"].values, force_x=ds["force_x"].values,
                   force_y=ds["force_y"].values, events=events[list(EVENT_FIELDS)],
                   steps=steps[list(STEP_FIELDS)])

    @classmethod
    def from_netcdf(cls, path: str | Path) -> Trajectory:
        """The trajectory in a netCDF file written by ``to_netcdf`` (or ``slipgait simulate
        --out traj.nc``): ``from_xarray`` of it.

        Raises
        ------
        ValueError
            If the file does not exist or is not a slipgait trajectory, in one line.
        """
        path = Path(path)
        if not path.is_file():
            raise ValueError(f"no trajectory file {str(path)!r}.")
        with xr.open_dataset(path) as ds:
            return cls.from_xarray(ds.load())


def csv_paths(path: str | Path) -> list[Path]:
    """The four files ``Trajectory.to_csv(path)`` writes: ``path`` and beside it
    ``<stem>_steps.csv``, ``<stem>_events.csv``, ``<stem>_columns.csv``."""
    path = Path(path)
    return [path, *(path.with_name(f"{path.stem}_{part}.csv")
                    for part in ("steps", "events", "columns"))]


def is_trajectory_csv(path: str | Path) -> bool:
    """Whether the CSV file ``path`` is one of those ``Trajectory.to_csv`` writes: its header
    is exactly that of the samples, steps, events or columns table (a table of yours with
    some of those names is not)."""
    try:
        with open(path, encoding="utf-8") as file:
            header = tuple(file.readline(1 << 16).rstrip("\r\n").split(","))
    except (OSError, UnicodeDecodeError):
        return False
    return header in (SAMPLE_FIELDS, STEP_FIELDS, EVENT_FIELDS, DESCRIPTION_FIELDS)


COLUMNS = {
    "t": ("s", "time"), "x": ("m", "body horizontal position"), "y": ("m", "body height"),
    "vx": ("m/s", "forward speed"), "vy": ("m/s", "vertical speed"),
    "phase": ("1", "contact phase"), "step": ("1", "step index"),
    "foot_x": ("m", "foot position (nan in swing)"),
    "force_x": ("N", "horizontal leg force on the body"),
    "force_y": ("N", "vertical leg force on the body"),
    "grf_y": ("1", "vertical ground reaction force / (m g)"),
    "alpha": ("deg", "angle of attack of the step, chosen on S"),
    "landing_alpha": ("deg", "angle of the new leg at touchdown, by the swing-leg law "
                             "(alpha for the held leg; nan if it never touched down)"),
    "outcome": ("1", "gait or failure"),
    "code": ("1", "Outcome code of the step"), "r": ("m", "leg length on S at the step's start"),
    "r_next": ("m", "leg length on S after the step"),
    "vy_next": ("m/s", "vertical speed on S after the step"),
    "vx_next": ("m/s", "forward speed on S after the step"),
    "duration": ("s", "time from S to the next S"), "kind": ("1", "event kind"),
}
"""Units and meaning of every trajectory column, per-leg columns by their stem."""


def _column_stem(name: str) -> str:
    """The ``COLUMNS`` key of a trajectory column: ``grf_y`` for the per-leg ``grf_y_1``."""
    return name[:-2] if name.endswith(("_0", "_1")) else name


def _column_description(name: str) -> tuple[str, str]:
    """(units, meaning) of a trajectory column such as ``grf_y_1`` or ``r_next``."""
    return COLUMNS[_column_stem(name)]


FLAGS = {"phase": Phase, "code": Outcome, "kind": EventKind}
"""Categorical columns and the codes behind them (CF flags in netCDF)."""


def _attributes(name: str) -> dict:
    """netCDF attributes of a trajectory variable (``x``, ``step_r_next``, ``event_kind``...):
    units, long_name, and CF flags for categorical codes."""
    table, stem = next(((prefix, name[len(prefix) + 1:]) for prefix in ("step", "event")
                        if name.startswith(prefix + "_")), ("", name))
    units, text = COLUMNS[stem]
    attrs = {"units": units, "long_name": f"{table}: {text}" if table else text}
    return attrs | (enum_flags(FLAGS[stem]) if stem in FLAGS else {})


LANDINGS = (EventKind.TOUCHDOWN, EventKind.FLIGHT_TOUCHDOWN)
"""The events at which a step's new leg touches down."""


def landing_angle(events: np.ndarray) -> float:
    """The angle [deg] at which a step's new leg touched down, as the kernel recorded it in
    the step's touchdown event (``kernels.recording.EVENT_COLUMNS``), nan without one."""
    landed = [row[6] for row in events if int(row[1]) in LANDINGS]
    return math.degrees(landed[0]) if landed else float("nan")


def _events_table(blocks: list[tuple]) -> pd.DataFrame:
    """``Trajectory.events`` from per-step column blocks in ``EVENT_FIELDS`` order, the kind as
    the kernel's code; built column by column (a frame of row dicts cost most of a short
    simulation)."""
    columns = dict(zip(EVENT_FIELDS, (np.concatenate(parts) for parts in zip(*blocks))))
    columns["kind"] = [EventKind(int(code)).name.lower() for code in columns["kind"]]
    return pd.DataFrame(columns)


def assemble_trajectory(E: float, records: list[tuple], params: SLIPParams) -> Trajectory:
    """Join per-step kernel recordings into one ``Trajectory``.

    Parameters
    ----------
    E : float
        Total energy [J].
    records : list of tuple
        Per step: ``(alpha_deg, (code, r_next, vy_next, vx_next, duration), samples, events)``
        with the kernel's sample and event rows (``kernels.recording``).
    params : SLIPParams
        Model parameters.
    """
    sample_blocks, event_blocks, step_rows = [], [], []
    t_offset = x_offset = 0.0
    for index, (alpha, result, samples, events) in enumerate(records):
        stance_leg, swing_leg = index % 2, (index + 1) % 2
        block = samples.copy()
        block[:, 0] += t_offset
        block[:, [1, 6, 7]] += x_offset
        ordered = np.empty((block.shape[0], 13))
        ordered[:, :6] = block[:, :6]
        ordered[:, 6] = index
        for leg, (foot_col, force_col) in ((stance_leg, (6, 8)), (swing_leg, (7, 10))):
            ordered[:, 7 + leg] = block[:, foot_col]
            ordered[:, 9 + 2 * leg: 11 + 2 * leg] = block[:, force_col: force_col + 2]
        sample_blocks.append(ordered)
        start = events[0]
        # Each recording opens with its start on S, which is the previous step's last event.
        rows = events[1 if index else 0:]
        event_blocks.append((np.full(len(rows), index), rows[:, 0] + t_offset, rows[:, 1],
                             rows[:, 2] + x_offset, rows[:, 3], rows[:, 4], rows[:, 5]))
        code, r_next, vy_next, vx_next, duration = result
        step_rows.append((index, alpha, landing_angle(events), Outcome(code).label, int(code),
                          start[3], start[5], start[4], r_next, vy_next, vx_next, duration))
        t_offset += duration
        x_offset += events[-1][2]
    data = np.concatenate(sample_blocks)
    return Trajectory(
        E=E, params=params, t=data[:, 0], x=data[:, 1], y=data[:, 2], vx=data[:, 3],
        vy=data[:, 4], phase=data[:, 5].astype(np.int8), step=data[:, 6].astype(int),
        foot_x=data[:, 7:9], force_x=data[:, [9, 11]], force_y=data[:, [10, 12]],
        events=_events_table(event_blocks),
        steps=pd.DataFrame(step_rows, columns=list(STEP_FIELDS)),
    )
