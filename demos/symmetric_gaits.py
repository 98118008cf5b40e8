"""The symmetric gaits at 840 J — walking, running, grounded running — with their Froude
number, hip excursion and duty factor (guide: symmetric gaits).

    python demos/symmetric_gaits.py [output folder]
"""

import slipgait as sg
from _output import output_folder

out = output_folder()
gaits = sg.symmetric_gaits(840.0, gait="all", n_r=41)
summary = gaits.groupby("gait").agg(gaits=("r", "size"), froude_min=("froude", "min"),
                                    froude_max=("froude", "max"))
print(summary.round(3).to_string())
gaits.to_csv(out / "symmetric_gaits.csv", index=False)
fastest = gaits.loc[gaits.froude.idxmax()]
traj = sg.simulate(840.0, fastest.r, 0.0, [fastest.alpha] * 4)
sg.plot.trajectory_figure(traj).savefig(out / "fastest_symmetric_gait.png")
