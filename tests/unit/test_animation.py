"""The animation of a trajectory: what each frame draws, and the files it is written to."""

import gc
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from slipgait import simulate
from slipgait.cli import app
from slipgait import SLIPParams
from slipgait.figures.animation import (frame_times, leg_lines, swing_leg_angles,
                                        trajectory_animation, write_animation)


@pytest.fixture(scope="module")
def walk():
    return simulate(820.0, 0.97, 0.0, [69.0, 69.0], dt=0.005)


@pytest.mark.filterwarnings("ignore:Animation was deleted without rendering")
def test_each_frame_draws_the_body_the_legs_on_the_ground_and_the_swing_leg(walk):
    from matplotlib.lines import Line2D

    anim = trajectory_animation(walk, fps=20.0, speed=1.0)
    assert anim.n_frames == anim._save_count == len(frame_times(walk, 20.0, 1.0))
    double = int(np.flatnonzero(np.isfinite(walk.foot_x).all(axis=1))[5])  # double stance
    drawn = anim.draw_frame(int(np.searchsorted(frame_times(walk, 20.0, 1.0), walk.t[double])))
    legs = [line for line in drawn if isinstance(line, Line2D) and len(line.get_xdata()) == 2
            and line.get_marker() in ("None", None, "")]
    solid = [line for line in legs if line.get_linestyle() == "-"]
    assert len(solid) == 2  # both feet on the ground, each a line from foot to body
    for line in solid:
        (foot_x, body_x), (foot_y, body_y) = line.get_xdata(), line.get_ydata()
        assert foot_y == 0.0 and np.hypot(body_x - foot_x, body_y) <= walk.params.r0 + 1e-9
    del anim, drawn, legs, solid  # never saved: its warning is raised here, under the filter
    gc.collect()


def test_the_swing_leg_is_held_at_rest_length_and_the_angle_of_attack(walk):
    single = int(np.flatnonzero(np.isfinite(walk.foot_x).sum(axis=1) == 1)[3])
    from slipgait.figures.animation import _next_contact

    lines = leg_lines(walk, single, _next_contact(walk.foot_x), swing_leg_angles(walk))
    stance = [line for line in lines if not line[3]]
    swing = [line for line in lines if line[3]]
    assert len(stance) == 1 and len(swing) == 1 and swing[0][0] != stance[0][0]
    _, foot_x, foot_y, _ = swing[0]
    dx, dy = foot_x - walk.x[single], walk.y[single] - foot_y
    assert np.hypot(dx, dy) == pytest.approx(walk.params.r0)
    assert np.degrees(np.arctan2(dy, dx)) == pytest.approx(69.0)


def test_a_retracting_swing_leg_turns_from_its_angle_on_S_to_its_landing_angle():
    """With retraction the drawn swing leg is at α + ω·t from the step's start on S and lands
    at the step's ``landing_alpha``; after the touchdown the next step's leg is drawn."""
    rate = 120.0
    walk = simulate(820.0, 0.97, 0.0, [66.0, 64.0], SLIPParams(retraction_rate=rate), dt=0.002)
    assert walk.steps.outcome.tolist() == ["walk", "walk"]
    angles = swing_leg_angles(walk)
    first = (walk.step == 0) & (walk.t < walk.events.t[walk.events.kind == "touchdown"].iloc[0])
    assert np.allclose(angles[first], 66.0 + rate * walk.t[first])
    touchdown = walk.events[walk.events.kind == "touchdown"].iloc[0]
    landing = walk.steps.landing_alpha.iloc[0]
    assert landing == pytest.approx(66.0 + rate * touchdown.t)
    assert angles[first][-1] == pytest.approx(landing, abs=rate * 0.002)
    second = walk.t > walk.steps.duration.iloc[0]
    start = walk.steps.duration.iloc[0]
    before_touchdown = second & (walk.step == 1) & (walk.t < walk.events.t[
        walk.events.kind == "touchdown"].iloc[1])
    assert np.allclose(angles[before_touchdown], 64.0 + rate * (walk.t[before_touchdown] - start))


def test_a_gif_is_written_frame_by_frame_with_progress(walk, tmp_path, capsys):
    from PIL import Image

    path = write_animation(trajectory_animation(walk, fps=10.0, speed=2.0), tmp_path / "w.gif",
                           fps=10.0, progress=True)
    frames = len(frame_times(walk, 10.0, 2.0))
    with Image.open(path) as gif:
        assert gif.n_frames == frames and gif.info["duration"] == 100
    assert f"animation frames: {frames}/{frames} completed" in capsys.readouterr().err


