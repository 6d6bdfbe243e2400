"""Chapter 3 — evidential particle filtering (thesis Sect. 3.3–3.6, Eq. 3.1–3.53, Fig. 3.2–3.12).

Three filters on the same problem, with one naming scheme: the filter's prefix, then the step
(``*_predict``, ``*_correct``, ``*_update`` = predict then correct, ``*_filter`` = a whole run):

* ``exact_*`` — the exact evidential filter on small frames (:mod:`ebf.filtering.exact`, Sect. 3.3);
  ``bayes_*`` — the exact Bayesian filter it reduces to (same module);
* ``epf_*`` — the evidential particle filter on focal-set samples (:mod:`ebf.filtering.particle`,
  Sect. 3.4–3.5; the samples themselves are :mod:`ebf.samples`);
* ``bpf_*`` — the Bayesian SIR particle filter (:mod:`ebf.filtering.bayes_particle`).

Every public name of these modules is also a name of this package (``ebf.filtering.X``); ``__all__``
lists them.
"""

from . import exact
from . import particle
from . import bayes_particle
from .exact import *  # noqa: F401,F403
from .particle import *  # noqa: F401,F403
from .bayes_particle import *  # noqa: F401,F403

__all__ = [*exact.__all__, *particle.__all__, *bayes_particle.__all__]
if len(set(__all__)) != len(__all__):  # one name, one meaning
    raise ImportError(f"ebf.filtering: a public name is defined twice: {sorted({n for n in __all__ if __all__.count(n) > 1})}")
