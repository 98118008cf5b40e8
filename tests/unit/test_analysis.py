"""Signal analysis on synthetic signals with known ground truth."""

import warnings

import numpy as np
import pandas as pd
import pytest

from slipgait.analysis import analyze_phase, detect_touchdowns, load_recording
from slipgait.analysis.phase import wrap_degrees
from slipgait.analysis.recording import make_recording

FS = 200.0  # sampling rate [Hz]


def joined_sinusoids(jump_deg, t0=6.0, f1=1.8, f2=2.6, duration=12.0, noise_snr_db=None,
                     seed=0):
    """Hip height: a sinusoid at f1, then at f2 from t0 with a phase jump of ``jump_deg``."""
    t = np.arange(0.0, duration, 1.0 / FS)
    jump = np.radians(jump_deg)
    phase = np.where(t < t0, 2 * np.pi * f1 * t, 2 * np.pi * f1 * t0 + 2 * np.pi * f2 * (t - t0)
                     + jump)
    y = 0.95 + 0.03 * np.cos(phase) + 0.002 * t  # a slow drift to be removed
    if noise_snr_db is not None:
        noise_rms = 0.03 / np.sqrt(2) / 10 ** (noise_snr_db / 20)
        y = y + np.random.default_rng(seed).normal(0.0, noise_rms, t.size)
    return t, y


@pytest.mark.parametrize("jump", [-120.0, -35.0, 55.0, 110.0])
def test_phase_jump_and_transition_instant_recovered(jump):
    t, y = joined_sinusoids(jump)
    result = analyze_phase(t=t, hip_height=y)
    assert abs(wrap_degrees(result.phase_change_deg - jump)) < 2.0
    assert abs(result.transition_time - 6.0) <= 5 / FS
    assert result.fit_before[0] == pytest.approx(2 * np.pi * 1.8, rel=0.02)
    assert result.fit_after[0] == pytest.approx(2 * np.pi * 2.6, rel=0.02)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_phase_jump_with_noise_at_20_db(seed):
    t, y = joined_sinusoids(80.0, noise_snr_db=20.0, seed=seed)
    result = analyze_phase(t=t, hip_height=y)
    assert abs(wrap_degrees(result.phase_change_deg - 80.0)) < 5.0


@pytest.mark.parametrize("snr_db, finding", [(None, "no gait change"), (20.0, "no gait change"),
                                              (3.0, "no oscillation")])
def test_steady_oscillation_has_no_transition(snr_db, finding):
    t, y = joined_sinusoids(0.0, f2=1.8, duration=20.0, noise_snr_db=snr_db)
    result = analyze_phase(t=t, hip_height=y)
    assert result.finding == finding and np.isnan(result.phase_change_deg), result.reason


def test_ramp_and_noise_do_not_oscillate():
    t = np.arange(0.0, 25.0, 1.0 / FS)
    for hip in (0.9 + 0.01 * t, np.random.default_rng(1).normal(0.95, 0.01, t.size)):
        result = analyze_phase(t=t, hip_height=hip)
        assert result.finding == "no oscillation" and np.isnan(result.phase_change_deg)
        assert "does not oscillate regularly" in result.reason
    flat = analyze_phase(t=t, hip_height=np.full(t.size, 0.95))
    assert flat.finding == "no oscillation" and "does not advance" in flat.reason


def test_transition_found_says_so_with_its_numbers():
    t, y = joined_sinusoids(55.0)
    result = analyze_phase(t=t, hip_height=y)
    assert result.finding == "transition" and "1.80 → 2.60 Hz" in result.reason
    assert result.scatter_before < 0.05 and result.scatter_after < 0.05


def test_wrap_degrees():
    assert wrap_degrees(190.0) == -170.0
    assert wrap_degrees(-180.0) == 180.0
    assert wrap_degrees(540.0) == 180.0


