"""Figures build from real data and carry labelled axes (each module is a pure function)."""

import numpy as np
import pytest
import xarray as xr
from matplotlib.backends.backend_agg import FigureCanvasAgg

import slipgait as sg
from slipgait.figures.region_plane import region_plane_figure
from slipgait.figures.robust_areas import robust_areas_figure
from slipgait.figures.trajectory import trajectory_figure
from slipgait.figures.viability import viability_figure
from slipgait.maps import Grid, compute_maps
from slipgait.regions import compute_regions
from slipgait.section import apex, feasible_boundary

from .composition import assert_composes, assert_draws_into_axes

GRID = Grid(n_r=15, n_vy=15, alpha_min=60.0, alpha_max=90.0, alpha_step=1.0)


@pytest.fixture(scope="module")
def regions(tmp_path_factory):
    maps = compute_maps([800.0, 840.0], GRID, cache_dir=tmp_path_factory.mktemp("cache"))
    return compute_regions(maps, [1.0, 2.0])


DIMENSIONLESS = ("step number", "steps", "duty factor", "Froude number", "vertical GRF / (m g)",
                 "fraction still in the gait", "number of")
"""Axis labels of dimensionless quantities: no unit, and never "[1]"."""


def _check(fig, tmp_path, n_axes):
    axes = [ax for ax in fig.axes if ax.get_xlabel()]
    assert len(axes) >= n_axes
    for ax in fig.axes:
        for label in (ax.get_xlabel(), ax.get_ylabel()):
            assert "[1]" not in label
            assert not label or "[" in label or label.startswith(DIMENSIONLESS), label
    fig.savefig(tmp_path / "figure.png")
    assert (tmp_path / "figure.png").stat().st_size > 5_000
    _check_legends_inside(fig)


def _check_legends_inside(fig):
    """Every legend of the figure and of its axes is drawn inside the figure (none clipped)."""
    renderer = FigureCanvasAgg(fig).get_renderer()
    fig.draw(renderer)
    legends = list(fig.legends) + [ax.get_legend() for ax in fig.axes if ax.get_legend()]
    for legend in legends:
        box = legend.get_window_extent(renderer)
        assert box.x0 >= fig.bbox.x0 - 1 and box.x1 <= fig.bbox.x1 + 1, (box, fig.bbox)
        assert box.y0 >= fig.bbox.y0 - 1 and box.y1 <= fig.bbox.y1 + 1, (box, fig.bbox)


def test_trajectory_figure_draws_the_path_and_each_legs_force_over_the_phases(tmp_path):
    traj = sg.simulate(820.0, 0.97, 0.0, [69.0, 69.0])
    fig = trajectory_figure(traj)
    _check(fig, tmp_path, 2)
    assert_composes(lambda **where: trajectory_figure(traj, **where))
    path, force = fig.axes[:2]
    np.testing.assert_array_equal(path.lines[0].get_xdata(), traj.x)
    np.testing.assert_array_equal(path.lines[0].get_ydata(), traj.y)
    assert [line.get_label() for line in force.lines] == ["leg 0", "leg 1"]
    for leg, line in enumerate(force.lines):
        np.testing.assert_array_equal(line.get_ydata(), traj.grf_y[:, leg])
    shaded = {patch.get_label() for patch in force.patches}
    assert "double stance" in shaded  # a walking step has double stance
    _legends_clear_of_the_data(fig)
    labels = [text.get_text() for text in fig.legends[0].get_texts()]
    assert labels == ["centre of mass", "leg 0", "leg 1", "double stance", "flight"]


def _legends_clear_of_the_data(fig):
    """No legend inside an axes: each is the figure's, outside every panel."""
    renderer = FigureCanvasAgg(fig).get_renderer()
    fig.draw(renderer)
    assert all(ax.get_legend() is None for ax in fig.axes)
    for legend in fig.legends:
        box = legend.get_window_extent(renderer)
        for ax in fig.axes:
            assert not box.overlaps(ax.get_window_extent(renderer)), (box, ax.get_title())


