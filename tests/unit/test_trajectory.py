import numpy as np
import pandas as pd
import pytest
import xarray as xr

import slipgait as sg
from slipgait import Outcome, Phase

ENERGY_TOLERANCE = 1e-9
"""Largest allowed relative energy error over a trajectory (docs/model.md)."""
FIXED_POINT_TOLERANCE = 1e-9


def test_symmetric_walking_fixed_point_maps_back(walking_fixed_point):
    E, r, alpha = walking_fixed_point
    res = sg.step(E, r, 0.0, alpha)
    assert res.outcome == Outcome.WALK
    assert abs(res.vy) < 1e-10
    assert abs(res.r - r) < FIXED_POINT_TOLERANCE


def test_symmetric_running_fixed_point_maps_back(running_fixed_point):
    E, r, alpha = running_fixed_point
    res = sg.step(E, r, 0.0, alpha)
    assert res.outcome == Outcome.RUN
    assert abs(res.r - r) < FIXED_POINT_TOLERANCE


@pytest.mark.parametrize("gait", ["walking", "running"])
def test_energy_conserved_over_twenty_steps(gait, walking_fixed_point, running_fixed_point):
    E, r, alpha = walking_fixed_point if gait == "walking" else running_fixed_point
    tr = sg.simulate(E, r, 0.0, [alpha] * 20)
    assert len(tr.steps) == 20 and tr.completed
    assert np.max(np.abs(tr.energy() - E)) / E <= ENERGY_TOLERANCE


def test_trajectory_is_continuous_and_alternates_legs(walking_fixed_point):
    E, r, alpha = walking_fixed_point
    tr = sg.simulate(E, r, 0.0, [alpha] * 4)
    assert np.all(np.diff(tr.t) >= 0) and np.all(np.diff(tr.x) >= 0)
    starts = tr.events[tr.events.kind == "midstance"]
    assert len(starts) == 5
    # At each midstance the stance foot is under the body; stance legs alternate.
    for step in range(4):
        rows = np.nonzero(tr.step == step)[0]
        stance_leg = step % 2
        assert np.isnan(tr.foot_x[rows[0], 1 - stance_leg])
        assert tr.foot_x[rows[0], stance_leg] == pytest.approx(tr.x[rows[0]], abs=1e-12)
    double = tr.phase == Phase.DOUBLE_STANCE
    assert np.all(~np.isnan(tr.foot_x[double]).any(axis=1) == True)  # noqa: E712


def test_grf_is_weight_normalised_spring_force(walking_fixed_point):
    """At each midstance the leg is vertical: its force is k·(r0 − r), normalised by m·g."""
    E, r, alpha = walking_fixed_point
    tr = sg.simulate(E, r, 0.0, [alpha] * 2)
    p = tr.params
    for step in range(2):
        first = np.nonzero(tr.step == step)[0][0]
        stance = step % 2
        expected = p.k * (p.r0 - tr.y[first]) / (p.m * p.g)
        assert tr.grf_y[first, stance] == pytest.approx(expected, rel=1e-12)
        assert tr.grf_y[first, 1 - stance] == 0.0
    assert np.all(tr.grf_y >= -1e-9)


def test_running_has_flight_with_zero_force(running_fixed_point):
    E, r, alpha = running_fixed_point
    tr = sg.simulate(E, r, 0.0, [alpha])
    flight = tr.phase == Phase.FLIGHT
    assert flight.any()
    assert np.all(tr.force_y[flight] == 0.0) and np.all(np.isnan(tr.foot_x[flight]))


def test_simulation_stops_at_failure():
    tr = sg.simulate(820.0, 0.97, 0.0, [69.0, 45.0, 69.0])
    assert list(tr.steps.outcome)[-1] != "walk" or len(tr.steps) == 3
    assert not tr.completed
    assert tr.events.kind.iloc[-1] == "failure"


def test_exports_round_trip(tmp_path, walking_fixed_point):
    E, r, alpha = walking_fixed_point
    tr = sg.simulate(E, r, 0.0, [alpha] * 2)
    tr.to_csv(tmp_path / "t.csv")
    table = pd.read_csv(tmp_path / "t.csv")
    np.testing.assert_allclose(table["grf_y_1"], tr.grf_y[:, 1])
    tr.to_netcdf(tmp_path / "t.nc")
    ds = xr.open_dataset(tmp_path / "t.nc")
    after_events = np.r_[np.diff(tr.t) > 0, True]  # one sample per instant: the later one
    np.testing.assert_allclose(ds["y"].values, tr.y[after_events])
    np.testing.assert_allclose(ds["time"].values, np.unique(tr.t))
    assert ds["grf_y"].attrs["units"] == "1" and ds.attrs["param_k"] == 20_000.0
    ds.close()


