"""`marcer ros all`: every part in one process, still over ROS; a recording from the speech node."""

from __future__ import annotations

import pytest

from marcer.ros import names
from marcer.speech.tts import synthesize
from tests.ros.conftest import RosGraph

pytestmark = pytest.mark.slow


def test_a_spoken_command_reaches_the_all_in_one_node_and_stacks(
        tmp_path_factory: pytest.TempPathFactory) -> None:
    """espeak-ng audio → speech node (wake word, pocketsphinx) → `all` → stacked in physics."""
    tmp = tmp_path_factory.mktemp("ros_all")
    wav = synthesize("hey fetch, stack the red block on the blue block", tmp / "stack.wav")
    graph = RosGraph(tmp)
    try:
        graph.start_master()
        graph.node("all")
        graph.wait(lambda: graph.try_call(names.SIM_TRUTH)["ok"], 90, "the all-in-one node")
        assert graph.support("red block") == "table"
        graph.node("speech", "--wav", str(wav))
        graph.settled_support("red block", "blue block", timeout_s=150)
        assert "user (speech): stack the red block on the blue block" in graph.log("speech")
        assert "robot: Okay." in graph.log("speech")
    finally:
        graph.close()