def test_robust_areas_figure_plots_each_gaits_area_per_delta_alpha(regions, tmp_path):
    fig = robust_areas_figure(regions)
    _check(fig, tmp_path, 3)
    assert_composes(lambda **where: robust_areas_figure(regions, **where))
    robust, transitions, coverage = fig.axes[:3]
    assert [ax.get_title()[:3] for ax in (robust, transitions, coverage)] == ["(a)", "(b)", "(c)"]
    assert len(robust.lines) == len(transitions.lines) == 3 * 2  # three gaits × two Δα
    assert len(coverage.lines) == 2 * 2
    walk_1 = 100 * regions["fraction_robust_walk"].sel(delta_alpha=1.0).values
    np.testing.assert_allclose(robust.lines[0].get_ydata(), walk_1)
    np.testing.assert_array_equal(robust.lines[0].get_xdata(), regions["energy"].values)
    run_2 = 100 * regions["fraction_transition_to_run"].sel(delta_alpha=2.0).values
    np.testing.assert_allclose(transitions.lines[3].get_ydata(), run_2)
    labels = {text.get_text() for legend in fig.legends for text in legend.get_texts()}
    assert {"walk", "run", "grounded run", "Δα = 1°", "Δα = 2°"} <= labels


def test_region_plane_figure_fills_the_regions_and_draws_boundary_and_apex(regions, tmp_path):
    p = sg.SLIPParams()
    boundary = feasible_boundary(800.0, p)
    known = regions.copy(deep=True)  # regions of known shape: blocks of the grid
    known["robust_run"][:] = False
    known["robust_walk"][:] = False
    known["robust_run"][0, 0, 2:5, 3:9] = True  # 800 J, Δα = 1°: 3 × 6 points
    known["robust_walk"][1, 0, 6:8, 5:7] = True  # 840 J: 2 × 2 points
    fig = region_plane_figure(known, [800.0, 840.0], 1.0, boundaries={800.0: boundary},
                              apexes={840.0: apex(840.0, p)[:2]})
    _check(fig, tmp_path, 2)
    low, high = fig.axes[:2]
    assert [low.get_title(), high.get_title()] == ["E = 800 J, Δα = 1°", "E = 840 J, Δα = 1°"]
    for ax, expected in ((low, (18, 0)), (high, (0, 4))):
        meshes = [c for c in ax.collections if c.__class__.__name__ == "QuadMesh"]
        filled = tuple(np.count_nonzero(~np.isnan(mesh.get_array())) for mesh in meshes)
        assert filled == expected  # robust running, then robust walking
    np.testing.assert_array_equal(low.lines[0].get_ydata(), boundary[1])
    np.testing.assert_array_equal(low.lines[1].get_ydata(), -boundary[1])
    assert high.lines[0].get_marker() == "*" and not high.lines[1:]
    labels = {text.get_text() for legend in fig.legends for text in legend.get_texts()}
    assert labels == {"robust running", "robust walking", "transition to robust running",
                      "transition to robust walking", "boundary of S",
                      "apex of S (fastest state)"}  # every mark drawn is named
    # from the regions alone: the boundary and apex of the model they were computed with
    alone = region_plane_figure(known, [800.0, 840.0], 1.0)
    assert_composes(lambda **where: region_plane_figure(known, [800.0, 840.0], 1.0, **where))
    for ax, E in zip(alone.axes, (800.0, 840.0)):
        np.testing.assert_array_equal(ax.lines[0].get_ydata(), feasible_boundary(E, p)[1])
        assert ax.lines[2].get_marker() == "*"
        assert tuple(ax.lines[2].get_xydata()[0]) == apex(E, p)[:2]


def test_region_plane_draws_symmetric_gaits_as_lines_robust_apart(regions, tmp_path):
    """The caption: "The solid black line depicts the symmetric gaits" (they were dots, robust
    and not robust alike); panels lettered as the paper's (e)–(g)."""
    import pandas as pd

    table = pd.DataFrame({"r": [0.93, 0.94, 0.95, 0.96, 0.99],
                          "robust": [True, True, False, False, True]})
    fig = region_plane_figure(regions, [800.0], 1.0, boundaries={}, apexes={},
                              symmetric={800.0: table}, letters="e")  # {}: none drawn
    _check(fig, tmp_path, 1)
    ax = fig.axes[0]
    assert ax.get_title().startswith("(e) E = 800 J")
    drawn = [(line.get_xdata().tolist(), line.get_linewidth()) for line in ax.lines]
    assert drawn == [([0.93, 0.94], 2.6), ([0.95, 0.96], 1.0), ([0.99], 2.6)]
    labels = {text.get_text() for legend in fig.legends for text in legend.get_texts()}
    assert {"symmetric gaits, robust", "symmetric gaits, not robust"} <= labels