def limb_trace(touchdown_deg, fs=FS, stance=0.65, swing=0.45, liftoff_deg=-30.0):
    """Limb angle from the vertical: linear backward rotation in stance, a cosine swing that
    ends at rest at each stride's touchdown angle; ``stance`` and ``swing`` [s] per stride or
    one for all."""
    strides = len(touchdown_deg)
    stance, swing = np.broadcast_to(stance, strides), np.broadcast_to(swing, strides)
    t_all, a_all, t0 = [], [], 0.0
    for k, td in enumerate(touchdown_deg):
        ts = np.arange(0.0, stance[k], 1 / fs)
        start = touchdown_deg[k - 1] if k else td
        a_all.append(start + (liftoff_deg - start) * ts / stance[k])
        t_all.append(t0 + ts)
        tw = np.arange(0.0, swing[k], 1 / fs)
        a_all.append(liftoff_deg + (td - liftoff_deg) * 0.5 * (1 - np.cos(np.pi * tw / swing[k])))
        t_all.append(t0 + stance[k] + tw)
        t0 += stance[k] + swing[k]
    return np.concatenate(t_all), np.concatenate(a_all)


def test_touchdown_angles_recovered():
    truth = np.array([20.0, 21.0, 22.5, 24.0, 21.5, 20.0])
    t, angle = limb_trace(truth)
    result = detect_touchdowns(t=t, limb_angle=angle)
    # Each swing ends at a touchdown: the last stride's touchdown closes the record.
    found = result.touchdown_angles
    assert found.size >= truth.size - 1
    np.testing.assert_allclose(found[: truth.size - 1], truth[: truth.size - 1], atol=0.5)
    np.testing.assert_allclose(result.alpha, 90.0 - found)
    np.testing.assert_allclose(result.alpha_change[:3].mean(), 0.0, atol=1e-12)


def test_slow_walking_swings_before_fast_running_ones_are_all_found():
    """Walk → run: walking swings (0.6 s) are far slower than running ones (0.15 s); a threshold
    relative to the fastest swings missed every walking touchdown."""
    truth = np.array([18.0, 18.5, 19.0, 18.0, 25.0, 26.0, 25.5, 26.5, 25.0])
    swing = np.where(np.arange(truth.size) < 4, 0.6, 0.15)
    stance = np.where(np.arange(truth.size) < 4, 0.7, 0.25)
    t, angle = limb_trace(truth, stance=stance, swing=swing)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a plausible sequence: no warning
        result = detect_touchdowns(t=t, limb_angle=angle)
    np.testing.assert_allclose(result.touchdown_angles[:4], truth[:4], atol=0.5)
    assert result.touchdown_angles.size >= truth.size - 1
    np.testing.assert_allclose(result.alpha_change[:3].mean(), 0.0, atol=1e-12)


def test_an_implausible_touchdown_sequence_is_warned_about():
    truth = np.full(10, 20.0)
    t, angle = limb_trace(truth)
    gap = (t > 4.0) & (t < 7.5)  # the limb drifts slowly: no swing for three strides
    ends = angle[np.searchsorted(t, [4.0, 7.5])]
    angle = np.where(gap, np.interp(t, [4.0, 7.5], ends), angle)
    with pytest.warns(UserWarning, match="irregular touchdown intervals"):
        detect_touchdowns(t=t, limb_angle=angle)


def test_non_uniform_sampling_is_resampled_with_a_warning():
    t, y = joined_sinusoids(30.0)
    jitter = t + np.random.default_rng(3).uniform(0, 0.3 / FS, t.size)
    with pytest.warns(UserWarning, match="Non-uniform sampling"):
        recording = make_recording(jitter, hip_height=y)
    assert np.allclose(np.diff(recording.t), np.diff(recording.t)[0])


def test_csv_recording_and_errors(tmp_path):
    t, y = joined_sinusoids(30.0)
    path = tmp_path / "rec.csv"
    pd.DataFrame({"time": t, "hip_height": y}).to_csv(path, index=False)
    assert load_recording(path).limb_angle is None
    assert load_recording(path).hip_height.size == t.size
    with pytest.raises(ValueError, match=r"lacks the columns \['hip'\]"):
        load_recording(path, hip_height="hip")
    with pytest.raises(ValueError, match="No such recording"):
        load_recording(tmp_path / "missing.csv")
    gap = y.copy()
    gap[100] = np.nan
    with pytest.raises(ValueError, match="missing values"):
        make_recording(t, hip_height=gap)
    with pytest.raises(ValueError, match="at least 32 samples"):
        make_recording(t[:10], hip_height=y[:10])
    with pytest.raises(ValueError, match="needs a `limb_angle` signal"):
        detect_touchdowns(make_recording(t, hip_height=y))


