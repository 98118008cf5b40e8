"""A planned walk-to-run transition at 840 J under the paper's Froude strategy, on the quick
grid (guide: transitions and hopping; the hopping cycle, ``sg.find_hopping``, needs the paper
grid: the quick grid has none from 820 to 880 J).

    python demos/transition.py [output folder]
"""

import slipgait as sg
from _output import output_folder

out = output_folder()
plan = sg.plan_transition(840.0, delta_alpha=1.0, start="walk", strategy="froude",
                          grid=sg.Grid.quick())
print(plan)
print(plan.steps[["gait", "alpha", "froude"]].to_string())
sg.plot.trajectory_figure(plan.trajectory).savefig(out / "walk_to_run.png")
