"""vibrissa: the whisker mechanics and contact detection of Claverie, Boubenec, Debrégeas, Prevost &
Wandersman, "Whisker Contact Detection of Rodents Based on Slow and Fast Mechanical Inputs",
*Front. Behav. Neurosci.* 10:251 (2017), as a numpy package on the Rust library that the
``vibrissa`` program uses. SI units everywhere (m, s, kg, N·m, rad, Hz); s is the distance from the
cone's virtual tip over L = b/α (0 at the virtual tip, 1 at the base), a contact sits at s = ε.

>>> import vibrissa
>>> w = vibrissa.Whisker.preset("rat-c1")          # Table 1
>>> round(w.length * 100, 2)                        # cone length L = b/α, in cm
4.89
>>> m = vibrissa.modes(w, "clamped-pinned", contact=0.44, count=5)   # Eq. 5
>>> len(m.frequency_hz)
5

Long calls release the GIL; bad arguments raise ``ValueError`` naming the parameter and its range.
"""

from ._core import Whisker, __version__
from . import signal
from .detection import (Detection, DetectionMap, DetectionReport, detect, detection_map,
                        sweep)
from .experiments import Event, Simulation, simulate
from .mechanics import (ContactEvent, FreeWhisking, Modes, Shock, Statics, Wavefront,
                        WhiskingRun, modes, shock, shock_profiles, statics, wavefront, whisk)
from .video import Traced, Tracked, Video, open_video, torque, trace, track
from .readers import read_dlc, read_whisk
from .render import Rendered, render, render_pad
from .reproduction import Report, reproduce

__all__ = [
    "__version__", "Whisker", "signal", "statics", "Statics", "modes", "Modes", "shock", "Shock",
    "shock_profiles", "wavefront", "Wavefront", "whisk", "FreeWhisking", "WhiskingRun",
    "ContactEvent", "simulate", "Simulation", "Event", "detect", "Detection", "DetectionReport",
    "detection_map", "DetectionMap", "sweep", "open_video", "Video", "track", "Tracked", "trace",
    "Traced", "torque", "read_whisk", "read_dlc", "render", "Rendered", "render_pad", "reproduce", "Report",
]


def __getattr__(name):
    # vibrissa.nwb needs pynwb (an optional dependency): imported on first use.
    if name == "nwb":
        import importlib

        return importlib.import_module(".nwb", __name__)
    raise AttributeError(f"module 'vibrissa' has no attribute {name!r}")
