"""The application: the ``storm`` command line (:mod:`storm_sim.app.cli`) and the demo job.

Names are imported on first use (:mod:`storm_sim._lazy`): importing this package loads no MuJoCo.
"""

from typing import TYPE_CHECKING

from storm_sim._lazy import lazy_exports

if TYPE_CHECKING:
    from storm_sim.app._demo import DemoResult as DemoResult
    from storm_sim.app._demo import run_demo as run_demo
    from storm_sim.app._demo_page import DemoSettings as DemoSettings

#: Public name -> the private module it lives in.
_EXPORTS: dict[str, str] = {
    "DemoResult": "storm_sim.app._demo",
    "DemoSettings": "storm_sim.app._demo_page",
    "run_demo": "storm_sim.app._demo",
}

__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
__all__ = list(_EXPORTS)
