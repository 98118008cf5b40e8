"""The first hour in a Jupyter notebook, executed by a real kernel (nbclient), without
``%matplotlib inline``: every figure shows as an image — as a cell's last expression and by
``fig.show()``, each of the 24 figure functions, alone or drawn into one's own figure
(``figure=``, ``ax=``) — an animation plays as a cell's last expression, a trajectory shows as
its summary above its table, and a long computation's progress is a bar, not lines in a red
box.
Kept with the docs' examples: CI runs it after the README's test command."""

import nbformat
import pytest
from nbclient import NotebookClient

CELLS = {
    "trajectory": "import os\nos.environ.pop('CI', None)  # as on a researcher's machine\n"
                  "import slipgait as sg\n"
                  "traj = sg.simulate(820.0, 0.97, 0.0, [69.0] * 3, dt=0.01)\n"
                  "sg.plot.trajectory_figure(traj)",
    "summary": "traj",
    "show": "fig = sg.plot.trajectory_figure(traj)\nfig.show()",
    "regions": "maps = sg.compute_maps([840.0], sg.Grid.quick(), cache_dir='maps')\n"
               "regions = sg.compute_regions(maps, [1.0])\n"
               "sg.plot.region_plane_figure(regions, [840.0], 1.0)",
    "survival": "mc = sg.monte_carlo(820.0, 'walk', 1.0, n_walkers=20, n_steps=5,\n"
                "                    grid=sg.Grid.quick(), progress=False)\n"
                "sg.plot.survival_figure(mc)",
    "survival_map": "sg.plot.survival_map_figure(mc)",
    "robust_areas": "sg.plot.robust_areas_figure(regions)",
    "viability": "sg.plot.viability_figure(regions, [840.0])",
    "section_s": "sg.plot.section_s_figure({'walking': traj})",
    "phase": "phase = sg.analyze_phase(sg.load_recording(sg.sample_recording()))\n"
             "sg.plot.phase_difference_figure(phase)",
    "transition_point": "sg.plot.transition_point_figure(phase)",
    "composed": "import matplotlib.figure\n"
                "fig = matplotlib.figure.Figure(figsize=(13, 4), layout='constrained')\n"
                "mine, theirs = fig.subfigures(1, 2, width_ratios=(1, 2))\n"
                "mine.subplots().plot(traj.t, traj.y)\n"
                "sg.plot.phase_difference_figure(phase, figure=theirs)\n"
                "fig",
    "axes": "fig = matplotlib.figure.Figure(figsize=(11, 4), layout='constrained')\n"
            "left, right = fig.subplots(1, 2)\n"
            "left.plot(traj.t, traj.y)\n"
            "sg.plot.transition_point_figure(phase, ax=right)",
    "froude_range": "import slipgait.gaits\n"
                    "gaits = sg.symmetric_gaits(840.0, 'all', grid=sg.Grid.quick(), "
                    "regions=regions,\n"
                    "                           delta_alpha=1.0, cache_dir='maps')\n"
                    "sg.plot.froude_range_figure(slipgait.gaits.robust_froude_range(regions),\n"
                    "                            {840.0: gaits}, 1.0)",
    "froude_hip": "sg.plot.froude_hip_figure(gaits, 840.0)",
    "transitions": "walk = sg.plan_transition(840.0, 1.0, 'walk', 'froude', grid=sg.Grid.quick(),"
                   " maps=maps)\n"
                   "run = sg.plan_transition(840.0, 1.0, 'run', 'froude', grid=sg.Grid.quick(), "
                   "maps=maps)\n"
                   "walk",
    "dfe": "sg.plot.dfe_figure({'constant Froude number': walk})",
    "angle_sequence": "sg.plot.angle_sequence_figure({'walk → run': walk, 'run → walk': run})",
    "grf_transitions": "sg.plot.grf_transitions_figure({('froude', 'walk'): walk,\n"
                       "                                ('froude', 'run'): run})",
    "transition_regions": "sg.plot.transition_regions_figure(regions, [840.0], 1.0,\n"
                          "    examples={'walk → run': walk.path()}, example_energy=840.0)",
    "hopping": "fine = sg.Grid(n_r=61, n_vy=61, alpha_min=55.0, alpha_max=90.0, alpha_step=0.2)\n"
               "fine_maps = sg.compute_maps([840.0], fine, cache_dir='maps')\n"
               "cycle = sg.find_hopping(840.0, 1.0, grid=fine, maps=fine_maps)\n"
               "sg.plot.hopping_figure(sg.compute_regions(fine_maps, 1.0)"
               ".isel(energy=0, delta_alpha=0), cycle)",
    "sweep": "sg.plot.sweep_figure(sg.sweep('k', [18000.0, 22000.0], '840', "
             "grid=sg.Grid.quick(),\n"
             "                             cache_dir='maps'))",
    "retraction": "sg.plot.retraction_figure(sg.sweep('retraction_rate', [0.0, 50.0], '840',\n"
                  "    grid=sg.Grid.quick(), cache_dir='maps'))",
    "retracted_step": "sg.plot.retracted_step_figure({rate: sg.simulate(860.0, 0.90, 0.0, [78.0],\n"
                      "    sg.SLIPParams(retraction_rate=rate)) for rate in (0.0, 40.0)})",
    "calibration": "from slipgait.claims import QUANTITIES\n"
                   "def drifting(params):  # a made-up evaluation: each claim drifts with k\n"
                   "    return {name: q.paper + (params.k - 25000.0) / 5000.0 * q.tolerance\n"
                   "            for name, q in QUANTITIES.items()}\n"
                   "sg.plot.calibration_figure(sg.calibrate('15000:35000:5000', "
                   "evaluate=drifting))",
    "seyfarth": "import numpy as np\n"
                "from slipgait import seyfarth\n"
                "coarse = seyfarth.SeyfarthSettings(alpha_range=(52.0, 74.0, 1.0), heights=150,\n"
                "    stiffness_range=(10_000.0, 70_000.0, 5_000.0), periodic_steps=120)\n"
                "fixed = seyfarth.fixed_point_table(coarse)\n"
                "attraction = seyfarth.attraction_table(fixed)\n"
                "sg.plot.apex_return_maps_figure(seyfarth.return_map_curves(attraction, coarse),\n"
                "                                attraction, 5.0)",
    "apex_runs": "sg.plot.apex_runs_figure(seyfarth.steady_state_runs(coarse),\n"
                 "                         seyfarth.steady_state_paths(coarse))",
    "stiffness": "sg.plot.stiffness_figure(seyfarth.stiffness_table(seyfarth.range_table(fixed),"
                 " coarse))",
    "surface": "sg.plot.return_map_surface_figure(seyfarth.return_map_surface(\n"
               "    coarse, alphas=np.array([64.0, 68.0, 72.0])))",
    "animation": "sg.plot.trajectory_animation(traj, fps=5.0)",
}
"""Cells of the notebook, by what each shows."""


