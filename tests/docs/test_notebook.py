"""The first hour in a Jupyter notebook, executed by a real kernel (nbclient), without
``%matplotlib inline``: every figure shows as an image — as a cell's last expression and by
``fig.show()``, alone or drawn into one's own figure (``figure=``, ``ax=``) — an animation plays as a cell's last expression, a trajectory shows as its
summary above its table, and a long computation's progress is a bar, not lines in a red box.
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


@pytest.mark.docs_examples
@pytest.mark.parametrize("cell", ["trajectory", "show", "regions", "survival", "survival_map",
                                  "robust_areas", "viability", "section_s", "phase",
                                  "composed", "axes"])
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
