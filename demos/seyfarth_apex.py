"""Swing-leg retraction as Seyfarth, Geyer & Herr (2003) model it: the apex return map of
running at 5 m/s, its stable fixed points and their basins, with the leg held and retracting
at 50 deg/s from the apex (guide: Seyfarth 2003).

    python demos/seyfarth_apex.py [output folder]
"""

import slipgait as sg
from slipgait.figures import Figure
from _output import output_folder

out = output_folder()
E = sg.apex_energy(5.0, 1.0)  # 5 m/s at an apex of 1 m, as their figures
for rate in (0.0, 25.0, 50.0):
    params = sg.SLIPParams().with_swing_law("retract-from-apex", rate)
    stable = [point for point in sg.apex_fixed_points(E, 68.0, params, legs="monopod")
              if point.stable]
    for point in stable:
        low, high = sg.apex_basin(E, 68.0, point, params, legs="monopod")
        print(f"α_R = 68°, ω = {rate:g} deg/s: stable apex {point.height:.3f} m, attracting "
              f"{low:.3f}–{high:.3f} m")
    if not stable:
        print(f"α_R = 68°, ω = {rate:g} deg/s: no stable apex")
retracting = sg.SLIPParams(retraction_from="apex", retraction_rate=50.0)
heights = sg.iterate_apex(E, 1.25, 60.0, 8, retracting, legs="monopod")
print("from 1.25 m at α_R = 60°, ω = 50 deg/s, the apexes [m]:", heights.round(3))
path = sg.apex_path(E, 1.25, 60.0, 8, retracting, legs="monopod").samples
fig = Figure(figsize=(8, 2.5), layout="constrained")
ax = fig.subplots()
ax.plot(path.x, path.y, color="k")
ax.set(xlabel="x [m]", ylabel="y [m] (not to scale)",
       title="centre of mass from a 1.25 m apex, retracting at 50 deg/s from the apex")
fig.savefig(out / "seyfarth_path.png")
