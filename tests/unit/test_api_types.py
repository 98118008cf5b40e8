"""Wrong types and foreign Datasets given to the public API: a TypeError or ValueError naming
the argument, never an AttributeError, KeyError or MemoryError from deep inside."""

import pytest

import slipgait as sg
from slipgait.gaits import symmetric_gaits
from slipgait.maps import Grid
from slipgait.montecarlo import monte_carlo
from slipgait.transitions import find_hopping, plan_transition

TINY = Grid(n_r=9, n_vy=9, alpha_min=60.0, alpha_max=90.0, alpha_step=2.0)


@pytest.fixture(scope="module")
def maps(tmp_path_factory):
    return sg.compute_maps([840.0], TINY, cache_dir=tmp_path_factory.mktemp("cache"))


@pytest.mark.parametrize("call, error, match", [
    (lambda m: sg.compute_regions("x", 1.0), TypeError, "`maps` must be the xarray.Dataset"),
    (lambda m: plan_transition(840.0, maps="x"), TypeError, "`maps` must be an xarray.Dataset"),
    (lambda m: find_hopping(840.0, maps=m.drop_vars("energy").rename(energy="E")), ValueError,
     "`maps` has no `energy` dimension"),
    (lambda m: plan_transition(850.0, maps=m, grid=TINY), ValueError,
     "`maps` has no energy = 850.0; it has 840"),
    (lambda m: symmetric_gaits(840.0, "walk", grid=TINY,
                               regions=sg.compute_regions(m, 2.0), delta_alpha=1.0),
     ValueError, "`regions` has no delta_alpha = 1.0; it has 2"),
    (lambda m: symmetric_gaits(840.0, "walk", params="paper"), TypeError,
     "`params` must be a SLIPParams"),
    (lambda m: monte_carlo(820.0, grid="quick"), TypeError, "`grid` must be a Grid"),
    (lambda m: sg.step_batch("820", 0.97, 0.0, 69.0), TypeError, "`E` must be a real number"),
    (lambda m: sg.simulate(820.0, 0.97, 0.0, [69.0] * 10_001), ValueError,
     "sequence of 1 to 10000 angles"),
])
def test_wrong_inputs_are_named(maps, call, error, match):
    with pytest.raises(error, match=match):
        call(maps)


def test_smallest_angle_falls_and_is_not_misclassified():
    from slipgait.step import ALPHA_MIN_DEG

    for E, r, vy in [(820.0, 0.97, 0.3), (880.0, 0.9, 0.3), (820.0, 0.97, -0.2)]:
        assert sg.step(E, r, vy, ALPHA_MIN_DEG).outcome == sg.Outcome.FALL


def test_a_notebook_needs_only_import_slipgait():
    """The analyses of the guide and every figure from the top-level namespace; results show
    as a summary and a table in a notebook, not thousands of numbers."""
    import slipgait as sg
    import slipgait.figures as figures_package

    for name in ("symmetric_gaits", "plan_transition", "find_hopping", "monte_carlo", "sweep",
                 "calibrate", "reproduce", "load_recording", "analyze_phase",
                 "detect_touchdowns", "sample_recording"):
        assert callable(getattr(sg, name)) and name in dir(sg), name
    drawn = {name for name in sg.plot.__all__ if callable(getattr(sg.plot, name))}
    import re
    from pathlib import Path

    defined = {match for path in Path(figures_package.__file__).parent.glob("*.py")
               for match in re.findall(r"^def (\w+_figure|\w+_animation)\(", path.read_text(),
                                       re.M)}
    assert drawn == defined | {"write_animation"}  # every figure function, none forgotten
    traj = sg.simulate(820.0, 0.97, 0.0, [73.7697] * 2)
    page = traj._repr_html_()
    assert page.startswith("<p><code>Trajectory(E=820 J, 2 steps") and page.count("<tr") == 3