@pytest.fixture(scope="module")
def outputs(tmp_path_factory):
    notebook = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(source)
                                               for source in CELLS.values()])
    folder = tmp_path_factory.mktemp("notebook")
    NotebookClient(notebook, timeout=1800, kernel_name="python3",
                   resources={"metadata": {"path": str(folder)}}).execute()
    return {name: cell.outputs for name, cell in zip(CELLS, notebook.cells)}


def shown(outputs, kind):
    return [output for output in outputs if kind in output.get("data", {})]


NOT_FIGURES = ("summary", "transitions", "animation")
"""The cells that show something else than a figure."""


@pytest.mark.docs_examples
def test_the_notebook_draws_every_figure_function():
    """Each of ``sg.plot``'s figure functions is the last call of a cell that shows a figure:
    a figure function added without its cell fails here."""
    import re

    import slipgait as sg

    drawn = {name for cell, source in CELLS.items() if cell not in NOT_FIGURES
             for name in re.findall(r"sg\.plot\.(\w+_figure)\(", source)}
    assert drawn == {name for name in sg.plot.__all__ if name.endswith("_figure")}


@pytest.mark.docs_examples
@pytest.mark.parametrize("cell", [name for name in CELLS if name not in NOT_FIGURES])
def test_every_figure_shows_as_an_image(outputs, cell):
    images = shown(outputs[cell], "image/png")
    assert len(images) == 1, [output.get("data", {}).keys() for output in outputs[cell]]
    assert len(images[0]["data"]["image/png"]) > 10_000  # base64 of a drawn figure


@pytest.mark.docs_examples
def test_an_animation_plays_and_a_trajectory_is_its_summary(outputs):
    player = shown(outputs["animation"], "text/html")
    assert len(player) == 1 and "<script" in player[0]["data"]["text/html"]
    assert not [output for output in outputs["animation"] if output.get("name") == "stdout"]
    summary = shown(outputs["summary"], "text/html")[0]["data"]["text/html"]
    assert "Trajectory(E=820 J, 3 steps" in summary and "<table" in summary


@pytest.mark.docs_examples
def test_progress_in_a_notebook_is_a_bar(outputs):
    text = "".join(output.get("text", "") for output in outputs["regions"]
                   if output.get("name") == "stderr")
    widgets = shown(outputs["regions"], "application/vnd.jupyter.widget-view+json")
    assert widgets or "100%" in text, text  # tqdm's widget, or its line redrawn in place
    assert "completed in" not in text  # not the plain lines written to logs
    assert "Warning" not in text  # tqdm.auto's "IProgress not found" without ipywidgets
