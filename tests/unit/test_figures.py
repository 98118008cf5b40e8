"""Figures build from real data and carry labelled axes (each module is a pure function)."""

import pytest

import slipgait as sg
from slipgait.figures.region_plane import region_plane_figure
from slipgait.figures.robust_areas import robust_areas_figure
from slipgait.figures.trajectory import trajectory_figure
from slipgait.figures.viability import viability_figure
from slipgait.maps import Grid, compute_maps
from slipgait.regions import compute_regions
from slipgait.section import apex, feasible_boundary

GRID = Grid(n_r=15, n_vy=15, alpha_min=60.0, alpha_max=90.0, alpha_step=1.0)


@pytest.fixture(scope="module")
def regions(tmp_path_factory):
    maps = compute_maps([800.0, 840.0], GRID, cache_dir=tmp_path_factory.mktemp("cache"))
    return compute_regions(maps, [1.0, 2.0])


DIMENSIONLESS = ("step number", "steps", "duty factor", "Froude number", "vertical GRF / (m g)",
                 "fraction still in the gait")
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


def test_trajectory_figure(tmp_path):
    _check(trajectory_figure(sg.simulate(820.0, 0.97, 0.0, [69.0, 69.0])), tmp_path, 2)


def test_robust_areas_figure(regions, tmp_path):
    _check(robust_areas_figure(regions), tmp_path, 3)


def test_region_plane_figure(regions, tmp_path):
    p = sg.SLIPParams()
    fig = region_plane_figure(regions, [800.0, 840.0], 1.0,
                              boundaries={800.0: feasible_boundary(800.0, p)},
                              apexes={840.0: apex(840.0, p)[:2]})
    _check(fig, tmp_path, 2)


def test_viability_figure(regions, tmp_path):
    _check(viability_figure(regions, [800.0, 840.0]), tmp_path, 4)


def test_froude_figures(regions, tmp_path):
    from slipgait.figures.froude_hip import froude_hip_figure
    from slipgait.figures.froude_range import froude_range_figure
    from slipgait.gaits import robust_froude_range, symmetric_gaits

    _check(froude_range_figure(robust_froude_range(regions)), tmp_path, 1)
    table = symmetric_gaits(840.0, "all", n_r=15, grid=GRID, regions=regions, delta_alpha=1.0)
    _check(froude_hip_figure(table, 840.0), tmp_path, 1)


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


def test_transition_figures(tmp_path):
    from slipgait.figures.angle_sequence import angle_sequence_figure
    from slipgait.figures.dfe import dfe_figure
    from slipgait.figures.grf_transitions import grf_transitions_figure
    from slipgait.transitions import plan_transition

    grid = Grid(n_r=41, n_vy=41, alpha_min=55.0, alpha_max=90.0, alpha_step=0.25)
    maps = compute_maps([840.0], grid, cache_dir=tmp_path / "cache")
    walk = plan_transition(840.0, 1.0, "walk", "froude", grid=grid, maps=maps)
    run = plan_transition(840.0, 1.0, "run", "froude", grid=grid, maps=maps)
    _check(grf_transitions_figure({("froude", "walk"): walk, ("froude", "run"): run}),
           tmp_path, 2)
    _check(dfe_figure({"constant Froude": walk}), tmp_path, 1)
    _check(angle_sequence_figure({"walk → run": walk, "run → walk": run}), tmp_path, 2)
    regions = compute_regions(maps, 1.0)
    _check(region_plane_figure(regions, [840.0], 1.0, paths={840.0: [walk.steps]}),
           tmp_path, 1)


def test_survival_figures(tmp_path):
    from slipgait.figures.survival import survival_figure, survival_map_figure
    from slipgait.montecarlo import monte_carlo

    cache = tmp_path / "cache"
    result = monte_carlo(840.0, "walk", 1.0, n_walkers=30, n_steps=5, seed=1, grid=GRID,
                         cache_dir=cache)
    _check(survival_figure([result, result]), tmp_path, 2)
    _check(survival_map_figure(result), tmp_path, 1)


def test_sweep_figures(tmp_path):
    from slipgait.figures.sweep import sweep_figure
    from slipgait.sweeps import sweep

    cache = tmp_path / "cache"
    for parameter, values in (("k", [18000.0, 22000.0]), ("energy", [800.0, 840.0])):
        result = sweep(parameter, values, "800,840", grid=GRID, cache_dir=cache)
        _check(sweep_figure(result), tmp_path, 3)