def test_viability_figure_has_a_running_and_a_walking_panel_per_energy(regions, tmp_path):
    fig = viability_figure(regions, [800.0, 840.0])
    assert_composes(lambda **where: viability_figure(regions, [800.0, 840.0], **where))
    _check(fig, tmp_path, 4)
    assert [ax.get_title() for ax in fig.axes] == [
        "viable running, E = 800 J", "viable walking, E = 800 J",
        "viable running, E = 840 J", "viable walking, E = 840 J"]
    from slipgait.figures.robust_areas import delta_colours

    shades = delta_colours(np.sort(regions["delta_alpha"].values))
    for ax in fig.axes:
        assert len(ax.collections) == 2  # one shade per Δα
        drawn = [tuple(c.get_facecolor()[0][:3]) for c in ax.collections]
        assert drawn == [tuple(shade[:3]) for shade in shades]  # the copper scale of (a)–(d)
    labels = {text.get_text() for legend in fig.legends for text in legend.get_texts()}
    assert labels == {"Δα = 1°", "Δα = 2°"}


def test_plane_axes_are_labelled_from_the_datas_attributes(regions):
    """Axis labels come from ``long_name`` and ``units`` of the data (one source of truth),
    so renaming or re-dimensioning a variable relabels every figure."""
    from slipgait.figures.region_plane import region_plane_figure
    from slipgait.figures.style import axis_label

    expected = (f"{regions['r'].attrs['long_name']} [{regions['r'].attrs['units']}]",
                f"{regions['vy'].attrs['long_name']} [{regions['vy'].attrs['units']}]")
    assert (axis_label(regions["r"]), axis_label(regions["vy"])) == expected
    for fig in (viability_figure(regions, [800.0]),
                region_plane_figure(regions, [800.0], 1.0)):
        assert (fig.axes[0].get_xlabel(), fig.axes[0].get_ylabel()) == expected
    renamed = regions["r"].assign_attrs(long_name="leg length", units="cm")
    assert axis_label(renamed) == "leg length [cm]"
    assert axis_label(renamed.drop_attrs()) == "r"


def test_viability_figure_legend_of_the_reproductions_eight_delta_alpha_fits(regions, tmp_path):
    # The reproduction draws eight Δα values; in one row their legend ran off both sides.
    viable = regions[["viable_run", "viable_walk"]]
    eight = xr.concat([viable.assign_coords(delta_alpha=viable["delta_alpha"] + 2.0 * k)
                       for k in range(4)], "delta_alpha", data_vars="all", coords="minimal",
                      compat="override", join="outer")
    fig = viability_figure(eight, [800.0, 840.0])
    _check(fig, tmp_path, 4)
    assert len(fig.legends[0].get_texts()) == 8


def test_froude_figures(regions, tmp_path):
    from slipgait.figures.froude_hip import froude_hip_figure
    from slipgait.figures.froude_range import froude_range_figure
    from slipgait.gaits import robust_froude_range, symmetric_gaits

    _check(froude_range_figure(robust_froude_range(regions)), tmp_path, 1)
    for where in (assert_composes, assert_draws_into_axes):
        where(lambda **w: froude_range_figure(robust_froude_range(regions), **w))
    table = symmetric_gaits(840.0, "all", n_r=15, grid=GRID, regions=regions, delta_alpha=1.0)
    _check(froude_hip_figure(table, 840.0), tmp_path, 1)
    for where in (assert_composes, assert_draws_into_axes):
        where(lambda **w: froude_hip_figure(table, 840.0, **w))
    # Panel (d) shows what the text reads off it: the symmetric robust gaits' Froude range
    fig = froude_range_figure(robust_froude_range(regions), {840.0: table}, 1.0)
    _check(fig, tmp_path, 1)
    lines = {line.get_label(): line for line in fig.axes[0].get_lines()}
    walking = table[(table.gait == "walk") & (table.robust == True)].froude  # noqa: E712
    drawn = lines["symmetric robust walking, maximum (Δα = 1°)"].get_ydata()
    assert drawn[0] == pytest.approx(walking.max()) if len(walking) else np.isnan(drawn[0])
    assert lines["symmetric robust walking, maximum (Δα = 1°)"].get_linewidth() == 2.0
    region_lines = [line for line in fig.axes[0].get_lines() if line.get_alpha() == 0.35]
    assert region_lines  # the whole regions stay, lighter


