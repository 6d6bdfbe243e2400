"""Chapter 4 — evidential FastSLAM with sonar (thesis Sect. 4.2–4.6, A.2, Eq. 4.12–4.65, Fig. 4.2–4.13).

* :mod:`ebf.slam.gridmap` — evidential grid maps, one binary frame per cell, rules vectorised over cells;
* :mod:`ebf.slam.motion` — the velocity motion model (Eq. 4.25–4.28);
* :mod:`ebf.slam.sonar` — forward model, importance weight and inverse model (Eq. 4.29–4.65);
* :mod:`ebf.slam.cones` — which cells lie in each sonar cone (Sect. 4.4.2, Fig. 4.7);
* :mod:`ebf.slam.fastslam` — the filter of Fig. 4.2 and the experiments' measures;
* :mod:`ebf.slam.compiled` — the filter's correction step as one compiled loop (numba; no public names).

Every public name of these modules is also a name of this package (``ebf.slam.X``); ``__all__``
lists them.
"""

from . import gridmap
from . import motion
from . import sonar
from . import cones
from . import fastslam
from . import compiled
from .gridmap import *  # noqa: F401,F403
from .motion import *  # noqa: F401,F403
from .sonar import *  # noqa: F401,F403
from .cones import *  # noqa: F401,F403
from .fastslam import *  # noqa: F401,F403

__all__ = [*gridmap.__all__, *motion.__all__, *sonar.__all__, *cones.__all__, *fastslam.__all__, *compiled.__all__]
if len(set(__all__)) != len(__all__):  # one name, one meaning
    raise ImportError(f"ebf.slam: a public name is defined twice: {sorted({n for n in __all__ if __all__.count(n) > 1})}")
