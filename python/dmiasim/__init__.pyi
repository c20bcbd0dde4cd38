# Type stubs of the package dmiasim: the extension's names (_dmiasim.pyi) and the Python helpers.
import os
from typing import Optional, Union

import numpy as np
import numpy.typing as npt

from ._dmiasim import *  # noqa: F401,F403
from ._dmiasim import HAVE_RENDER as HAVE_RENDER, Simulation, __version__ as __version__

def scenarios_dir() -> str: ...
def scenario_path(name: str) -> str: ...
def render_frame(simulation: Simulation, width_px: Optional[int] = None,
                 event: Optional[int] = None) -> npt.NDArray[np.uint8]: ...
def write_png(simulation: Simulation, path: Union[str, os.PathLike[str]], width_px: Optional[int] = None,
              event: Optional[int] = None) -> None: ...
