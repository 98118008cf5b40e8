"""Animation of one simulated trajectory: the body, its legs on the ground and the swing leg at
its angle (held at the angle of attack, or retracting), frame by frame (matplotlib's
``FuncAnimation``; GIF through pillow, MP4 through ffmpeg)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib import animation
from matplotlib.backends.backend_agg import FigureCanvasAgg

from ..codes import Phase
from ..outputs import write_atomically
from ..progress import map_progress
from ..trajectory import LEGS, Trajectory
from . import Figure
from .style import LEG_COLOURS, PHASE_COLOURS

ANIMATION_SUFFIXES = (".gif", ".mp4")
"""Files an animation is written to: GIF (pillow, always there) or MP4 (needs ffmpeg)."""
MAX_FRAMES = 3000
"""Most frames of one animation (two minutes at 25 frames/s): a longer one is refused."""


def check_film(fps: float, speed: float) -> None:
    """Refuse a film rate ``fps`` [frames/s] outside [1, 60] or a ``speed`` (film time over
    model time) outside [0.05, 5], before anything is simulated.

    Raises
    ------
    ValueError
        Naming the value.
    """
    if not (np.isfinite(fps) and 1.0 <= fps <= 60.0):
        raise ValueError(f"`fps` must be in [1, 60] frames per second, got {fps!r}.")
    if not (np.isfinite(speed) and 0.05 <= speed <= 5.0):
        raise ValueError(f"`speed` must be in [0.05, 5] (1: real time), got {speed!r}.")


def frame_times(traj: Trajectory, fps: float, speed: float) -> np.ndarray:
    """Trajectory times [s] of the frames: ``fps`` frames per second of the film, the motion
    slowed down (``speed`` < 1) or sped up.

    Raises
    ------
    ValueError
        For a film rate or speed out of range (``check_film``), a trajectory without motion
        (its first step failed at once) or more than ``MAX_FRAMES`` frames.
    """
    check_film(fps, speed)
    if traj.t.size < 2 or not traj.t[-1] > traj.t[0]:
        failure = traj.steps.outcome.iloc[0] if len(traj.steps) else "no step"
        raise ValueError(f"nothing to film: the walker does not move (its first step ends at "
                         f"once: {failure}).")
    times = np.arange(traj.t[0], traj.t[-1], speed / fps)
    if times.size > MAX_FRAMES:
        raise ValueError(f"{times.size} frames: at most {MAX_FRAMES} (fewer steps, a lower "
                         "fps or a higher speed).")
    return times


def _next_contact(foot_x: np.ndarray) -> np.ndarray:
    """For each sample and leg, the index of the first sample at or after it where that leg is
    on the ground (len(foot_x) if never)."""
    on_ground = np.isfinite(foot_x)
    following = np.full(foot_x.shape, len(foot_x))
    for leg in LEGS:
        hits = np.flatnonzero(on_ground[:, leg])
        where = np.searchsorted(hits, np.arange(len(foot_x)))
        valid = where < hits.size
        following[valid, leg] = hits[where[valid]]
    return following


def swing_leg_angles(traj: Trajectory) -> np.ndarray:
    """The angle from the horizontal [deg] of the swing leg that lands next, at each sample,
    drawn turning evenly from the angle of attack of the step it lands in, at that step's
    start on S, to the angle at which the kernel landed it (``steps.landing_alpha``): exact
    for the held and the retracting leg (α + ω·t, and before the step's start the leg still
    turning towards α), a drawing of the other swing-leg laws' paths between their two true
    ends. Until a step's touchdown its own new leg lands next, after it the next step's (after
    the last step's, that step's angle again); a leg that never landed is drawn at α."""
    steps = traj.steps
    starts = np.r_[0.0, np.cumsum(steps.duration.to_numpy())]
    landed = traj.landings().t.to_numpy(float)
    index = np.minimum(traj.step, len(steps) - 1)
    lands_in = index + (traj.t > landed[index])  # nan: the step never landed, its leg is next
    alpha = np.r_[steps.alpha.to_numpy(float), steps.alpha.to_numpy(float)[-1:]]
    landing = np.r_[steps.landing_alpha.to_numpy(float), np.nan]
    to_landing = np.r_[landed, np.nan] - starts  # [s] from each step's start on S
    with np.errstate(invalid="ignore", divide="ignore"):
        rate = np.where(np.isfinite(landing), (landing - alpha) / to_landing, 0.0)
    return alpha[lands_in] + rate[lands_in] * (traj.t - starts[lands_in])


def leg_lines(traj: Trajectory, i: int, next_contact: np.ndarray,
              swing_angles: np.ndarray) -> list[tuple]:
    """The legs drawn at sample ``i``: (leg, foot x, foot y, in swing) for each leg on the
    ground, and for the swing leg that lands next, at rest length and its angle
    ``swing_angles[i]`` [deg] (``swing_leg_angles``: the model's swing leg lands at that angle
    when its foot reaches the ground)."""
    x, y = traj.x[i], traj.y[i]
    lines = [(leg, traj.foot_x[i, leg], 0.0, False) for leg in LEGS
             if np.isfinite(traj.foot_x[i, leg])]
    swinging = [leg for leg in LEGS if not np.isfinite(traj.foot_x[i, leg])]
    if swinging:
        leg = min(swinging, key=lambda g: next_contact[i, g])
        alpha = np.radians(swing_angles[i])
        r0 = traj.params.r0
        lines.append((leg, x + r0 * np.cos(alpha), y - r0 * np.sin(alpha), True))
    return lines


class TrajectoryAnimation(animation.FuncAnimation):
    """A ``FuncAnimation`` of a trajectory that plays in a notebook as a cell's last expression
    (its JavaScript player, ``to_jshtml``: matplotlib's own shows nothing unless
    ``rcParams["animation.html"]`` is set, and ``to_jshtml()`` typed in a cell printed 586 044
    characters of HTML), and whose frames ``write_animation`` renders fast (``rgba_frames``).

    Parameters
    ----------
    fig : Figure
        The figure drawn on, its layout already fixed (``trajectory_animation``).
    draw_frame : callable
        ``draw_frame(frame)`` sets the moving artists to frame ``frame`` and returns them.
    backdrop : Artist
        The one moving artist behind the others (the phase's colour over the whole axes).
    n_frames : int
        Number of frames.
    fps : float
        Frames per second of the film.
    """

    def __init__(self, fig: Figure, draw_frame, backdrop, n_frames: int, fps: float):
        super().__init__(fig, draw_frame, frames=n_frames, interval=1000.0 / fps, blit=False)
        self.figure, self.draw_frame, self.backdrop = fig, draw_frame, backdrop
        self.n_frames, self.fps = n_frames, fps

    def _repr_html_(self) -> str:
        return self.to_jshtml()

    def rgba_frames(self):
        """Yield each frame's pixels, a (height, width, 4) uint8 RGBA array, drawn by blitting:
        the still figure under each backdrop colour drawn once, each frame's moving artists
        over it. matplotlib's ``Animation.save`` draws every frame in full three times (the
        README's five-step example took 101 s; ``benchmarks/animation_speed.py``)."""
        canvas = self.figure.canvas
        moving = sorted((artist for artist in self.draw_frame(0) if artist is not self.backdrop),
                        key=lambda artist: artist.get_zorder())  # stable: ties as returned
        backgrounds = {}
        for artist in moving:
            artist.set_animated(True)  # left out of a full draw: the still background
        try:
            for frame in range(self.n_frames):
                self.draw_frame(frame)
                colour = tuple(self.backdrop.get_facecolor())
                if colour in backgrounds:
                    canvas.restore_region(backgrounds[colour])
                else:
                    canvas.draw()
                    backgrounds[colour] = canvas.copy_from_bbox(self.figure.bbox)
                    self.draw_frame(frame)  # the figure's first draw has matplotlib draw frame 0
                for artist in moving:
                    self.figure.draw_artist(artist)
                yield np.array(canvas.buffer_rgba())
        finally:
            for artist in moving:
                artist.set_animated(False)


def trajectory_animation(traj: Trajectory, fps: float = 25.0,
                         speed: float = 0.5) -> TrajectoryAnimation:
    """An animation of a trajectory: the body (a disc), each leg on the ground (solid, its
    colour as in the trajectory figure), the swing leg that lands next (dashed, at rest length
    and the angle of attack), the ground, the path so far, and time, step and phase.

    Parameters
    ----------
    traj : Trajectory
        A simulation from ``slipgait.simulate``.
    fps : float
        Frames per second of the film, in [1, 60].
    speed : float
        Film time over model time, in [0.05, 5]: 0.5 shows the motion at half speed.

    Returns
    -------
    TrajectoryAnimation
        A ``matplotlib.animation.FuncAnimation``: write it with ``write_animation``; as a
        notebook cell's last expression it plays there.
    """
    times = frame_times(traj, fps, speed)
    samples = np.clip(np.searchsorted(traj.t, times), 0, len(traj.t) - 1)
    next_contact, swing_angles = _next_contact(traj.foot_x), swing_leg_angles(traj)
    fig = Figure(figsize=(8, 3.2), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    r0 = traj.params.r0
    ax.set(xlim=(float(np.nanmin(traj.x)) - 0.6 * r0, float(np.nanmax(traj.x)) + 0.9 * r0),
           ylim=(-0.05, 1.25 * r0), aspect="equal", xlabel="horizontal position x [m]",
           ylabel="height y [m]", title=f"E = {traj.E:g} J, {len(traj.steps)} steps")
    ax.axhline(0.0, color="0.3", lw=1.0)
    path, = ax.plot([], [], color="0.6", lw=0.8)
    legs = {(leg, swing): ax.plot([], [], color=LEG_COLOURS[leg], lw=2.0,
                                  ls="--" if swing else "-")[0]
            for leg in LEGS for swing in (False, True)}
    body, = ax.plot([], [], "o", color="k", ms=9)
    label = ax.text(0.01, 0.97, "", transform=ax.transAxes, va="top", fontsize="small")
    low, high = ax.get_xlim()
    backdrop = ax.axvspan(low, high, color="none", alpha=0.35)  # the phase of each frame
    fig.get_layout_engine().execute(fig)
    fig.set_layout_engine("none")  # laid out once: constrained layout took half of each frame

    def draw(frame: int):
        i = samples[frame]
        path.set_data(traj.x[:i + 1], traj.y[:i + 1])
        body.set_data([traj.x[i]], [traj.y[i]])
        for line in legs.values():
            line.set_data([], [])
        for leg, foot_x, foot_y, swing in leg_lines(traj, i, next_contact, swing_angles):
            legs[leg, swing].set_data([foot_x, traj.x[i]], [foot_y, traj.y[i]])
        phase = Phase(int(traj.phase[i]))
        backdrop.set_color(PHASE_COLOURS.get(phase, "none"))
        backdrop.set_alpha(0.35)
        label.set_text(f"t = {traj.t[i]:.3f} s, step {int(traj.step[i]) + 1}, "
                       f"{phase.name.lower().replace('_', ' ')}")
        return [path, *legs.values(), body, label, backdrop]  # in the order drawn

    return TrajectoryAnimation(fig, draw, backdrop, len(samples), fps)


def check_animation_writer(path: Path) -> None:
    """Refuse, before any work, an animation file whose format cannot be written here: a
    suffix other than ``ANIMATION_SUFFIXES``, or MP4 without ffmpeg."""
    suffix = Path(path).suffix.lower()
    if suffix not in ANIMATION_SUFFIXES:
        raise ValueError(f"an animation is written as {' or '.join(ANIMATION_SUFFIXES)}, got "
                         f"{str(path)!r}.")
    if suffix == ".mp4" and not animation.writers.is_available("ffmpeg"):
        raise ValueError("MP4 needs ffmpeg, which is not installed here; write a .gif "
                         "(pillow) instead.")


def write_animation(anim: TrajectoryAnimation, path: str | Path, fps: float | None = None,
                    progress: bool | None = None) -> Path:
    """Write ``anim`` to ``path``: GIF through pillow from its blitted frames
    (``TrajectoryAnimation.rgba_frames``), MP4 through ffmpeg, one full draw per frame (the
    suffix picks; ``check_animation_writer`` says what is possible).

    Parameters
    ----------
    anim : TrajectoryAnimation
        From ``trajectory_animation``.
    path : str or Path
        The file, ``.gif`` or ``.mp4``; written atomically (an interrupted write leaves none).
    fps : float, optional
        Frames per second of the film; by default the animation's own.
    progress : bool, optional
        A bar of the frames written; None shows it where a person watches.

    Returns
    -------
    Path
        The file written.
    """
    path = Path(path)
    check_animation_writer(path)
    fps = anim.fps if fps is None else fps
    check_film(fps, 1.0)
    write = _write_gif if path.suffix.lower() == ".gif" else _write_mp4
    with map_progress(anim.n_frames, progress, "animation frames") as advance:
        return write_atomically(path, lambda target: write(anim, target, fps, advance))


def _write_gif(anim: TrajectoryAnimation, target: Path, fps: float, advance) -> None:
    """The frames as one looping GIF (pillow), each frame's 256 colours chosen by pillow's fast
    octree: within one level of each flat colour and at most 15 on antialiased edges, where
    pillow's default for RGBA frames merged the white figure into the phase's tint and the
    median cut of matplotlib's ``PillowWriter`` took 3.5 of the README example's 5 s."""
    from PIL import Image

    frames = []
    for pixels in anim.rgba_frames():
        frames.append(Image.fromarray(pixels[..., :3]).quantize(
            256, method=Image.Quantize.FASTOCTREE, dither=Image.Dither.NONE))
        advance(1)
    frames[0].save(target, save_all=True, append_images=frames[1:],
                   duration=int(1000 / fps), loop=0)


def _write_mp4(anim: TrajectoryAnimation, target: Path, fps: float, advance) -> None:
    """The frames as an MP4 through matplotlib's ``FFMpegWriter``, each drawn once."""
    writer = animation.FFMpegWriter(fps=fps)
    with writer.saving(anim.figure, target, dpi=anim.figure.dpi):
        for frame in range(anim.n_frames):
            anim.draw_frame(frame)
            writer.grab_frame()
            advance(1)
