"""Chapter 5 — active evidential recognition (thesis Sect. 5.1–5.6, Eq. 5.1–5.43, Fig. 5.3–5.13).

* :mod:`ebf.recognition.learning` — belief functions from data (ML, Laplace, IDM, BelMax, MCD; Sect. 5.4);
* :mod:`ebf.recognition.inference` — exact and importance-sampling updates, GBT closed forms (Sect. 5.3);
* :mod:`ebf.recognition.information_gain` — expected gain, exact, approximate and sampled (Sect. 5.2);
* :mod:`ebf.recognition.active` — the recognition loop and its evaluation (Sect. 5.5–5.6).

Every public name of these modules is also a name of this package (``ebf.recognition.X``); ``__all__``
lists them.
"""

from . import learning
from . import inference
from . import information_gain
from . import active
from .learning import *  # noqa: F401,F403
from .inference import *  # noqa: F401,F403
from .information_gain import *  # noqa: F401,F403
from .active import *  # noqa: F401,F403

__all__ = [*learning.__all__, *inference.__all__, *information_gain.__all__, *active.__all__]
if len(set(__all__)) != len(__all__):  # one name, one meaning
    raise ImportError(f"ebf.recognition: a public name is defined twice: {sorted({n for n in __all__ if __all__.count(n) > 1})}")
