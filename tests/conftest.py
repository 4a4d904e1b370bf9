"""Shared fixtures: paths to the examples and a writer for scene / scenario files; which
tests must run alone (`serial`)."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
import yaml

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "examples"
SCENES = EXAMPLES / "scenes"
SCENARIOS = EXAMPLES / "scenarios"

SERIAL = ("tests/ui/", "tests/ros/", "tests/speech/", "tests/language/test_llm",
          "tests/reliability/", "tests/bench/test_ros_suite.py", "tests/bench/test_soak.py")
"""Tests that race the wall clock (a browser, real-time audio, ROS nodes, a language model
server, process kills): `make test` runs them alone, after the rest has run in two processes
(pytest-xdist). The kitchen's tight spots no longer do: OMPL's budget is counted, not timed."""


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Mark the tests under SERIAL `serial`."""
    for item in items:
        path = item.path.relative_to(ROOT).as_posix()
        if path.startswith(SERIAL):
            item.add_marker(pytest.mark.serial)


@pytest.fixture
def write_yaml(tmp_path: Path) -> Callable[[str, Any], Path]:
    """Write a mapping (or raw text) as a YAML file under tmp_path and return its path."""
    def write(name: str, content: Any) -> Path:
        path = tmp_path / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(content if isinstance(content, str) else yaml.safe_dump(content))
        return path
    return write