def test_a_long_gap_in_the_time_series_is_refused_not_resampled():
    t = np.arange(0.0, 1.0, 0.01)
    t[50:] += 1e9  # one huge gap: resampling would ask for 1e11 samples
    with pytest.raises(ValueError, match="gap of 1e\\+09 s at t = 0.49 s"):
        make_recording(t, hip_height=np.ones_like(t))


def test_a_path_in_place_of_a_recording_is_a_clear_error(tmp_path):
    for analysis in (analyze_phase, detect_touchdowns):
        with pytest.raises(TypeError, match="load_recording"):
            analysis(str(tmp_path / "rec.csv"))


@pytest.mark.parametrize("suffix", [".zip", ".xz", ".tar", ".zst", ".gz"])
def test_junk_under_a_compression_suffix_is_one_clear_error(tmp_path, suffix):
    """pandas picked a decompressor from the suffix and raised from inside it."""
    path = tmp_path / f"rec{suffix}"
    path.write_bytes(np.random.default_rng(0).bytes(4000))
    with pytest.raises(ValueError, match="not a readable CSV table|header line longer"):
        load_recording(path)


def test_a_huge_header_is_refused_without_reading_it_whole(tmp_path):
    path = tmp_path / "wide.csv"
    path.write_text(",".join(f"c{i}" for i in range(200_000)) + "\n")
    with pytest.raises(ValueError, match="header line longer than 64 KiB"):
        load_recording(path)


def test_a_missing_column_message_stays_short(tmp_path):
    path = tmp_path / "many.csv"
    path.write_text(",".join(f"c{i}" for i in range(500)) + "\n" + ",".join("1" * 500) + "\n")
    with pytest.raises(ValueError, match="and 480 more") as err:
        load_recording(path)
    assert len(str(err.value)) < 600


def test_the_shipped_sample_recording_is_what_its_script_makes_and_analyzes(tmp_path):
    """The sample (``samples.sample_recording``) is regenerated by its script byte for byte
    (if the model's numbers change, rerun ``python -m slipgait.samples``), and the analysis
    finds in it the simulated transition and touchdowns."""
    from slipgait.analysis import analyze_phase, detect_touchdowns, load_recording
    from slipgait.samples import make_sample_recording, sample_recording

    shipped = sample_recording()
    make_sample_recording(tmp_path / "again.csv")
    assert (tmp_path / "again.csv").read_bytes() == shipped.read_bytes()
    rec = load_recording(shipped)
    phase = analyze_phase(rec)
    assert phase.finding == "transition" and 1.8 < phase.transition_time < 2.4
    touch = detect_touchdowns(rec)
    simulated = [(0.676, 65.85), (1.648, 65.85), (2.312, 74.5), (3.011, 79.75), (3.743, 80.0)]
    assert len(touch.touchdown_times) == len(simulated)
    for (t, alpha), found_t, found_alpha in zip(simulated, touch.touchdown_times, touch.alpha):
        assert abs(found_t - t) < 0.025 and abs(found_alpha - alpha) < 0.6


def test_the_analysis_results_read_in_one_line_and_a_small_table():
    """In a notebook ``PhaseAnalysis`` printed 78 605 characters, ``TouchdownAnalysis`` 26 935
    and ``Recording`` 23 687: every array in full."""
    import slipgait as sg
    from slipgait.analysis import analyze_phase, detect_touchdowns, load_recording

    rec = load_recording(sg.sample_recording())
    phase, touchdowns = analyze_phase(rec), detect_touchdowns(rec)
    assert repr(rec).startswith("Recording(851 samples over 4.25 s at 200 Hz")
    assert repr(phase).startswith("PhaseAnalysis(transition at t = ")
    assert f"{phase.phase_change_deg:+.1f}°" in repr(phase)
    assert repr(touchdowns).startswith(f"TouchdownAnalysis({touchdowns.touchdown_times.size} ")
    for result in (rec, phase, touchdowns):
        assert len(repr(result)) < 120 and len(result._repr_html_()) < 3000
        assert "<table" in result._repr_html_()
