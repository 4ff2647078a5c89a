"""formflight: satellite formation-flying GNC simulator and flight-software workbench.

SI units everywhere (m, m/s, s, kg, N, rad); see docs/units.md and docs/frames.md.

Scenarios are the Python API too: `formflight.load("canx45")` (a built-in name or a .toml
path) gives the scenario model, `model.model_copy(update=...)` varies it with the file's
own checks, and `formflight.run(model)` runs it in memory.
"""

from formflight import elements, relative
from formflight._core import __version__
from formflight.errors import InputError, SimulationStopped
from formflight.gravity import Drag, Gravity
from formflight.propagation import Propagation, PropagationError, propagate, propagate_batch
from formflight.runners import Result, run
from formflight.scenario.loader import load_scenario as load

__all__ = ["__version__", "Drag", "Gravity", "InputError", "Propagation", "PropagationError", "Result",
           "SimulationStopped", "elements", "load", "propagate", "propagate_batch", "relative", "run"]
