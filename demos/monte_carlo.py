"""Robustness checked by simulation: 200 walkers at 820 J whose angle of attack is drawn
inside the robust interval, 50 steps, on the quick grid (guide: Monte Carlo).

    python demos/monte_carlo.py [output folder]
"""

import slipgait as sg
from _output import output_folder

out = output_folder()
result = sg.monte_carlo(820.0, "walk", delta_alpha=1.0, n_walkers=200, n_steps=50,
                        grid=sg.Grid.quick())
for start, rate in zip(result.start_class.values, result.survival_rate.values):
    print(f"walkers starting {start}: {100 * rate:.0f} % walk all 50 steps")
sg.plot.survival_figure(result).savefig(out / "survival.png")
