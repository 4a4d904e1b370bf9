"""`marcer ros NODE` for a node that does not simulate loads no simulator: pybullet's C code
prints its build banner on stdout when imported."""

from __future__ import annotations

import subprocess
import sys

import pytest

from tests.conftest import ROOT

# Each node's part, imported alone in a fresh interpreter, as `marcer ros NODE` imports it.
PARTS = ["speech", "rule_generator", "rule_monitor", "scene_graph", "perception", "camera",
         "dispatcher"]


@pytest.mark.parametrize("part", PARTS)
def test_nodes_that_do_not_simulate_import_no_simulator(part: str) -> None:
    out = subprocess.run([sys.executable, "-X", "importtime", "-c",
                          f"import marcer.ros.parts.{part}"], capture_output=True, text=True,
                         timeout=120, cwd=ROOT)
    assert out.returncode == 0, out.stderr[-2000:]
    timed = [line for line in out.stderr.splitlines() if line.startswith("import time:")]
    imported = {line.rsplit("|", 1)[1].strip().split(".")[0] for line in timed}
    assert "pybullet" not in imported
    assert out.stdout == ""
