"""The recorder: capacity, counts and the uniform clock."""

import math

import numpy as np
import pytest

from slipgait.kernels.model import Model
from slipgait.kernels.recording import (CLOCK_SIZE, EVENT_COLUMNS, SAMPLE_COLUMNS, no_recorder,
                                        record_event, record_sample, uniform_times)

MODEL = Model(80.0, 20_000.0, 1.0, 9.81)


def test_rows_past_the_capacity_are_counted_not_written():
    samples, counts = np.full((2, SAMPLE_COLUMNS), -7.0), np.zeros(2, dtype=np.int64)
    state = np.array([0.1, 0.95, 1.0, -0.1])
    for t in (0.0, 0.1, 0.2):
        record_sample(samples, counts, t, state, 1, 0.0, math.nan, MODEL)
    assert counts.tolist() == [3, 0] and samples[:, 0].tolist() == [0.0, 0.1]
    events = np.zeros((1, EVENT_COLUMNS))
    record_event(events, counts, 0.3, 2, state)
    record_event(events, counts, 0.4, 3, state)
    assert counts.tolist() == [3, 2] and events[0, :2].tolist() == [0.3, 2.0]


def test_a_sample_holds_the_leg_force_of_each_stance_foot():
    samples, counts = np.empty((1, SAMPLE_COLUMNS)), np.zeros(2, dtype=np.int64)
    record_sample(samples, counts, 0.0, np.array([0.0, 0.95, 1.0, 0.0]), 1, 0.0, math.nan,
                  MODEL)
    assert samples[0, 8:10] == pytest.approx([0.0, 20_000.0 * 0.05])  # vertical leg, k·Δ
    assert samples[0, 10:12].tolist() == [0.0, 0.0]  # the new leg is in swing


def test_uniform_clock_takes_each_time_once_across_intervals():
    clock = np.array([0.1, 0.0, 0.0])
    first = uniform_times(clock, 0.0, 0.25)
    second = uniform_times(clock, 0.25, 0.5)
    assert first == pytest.approx([0.0, 0.1, 0.2]) and second == pytest.approx([0.3, 0.4, 0.5])
    clock = np.array([0.1, 0.0, 0.05])  # this step's time 0 is trajectory time 0.05
    assert uniform_times(clock, 0.0, 0.2) == pytest.approx([0.05, 0.15])


def test_no_recorder_records_nothing():
    quiet = no_recorder()
    assert quiet.record is False and quiet.clock.shape == (CLOCK_SIZE,)
    assert quiet.samples.shape == (1, SAMPLE_COLUMNS) and quiet.counts.tolist() == [0, 0]