def test_phase_figures(tmp_path):
    import numpy as np

    from slipgait.analysis import analyze_phase
    from slipgait.figures.phase_difference import phase_difference_figure
    from slipgait.figures.transition_point import transition_point_figure

    t = np.arange(0.0, 10.0, 0.005)
    y = np.where(t < 5, np.cos(2 * np.pi * 1.8 * t), np.cos(2 * np.pi * 2.5 * t + 1.0))
    result = analyze_phase(t=t, hip_height=0.95 + 0.03 * y)
    _check(transition_point_figure(result), tmp_path, 1)
    _check(phase_difference_figure(result), tmp_path, 1)
    for where in (assert_composes, assert_draws_into_axes):
        where(lambda **w: transition_point_figure(result, **w))
    assert_composes(lambda **where: phase_difference_figure(result, "walk → run", **where))
    named = phase_difference_figure(result, "const. Froude number, walk → run")
    title = named.get_suptitle()
    assert f"Δφ = {result.phase_change_deg:.1f}°" in title and "const. Froude number" in title
    # panel (b) shows the jump at its own scale: the fit after, relative to the fit before,
    # starts at the transition at the unwrapped phase change, drawn as an arrow from 0
    after_line = named.axes[1].lines[3]
    jump = np.degrees(result.fit_after[1] - result.fit_before[1])
    assert after_line.get_xdata()[0] == 0.0
    assert after_line.get_ydata()[0] == pytest.approx(jump)
    assert (jump - result.phase_change_deg) % 360 == pytest.approx(0.0, abs=1e-9) or \
        (jump - result.phase_change_deg) % 360 == pytest.approx(360.0, abs=1e-9)
    arrows = [a for a in named.axes[1].texts if a.arrow_patch is not None]
    assert len(arrows) == 1 and arrows[0].xy == (0.0, pytest.approx(jump))
    # (a) spans the phase of the whole recording, (b) a few periods around the jump
    span_a = np.degrees(np.ptp(named.axes[0].get_ylim()))
    span_b = np.ptp(named.axes[1].get_ylim())
    assert span_b < span_a / 5 and abs(jump) > 0.02 * span_b
    named = transition_point_figure(result, "const. Froude number, walk → run")
    assert "const. Froude number" in named.axes[0].get_title()


@pytest.fixture(scope="module")
def transitions_840(tmp_path_factory):
    from slipgait.transitions import plan_transition

    grid = Grid(n_r=41, n_vy=41, alpha_min=55.0, alpha_max=90.0, alpha_step=0.25)
    maps = compute_maps([830.0, 840.0], grid, cache_dir=tmp_path_factory.mktemp("cache"))
    walk = plan_transition(840.0, 1.0, "walk", "froude", grid=grid, maps=maps)
    run = plan_transition(840.0, 1.0, "run", "froude", grid=grid, maps=maps)
    return walk, run, compute_regions(maps, 1.0)


def _transition_span(ax):
    """The x range of the shaded 'transition' span of a per-step axis."""
    span = next(p for p in ax.patches if p.get_label() == "transition")
    return span.get_x(), span.get_x() + span.get_width()


def test_per_step_figures_show_steady_steps_around_the_shaded_transition(transitions_840,
                                                                         tmp_path):
    from slipgait.figures.angle_sequence import angle_sequence_figure
    from slipgait.figures.dfe import dfe_figure
    from slipgait.transitions import HOLD_STEPS, LEAD_STEPS

    walk, run, _ = transitions_840
    fig = dfe_figure({"constant Froude": walk})
    _check(fig, tmp_path, 1)
    assert_composes(lambda **where: dfe_figure({"constant Froude": walk}, **where))
    hip = fig.axes[0].lines[0].get_ydata()
    assert len(hip) == len(walk.steps)
    assert np.ptp(hip[:LEAD_STEPS]) < 1e-6  # steady before
    low, high = _transition_span(fig.axes[0])
    assert low == LEAD_STEPS - 0.5 and high == len(walk.steps) - HOLD_STEPS - 0.5
    fig = angle_sequence_figure({"walk → run": walk, "run → walk": run})
    _check(fig, tmp_path, 2)
    assert_composes(lambda **where: angle_sequence_figure({"walk → run": walk}, **where))
    # appendix B: against the angle of walking — the start gait of walk → run, the target
    # gait of run → walk
    walk_change, run_change = (ax.lines[0].get_ydata() for ax in fig.axes)
    np.testing.assert_array_equal(walk_change[:LEAD_STEPS], 0.0)
    assert np.all(run_change[:LEAD_STEPS] == float(run.start.alpha - run.target.alpha))


