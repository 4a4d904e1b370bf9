"""Where the project's own files are: the examples shipped beside the package."""

from __future__ import annotations

import os
from pathlib import Path


def examples_dir() -> Path:
    """The examples folder: $MARCER_EXAMPLES, else the one in the source checkout."""
    env = os.environ.get("MARCER_EXAMPLES")
    if env:
        return Path(env)
    here = Path(__file__).resolve()
    for parent in here.parents:
        if (parent / "examples" / "scenes").is_dir():
            return parent / "examples"
    raise FileNotFoundError("cannot find the examples folder: set MARCER_EXAMPLES")
