"""Integer codes of the API: step outcomes, contact phases, event kinds.

Defined in ``kernels.codes`` (the kernels compile them in as constants) and imported from here
by everything above the step/maps/gridsets layer, so that no other module reaches into
``kernels``. The values are stable: they are stored in return maps on disk.
"""

from .kernels.codes import EventKind, Outcome, Phase

__all__ = ["EventKind", "Outcome", "Phase"]
