"""Analysis of measured or simulated signals (paper appendices B and C): the angle of attack
from limb angles, and the Hilbert-transform phase analysis of hip trajectories.

Works on plain time series (numpy arrays or CSV files); knows nothing of the model.
"""

from .phase import PhaseAnalysis, analyze_phase
from .recording import Recording, load_recording
from .touchdown import TouchdownAnalysis, detect_touchdowns

__all__ = ["PhaseAnalysis", "Recording", "TouchdownAnalysis", "analyze_phase",
           "detect_touchdowns", "load_recording"]
