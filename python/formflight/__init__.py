"""formflight: satellite formation-flying GNC simulator and flight-software workbench.

SI units everywhere (m, m/s, s, kg, N, rad); see docs/units.md and docs/frames.md.
"""

from formflight import relative
from formflight._core import __version__
from formflight.gravity import Drag, Gravity
from formflight.propagation import Propagation, PropagationError, propagate, propagate_batch

__all__ = ["__version__", "Drag", "Gravity", "Propagation", "PropagationError", "propagate", "propagate_batch", "relative"]
