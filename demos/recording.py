"""A measured gait analysed as the paper's appendix does: the angle of attack at each
touchdown and the Hilbert phase of the hip height across a transition (guide: recorded
signals). The sample recording ships with slipgait; use your own CSV instead.

    python demos/recording.py [output folder]
"""

import slipgait as sg
from _output import output_folder

out = output_folder()
recording = sg.load_recording(sg.sample_recording())
phase = sg.analyze_phase(recording)
touchdowns = sg.detect_touchdowns(recording)
print(phase)
print(touchdowns)
sg.plot.phase_difference_figure(phase).savefig(out / "phase.png")