def test_grf_transition_figure_shows_strides_before_the_change(transitions_840, tmp_path):
    from slipgait.comparison import steps_at_axis_end
    from slipgait.figures.grf_transitions import grf_transitions_figure
    from slipgait.transitions import LEAD_STEPS

    walk, run, _ = transitions_840
    fig = grf_transitions_figure({("froude", "walk"): walk, ("froude", "run"): run})
    _check(fig, tmp_path, 2)
    assert_composes(lambda **where: grf_transitions_figure({("froude", "walk"): walk}, **where))
    switch = fig.axes[0].lines[-1].get_xdata()[0]  # the dotted line at the gait change
    assert switch >= walk.trajectory.steps.duration.iloc[:LEAD_STEPS].sum() - 1e-9
    # a panel whose transition steps at the end of the angle axis says so, the others do not
    last = float(run.transition.alpha.iloc[0])
    fig = grf_transitions_figure({("froude", "walk"): walk, ("froude", "run"): run}, last)
    for ax, result in zip(fig.axes[:2], (walk, run)):
        noted = any("the end of the angle axis" in text.get_text() for text in ax.texts)
        assert noted == bool(steps_at_axis_end(result, last))
    assert steps_at_axis_end(run, last)


def test_transition_regions_figure_hatches_both_mechanisms_and_numbers_states(transitions_840,
                                                                              tmp_path):
    from slipgait.figures.transition_regions import transition_regions_figure

    walk, run, regions = transitions_840
    fig = transition_regions_figure(regions, [830.0, 840.0], 1.0,
                                    examples={"walk → run": walk.path(), "run → walk": run.path()},
                                    example_energy=840.0)
    _check(fig, tmp_path, 3)
    assert_composes(lambda **where: transition_regions_figure(regions, [840.0], 1.0, **where))
    assert [ax.get_title() for ax in fig.axes] == ["E = 830 J", "E = 840 J",
                                                   "examples at E = 840 J"]
    hatched = {c.hatches[0] for ax in fig.axes for c in ax.collections
               if getattr(c, "hatches", [None])[0] and any(len(p.vertices) for p in c.get_paths())}
    assert {"////", 4 * "\\", "----"} <= hatched  # both one-step directions, and mechanism 1
    one = regions.sel(energy=840.0, delta_alpha=1.0)
    assert one.mechanism2_walk_to_run.any() and one.mechanism2_run_to_walk.any()
    # the example paths are named in the figure's legend, below the panels, not over a set
    assert all(ax.get_legend() is None for ax in fig.axes)
    assert {"walk → run", "run → walk"} <= {t.get_text() for t in fig.legends[0].get_texts()}
    _check_legends_inside(fig)
    labels = [t for t in fig.axes[-1].texts]
    assert labels[0].get_text().startswith("1")
    positions = [tuple(np.round(t.xy, 4)) for t in labels]
    assert len(positions) == len(set(positions))  # no labels piled on one state


def test_froude_hip_figure_draws_an_arrow_per_strategy(transitions_840, tmp_path):
    from slipgait.figures.froude_hip import froude_hip_figure
    from slipgait.gaits import symmetric_gaits

    walk, run, regions = transitions_840
    table = symmetric_gaits(840.0, "all", n_r=15, grid=GRID, regions=regions.sel(energy=[840.0]),
                            delta_alpha=1.0)
    fig = froude_hip_figure(table, 840.0, arrows={"constant Froude number": (walk.start,
                                                                            walk.target)})
    _check(fig, tmp_path, 1)
    arrows = [t for t in fig.axes[0].texts if t.arrow_patch is not None]
    assert len(arrows) == 1
    assert tuple(arrows[0].xy) == (100 * walk.target.hip_amplitude, walk.target.froude)


def test_section_s_figure_marks_S_and_the_phases(tmp_path):
    from slipgait.figures.section_s import section_s_figure

    walk = sg.simulate(840.0, 0.97, 0.0, [69.0])
    fig = section_s_figure({"walking": walk})
    _check(fig, tmp_path, 1)
    assert_composes(lambda **where: section_s_figure({"walking": walk}, **where))
    texts = [t.get_text() for t in fig.axes[0].texts]
    assert texts.count("S") == 2 and "touchdown" in texts
    assert len(fig.axes[0].patches) >= 1  # the double stance shaded

    def legs(figure):
        return [line for line in figure.axes[0].lines
                if len(line.get_xdata()) == 2 and line.get_ydata()[0] == 0.0 < line.get_ydata()[1]]

    uniform = sg.simulate(840.0, 0.97, 0.0, [69.0], dt=0.01)  # no sample at any event
    assert len(legs(section_s_figure({"walking": uniform}))) == len(legs(fig)) >= 3


