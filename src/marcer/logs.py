"""Where the `marcer.*` loggers' records go: stderr, and a timestamped log file if asked.

Each package logs to its own stdlib logger (`marcer.dispatch`, `marcer.rules`,
`marcer.planning`, ...); only the command line decides where records go, here. Handlers
hang on the `marcer` logger, so other libraries' loggers stay as they are.
"""

from __future__ import annotations

import logging
import sys
from pathlib import Path

LEVELS = {"debug": logging.DEBUG, "info": logging.INFO, "warning": logging.WARNING,
          "error": logging.ERROR}
"""The names `--log-level` takes."""
STDERR_LEVEL = "warning"
"""What reaches stderr unless `--log-level` (or the command) says otherwise."""
FILE_LEVEL = "info"
"""What a log file records unless `--log-level` says otherwise: every decision."""
FILENAME = "marcer.log"
"""The demo's log file, next to the rule store."""
STDERR_FORMAT = "%(levelname)s %(name)s: %(message)s"
FILE_FORMAT = "%(asctime)s.%(msecs)03d %(levelname)s %(name)s: %(message)s"
DATE_FORMAT = "%Y-%m-%d %H:%M:%S"

_ROOT = logging.getLogger("marcer")
_ours: list[logging.Handler] = []
"""The handlers configure() added (replaced when it is called again, as tests do)."""


class _Stderr(logging.StreamHandler):
    """Writes to sys.stderr as it is when the record comes (tests swap it), as logging's own
    last-resort handler does."""

    def __init__(self) -> None:
        super().__init__(sys.stderr)

    @property
    def stream(self) -> object:
        """The current sys.stderr."""
        return sys.stderr

    @stream.setter
    def stream(self, _: object) -> None:
        pass


def configure(level: str | None = None, file: str | Path | None = None,
              stderr_level: str = STDERR_LEVEL) -> None:
    """Send records to stderr at `level` (default stderr_level), and to `file` if given."""
    reset()
    stderr = _Stderr()
    stderr.setFormatter(logging.Formatter(STDERR_FORMAT))
    _add(stderr, level or stderr_level)
    if file is not None:
        add_file(file, level)


def reset() -> None:
    """Take away what configure() and add_file() set up (a command's end, in tests)."""
    for handler in _ours:
        _ROOT.removeHandler(handler)
        handler.close()
    _ours.clear()
    _ROOT.setLevel(logging.NOTSET)


def add_file(path: str | Path, level: str | None = None) -> Path:
    """Also append records to a file (at `level`, default FILE_LEVEL), timestamped."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    handler = logging.FileHandler(path, encoding="utf-8")
    handler.setFormatter(logging.Formatter(FILE_FORMAT, DATE_FORMAT))
    _add(handler, level or FILE_LEVEL)
    return path


def _add(handler: logging.Handler, level: str) -> None:
    handler.setLevel(LEVELS[level])
    _ROOT.addHandler(handler)
    _ours.append(handler)
    # The logger lets through what its most talkative handler wants; each handler filters.
    _ROOT.setLevel(min(h.level for h in _ours))
