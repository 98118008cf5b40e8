"""One step of the bipedal SLIP, then six steps as a trajectory: its figure, a film, and the
file it is saved in, loaded back (guide: getting started).

    python demos/step_and_trajectory.py [output folder]
"""

import slipgait as sg
from _output import output_folder

out = output_folder()
result = sg.step(E=820.0, r=0.97, vy=0.0, alpha=69.0)
print(f"one step from (r, v_y) = (0.97 m, 0 m/s) at α = 69°: {result.outcome.label}, "
      f"next state ({result.r:.4f} m, {result.vy:+.4f} m/s)")

traj = sg.simulate(820.0, 0.97, 0.0, [69.0] * 6, dt=0.01)
print(traj)
sg.plot.trajectory_figure(traj).savefig(out / "trajectory.png")
sg.plot.write_animation(sg.plot.trajectory_animation(traj), out / "walk.gif")
again = sg.Trajectory.from_netcdf(traj.to_netcdf(out / "walk.nc"))
print(f"saved and loaded back: {len(again.steps)} steps, energy {again.energy().mean():.3f} J")
