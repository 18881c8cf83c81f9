"""Files: mechanism XML, URDF and SDF import, link visuals, CSV/JSON export."""

from storm_core.io._dynamics import Dynamics as Dynamics
from storm_core.io._visuals import require_usable as require_usable
