"""ebf — a reference implementation of belief-function (Dempster–Shafer) theory, after Reineking (2014).

The package mirrors the thesis *Belief Functions: Theory and Algorithms*; every function's docstring
names the equations it implements. Its namespace follows one rule:

**The top level** (``ebf.X``) holds every public name of the Chapter 2 core and of the modules that
all later chapters share:

==============================  ===================================================================
:mod:`ebf.frame`                frames of discernment, subsets as bitmasks (Sect. 2.1)
:mod:`ebf.mass`                 :class:`MassFunction` and its representations m, bel, pl, q, b, w
                                (Eq. 2.1–2.29, 2.46)
:mod:`ebf.transforms`           the fast zeta/Möbius transforms on dense 2^n vectors (Eq. 2.11, 2.18)
:mod:`ebf.rules`                combination rules (Sect. 2.2, Eq. 2.30–2.47)
:mod:`ebf.product`              product frames, marginalization, extension (Sect. 2.3, Eq. 2.48–2.53)
:mod:`ebf.conditioning`         Dempster's conditioning (Sect. 2.4, Eq. 2.54–2.58)
:mod:`ebf.conditional_beliefs`  conditional beliefs from singleton-conditioned ones, f-total law
                                (Sect. 2.4, Eq. 2.59–2.64)
:mod:`ebf.independence`         independence concepts (Sect. 2.5, Eq. 2.65–2.69)
:mod:`ebf.generalized_bayes`    the generalized Bayesian theorem (Sect. 2.6, Eq. 2.70–2.82)
:mod:`ebf.decision`             the pignistic transformation (Sect. 2.7, Eq. 2.83)
:mod:`ebf.uncertainty`          uncertainty measures (Sect. 2.8, Eq. 2.84–2.89)
:mod:`ebf.discounting`          Shafer's discounting
:mod:`ebf.distance`             the Euclidean distance between mass functions
:mod:`ebf.samples`              weighted focal-set samples, shared by Chapters 3–5 (Sect. 3.4, 5.3)
:mod:`ebf.sample_kernels`       the compatible-sample draw's row loops, compiled (numba; no public names)
:mod:`ebf.repetitions`          independent runs through a ``concurrent.futures`` executor, paired differences
:mod:`ebf.validation`           the argument checks every public function uses
:mod:`ebf.errors`               the error classes, all subclasses of :class:`EBFError`
==============================  ===================================================================

**Each later chapter is a subpackage**, reached as ``ebf.<chapter>.X`` and imported on first use
(so ``import ebf`` stays light): :mod:`ebf.filtering` (Chapter 3), :mod:`ebf.slam` (Chapter 4),
:mod:`ebf.recognition` (Chapter 5), and :mod:`ebf.plotting` for the book's figures (matplotlib).
Every subpackage lists its names in its own ``__all__``; :data:`SUBPACKAGES` names them in chapter
order. No public name shadows a module.
"""

from __future__ import annotations

import importlib as _importlib

from . import (conditional_beliefs, conditioning, decision, discounting, distance, errors, frame, generalized_bayes,
               independence, mass, product, repetitions, rules, samples, transforms, uncertainty, validation)
from .errors import *  # noqa: F401,F403
from .frame import *  # noqa: F401,F403
from .mass import *  # noqa: F401,F403
from .transforms import *  # noqa: F401,F403
from .rules import *  # noqa: F401,F403
from .product import *  # noqa: F401,F403
from .conditioning import *  # noqa: F401,F403
from .conditional_beliefs import *  # noqa: F401,F403
from .independence import *  # noqa: F401,F403
from .generalized_bayes import *  # noqa: F401,F403
from .decision import *  # noqa: F401,F403
from .uncertainty import *  # noqa: F401,F403
from .discounting import *  # noqa: F401,F403
from .distance import *  # noqa: F401,F403
from .samples import *  # noqa: F401,F403
from .repetitions import *  # noqa: F401,F403
from .validation import *  # noqa: F401,F403

#: the modules whose public names make up the top level, in the order of the thesis
CORE_MODULES = ("errors", "frame", "mass", "transforms", "rules", "product", "conditioning", "conditional_beliefs",
                "independence", "generalized_bayes", "decision", "uncertainty", "discounting", "distance", "samples",
                "repetitions", "validation")
#: the chapter subpackages (and the figure helpers), in chapter order; imported on first use
SUBPACKAGES = ("filtering", "slam", "recognition", "plotting")

__all__ = [name for _m in CORE_MODULES for name in globals()[_m].__all__]
if len(set(__all__)) != len(__all__):  # one name, one meaning
    raise ImportError(f"ebf: a public name is defined twice: {sorted({n for n in __all__ if __all__.count(n) > 1})}")
__version__ = "0.1.0"


def __getattr__(name: str):
    if name in SUBPACKAGES:  # lazy: the chapter subpackages load scipy and matplotlib
        return _importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module 'ebf' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *SUBPACKAGES})
