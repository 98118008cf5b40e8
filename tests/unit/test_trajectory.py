import numpy as np
import pandas as pd
import pytest
import xarray as xr

import slipgait as sg
from slipgait import Outcome, Phase

ENERGY_TOLERANCE = 1e-9
"""Largest allowed relative energy error over a trajectory (DESIGN.md §1)."""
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
    np.testing.assert_allclose(ds["y"].values, tr.y)
    assert ds["grf_y"].attrs["units"] == "1" and ds.attrs["param_k"] == 20_000.0
    ds.close()


def test_simulate_rejects_bad_angles():
    with pytest.raises(ValueError, match=r"`alpha` must lie in \[0.01, 90\] deg"):
        sg.simulate(820.0, 0.97, 0.0, [69.0, 120.0])
    with pytest.raises(ValueError, match="sequence of 1 to 10000 angles"):
        sg.simulate(820.0, 0.97, 0.0, [])