def test_survival_figures(tmp_path):
    from slipgait.figures.survival import survival_figure, survival_map_figure
    from slipgait.montecarlo import monte_carlo

    cache = tmp_path / "cache"
    result = monte_carlo(840.0, "walk", 1.0, n_walkers=30, n_steps=5, seed=1, grid=GRID,
                         cache_dir=cache)
    _check(survival_figure([result, result]), tmp_path, 2)
    _check(survival_map_figure(result), tmp_path, 1)
    assert_composes(lambda **where: survival_figure(result, **where))
    for where in (assert_composes, assert_draws_into_axes):
        where(lambda **w: survival_map_figure(result, **w))


def test_sweep_figures(tmp_path):
    from slipgait.figures.sweep import sweep_figure
    from slipgait.sweeps import sweep

    cache = tmp_path / "cache"
    for parameter, values in (("k", [18000.0, 22000.0]), ("energy", [800.0, 840.0])):
        result = sweep(parameter, values, "800,840", grid=GRID, cache_dir=cache)
        _check(sweep_figure(result), tmp_path, 3)
    assert_composes(lambda **where: sweep_figure(result, **where))


def test_hopping_figure_shows_the_regions_and_the_alternating_states(tmp_path):
    from slipgait.figures.hopping import hopping_figure
    from slipgait.transitions import find_hopping

    grid = Grid(n_r=61, n_vy=61, alpha_min=55.0, alpha_max=90.0, alpha_step=0.2)
    maps = compute_maps([840.0], grid, cache_dir=tmp_path / "cache")
    cycle = find_hopping(840.0, 1.0, grid=grid, maps=maps)
    one = compute_regions(maps, 1.0).isel(energy=0, delta_alpha=0)
    fig = hopping_figure(one, cycle)
    _check(fig, tmp_path, 2)
    assert_composes(lambda **where: hopping_figure(one, cycle, **where))
    plane, force = fig.axes[:2]
    arrows = [t for t in plane.texts if t.arrow_patch is not None]
    assert {tuple(a.xy) for a in arrows} == {(cycle.r, cycle.vy), tuple(cycle.middle)}
    assert len(force.lines) == 2 and force.get_xlabel() == "time t [s]"


def test_calibration_figure_marks_subsets_the_agreement_band_and_the_best_value(tmp_path):
    from slipgait.calibration import HELD_OUT, calibrate
    from slipgait.claims import QUANTITIES
    from slipgait.figures.calibration import calibration_figure

    def synthetic(params):
        drift = (params.k - 25_000.0) / 5000.0
        return {name: q.paper + drift * q.tolerance for name, q in QUANTITIES.items()}

    result = calibrate("15000:35000:2500", evaluate=synthetic)
    fig = calibration_figure(result)
    _check(fig, tmp_path, 2)
    assert_composes(lambda **where: calibration_figure(result, **where))
    claims_ax = fig.axes[0]
    lines = [line for line in claims_ax.lines if not line.get_label().startswith("_")]
    assert len(lines) == len(QUANTITIES)
    dashed = {line.get_label() for line in lines if line.get_linestyle() == "--"}
    assert dashed == {f"{name} (held out)" for name in HELD_OUT}
    from matplotlib.colors import same_color

    assert any(float(np.asarray(line.get_xdata())[0]) == 25_000.0 for line in claims_ax.lines
               if same_color(line.get_color(), "#1b6e20"))  # the best value


def _retraction_sweep():
    """A retraction sweep by hand (the figure computes nothing): 3 rates × 2 energies, stable
    running at 50 deg/s only."""
    from slipgait.codes import Gait

    rates, energies = np.array([0.0, 50.0, 100.0]), np.array([[820.0, 860.0]] * 3)
    dims = ("value", "energy_index")
    data = {f"fraction_robust_{gait}": (dims, np.array([[0.2, 0.3], [0.25, 0.35], [0.1, 0.0]])
                                        + 0.01 * i) for i, gait in enumerate(Gait)}
    nan = np.nan
    for gait in Gait:
        low = [[nan, nan], [62.0, 64.0], [nan, nan]] if gait is Gait.RUN else [[nan] * 2] * 3
        high = [[nan, nan], [65.0, 66.5], [nan, nan]] if gait is Gait.RUN else [[nan] * 2] * 3
        data[f"stable_alpha_min_{gait}"] = (dims, np.array(low))
        data[f"stable_alpha_max_{gait}"] = (dims, np.array(high))
        data[f"stable_count_{gait}"] = (dims, np.isfinite(np.array(low)).astype(int) * 3)
    data["transition_energy"] = ("value", np.array([840.0, 830.0, np.nan]), {"units": "J"})
    return xr.Dataset(data, coords={
        "value": ("value", rates, {"units": "deg/s", "long_name": "swing-leg retraction rate ω"}),
        "energy": (dims, energies, {"units": "J", "long_name": "total energy"})}).assign_attrs(
        parameter="retraction_rate")