def test_blitted_frames_are_the_full_drawings_pixel_for_pixel(walk):
    """``rgba_frames`` draws the still figure once per backdrop colour and the moving artists
    over it: each frame, in every phase, must be exactly what a full draw of it shows."""
    anim = trajectory_animation(walk, fps=20.0, speed=1.0)
    frames = list(anim.rgba_frames())
    assert len(frames) == anim.n_frames
    phases = walk.phase[np.clip(np.searchsorted(walk.t, frame_times(walk, 20.0, 1.0)), 0,
                                len(walk.t) - 1)]
    firsts = [int(np.flatnonzero(phases == phase)[0]) for phase in np.unique(phases)]
    assert len(firsts) >= 2  # single and double stance at least
    canvas = anim.figure.canvas
    for frame in {0, anim.n_frames - 1, *firsts, *(f + 1 for f in firsts)} - {anim.n_frames}:
        anim.draw_frame(frame)
        canvas.draw()
        assert np.array_equal(frames[frame], np.asarray(canvas.buffer_rgba())), frame
    assert not np.array_equal(frames[0], frames[-1])  # the frames move


def test_an_mp4_draws_each_frame_once_through_its_writer(walk, tmp_path, monkeypatch):
    """Without ffmpeg here, a stand-in for matplotlib's ``FFMpegWriter`` records what reaches
    it: every frame, in order, on the animation's figure."""
    from matplotlib import animation

    import slipgait.figures.animation as module

    grabbed = []

    class Recorder(animation.AbstractMovieWriter):
        def setup(self, fig, outfile, dpi=None):
            super().setup(fig, outfile, dpi)

        def grab_frame(self, **savefig_kwargs):  # draws, as FFMpegWriter's savefig does
            self.fig.canvas.draw()
            grabbed.append(self.fig.axes[0].texts[0].get_text())

        def finish(self):
            Path(self.outfile).write_bytes(b"mp4")

    monkeypatch.setattr(module.animation, "FFMpegWriter", Recorder)
    monkeypatch.setattr(module, "check_animation_writer", lambda path: None)
    anim = trajectory_animation(walk, fps=10.0, speed=2.0)
    draws = []
    anim.figure.canvas.mpl_connect("draw_event", draws.append)
    assert write_animation(anim, tmp_path / "w.mp4").read_bytes() == b"mp4"
    assert len(draws) == anim.n_frames  # the writer's draw only
    expected = []
    for frame in range(anim.n_frames):
        anim.draw_frame(frame)
        expected.append(anim.figure.axes[0].texts[0].get_text())
    assert grabbed == expected and len(set(grabbed)) > 1


def test_animate_films_a_saved_trajectory(walk, tmp_path, monkeypatch):
    from PIL import Image

    monkeypatch.chdir(tmp_path)
    walk.to_netcdf(tmp_path / "walk.nc")
    result = CliRunner().invoke(app, ["animate", "--trajectory", "walk.nc", "--out", "w.gif",
                                      "--fps", "10", "--speed", "2"])
    assert result.exit_code == 0, result.output
    with Image.open(tmp_path / "w.gif") as gif:
        assert gif.n_frames == len(frame_times(walk, 10.0, 2.0))
    missing = CliRunner().invoke(app, ["animate", "-t", "gone.nc", "--out", "w2.gif"])
    assert missing.exit_code == 2 and "no trajectory file 'gone.nc'" in missing.output
    assert not (tmp_path / "w2.gif").exists()


@pytest.mark.parametrize("args, message", [
    (["--out", "w.png", "--r", "0.97", "--alpha", "69"], "must end in .gif, .mp4"),
    (["--out", "w.gif"], "give `--r` and `--alpha`"),
    (["--out", "w.gif", "--gait", "walk", "--r", "0.97"], "either `--gait`"),
    (["--out", "w.gif", "--r", "0.97", "--alpha", "69", "--fps", "500"], "`--fps` must be"),
    (["--out", "w.gif", "--trajectory", "walk.nc"], "either `--trajectory`"),
])
def test_animate_refuses_bad_input_in_one_line(args, message, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    result = CliRunner().invoke(app, ["animate", "-E", "820", *args])
    assert result.exit_code == 2 and message in result.output, result.output
    assert not list(tmp_path.iterdir())