def test_a_saved_trajectory_loads_back_to_plot_and_animate(tmp_path):
    """``Trajectory.from_netcdf`` gives back what ``to_netcdf`` wrote: steps and events whole,
    energy and model (here a retracting leg), the samples one per instant; it can be drawn and
    filmed again."""
    from slipgait.figures.animation import swing_leg_angles, trajectory_animation
    from slipgait.trajectory import Trajectory

    params = sg.SLIPParams(retraction_rate=30.0)
    traj = sg.simulate(820.0, 0.97, 0.0, [68.0, 69.0, 70.0], params)
    loaded = Trajectory.from_netcdf(traj.to_netcdf(tmp_path / "walk.nc"))
    assert loaded.E == traj.E and loaded.params == params
    pd.testing.assert_frame_equal(loaded.steps, traj.steps)
    pd.testing.assert_frame_equal(loaded.events, traj.events)
    kept = np.r_[np.diff(traj.t) > 0, True]
    for name in ("t", "x", "y", "vx", "vy", "phase", "step", "foot_x", "force_y"):
        np.testing.assert_array_equal(getattr(loaded, name), getattr(traj, name)[kept], name)
    np.testing.assert_allclose(loaded.energy(), traj.E, rtol=1e-7)
    np.testing.assert_allclose(swing_leg_angles(loaded), swing_leg_angles(traj)[kept])
    film = trajectory_animation(loaded, fps=5.0)
    assert film.n_frames > 1 and len(list(film.rgba_frames())) == film.n_frames
    assert len(sg.plot.trajectory_figure(loaded).axes) == 2


def test_loading_what_is_not_a_trajectory_says_so_in_one_line(tmp_path):
    from slipgait.trajectory import Trajectory

    with pytest.raises(ValueError, match="no trajectory file"):
        Trajectory.from_netcdf(tmp_path / "missing.nc")
    xr.Dataset({"x": ("time", [0.0, 1.0])}).to_netcdf(tmp_path / "other.nc")
    with pytest.raises(ValueError, match=r"not a slipgait trajectory .*: it has no y, vx"):
        Trajectory.from_netcdf(tmp_path / "other.nc")


def test_simulate_rejects_bad_angles():
    with pytest.raises(ValueError, match=r"`alpha` must lie in \[0.01, 90\] deg"):
        sg.simulate(820.0, 0.97, 0.0, [69.0, 120.0])
    with pytest.raises(ValueError, match="sequence of 1 to 10000 angles"):
        sg.simulate(820.0, 0.97, 0.0, [])


def test_netcdf_time_is_unique_and_carries_steps_events_and_flags(tmp_path):
    traj = sg.simulate(820.0, 0.97, 0.0, [69.0] * 6)
    assert np.any(np.diff(traj.t) == 0)  # the samples repeat event instants...
    traj.to_netcdf(tmp_path / "walk.nc")
    ds = xr.open_dataset(tmp_path / "walk.nc")
    assert np.all(np.diff(ds.time.values) > 0)  # ...the exported time index does not
    assert float(ds.sel(time=0.5, method="nearest").time) == pytest.approx(0.5, abs=0.02)
    ds.interp(time=[0.25, 0.75])  # raises on a non-unique index
    assert ds.sizes["step_index"] == 6 and ds.sizes["event"] == len(traj.events)
    np.testing.assert_array_equal(ds.step_alpha.values, 69.0)
    for name, meaning in (("phase", "double_stance"), ("step_code", "walk"),
                          ("event_kind", "touchdown")):
        assert meaning in ds[name].attrs["flag_meanings"].split()
        assert len(ds[name].attrs["flag_values"]) == len(ds[name].attrs["flag_meanings"].split())


def test_csv_export_writes_steps_events_and_the_units_of_every_column(tmp_path):
    traj = sg.simulate(820.0, 0.97, 0.0, [69.0] * 2)
    paths = traj.to_csv(tmp_path / "walk.csv")
    assert [p.name for p in paths] == ["walk.csv", "walk_steps.csv", "walk_events.csv",
                                       "walk_columns.csv"]
    columns = pd.read_csv(paths[-1])
    for path in paths[:3]:
        header = pd.read_csv(path, nrows=0).columns
        described = columns[columns.file == path.name]
        assert list(described.column) == list(header) and described.units.notna().all()
    assert columns.set_index("column").loc["grf_y_1", "units"] == "1"
    assert pd.read_csv(paths[1]).alpha.tolist() == [69.0, 69.0]