def test_retraction_figure_draws_each_rate_the_transition_and_the_stable_angles(tmp_path):
    from slipgait.figures.retraction import ENERGY_SPREAD, retraction_figure

    sweep = _retraction_sweep()
    fig = retraction_figure(sweep)
    walk, grounded, run, transition, stable, counts = fig.axes[:6]
    for ax, gait in ((walk, "walk"), (grounded, "grounded_run"), (run, "run")):
        curves = [line.get_ydata() for line in ax.get_lines()]
        assert len(curves) == 3  # one per rate
        for curve, expected in zip(curves, 100 * sweep[f"fraction_robust_{gait}"].values):
            np.testing.assert_allclose(curve, expected)
    np.testing.assert_array_equal(transition.get_lines()[0].get_ydata(), [840.0, 830.0, np.nan])
    assert [t.get_text() for t in transition.texts] == ["none"]  # no transition at 100 deg/s
    bars = [line for line in stable.get_lines() if len(line.get_xdata()) == 2]
    assert sorted(tuple(line.get_ydata()) for line in bars) == [(62.0, 65.0), (64.0, 66.5)]
    spread = 0.5 * ENERGY_SPREAD * 50.0  # the bars of one rate sit side by side around it
    assert all(abs(line.get_xdata()[0] - 50.0) <= spread for line in bars)
    assert len({line.get_xdata()[0] for line in bars}) == 2
    assert [t.get_text() for t in stable.texts] == ["none", "820 J", "860 J", "none"]
    run_counts = [line for line in counts.get_lines()
                  if line.get_label() == "running"][0].get_ydata()
    np.testing.assert_array_equal(run_counts, [0, 6, 0])
    assert len(fig.legends) == 1 and len(fig.legends[0].get_texts()) == 3
    _check(fig, tmp_path, 6)
    assert_composes(lambda **where: retraction_figure(sweep, **where))


def test_retracted_step_figure_lands_each_leg_at_its_retracted_angle(tmp_path):
    from slipgait.figures.retraction import retracted_step_figure

    steps = {rate: sg.simulate(860.0, 0.90, 0.0, [78.0], sg.SLIPParams(retraction_rate=rate))
             for rate in (0.0, 40.0)}  # 40 deg/s lands at 88.3°, short of the vertical
    fig = retracted_step_figure(steps)
    path, angle = fig.axes[:2]
    for rate, traj in steps.items():
        touchdown = traj.events[traj.events.kind == "flight_touchdown"].iloc[0]
        landing = float(traj.steps.landing_alpha.iloc[0])
        assert landing == pytest.approx(78.0 + rate * touchdown.t)
        dots = [line for line in angle.get_lines() if line.get_marker() == "o"
                and line.get_xdata()[0] == pytest.approx(touchdown.t)]
        assert dots and dots[0].get_ydata()[0] == pytest.approx(landing)
        legs = [line for line in path.get_lines() if len(line.get_xdata()) == 2
                and line.get_xdata()[0] == pytest.approx(touchdown.x)]
        (x0, x1), (y0, y1) = legs[0].get_xdata(), legs[0].get_ydata()
        assert np.degrees(np.arctan2(y0 - y1, x1 - x0)) == pytest.approx(landing)
        assert np.hypot(x1 - x0, y1 - y0) == pytest.approx(traj.params.r0)
    assert float(steps[40.0].steps.landing_alpha.iloc[0]) > 78.0 == float(
        steps[0.0].steps.landing_alpha.iloc[0])
    _check(fig, tmp_path, 2)
    assert_composes(lambda **where: retracted_step_figure(steps, **where))


