"""Every figure of slipgait in one place: ``import slipgait.plot as sp``, then
``sp.region_plane_figure(regions, [840.0], 1.0)``. Each function returns a matplotlib
``Figure`` (shown inline as a notebook cell's last expression or by ``fig.show()``, which
outside a notebook hands it to pyplot's window; ``fig.savefig(path)`` to write it) or, given
``figure=`` — one's own figure or one of its ``subfigures`` — draws into that and returns it;
the single-panel ones draw into one's own axes with ``ax=``. The exception is
``trajectory_animation``, which returns a ``TrajectoryAnimation``, a ``FuncAnimation``
(``write_animation(anim, "walk.gif")`` writes it in seconds, with a bar of the frames; it
plays as a notebook cell's last expression). The functions live in the modules of
``slipgait.figures``, one per figure, where their docstrings say what each draws."""

from .figures.angle_sequence import angle_sequence_figure
from .figures.animation import trajectory_animation, write_animation
from .figures.calibration import calibration_figure
from .figures.dfe import dfe_figure
from .figures.froude_hip import froude_hip_figure
from .figures.froude_range import froude_range_figure
from .figures.grf_transitions import grf_transitions_figure
from .figures.hopping import hopping_figure
from .figures.phase_difference import phase_difference_figure
from .figures.region_plane import region_plane_figure
from .figures.retraction import retracted_step_figure, retraction_figure
from .figures.robust_areas import robust_areas_figure
from .figures.section_s import section_s_figure
from .figures.seyfarth import (apex_return_maps_figure, apex_runs_figure,
                               return_map_surface_figure, stiffness_figure)
from .figures.survival import survival_figure, survival_map_figure
from .figures.sweep import sweep_figure
from .figures.trajectory import trajectory_figure
from .figures.transition_point import transition_point_figure
from .figures.transition_regions import transition_regions_figure
from .figures.viability import viability_figure

__all__ = [
    "angle_sequence_figure", "apex_return_maps_figure", "apex_runs_figure",
    "calibration_figure", "dfe_figure", "froude_hip_figure",
    "froude_range_figure", "grf_transitions_figure", "hopping_figure",
    "phase_difference_figure", "region_plane_figure", "retracted_step_figure",
    "retraction_figure", "return_map_surface_figure", "robust_areas_figure",
    "section_s_figure", "stiffness_figure", "survival_figure", "survival_map_figure",
    "sweep_figure",
    "trajectory_animation", "trajectory_figure", "transition_point_figure",
    "transition_regions_figure", "viability_figure", "write_animation",
]
