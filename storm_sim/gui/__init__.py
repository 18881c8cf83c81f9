"""The designer's page in the browser (STORM Sec. II-F-2): ``storm gui [NAME|FILE]``.

A local web application on viser (its client ships in its wheel: no internet): the mechanism in 3D with
its screw systems drawn as in Table I, sliders for the actuated joints re-analysed off the UI thread
(the latest slider state only), the DOF, motion type and singularity margin, and errors as a message on
the page. :class:`Design` and :class:`Snapshot` are what the page shows, computed without a browser.

Names are imported on first use (:mod:`storm_sim._lazy`): importing this package loads neither viser nor
MuJoCo.
"""

from typing import TYPE_CHECKING

from storm_sim._lazy import lazy_exports

if TYPE_CHECKING:
    from storm_sim.gui._cli import configure_gui as configure_gui
    from storm_sim.gui._cli import run_gui as run_gui
    from storm_sim.gui._page import GuiApp as GuiApp
    from storm_sim.gui._serve import GuiServer as GuiServer
    from storm_sim.gui._serve import serve as serve
    from storm_sim.gui._state import SYSTEMS as SYSTEMS
    from storm_sim.gui._state import Design as Design
    from storm_sim.gui._state import Slider as Slider
    from storm_sim.gui._state import Snapshot as Snapshot
    from storm_sim.gui._worker import LatestWorker as LatestWorker

#: Public name -> the private module it lives in.
_EXPORTS: dict[str, str] = {
    "configure_gui": "storm_sim.gui._cli",
    "run_gui": "storm_sim.gui._cli",
    "GuiApp": "storm_sim.gui._page",
    "GuiServer": "storm_sim.gui._serve",
    "serve": "storm_sim.gui._serve",
    "SYSTEMS": "storm_sim.gui._state",
    "Design": "storm_sim.gui._state",
    "Slider": "storm_sim.gui._state",
    "Snapshot": "storm_sim.gui._state",
    "LatestWorker": "storm_sim.gui._worker",
}

__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
__all__ = list(_EXPORTS)
