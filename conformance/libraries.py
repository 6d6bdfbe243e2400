"""The libraries under test: PyPI pins, the adapter that maps the vectors onto each one's API.

Each entry is installed into its own virtual environment (see :mod:`conformance.run`) with
exactly these requirements, so a new release of a library or of numpy/scipy changes the table
only when the pins here are changed. numpy and scipy are pinned to the versions of the project's
environment.txt, so that every library is tested on the same numerics stack as ebf.
"""

from __future__ import annotations

from dataclasses import dataclass, field

NUMPY = "numpy==2.4.6"
SCIPY = "scipy==1.17.1"


@dataclass(frozen=True)
class Library:
    """One library under test.

    Parameters
    ----------
    name : str
        Short name used in the table and for the cached virtual environment.
    distribution : str
        The PyPI distribution name (for ``importlib.metadata.version``).
    requirements : tuple of str
        Exact pip requirements installed into the library's own venv.
    adapter : str
        Module under ``conformance/adapters`` that runs inside that venv.
    homepage : str
        Where the library lives (shown in the table).
    """

    name: str
    distribution: str
    requirements: tuple[str, ...]
    adapter: str
    homepage: str = ""
    pip_options: tuple[str, ...] = field(default_factory=tuple)


LIBRARIES: dict[str, Library] = {lib.name: lib for lib in (
    Library("pyds", "py-dempster-shafer", ("py-dempster-shafer==0.7", NUMPY, SCIPY), "pyds_adapter",
            "https://github.com/reineking/pyds"),
    Library("evtools", "evtools-dst", ("evtools-dst==0.27.1", NUMPY, SCIPY), "evtools_adapter",
            "https://pypi.org/project/evtools-dst/"),
    Library("torchbelief", "torchbelief", ("torchbelief==0.3.0", "torch==2.13.0", NUMPY), "torchbelief_adapter",
            "https://pypi.org/project/torchbelief/"),
    Library("pybelief", "pybelief", ("pybelief==0.1.0",), "pybelief_adapter",
            "https://pypi.org/project/pybelief/"),
    Library("evidencelib", "evidencelib", ("evidencelib==1.3.0",), "evidencelib_adapter",
            "https://pypi.org/project/evidencelib/"),
    Library("dstz", "dstz", ("dstz==0.0.7", NUMPY), "dstz_adapter",
            "https://pypi.org/project/dstz/"),
    Library("tensorbelieffunction", "TensorBeliefFunction",
            ("tensorbelieffunction==0.0.8", NUMPY, SCIPY, "scikit-learn==1.8.0"), "tensorbelieffunction_adapter",
            "https://pypi.org/project/tensorbelieffunction/"),
)}
