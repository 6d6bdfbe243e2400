"""Figure helpers of the book (matplotlib; imported only when used).

* :mod:`ebf.plotting.belief` — Chapter 2: representations, subsets, the explorer widget;
* :mod:`ebf.plotting.slam` — Chapter 4: evidential grid maps;
* :mod:`ebf.plotting.recognition` — Chapter 5: curves, gain maps, recognition steps.

Every public name of these modules is also a name of this package (``ebf.plotting.X``); ``__all__``
lists them.
"""

from . import belief
from . import slam
from . import recognition
from .belief import *  # noqa: F401,F403
from .slam import *  # noqa: F401,F403
from .recognition import *  # noqa: F401,F403


def __getattr__(name: str):
    if name == "MassExplorer":  # built on first use, so that importing ebf.plotting does not need ipywidgets
        return belief.MassExplorer
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [*belief.__all__, *slam.__all__, *recognition.__all__]
if len(set(__all__)) != len(__all__):  # one name, one meaning
    raise ImportError(f"ebf.plotting: a public name is defined twice: {sorted({n for n in __all__ if __all__.count(n) > 1})}")