def test_figures_and_animations_show_themselves_in_a_notebook():
    """``sg.plot.trajectory_figure(traj)`` as a notebook cell's last expression showed
    ``<Figure size 900x600 with 2 Axes>``: made without pyplot, no inline backend registered
    it. ``trajectory_animation(traj)`` showed nothing, and ``.to_jshtml()`` printed HTML."""
    from IPython.core.interactiveshell import InteractiveShell

    from slipgait.figures import show_inline_in_notebooks
    from slipgait.figures.animation import trajectory_animation
    from slipgait.figures.trajectory import trajectory_figure

    shell = InteractiveShell.instance()
    try:
        traj = sg.simulate(820.0, 0.97, 0.0, [69.0])
        before, _ = shell.display_formatter.format(trajectory_figure(traj))
        assert show_inline_in_notebooks(shell)
        shown, _ = shell.display_formatter.format(trajectory_figure(traj))
        assert "image/png" not in before and shown["image/png"].startswith("iVBOR")  # PNG
        html = shell.display_formatter.format(trajectory_animation(traj, fps=5.0))[0]
        assert "<script" in html["text/html"] and "Animation" in html["text/html"]
    finally:
        InteractiveShell.clear_instance()


def test_show_displays_in_a_notebook_and_hands_the_figure_to_pyplot_elsewhere(monkeypatch):
    """``fig.show()`` raised "Figure.show works only for figures managed by pyplot": in a
    notebook (a shell with a kernel) it now displays the figure, elsewhere pyplot adopts it,
    so that ``pyplot.show()`` shows it too."""
    import IPython.display
    import matplotlib.pyplot as plt

    from slipgait import figures
    from slipgait.figures.trajectory import trajectory_figure

    fig = trajectory_figure(sg.simulate(820.0, 0.97, 0.0, [69.0]))
    shown = []
    monkeypatch.setattr(IPython.display, "display", shown.append)
    monkeypatch.setattr(figures, "running_shell", lambda: type("Kernel", (), {"kernel": 1})())
    fig.show()
    assert shown == [fig] and fig.canvas.manager is None
    monkeypatch.setattr(figures, "running_shell", lambda: None)
    try:
        fig.show(warn=False)
        assert fig.canvas.manager is not None and plt.gcf() is fig
    finally:
        plt.close(fig)


def test_every_figure_function_composes_and_its_composition_is_tested():
    """Every ``sg.plot`` figure function takes ``figure=`` (the single-panel ones ``ax=`` as
    well), and the tests draw each one into a subfigure: a function added without it fails."""
    import inspect
    import re
    from pathlib import Path

    tests = "".join(path.read_text() for path in Path(__file__).parent.glob("test_*.py"))
    composed = set(re.findall(r"lambda \*\*w(?:here)?: (\w+_figure)\(", tests))
    figures = [name for name in sg.plot.__all__ if name.endswith("_figure")]
    assert len(figures) == 24
    for name in figures:
        parameters = inspect.signature(getattr(sg.plot, name)).parameters
        assert parameters["figure"].kind is inspect.Parameter.KEYWORD_ONLY, name
        assert parameters["figure"].default is None and name in composed, name
    single = {name for name in figures if "ax" in inspect.signature(getattr(sg.plot, name))
              .parameters}
    assert single == {"froude_hip_figure", "froude_range_figure", "survival_map_figure",
                      "transition_point_figure"}
    assert single <= set(re.findall(r"assert_draws_into_axes\):\n\s+where\(lambda \*\*w: "
                                    r"(\w+_figure)\(", tests))


def test_a_figure_or_axes_that_cannot_be_drawn_into_is_refused_in_one_line():
    import matplotlib.figure

    from slipgait.figures import canvas, canvas_axes

    with pytest.raises(TypeError, match="takes a matplotlib Figure or SubFigure.*not int"):
        canvas(3, (4.0, 3.0))
    with pytest.raises(TypeError, match="ax= takes a matplotlib Axes, not str"):
        canvas_axes("left", None, (4.0, 3.0))
    host = matplotlib.figure.Figure()
    ax = host.subplots()
    with pytest.raises(ValueError, match="not both"):
        canvas_axes(ax, host, (4.0, 3.0))
    with pytest.raises(ValueError, match="already holds 1 axes"):
        canvas(host, (4.0, 3.0))
    assert canvas_axes(ax, None, (4.0, 3.0)) == (host, ax)
    new = canvas(None, (4.0, 3.0))
    assert isinstance(new, sg.figures.Figure) and tuple(new.get_size_inches()) == (4.0, 3.0)
    assert new.get_layout_engine().__class__.__name__ == "ConstrainedLayoutEngine"
