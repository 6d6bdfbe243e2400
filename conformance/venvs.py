"""Cached virtual environments, one per library under test.

The cache lives in ``$EBF_CONFORMANCE_CACHE`` or ``~/.cache/ebf-conformance``; an environment is
reused when the requirements it was built with (recorded in ``ebf-requirements.txt`` inside it)
equal the library's pins, and rebuilt otherwise.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

from conformance.libraries import Library


def cache_dir() -> Path:
    """The directory holding the cached environments."""
    env = os.environ.get("EBF_CONFORMANCE_CACHE")
    return Path(env) if env else Path.home() / ".cache" / "ebf-conformance"


def base_python() -> str:
    """The interpreter the environments are created from (the one running this, outside any venv)."""
    return getattr(sys, "_base_executable", None) or sys.executable


def venv_python(lib: Library, root: Path | None = None) -> Path:
    """Path of the Python interpreter of ``lib``'s environment."""
    return (root or cache_dir()) / f"{lib.name}" / "bin" / "python"


def ensure_venv(lib: Library, root: Path | None = None, log=print) -> Path:
    """Create (or reuse) the environment of ``lib`` and return its interpreter.

    Raises
    ------
    subprocess.CalledProcessError
        If ``venv`` or ``pip install`` fails (the output is in the log file beside the venv).
    """
    root = root or cache_dir()
    target = root / lib.name
    marker = target / "ebf-requirements.txt"
    wanted = "\n".join(lib.requirements) + "\n"
    py = venv_python(lib, root)
    if py.exists() and marker.exists() and marker.read_text() == wanted:
        return py
    root.mkdir(parents=True, exist_ok=True)
    log(f"[{lib.name}] creating {target}")
    subprocess.run([base_python(), "-m", "venv", "--clear", str(target)], check=True)
    logfile = root / f"{lib.name}-install.log"
    with open(logfile, "w") as fh:
        subprocess.run([str(py), "-m", "pip", "install", "--disable-pip-version-check", *lib.pip_options,
                        *lib.requirements], check=True, stdout=fh, stderr=subprocess.STDOUT)
    marker.write_text(wanted)
    log(f"[{lib.name}] installed {' '.join(lib.requirements)}")
    return py