@pytest.mark.parametrize("gait", ["walking", "running"])
def test_uniform_sampling_from_the_dense_output(gait, walking_fixed_point, running_fixed_point):
    """``dt=``: samples exactly every dt from t = 0, through every phase (flight included),
    on the same trajectory (steps and events bit for bit) and as accurate (energy)."""
    E, r, alpha = walking_fixed_point if gait == "walking" else running_fixed_point
    nodes = sg.simulate(E, r, 0.0, [alpha] * 3)
    dt = 0.004
    uniform = sg.simulate(E, r, 0.0, [alpha] * 3, dt=dt)
    pd.testing.assert_frame_equal(uniform.steps, nodes.steps)
    pd.testing.assert_frame_equal(uniform.events, nodes.events)
    total = float(nodes.steps["duration"].sum())
    assert uniform.t[0] == 0.0
    np.testing.assert_allclose(np.diff(uniform.t), dt, rtol=0, atol=1e-12)
    assert total - dt < uniform.t[-1] <= total
    assert set(np.unique(uniform.phase)) == set(np.unique(nodes.phase))
    assert np.max(np.abs(uniform.energy() - E)) / E <= ENERGY_TOLERANCE
    # the dense output agrees with the integrator's own samples between them
    y_nodes = np.interp(uniform.t, nodes.t, nodes.y)
    assert np.max(np.abs(uniform.y - y_nodes)) < 1e-3
    ds = uniform.to_xarray()
    assert ds.sizes["time"] == uniform.t.size
    assert ds.interp(time=0.0123)["y"].notnull().all()
    assert float(ds.sel(time=2 * dt, method="nearest")["time"]) == pytest.approx(2 * dt)


@pytest.mark.parametrize("dt, error", [(0.0, ValueError), (-0.01, ValueError), (2.0, ValueError),
                                       (float("nan"), ValueError), ([0.01, 0.02], ValueError),
                                       ("0.01", TypeError)])
def test_simulate_rejects_bad_sampling_intervals(dt, error):
    with pytest.raises(error, match="`dt`"):
        sg.simulate(820.0, 0.97, 0.0, [69.0], dt=dt)


def test_a_trajectory_beyond_memory_is_refused_after_its_first_step(monkeypatch):
    """``--steps 10000 --dt 1e-5`` needed ~33 GB and ended in a MemoryError."""
    import importlib

    step_module = importlib.import_module("slipgait.step")  # sg.step is the function
    monkeypatch.setattr(step_module, "physical_memory_bytes", lambda: 2 * 10**9)
    with pytest.raises(ValueError, match="sample less often"):
        sg.simulate(820.0, 0.97, 0.0, [69.0] * 10_000, dt=1e-5)
    assert len(sg.simulate(820.0, 0.97, 0.0, [69.0] * 3, dt=1e-3).steps) == 3


def test_a_trajectory_prints_in_one_line():
    """Its repr dumped thousands of numbers into a notebook."""
    traj = sg.simulate(820.0, 0.97, 0.0, [69.0] * 3)
    text = repr(traj)
    assert text.startswith("Trajectory(E=820 J, 3 steps (walk)") and "\n" not in text
    assert len(text) < 200 and f"{traj.t.size} samples" in text


def test_landings_give_each_steps_touchdown_and_nan_where_it_never_landed():
    traj = sg.simulate(860.0, 0.90, 0.0, [78.0], sg.SLIPParams(retraction_rate=200.0))
    assert traj.steps.outcome.tolist() == ["landing past vertical"]  # turned before it landed
    assert traj.landings().t.isna().all()
    walk = sg.simulate(820.0, 0.97, 0.0, [69.0, 69.0])
    touchdowns = walk.events[walk.events.kind == "touchdown"]
    assert walk.landings().t.tolist() == touchdowns.t.tolist()
    assert walk.landings().index.tolist() == [0, 1]


@pytest.mark.parametrize("companion", ["walk_steps.csv", "walk_events.csv", "walk_columns.csv"])
def test_to_csv_never_replaces_a_companion_file_it_did_not_write(tmp_path, companion):
    """``Trajectory.to_csv("walk.csv")`` overwrote the user's ``walk_steps.csv`` without a word
    (the CLI refused): one rule for both. A table of the user's with trajectory column names
    is not taken for ours either."""
    traj = sg.simulate(820.0, 0.97, 0.0, [69.0] * 2)
    mine = tmp_path / companion
    for text in ("my notes\n", "t,x,y\n0,1,2\n"):
        mine.write_text(text)
        with pytest.raises(ValueError, match=f"{companion}.*was not written by slipgait"):
            traj.to_csv(tmp_path / "walk.csv")
        assert mine.read_text() == text and not (tmp_path / "walk.csv").exists()
    mine.unlink()
    paths = traj.to_csv(tmp_path / "walk.csv")
    assert traj.to_csv(tmp_path / "walk.csv") == paths  # its own files: replaced
    assert pd.read_csv(paths[1]).columns.tolist() == list(traj.steps.columns)
