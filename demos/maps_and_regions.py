"""Return maps at two energies on the quick grid, the robust regions for Δα = 1°, and their
plane figure (guide: return maps, regions).

    python demos/maps_and_regions.py [output folder]
"""

import slipgait as sg
from _output import output_folder

out = output_folder()
maps = sg.compute_maps([830.0, 840.0], sg.Grid.quick())  # cached after the first run
regions = sg.compute_regions(maps, delta_alpha=[1.0])
for gait in ("walk", "run"):
    fraction = regions[f"fraction_robust_{gait}"].sel(delta_alpha=1.0).values
    print(f"robust {gait}ing at Δα = 1°, fraction of S at 830 and 840 J: "
          f"{fraction[0]:.3f}, {fraction[1]:.3f}")
sg.plot.region_plane_figure(regions, [830.0, 840.0], 1.0).savefig(out / "regions.png")
